"""The compiled twin of a body built from the library's blocks.

:func:`compile_plan` reads the objects a Python user or a scenario builds (a
:class:`~rigidmotion.RigidBody` or :class:`~rigidmotion.RigidBody3DoF` whose forces
are a :class:`~rigidmotion.forcemodels.CompositeForces` of library force models,
the library's environment and mass models, its events and probes) and packs their
parameters into one float64 vector for the jitted
:func:`~rigidmotion.compiled.scenario_model.scenario_model`. Anything else (a user
callback, an unknown block) raises :class:`~rigidmotion.errors.NotCompilable` naming
the object and why; the Python path still runs it.

Model contract (what an engine calls)::

    model(t, s, p, out)     s: 13 values r, v, q (w, x, y, z), w_body (6-DoF) or 6 values r, v
      out[0:3]   force: body axes (6-DoF) or global (3-DoF), N
      out[3:6]   moment about the current CG, body axes, N m
      out[6:9]   global acceleration added to F/m (gravity), m/s^2
      out[9]     mass, kg
      out[10:16] tensor about the CG (xx, xy, xz, yy, yz, zz); out[16:22] its rate
      out[22]    fault code (0 ok; FAULT_TABLE, FAULT_ALTITUDE, FAULT_GRAVITY: the
                 Python path raises there)
      out[23]    reserved (0)
    probes(t, s, p, values) fills values[0:len(probe_names)] (NaN where Python raises)

Events are rows ``(kind, index, value, direction, terminal)`` of
:attr:`CompiledPlan.event_table`: ``g = quantity - value`` with the quantity the time
(kind 0), the physical state component ``index`` (kind 1) or the probe column
``index`` (kind 2).
"""

from __future__ import annotations

import sys
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..aero import MAPLEAF_AXES, BodyAxes
from ..bodies import RigidBody, RigidBody3DoF
from ..bodies.equations import equations_of
from ..environment import (
    ConstantAtmosphere,
    ConstantWind,
    FlatEarthAltitude,
    J2Gravity,
    PointMassGravity,
    ProfileWind,
    SphericalEarthAltitude,
    StandardAtmosphere1976,
    TableAtmosphere,
    UniformGravity,
)  # fmt: skip
from ..errors import NotCompilable
from ..forcemodels import (
    BurningMassModel,
    CompositeForces,
    ConstantForce,
    ConstantMoment,
    DampingMoments,
    Drag,
    InterpolatedMassModel,
    MassModel,
    NormalForce,
    Parachute,
    Thrust,
)  # fmt: skip
from ..inertia import Inertia
from ..simulation.events import STATE_COMPONENTS, Apogee, GroundImpact, RailExit, Threshold
from ..simulation.probes import StandardProbe
from ..vector import Vector
from . import scenario_model as sm
from .scenario_model import (
    FAULT_ALTITUDE,
    FAULT_GRAVITY,
    FAULT_TABLE,
    MODEL_OUTPUTS,
    OUT_FAULT,
    OUT_FORCE,
    OUT_GRAVITY,
    OUT_MASS,
    OUT_MOMENT,
    OUT_TENSOR,
    OUT_TENSOR_RATE,
    scenario_model,
    scenario_probes,
)  # fmt: skip

__all__ = [
    "FAULT_ALTITUDE",
    "FAULT_GRAVITY",
    "FAULT_TABLE",
    "MODEL_OUTPUTS",
    "OUT_FAULT",
    "OUT_FORCE",
    "OUT_GRAVITY",
    "OUT_MASS",
    "OUT_MOMENT",
    "OUT_TENSOR",
    "OUT_TENSOR_RATE",
    "CompiledPlan",
    "compile_plan",
    "mass_record",
]


@dataclass(frozen=True)
class CompiledPlan:
    """A body's compiled twin: the jitted model and probes, its parameters, events and start.

    Attributes
    ----------
    model, probes_function
        Module-level jitted functions ``model(t, s, p, out)`` and ``probes(t, s, p, values)``.
    six_dof : bool
    params : ndarray
        The float64 parameter vector ``p`` (contiguous).
    probe_names : tuple of str
        The columns ``probes_function`` fills, in order (requested probes, then the
        probes the events need).
    event_table : ndarray, shape (n_events, 5)
        ``kind, index, value, direction, terminal`` per event (module docstring).
    event_names : tuple of str
    state : ndarray
        The physical start state (13 or 6 values).
    t0 : float
        Start time, s.
    """

    model: Any
    probes_function: Any
    six_dof: bool
    params: np.ndarray
    probe_names: tuple[str, ...]
    event_table: np.ndarray
    event_names: tuple[str, ...]
    state: np.ndarray
    t0: float


