"""A dispersion plan: an ensemble's draws mapped straight to the compiled engine's parameters.

Validating, building and compiling a whole scenario for every run costs about 10 ms
of Python, more than the compiled integration of the built-in sounding rocket (about
8 ms of CPU). A :class:`DispersionPlan` does that work once per ensemble and, per run
(about 0.5 ms), only what the drawn values change:

* a value that the compiled twin copies into its parameter vector ``p`` (a wind
  vector, a drag coefficient, a reference area, an ignition time...) is written
  at its positions in ``p``;
* a value of the initial state (``initial.*`` but ``initial.time``: position,
  velocity, ``euler_deg``, rates) rebuilds the start state with
  :func:`~rigidmotion.scenario.build.initial_state`, as the build does;
* a value of the body's mass (``body.mass``, ``body.cg``, ``body.inertia``, a
  thrust force's ``propellant_*``) rebuilds the mass model with
  :func:`~rigidmotion.scenario.build.body_mass` and repacks its record with
  :func:`~rigidmotion.compiled.twin.mass_record`, as :func:`compile_plan` does.

Which case a path is in is not listed by hand: :func:`dispersion_plan` compiles
the scenario at two probe values of each path (and of all paths together) through
the full validation and build, and keeps the plan only if it reproduces those
parameter vectors and start states bit for bit; so a run of the plan is the run
of its fully built scenario.

Every run is still validated: each drawn value against its schema key's bounds,
then the cross-key and physics checks of
:func:`~rigidmotion.scenario.checks.check_semantics` on the dispersed data (the
data files are the ensemble's snapshot). A draw that fails either, or whose mass
record would change length, runs the full per-run path instead, whose validation
gives its usual error, word for word.

:func:`dispersion_plan` returns no plan (the ensemble runs every run through the
full path, :func:`~rigidmotion.montecarlo.chunks.run_chunk`) for: a scenario that
does not run on the compiled engine (``engine = "python"``, a Python-only model,
a flight in phases or on a rail), a custom batch runner, and a dispersed value that
changes anything else (the loop options: tolerances, ``end.t_end``,
``initial.time``, output times; events; a value packed through another formula,
e.g. an atmosphere's constants), is an integer, a quaternion component or a Mach
breakpoint, or is not used by the body.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import RigidMotionError
from ..scenario.schema import SCHEMA, ArrayOf, Key, Table, Union
from ..scenario.validate import range_problem
from .dispersions import Dispersion, draw_value, get_path

__all__ = ["DispersionPlan", "MappedRun", "Target", "dispersion_plan"]

#: Paths whose value the plan reads back through the initial state or the mass model.
_MASS_KEYS = ("body.mass", "body.cg", "body.inertia")
_PROPELLANT_KEYS = ("propellant_mass", "propellant_cg", "propellant_inertia")
#: Key kinds whose only schema check on a drawn float is its bounds (the others: see the module docs).
_BOUNDED_KINDS = ("number", "numbers", "vector", "vectors", "tensor", "coefficient")
#: Probe values: the nominal moved by these relative (and, for a zero nominal, absolute) steps,
#: small enough to stay inside a valid scenario, distinct from the nominal in every bit pattern.
_PROBE_STEPS = (2.0**-10, -(2.0**-11), 2.0**-7, -(2.0**-8))


@dataclass(frozen=True, kw_only=True)
class Target:
    """One dispersed path: its schema key (whose bounds a drawn value must pass) and where the
    compiled twin copies it."""

    path: str
    nominal: float
    key: Key
    copies: tuple[int, ...]

    def within(self, value: float) -> bool:
        """Whether ``value`` passes the schema key's bounds, as the scenario's validation checks them."""
        return not range_problem(value, self.key)


@dataclass(frozen=True)
class MappedRun:
    """One run mapped by the plan: its parameter vector, start state, dispersed data and the
    resources its validation read (what :func:`~rigidmotion.scenario.build.build_environment` needs)."""

    params: np.ndarray
    state: np.ndarray
    data: dict[str, Any]
    resources: dict[str, Any]


@dataclass(frozen=True, kw_only=True)
class DispersionPlan:
    """Built once per ensemble by :func:`dispersion_plan` (picklable: sent with every task).

    Attributes
    ----------
    token : str
        Identifies the ensemble's nominal scenario and dispersions (a worker keeps the
        compiled nominal run under it).
    targets : tuple of Target
        One per dispersion, in draw order.
    params, state : ndarray
        The nominal parameter vector and start state.
    state_from_initial : bool
        A draw changes the start state (rebuilt from ``initial``).
    mass_region : (offset, length, kind) or None
        The mass record that a draw changes (rebuilt from the mass model).
    rebuild_environment : bool
        A draw changes the altitude model a row's apogee altitude uses (found by probing, as
        the copies are: some probe's built environment has another altitude model).
    """

    token: str
    targets: tuple[Target, ...]
    params: np.ndarray
    state: np.ndarray
    six_dof: bool
    state_from_initial: bool
    mass_region: tuple[int, int, float] | None
    rebuild_environment: bool

    def draw(self, dispersions: Mapping[str, Dispersion], rng: np.random.Generator) -> dict[str, float]:
        """The drawn values, in order, from the run's generator (as
        :func:`~rigidmotion.montecarlo.dispersions.apply_dispersions` draws them)."""
        return {t.path: draw_value(t.path, dispersions[t.path], t.nominal, rng) for t in self.targets}

    def map(self, data: dict[str, Any], source: Any, values: Mapping[str, float]) -> MappedRun | None:
        """The run of the drawn ``values`` on nominal ``data``, or None when it must take the full path
        (a value outside its bounds, a failed physics check, a mass record of another length)."""
        from ..scenario.build import initial_state
        from ..scenario.checks import check_semantics

        # A custom sampler's non-float (np.int64, Fraction ...) or non-finite value goes to
        # the full path, whose schema check decides it, as it would for a run alone.
        if not all(type(v := values[t.path]) is float and v - v == 0.0 and t.within(v) for t in self.targets):
            return None
        run_data = with_values(data, values)
        resources, problems = check_semantics(run_data, source, set())
        if problems:
            return None
        params = self.params.copy()
        for target in self.targets:
            params[list(target.copies)] = values[target.path]
        state = self.state
        if self.state_from_initial:
            state = np.array(list(initial_state(run_data)), dtype=np.float64)
        if self.mass_region is not None:
            offset, length, kind = self.mass_region
            new_kind, record = _mass_record(run_data, resources, self.six_dof)
            if new_kind != kind or len(record) != length:
                return None
            params[offset : offset + length] = record
        return MappedRun(params, state, run_data, resources)


def _mass_record(data: dict[str, Any], resources: dict[str, Any], six_dof: bool) -> tuple[float, list[float]]:
    """The mass record of validated ``data``: the build's mass model, packed as ``compile_plan`` does."""
    from ..compiled.twin import mass_record
    from ..inertia import Inertia
    from ..scenario.build import body_mass

    mass = body_mass(data, resources)
    if not six_dof:  # what a 3-DoF body is built with: its mass, or the mass model's point_mass
        mass = mass.mass if isinstance(mass, Inertia) else mass.point_mass
    return mass_record(mass, six_dof)


