"""Building the objects of a run from a validated scenario.

Nothing here validates: the scenario was checked completely before (schema and
physics), so building only translates. Gravity goes to the body's ``gravity=``
option (never into the force models), so it is counted once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import aero
from ..bodies import RigidBody, RigidBody3DoF
from ..environment import (
    ConstantAtmosphere,
    ConstantWind,
    Environment,
    FlatEarthAltitude,
    J2Gravity,
    PointMassGravity,
    ProfileWind,
    SphericalEarthAltitude,
    StandardAtmosphere1976,
    UniformGravity,
)
from ..forcemodels import (
    BurningMassModel,
    CompositeForces,
    ConstantForce,
    ConstantMoment,
    DampingMoments,
    Drag,
    NormalForce,
    Parachute,
    Propellant,
    Thrust,
)
from ..inertia import Inertia
from ..launch import launch_orientation
from ..quaternion import Quaternion
from ..simulation.events import Apogee, Event, GroundImpact
from ..simulation.probes import StandardProbe
from ..simulation.runner import Simulation
from ..states import RigidBodyState, RigidBodyState3DoF
from ..vector import AngularVelocity, Vector

__all__ = ["PROBE_UNITS", "BodyModel", "ScenarioRun", "body_mass", "build_body", "build_environment",
           "build_run", "chosen_forces", "flight_metadata", "initial_state", "scenario_probes"]  # fmt: skip

PROBE_UNITS = {
    "altitude": "m", "airspeed": "m/s", "mach": "-", "dynamic_pressure": "Pa", "density": "kg/m^3",
    "total_angle_of_attack": "rad", "angle_of_attack": "rad", "sideslip": "rad", "mass": "kg", "thrust": "N",
}  # fmt: skip


@dataclass(frozen=True)
class ScenarioRun:
    """What a scenario builds: ready to :meth:`run`."""

    environment: Environment
    forces: CompositeForces
    mass: Any
    body: Any
    simulation: Any
    thrusts: tuple[Thrust, ...]
    flight: Any = None

    def run(self) -> Any:
        """Run the simulation; returns its :class:`~rigidmotion.simulation.runner.SimulationResult`
        (a :class:`~rigidmotion.simulation.flight.FlightResult` for a flight in phases: then
        ``simulation`` is the :class:`~rigidmotion.simulation.flight.Flight`)."""
        return self.simulation.run_detailed()


@dataclass(frozen=True)
class BodyModel:
    """A body built from scenario data, with its force composite, mass model and thrust blocks."""

    body: Any
    forces: CompositeForces
    mass: Any
    thrusts: tuple[Thrust, ...]


def build_environment(env: dict, resources: dict) -> Environment:
    atmosphere_spec, gravity_spec, wind_spec = env["atmosphere"], env["gravity"], env["wind"]
    model = atmosphere_spec["model"]
    if model == "USSA76":
        atmosphere: Any = StandardAtmosphere1976(outside=atmosphere_spec["outside"])
    elif model == "constant":
        atmosphere = ConstantAtmosphere(atmosphere_spec["temperature"], atmosphere_spec["pressure"],
                                        density=atmosphere_spec["density"],
                                        speed_of_sound=atmosphere_spec["speed_of_sound"])  # fmt: skip
    else:
        atmosphere = resources["atmosphere"]
    model = gravity_spec["model"]
    if model == "uniform":
        gravity: Any = UniformGravity(Vector(0.0, 0.0, -gravity_spec["g"]))
        altitude: Any = FlatEarthAltitude(env["elevation"])
    elif model == "point_mass":
        gravity = PointMassGravity(gravity_spec["mu"])
        altitude = SphericalEarthAltitude(gravity_spec["radius"])
    else:
        gravity = J2Gravity(gravity_spec["mu"], gravity_spec["radius"], gravity_spec["j2"])
        altitude = SphericalEarthAltitude(gravity_spec["radius"])
    model = wind_spec["model"]
    wind: Any = None
    if model == "constant":
        wind = ConstantWind(Vector(*wind_spec["velocity"]))
    elif model == "profile":
        wind = ProfileWind(wind_spec["altitudes"], wind_spec["velocities"], outside=wind_spec["outside"])
    return Environment(atmosphere, gravity, wind, altitude)


def _coefficient(value: Any) -> Any:
    return value if isinstance(value, float) else (value["mach"], value["values"])


def _optional_vector(value: Any) -> Vector | None:
    return None if value is None else Vector(*value)


def _force(spec: dict, axes: aero.BodyAxes) -> Any:
    kind = spec["type"]
    location = _optional_vector(spec.get("location"))
    if kind == "constant_force":
        return ConstantForce(Vector(*spec["force"]), spec["frame"], location)
    if kind == "constant_moment":
        return ConstantMoment(Vector(*spec["moment"]), spec["frame"])
    if kind == "drag":
        return Drag(_coefficient(spec["cd"]), spec["reference_area"], location)
    if kind == "normal_force":
        return NormalForce(_coefficient(spec["cn_alpha"]), spec["reference_area"], location, axes)
    return DampingMoments(spec["reference_area"], spec["reference_length"], spec["clp"], spec["cmq"],
                          spec["cnr"], spec["roll_reference_length"], axes)  # fmt: skip


def _blocks(data: dict, resources: dict, axes: aero.BodyAxes, indices: Any = None,
            deployed: dict[int, float] | None = None
            ) -> tuple[list[Any], list[Any], list[Thrust]]:  # fmt: skip
    """(force models, propellants, thrust models) of the forces ``indices`` (default all), in scenario order.

    ``deployed`` gives the deployment time of each parachute (default: the start time).
    """
    blocks, propellants, thrusts = [], [], []
    six_dof = data["body"]["kind"] == "6dof"
    for i in _indices(data, indices):
        spec = data["forces"][i]
        if spec["type"] == "parachute":
            deploy = (deployed or {}).get(i, data["initial"]["time"])
            location = _optional_vector(spec.get("location"))
            inflation = spec["inflation_time"], spec["inflation_exponent"]
            blocks.append(Parachute(spec["cd_area"], deploy, *inflation, location))
            continue
        if spec["type"] != "thrust":
            blocks.append(_force(spec, axes))
            continue
        key = f"forces[{i}]"
        curve = resources["curves"][key]
        direction = _optional_vector(spec["direction"]) or (
            axes.forward if six_dof else Vector(0.0, 0.0, 1.0)
        )
        thrust = Thrust(curve, direction, _optional_vector(spec["location"]), spec["ignition_time"])
        blocks.append(thrust)
        thrusts.append(thrust)
        grain = _propellant(spec, key, resources)
        if grain is not None:
            propellants.append(grain)
    return blocks, propellants, thrusts


def _indices(data: dict, indices: Any) -> Any:
    """The forces ``indices`` in scenario order (default all)."""
    return range(len(data["forces"])) if indices is None else sorted(indices)


def _propellant(spec: dict, key: str, resources: dict) -> Propellant | None:
    """The propellant of the thrust force ``spec`` (``key`` is ``forces[i]``), or None without one."""
    if not spec["propellant_mass"] > 0.0:
        return None
    grain = resources["propellants"].get(key)
    if grain is None:  # 3-DoF: only the mass matters
        grain = Inertia(spec["propellant_mass"], Vector(), (1.0, 1.0, 1.0))
    return Propellant(grain, resources["curves"][key], spec["ignition_time"])


def chosen_forces(data: dict) -> list[int] | None:
    """The indices of the forces that act on a run without phases (``body.forces``), None for all."""
    names = data["body"].get("forces")
    if names is None:
        return None
    from .flight_checks import force_names

    return [i for i, name in enumerate(force_names(data)) if name in set(names)]


def body_mass(data: dict, resources: dict, propellants: list[Propellant] | None = None) -> Any:
    """The body's mass model of a run without phases, as :func:`build_run` makes it.

    A :class:`~rigidmotion.forcemodels.BurningMassModel` of the dry inertia and the
    ``propellants`` (default: those of the :func:`chosen_forces`), or the dry
    :class:`~rigidmotion.inertia.Inertia` when there are none. ``resources`` are what
    the validation read (``resources["dry"]``, the propellant grains and curves).
    """
    if propellants is None:
        forces, chosen = data["forces"], _indices(data, chosen_forces(data))
        found = (_propellant(forces[i], f"forces[{i}]", resources) for i in chosen
                 if forces[i]["type"] == "thrust")  # fmt: skip
        propellants = [grain for grain in found if grain is not None]
    dry = resources.get("dry") or Inertia(data["body"]["mass"], Vector(), (1.0, 1.0, 1.0))
    return BurningMassModel(dry, propellants) if propellants else dry


def initial_state(data: dict, orientation: Quaternion | None = None) -> Any:
    """The initial state of validated ``data`` (``orientation`` replaces an attitude it does not give)."""
    state = _initial_state(data)
    initial = data["initial"]
    if orientation is None or data["body"]["kind"] == "3dof":
        return state
    if any(initial.get(key) is not None for key in ("quaternion", "euler_deg", "elevation_deg")):
        return state
    return RigidBodyState(state.position, state.velocity, orientation, state.angular_velocity)


def _initial_state(data: dict) -> Any:
    initial = data["initial"]
    position, velocity = Vector(*initial["position"]), Vector(*initial["velocity"])
    if data["body"]["kind"] == "3dof":
        return RigidBodyState3DoF(position, velocity)
    if initial["quaternion"] is not None:
        orientation = Quaternion(*initial["quaternion"]).normalized()
    elif initial["elevation_deg"] is not None:  # azimuth_deg may be omitted only for a vertical launch
        orientation = launch_orientation(initial["elevation_deg"], initial["azimuth_deg"] or 0.0,
                                         _axes(data["body"]))  # fmt: skip
    else:
        roll, pitch, yaw = (math.radians(a) for a in initial["euler_deg"] or (0.0, 0.0, 0.0))
        orientation = Quaternion.from_euler(roll, pitch, yaw)
    if initial["angular_velocity_deg"] is not None:
        rates = AngularVelocity(*(math.radians(r) for r in initial["angular_velocity_deg"]))
    else:
        rates = AngularVelocity(*(initial["angular_velocity"] or (0.0, 0.0, 0.0)))
    return RigidBodyState(position, velocity, orientation, rates)


def _events(data: dict, environment: Environment) -> list[Event]:
    end = data["end"]
    flat = data["environment"]["gravity"]["model"] == "uniform"
    terminal = end["apogee"] == "stop"
    events: list[Event] = []
    if end["ground_impact"]:
        altitude = None if flat else environment.altitude_function
        events.append(GroundImpact(end["ground_altitude"], altitude_model=altitude))
    events.append(Apogee(terminal=terminal, radial=not flat))
    return events


def _axes(body: dict) -> aero.BodyAxes:
    return aero.AIRCRAFT_AXES if body["axes"] == "aircraft" else aero.MAPLEAF_AXES


def flight_metadata(data: dict) -> dict[str, Any]:
    """What a trajectory needs to know of its frame (see :mod:`rigidmotion.simulation.flightpath`).

    Flat Earth: ``launch_site`` (the pad's altitude above sea level, ``environment.elevation``,
    and its latitude and longitude when given); Earth-centred: ``earth_radius_m``. And
    ``body_axes``.
    """
    env = data["environment"]
    gravity = env["gravity"]
    out: dict[str, Any] = {"body_axes": data["body"]["axes"] or "rocket"}
    if gravity["model"] == "uniform":
        out["frame"] = "flat_earth"
        out["launch_site"] = {"altitude_asl_m": env["elevation"], "latitude_deg": env["latitude_deg"],
                              "longitude_deg": env["longitude_deg"]}  # fmt: skip
    else:
        out.update(frame="earth_centred", earth_radius_m=gravity["radius"])
    return out


def default_probes(data: dict) -> list[str]:
    """The probes recorded when ``output.probes`` is not given.

    On a flat Earth the trajectory carries ``altitude_agl`` and ``altitude_asl``, so the
    ``altitude`` probe (the environment's altitude: above sea level) is left out.
    """
    flat = data["environment"]["gravity"]["model"] == "uniform"
    names = ["airspeed", "mach", "dynamic_pressure"] if flat else ["altitude", "airspeed", "mach",
                                                                   "dynamic_pressure"]  # fmt: skip
    if data["body"]["kind"] == "6dof":
        names.append("total_angle_of_attack")
    if any(f["type"] == "thrust" for f in data["forces"]):
        names += ["mass", "thrust"]
    return names


def _probes(names: list[str], env: Environment, mass: Any, thrusts: list[Thrust], axes: Any) -> dict:
    return {name: StandardProbe(name, env, mass, thrusts, axes) for name in names}


def scenario_probes(data: dict, env: Environment, mass: Any, thrusts: Any, axes: Any) -> dict:
    """The probes ``output.probes`` (or the default ones) of a body with ``mass`` and ``thrusts``."""
    names = data["output"]["probes"] if data["output"]["probes"] is not None else default_probes(data)
    return _probes(names, env, mass, list(thrusts), axes)


def build_body(data: dict, resources: dict, environment: Environment, *, indices: Any, dry: Any, state: Any,
               t0: float, integrator: dict, rail: Any = None,
               deployed: dict[int, float] | None = None) -> BodyModel:  # fmt: skip
    """The body of validated ``data`` with the forces ``indices`` and dry mass properties ``dry``.

    ``dry`` is an Inertia (6-DoF) or a mass (3-DoF); ``integrator`` holds ``method``,
    ``rtol``, ``atol`` and optionally ``max_step``, ``min_step``; ``rail`` a
    :class:`~rigidmotion.bodies.LaunchRail` constraint.
    """
    six_dof = data["body"]["kind"] == "6dof"
    axes = aero.AIRCRAFT_AXES if data["body"]["axes"] == "aircraft" else aero.MAPLEAF_AXES
    blocks, propellants, thrusts = _blocks(data, resources, axes, indices, deployed)
    if not isinstance(dry, Inertia):
        dry = Inertia(float(dry), Vector(), (1.0, 1.0, 1.0))
    mass: Any = BurningMassModel(dry, propellants) if propellants else dry
    forces = CompositeForces(blocks, environment, mass if six_dof else None)
    options = {"rtol": integrator["rtol"], "atol": integrator["atol"]}
    options.update({k: integrator[k] for k in ("max_step", "min_step") if integrator.get(k) is not None})
    method = integrator["method"]
    if six_dof:
        gravity = environment.gravity
        body: Any = RigidBody(state, forces, mass, method, t0, gravity, constraint=rail, **options)
    else:
        point_mass = mass.point_mass if propellants else dry.mass
        body = RigidBody3DoF(state, forces, point_mass, method, t0, environment.gravity, constraint=rail,
                             **options)
    return BodyModel(body, forces, mass, tuple(thrusts))


def build_run(data: dict, resources: dict, metadata: dict[str, Any]) -> ScenarioRun:
    """The environment, forces, mass model, body and simulation of validated scenario ``data``."""
    if data["rail"]["length"] is not None or data["phases"]:
        from .flight_build import build_flight

        return build_flight(data, resources, metadata)
    body_spec, integrator, end, output = data["body"], data["integrator"], data["end"], data["output"]
    six_dof = body_spec["kind"] == "6dof"
    axes = _axes(body_spec)
    environment = build_environment(data["environment"], resources)
    blocks, propellants, thrusts = _blocks(data, resources, axes, chosen_forces(data))
    mass = body_mass(data, resources, propellants)
    forces = CompositeForces(blocks, environment, mass if six_dof else None)
    options = {"rtol": integrator["rtol"], "atol": integrator["atol"]}
    options.update({k: integrator[k] for k in ("max_step", "min_step") if integrator[k] is not None})
    state, t0 = _initial_state(data), data["initial"]["time"]
    if six_dof:
        body: Any = RigidBody(state, forces, mass, integrator["method"], t0, environment.gravity, **options)
    else:
        point_mass = mass.point_mass if propellants else body_spec["mass"]
        body = RigidBody3DoF(
            state, forces, point_mass, integrator["method"], t0, environment.gravity, **options
        )
    names = output["probes"] if output["probes"] is not None else default_probes(data)
    probes = _probes(names, environment, mass, thrusts, axes)
    interval = output["interval"]
    output_times = None
    if interval is not None:
        output_times = t0 + interval * np.arange(1, math.floor((end["t_end"] - t0) / interval) + 1)
        output_times = output_times[output_times <= end["t_end"]]
    units = {name: PROBE_UNITS[name] for name in names}
    simulation = Simulation(body, end["t_end"], events=_events(data, environment), probes=probes,
                            output_times=output_times, record_steps=output["record_steps"],
                            dt=integrator["dt"], max_steps=integrator["max_steps"],
                            metadata={**metadata, **flight_metadata(data), "units": units},
                            engine=integrator["engine"])  # fmt: skip
    return ScenarioRun(environment, forces, mass, body, simulation, tuple(thrusts))