def _ten(inertia: Inertia) -> list[float]:
    t = inertia.tensor_tuple
    return [inertia.mass, *inertia.cg, t[0], t[1], t[2], t[4], t[5], t[8]]


def _curve(curve: Any) -> list[float]:
    return [float(len(curve.times)), *curve.times, *curve.thrusts, *curve.cumulative]


class _Packer:
    """Builds ``p``: a header and records appended after it."""

    def __init__(self) -> None:
        self.header = [0.0] * sm.HEADER
        self.records: list[float] = []

    def add(self, values: Iterable[float]) -> int:
        offset = sm.HEADER + len(self.records)
        self.records.extend(float(v) for v in values)
        return offset

    def vector(self) -> np.ndarray:
        return np.ascontiguousarray(np.array(self.header + self.records, dtype=np.float64))


def _altitude_record(model: Any, what: str) -> list[float]:
    if type(model) is FlatEarthAltitude:
        return [0.0, model.elevation]
    if type(model) is SphericalEarthAltitude:
        return [1.0, model.radius]
    raise NotCompilable(f"{what} is {model!r}, not FlatEarthAltitude or SphericalEarthAltitude")


def _environment(packer: _Packer, env: Any) -> None:
    h = packer.header
    h[sm.H_ALT_KIND], h[sm.H_ALT] = _altitude_record(env.altitude_function, "environment.altitude")
    atmosphere = env.atmosphere
    h[sm.H_ATM_RAISE] = 1.0 if atmosphere.outside == "raise" else 0.0
    # An unbounded side is +-inf; the engine takes finite parameters only, and +-float max bounds
    # every finite altitude exactly as +-inf does (a non-finite altitude is a fault anyway).
    lo, hi = atmosphere.altitude_range
    h[sm.H_ATM_LO], h[sm.H_ATM_HI] = max(lo, -sys.float_info.max), min(hi, sys.float_info.max)
    h[sm.H_ATM_GAS], h[sm.H_ATM_GAS + 1] = atmosphere.gas_constant, atmosphere.gamma
    if type(atmosphere) is ConstantAtmosphere:
        h[sm.H_ATM_VALUES : sm.H_ATM_VALUES + 5] = atmosphere.properties(0.0)
    elif type(atmosphere) is StandardAtmosphere1976:
        h[sm.H_ATM_KIND] = 1.0
    elif type(atmosphere) is TableAtmosphere:
        keys, t, logp, logr, a, mu = atmosphere.columns
        h[sm.H_ATM_KIND] = 2.0
        record = [len(keys), len(logr), len(a), len(mu), *keys, *t, *logp, *logr, *a, *mu]
        h[sm.H_ATM_TABLE] = packer.add(record)
    else:
        raise NotCompilable(
            f"environment.atmosphere is {atmosphere!r}, which the compiled engine does not know"
        )
    wind = env.wind
    if type(wind) is ConstantWind:
        h[sm.H_WIND : sm.H_WIND + 3] = wind.vector
    elif type(wind) is ProfileWind:
        keys, east, north, up = wind.columns
        h[sm.H_WIND_KIND], h[sm.H_WIND_RAISE] = 1.0, float(wind.outside == "raise")
        h[sm.H_WIND_TABLE] = packer.add([len(keys), *keys, *east, *north, *up])
    else:
        raise NotCompilable(f"environment.wind is {wind!r}, a user callback the compiled engine cannot run")


def _gravity(packer: _Packer, gravity: Any) -> None:
    h = packer.header
    if gravity is None:
        return
    if isinstance(gravity, Vector) or (isinstance(gravity, tuple | list) and len(gravity) == 3):
        h[sm.H_G : sm.H_G + 3] = gravity
    elif type(gravity) is UniformGravity:
        h[sm.H_G : sm.H_G + 3] = gravity.vector
    elif type(gravity) is PointMassGravity:
        h[sm.H_G_KIND], h[sm.H_G] = 1.0, gravity.mu
    elif type(gravity) is J2Gravity:
        h[sm.H_G_KIND] = 2.0
        h[sm.H_G : sm.H_G + 3] = gravity.mu, gravity.radius, gravity.j2
    else:
        raise NotCompilable(f"gravity is {gravity!r}, a user callback the compiled engine cannot run")