def with_values(data: dict[str, Any], values: Mapping[str, float]) -> dict[str, Any]:
    """``data`` with ``values`` at their dotted paths; only the containers on those paths are copied
    (the rest is shared with ``data``, which is left as it was)."""
    out = dict(data)
    for path, value in values.items():
        segments = [int(p) if p.isdigit() else p for p in path.split(".")]
        node = out
        for seg in segments[:-1]:
            child = node[seg]
            child = dict(child) if isinstance(child, dict) else list(child)
            node[seg] = child
            node = child
        node[segments[-1]] = value
    return out


def _schema_key(data: dict[str, Any], path: str) -> tuple[Key | None, list[str]]:
    """The schema key holding ``path`` and the segments below it (indices into its value)."""
    spec: Any = SCHEMA
    node: Any = data
    parts = path.split(".")
    for i, part in enumerate(parts):
        if isinstance(spec, Key):
            return spec, parts[i:]
        if isinstance(spec, ArrayOf):
            if not part.isdigit():
                return None, []
            spec, node = spec.item, node[int(part)]
            continue
        if isinstance(spec, Union):
            variant = spec.variants.get(node.get(spec.tag)) if isinstance(node, dict) else None
            if variant is None:
                return None, []
            spec = variant
        if not isinstance(spec, Table) or part not in spec.keys or not isinstance(node, dict):
            return None, []
        spec, node = spec.keys[part], node.get(part)
    return (spec, []) if isinstance(spec, Key) else (None, [])