def _mass_model(packer: _Packer, mass: Any, what: str, six_dof: bool) -> Any:
    """Pack the body's mass (a number, an Inertia, a MassModel or, for 3-DoF, its point_mass).

    Returns the mass model object (for identity checks), or None when constant.
    """
    h = packer.header
    model = mass
    owner = getattr(mass, "__self__", None)
    if isinstance(owner, MassModel) and getattr(mass, "__name__", "") == "point_mass":
        model = owner
    elif isinstance(mass, MassModel) and not six_dof:
        raise NotCompilable(f"{what} is {mass!r}: a 3-DoF body needs its point_mass")
    if isinstance(model, int | float) and not isinstance(model, bool):
        h[sm.H_M_DATA] = packer.add([model, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 1.0])
    elif isinstance(model, Inertia):
        h[sm.H_M_DATA] = packer.add(_ten(model))
    elif type(model) is BurningMassModel:
        acc, grains, full, dry = model.compiled_parameters()
        record = [*acc, len(grains), *_ten(full), *_ten(dry)]
        for times, thrusts, cumulative, ignition, grain in grains:
            record += [ignition, len(times), *times, *thrusts, *cumulative, *grain]
        h[sm.H_M_KIND], h[sm.H_M_DATA] = 1.0, packer.add(record)
    elif type(model) is InterpolatedMassModel:
        start, change, full, empty = model.compiled_parameters()
        record = [*start, *change, *_ten(full), *_ten(empty), model.ignition_time, *_curve(model.curve)]
        h[sm.H_M_KIND], h[sm.H_M_DATA] = 2.0, packer.add(record)
    else:
        raise NotCompilable(f"{what} is {_describe(mass)}, which the compiled engine cannot run")
    return model if isinstance(model, MassModel) else None


def mass_record(mass: Any, six_dof: bool) -> tuple[float, list[float]]:
    """``(kind, record)``: how :func:`compile_plan` packs the body's mass ``mass`` into ``p``.

    ``kind`` goes to ``p[H_M_KIND]`` and ``record`` starts at ``p[H_M_DATA]``; ``mass``
    is what the body was built with (an Inertia, a mass, a MassModel, or for a 3-DoF
    body its ``point_mass``). An ensemble whose draws change only the mass rewrites
    this record instead of compiling the whole body again.
    """
    packer = _Packer()
    _mass_model(packer, mass, "inertia" if six_dof else "mass", six_dof)
    return packer.header[sm.H_M_KIND], packer.records


def _describe(value: Any) -> str:
    name = getattr(value, "__qualname__", None) or getattr(value, "__name__", None)
    return f"a user callback {name!r}" if callable(value) and name else repr(value)


def _coefficient(coefficient: Any) -> list[float]:
    if coefficient.is_constant:
        return [0.0, coefficient.values, 0.0]
    keys, values = coefficient.values
    return [1.0, 0.0, len(keys), *keys, *values]


def _located(location: Any) -> list[float]:
    return [0.0, 0.0, 0.0, 0.0] if location is None else [1.0, *location]


def _block(block: Any, i: int, six_dof: bool) -> list[float]:
    """The record of force block ``i`` (the layouts: the block functions of :mod:`.scenario_model`)."""
    kind = type(block)
    if not six_dof and block.needs_attitude:
        raise NotCompilable(f"forces[{i}] {block!r} needs a 6-DoF body (the Python path raises too)")
    if kind is ConstantForce:
        return [sm.CONSTANT_FORCE, *_located(block.location), float(block.frame == "global"), *block.force]
    if kind is ConstantMoment:
        return [sm.CONSTANT_MOMENT, *_located(None), float(block.frame == "global"), *block.moment]
    if kind is Drag:
        return [sm.DRAG, *_located(block.location), block.reference_area, 0.0, 0.0, 0.0,
                *_coefficient(block.cd)]  # fmt: skip
    if kind is Parachute:
        return [sm.PARACHUTE, *_located(block.location), block.cd_area, block.deploy_time,
                block.inflation_time, block.exponent]  # fmt: skip
    if kind is NormalForce:
        return [sm.NORMAL_FORCE, *_located(block.location), block.reference_area, *block.axes.forward,
                *_coefficient(block.cn_alpha)]  # fmt: skip
    if kind is DampingMoments:
        record = [sm.DAMPING, *_located(None), block.reference_area]
        for axis, length, coefficient in block.damping_axes:
            record += [*axis, length, coefficient]
        return record
    if kind is Thrust:
        return [sm.THRUST, *_located(block.location), *block.direction, block.ignition_time,
                *_curve(block.curve)]  # fmt: skip
    raise NotCompilable(f"forces[{i}] is {_describe(block)} ({kind.__name__}), which the compiled engine "
                        "does not know")  # fmt: skip


def _forces(packer: _Packer, forces: Any, body_mass: Any, six_dof: bool) -> list[int]:
    """Pack the composite's blocks; returns their record offsets."""
    if not isinstance(forces, CompositeForces):
        raise NotCompilable(f"forces is {_describe(forces)}, a user callback the compiled engine cannot run")
    h = packer.header
    mass = forces.mass
    if mass is None or isinstance(mass, Inertia):
        h[sm.H_CG : sm.H_CG + 3] = (0.0, 0.0, 0.0) if mass is None else tuple(mass.cg)
    elif mass is body_mass:
        h[sm.H_CG_KIND] = 1.0
    else:
        raise NotCompilable(f"forces.mass {mass!r} is a mass model other than the body's inertia")
    offsets = [packer.add(_block(block, i, six_dof)) for i, block in enumerate(forces.models)]
    h[sm.H_CONDITIONS] = float(any(block.needs_conditions for block in forces.models))
    h[sm.H_NBLOCKS], h[sm.H_BLOCKS] = len(offsets), packer.add(offsets)
    return offsets


def _probe_record(probe: Any, column: str, env: Any, body_mass: Any, offsets: dict[int, int]) -> list[float]:
    """The record of a StandardProbe (layouts in :func:`scenario_model._probe`)."""
    if not isinstance(probe, StandardProbe):
        raise NotCompilable(f"probe {column!r} is {_describe(probe)}, a user callback the compiled engine "
                            "cannot run")  # fmt: skip
    name = probe.name
    if probe.environment is not env:
        raise NotCompilable(f"probe {column!r} reads an environment other than the forces' own")
    code = sm.PROBE_CODES[name]
    if name == "altitude":
        return [code, *_altitude_record(env.altitude_function, "environment.altitude")]
    if name in ("total_angle_of_attack", "angle_of_attack", "sideslip"):
        axes = probe.axes
        return [code, *axes.forward, *axes.alpha_axis, *axes.beta_axis]
    if name == "mass":
        mass = probe.mass
        if isinstance(mass, MassModel):
            if mass is not body_mass:
                raise NotCompilable(f"probe {column!r} reads a mass model other than the body's")
            return [code, 1.0, 0.0]
        return [code, 0.0, float(mass.mass) if hasattr(mass, "mass") else float(mass)]
    if name == "thrust":
        missing = [t for t in probe.thrusts if id(t) not in offsets]
        if missing:
            raise NotCompilable(f"probe {column!r} sums thrust blocks that are not the body's: {missing!r}")
        return [code, len(probe.thrusts), *(offsets[id(t)] for t in probe.thrusts)]
    return [code]


def _as_probes(probes: Any, env: Any, mass: Any, thrusts: list[Thrust], axes: BodyAxes) -> dict[str, Any]:
    if probes is None:
        return {}
    if isinstance(probes, Mapping):
        return dict(probes)
    out = {}
    for probe in probes:
        if isinstance(probe, str):
            out[probe] = StandardProbe(probe, env, mass, thrusts, axes)
        else:
            out[getattr(probe, "name", repr(probe))] = probe
    return out


def _event_row(event: Any, i: int, six_dof: bool, extra: dict[str, list[float]]) -> list[float]:
    """``[kind, index, value]`` of event ``i``; probe columns it needs go into ``extra``."""

    def column(name: str, record: list[float]) -> list[float]:
        extra[f"events[{i}].{name}"] = record
        return [2.0, float(len(extra) - 1)]

    if type(event) is GroundImpact:
        if event.altitude is not None:
            raise NotCompilable(
                f"events[{i}] ground_impact has {_describe(event.altitude)} as its altitude, which the "
                "compiled engine cannot run (use altitude_model=)"
            )
        if event.altitude_model is not None:
            record = _altitude_record(event.altitude_model, f"events[{i}].altitude_model")
            return [*column("altitude", [sm.PROBE_CODES["altitude"], *record]), event.ground_altitude]
        if tuple(event.up) == (0.0, 0.0, 1.0):
            return [1.0, 2.0, event.ground_altitude]
        return [*column("height", [sm.PROBE_CODES["height"], *event.up]), event.ground_altitude]
    if type(event) is Apogee:
        if event.radial:
            return [*column("radial_velocity", [sm.PROBE_CODES["radial_velocity"]]), 0.0]
        if tuple(event.up) == (0.0, 0.0, 1.0):
            return [1.0, 5.0, 0.0]
        return [*column("vertical_velocity", [sm.PROBE_CODES["vertical_velocity"], *event.up]), 0.0]
    if type(event) is RailExit:
        return [*column("rail_travel", [sm.PROBE_CODES["height"], *event.axis]), event.value]
    if type(event) is Threshold:
        quantity = event.quantity
        if quantity == "time":
            return [0.0, 0.0, event.value]
        if isinstance(quantity, str):
            index = STATE_COMPONENTS[quantity]
            if not six_dof and index >= 6:
                raise NotCompilable(f"events[{i}] names {quantity!r}, which a 3-DoF state does not have")
            return [1.0, float(index), event.value]
        return [*column(quantity.name, quantity), event.value]
    function = getattr(event, "function", event)
    raise NotCompilable(
        f"events[{i}] {getattr(event, 'name', '')!r} is {_describe(function)}, a user callback the compiled "
        "engine cannot run (use Threshold where possible)"
    )