def _bounded(key: Key | None, below: list[str]) -> bool:
    """Whether the schema checks a drawn float at this key by its bounds alone."""
    if key is None or key.kind not in _BOUNDED_KINDS:
        return False
    if key.kind == "coefficient":  # a number, or an entry of its values (the Mach keys must increase)
        return below == [] or (len(below) == 2 and below[0] == "values")
    return True


def _family(path: str) -> str:
    if path.startswith("initial.") and not path.startswith("initial.time"):
        return "state"
    parts = path.split(".")
    propellant = len(parts) >= 3 and parts[0] == "forces" and parts[2] in _PROPELLANT_KEYS
    if path.startswith(_MASS_KEYS) or propellant:
        return "mass"
    return ""


def _compiled(data: dict[str, Any], source: Any, paths: list[str]) -> Any:
    """``(plan, loop key, altitude model)`` of the fully validated and built ``data``, or None.

    The altitude model (what a row's apogee altitudes use) is given by its ``repr``: the class
    and exact parameters of the library's models (``FlatEarthAltitude(1400.0)``); a model
    without such a repr compares unequal at every build, which only makes the rows rebuild it."""
    from ..simulation.engines import compiled_arguments
    from .batching import group_key
    from .chunks import validated_scenario

    try:
        scenario = validated_scenario(data, source, paths)
        run = scenario.build()
    except RigidMotionError:
        return None
    if run.flight is not None:
        return None
    run.simulation.record_steps = False  # as an ensemble's runs
    _, plan = run.simulation.choose_engine()
    if plan is None:
        return None
    key = group_key(plan, compiled_arguments(run.simulation, plan), run.simulation.t_end)
    return plan, key, repr(scenario.environment().altitude_function)


def _probes(nominal: float) -> list[float]:
    scale = abs(nominal) if nominal != 0.0 else 1.0
    return [nominal + step * scale for step in _PROBE_STEPS]