def _events_and_probes(
    packer: _Packer, events: Iterable[Any], probes: dict[str, Any], env: Any, body_mass: Any,
    offsets: dict[int, int], six_dof: bool,
) -> tuple[Any, ...]:  # fmt: skip
    extra: dict[str, Any] = {}
    rows, names = [], []
    for i, event in enumerate(events):
        row = _event_row(event, i, six_dof, extra)
        rows.append([*row, float(event.direction), float(event.terminal)])
        names.append(event.name)
    records = [_probe_record(probe, name, env, body_mass, offsets) for name, probe in probes.items()]
    for name, record in extra.items():
        if not isinstance(record, list):
            record = _probe_record(record, name, env, body_mass, offsets)
        records.append(record)
    n = len(probes)
    for row in rows:  # event columns come after the requested probes
        if row[0] == 2.0:
            row[1] += n
    h = packer.header
    h[sm.H_NPROBES], h[sm.H_PROBES] = len(records), packer.add([packer.add(r) for r in records])
    table = np.array(rows, dtype=np.float64).reshape(len(rows), 5)
    return tuple(probes) + tuple(extra), table, tuple(names)


def compile_plan(body: Any, events: Iterable[Any] = (), probes: Any = None) -> CompiledPlan:
    """The compiled twin of ``body`` with its ``events`` and ``probes`` (see the module docstring).

    Parameters
    ----------
    body : RigidBody or RigidBody3DoF
        Built from the library's blocks, at its start time and state.
    events : iterable of Event
        GroundImpact, Apogee (flat or radial) and Threshold events.
    probes : mapping of name to StandardProbe, iterable of names or StandardProbes, or None
        Names get a StandardProbe of the forces' environment, the body's mass model,
        every thrust block and the first axes of a NormalForce/DampingMoments block
        (default the rocket axes).

    Raises
    ------
    NotCompilable
        Naming the first object the compiled engine cannot run, and why.
    """
    if type(body) not in (RigidBody, RigidBody3DoF):
        raise NotCompilable(f"body is {body!r}; the compiled engine runs RigidBody and RigidBody3DoF")
    six_dof = type(body) is RigidBody
    equations = equations_of(body)
    packer = _Packer()
    forces = equations.forces
    if not isinstance(forces, CompositeForces):
        raise NotCompilable(f"forces is {_describe(forces)}, a user callback the compiled engine cannot run")
    _environment(packer, forces.environment)
    _gravity(packer, equations.gravity)
    rail = equations.constraint
    if rail is not None:
        packer.header[sm.H_RAIL] = packer.add([*rail.direction, *rail.origin, rail.friction])
    source = equations.inertia if six_dof else equations.mass_source
    body_mass = _mass_model(packer, source, "inertia" if six_dof else "mass", six_dof)
    offsets = _forces(packer, forces, body_mass if body_mass is not None else source, six_dof)
    blocks = forces.models
    block_offsets = {id(block): offset for block, offset in zip(blocks, offsets, strict=True)}
    thrusts = [block for block in blocks if type(block) is Thrust]
    axes = next((b.axes for b in blocks if type(b) in (NormalForce, DampingMoments)), MAPLEAF_AXES)
    table = _as_probes(probes, forces.environment, body_mass or source, thrusts, axes)
    names, event_table, event_names = _events_and_probes(packer, events, table, forces.environment,
                                                         body_mass, block_offsets, six_dof)  # fmt: skip
    state = np.array(list(body.state), dtype=np.float64)
    return CompiledPlan(scenario_model, scenario_probes, six_dof, packer.vector(), names, event_table,
                        event_names, state, float(body.time))  # fmt: skip