def dispersion_plan(scenario: Any, dispersions: Mapping[str, Dispersion],
                    token: str) -> tuple[DispersionPlan | None, str]:  # fmt: skip
    """``(plan, why)``: the plan of an ensemble of ``scenario`` (its snapshot), or None and why not.

    Probes every dispersed path at two values through the full validation, build and
    compilation, and all paths together (2 n + 3 full builds for n dispersions), and
    keeps the plan only if it reproduces them bit for bit (see the module docstring).
    ``token`` names the ensemble (its fingerprint's digest): a worker keeps the compiled
    nominal run under it.
    """
    from ..compiled.scenario_model import H_M_DATA
    from ..scenario.checks import check_semantics

    data, source = scenario.data, scenario.source
    paths = list(dispersions)
    base = _compiled(data, source, paths)
    if base is None:
        return None, "the scenario does not run on the compiled engine in one piece"
    plan0 = base[0]
    mass_region = None
    if any(_family(path) == "mass" for path in paths):
        kind, record = _mass_record(data, check_semantics(data, source, set())[0], plan0.six_dof)
        mass_region = (int(plan0.params[H_M_DATA]), len(record), kind)
    seen: set[tuple[str, ...]] = set()
    targets, families, probed, moves_altitude = [], set(), {}, False
    for path in paths:
        segments = tuple(path.split("."))
        if segments in seen or any(s.isdigit() and s != str(int(s)) for s in segments):
            return None, f"{path}: another spelling of a dispersed path"
        seen.add(segments)
        try:
            nominal = get_path(data, path)
        except RigidMotionError:
            return None, f"{path}: not a value of the scenario"
        key, below = _schema_key(data, path)
        if isinstance(nominal, bool) or not isinstance(nominal, float | int) or not _bounded(key, below):
            return None, f"{path}: its schema check is more than bounds"
        found = _probe_path(data, source, paths, path, nominal=float(nominal), base=base,
                            mass_region=mass_region)  # fmt: skip
        if isinstance(found, str):
            return None, found
        copies, family, probed[path], moved = found
        families.add(family)
        moves_altitude |= moved
        targets.append(Target(path=path, nominal=float(nominal), key=key, copies=copies))
    mass_region = mass_region if "mass" in families else None
    plan = DispersionPlan(token=token, targets=tuple(targets), params=plan0.params, state=plan0.state,
                          six_dof=plan0.six_dof, state_from_initial="state" in families,
                          mass_region=mass_region, rebuild_environment=moves_altitude)  # fmt: skip
    for k in range(2):  # every path at once, at its k-th probe, against the full build
        values = {path: probed[path][k] for path in paths}
        full = _compiled(with_values(data, values), source, paths)
        mapped = plan.map(data, source, values)
        if full is None or mapped is None or not _same(full, mapped, base, moves_altitude):
            return None, "the draws together compile differently than the plan maps them"
    return plan, "draws mapped to the compiled parameters"


def _same(full: Any, mapped: MappedRun, base: Any, rebuild_environment: bool) -> bool:
    plan, key, altitude = full
    same_params = plan.params.shape == mapped.params.shape and np.array_equal(plan.params, mapped.params)
    same_altitude = rebuild_environment or altitude == base[2]  # else a row uses the nominal's
    return key == base[1] and same_params and np.array_equal(plan.state, mapped.state) and same_altitude


def _probe_path(data: dict[str, Any], source: Any, paths: list[str], path: str, *, nominal: float, base: Any,
                mass_region: tuple[int, int, float] | None) -> tuple[Any, ...] | str:  # fmt: skip
    """``(copies, family, probe values, moves the altitude model)`` of ``path`` from two probe
    compilations, or why the plan cannot map it."""
    plan0, key0, altitude0 = base
    family = _family(path)
    probes = []
    for value in _probes(nominal):
        full = _compiled(with_values(data, {path: value}), source, paths)
        if full is not None:
            probes.append((value, *full))
        if len(probes) == 2:
            break
    if len(probes) < 2:
        return f"{path}: no valid probe value near the nominal {nominal!r}"
    copies: set[int] = set()
    others: set[int] = set()
    for value, plan, key, _ in probes:
        if key != key0 or plan.params.shape != plan0.params.shape:
            return f"{path}: changes the run's options, events or layout, not only its parameters"
        if not np.array_equal(plan.state, plan0.state) and family != "state":
            return f"{path}: changes the start state through a formula the plan does not rebuild"
        changed = np.flatnonzero(plan.params != plan0.params)
        copies |= {int(k) for k in changed if plan.params[k] == value}
        others |= {int(k) for k in changed if plan.params[k] != value}
    for value, plan, _, _ in probes:  # a copy position holds the value at every probe
        others |= {k for k in copies if plan.params[k] != value}
    copies -= others
    if others and family != "mass":
        return f"{path}: packed into the parameters through a formula the plan does not rebuild"
    if others and mass_region is not None:
        offset, length, _ = mass_region
        if not all(offset <= k < offset + length for k in others):
            return f"{path}: changes parameters outside the mass record"
    moves_altitude = any(altitude != altitude0 for _, _, _, altitude in probes)
    kept = family if (others or family == "state") else ""
    return tuple(sorted(copies)), kept, [probe[0] for probe in probes], moves_altitude
