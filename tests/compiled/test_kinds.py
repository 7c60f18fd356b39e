"""Models specialised to their block kinds (rigidmotion.compiled.kinds) equal the generic model."""

from __future__ import annotations

import sys

import numpy as np
import pytest

pytest.importorskip("numba")

from rigidmotion.compiled import (
    GROUND_IMPACT,
    StandardModel,
    njit,
    simulate_batch,
    simulate_compiled,
    standard_model,
)
from rigidmotion.compiled.engine import engine_source
from rigidmotion.compiled.kinds import kind_lines, kinds_of, specialised, specialised_source

MACH_CD = ([0.0, 0.8, 1.2, 3.0], [0.3, 0.35, 0.6, 0.4])
THRUST = ([0.0, 0.1, 1.0, 1.2], [0.0, 40.0, 35.0, 0.0])

# One parameter set per kind of every block of the standard model (atmosphere, gravity, wind,
# drag, thrust); each is run on a 6-DoF and a 3-DoF state.
STANDARD_KINDS = {
    "no drag, no gravity": {"gravity": "none"},
    "constant drag, uniform gravity": {"cd": 0.4, "area": 0.01},
    "Mach-table drag, USSA76": {"cd": MACH_CD, "area": 0.01, "atmosphere": "ussa76"},
    "point-mass gravity, constant wind": {
        "gravity": "point_mass",
        "gravity_values": (3.986004418e14, 0, 0),
        "cd": 0.4,
        "area": 0.01,
        "wind": (3.0, -2.0, 0.5),
    },
    "J2 gravity, wind profile": {
        "gravity": "j2",
        "gravity_values": (3.986004418e14, 6378137.0, 1.08263e-3),
        "cd": MACH_CD,
        "area": 0.01,
        "wind": ([0.0, 500.0, 3000.0], [1.0, 4.0, 9.0], [0.0, -2.0, 3.0]),
    },
    "thrust, damping": {
        "cd": 0.4,
        "area": 0.01,
        "length": 0.2,
        "damping": (-0.1, -5.0, -4.0),
        "thrust": THRUST,
        "ignition": 0.05,
        "propellant": 0.3,
    },
}


def _states(six_dof: bool, n: int, earth: bool) -> np.ndarray:
    rng = np.random.default_rng(5)
    r = rng.uniform(-2e3, 2e3, (n, 3)) + ([0.0, 0.0, 6.4e6] if earth else [0.0, 0.0, 2e3])
    v = rng.normal(0.0, 150.0, (n, 3))
    if not six_dof:
        return np.hstack((r, v))
    q = rng.normal(size=(n, 4))
    return np.hstack((r, v, q / np.linalg.norm(q, axis=1)[:, None], rng.normal(size=(n, 3))))


@pytest.mark.parametrize("six_dof", [True, False])
@pytest.mark.parametrize("name", list(STANDARD_KINDS))
def test_specialised_standard_model_is_bit_identical(name: str, six_dof: bool) -> None:
    kwargs = STANDARD_KINDS[name]
    p = StandardModel(mass=2.0, inertia=(0.1, 0.0, 0.0, 1.0, 0.0, 1.0), **kwargs).vector()
    model = specialised(standard_model, p, six_dof)
    assert model is not standard_model
    earth = kwargs.get("gravity") in ("point_mass", "j2")
    generic, fixed = np.zeros(24), np.zeros(24)
    for t, s in zip(np.linspace(0.0, 1.5, 40), _states(six_dof, 40, earth), strict=True):
        generic[:], fixed[:] = np.nan, np.nan  # every output entry the model writes is compared
        standard_model(t, s, p, generic)
        model(t, s, p, fixed)
        # Only untaken branches are removed: the same float operations, so the same bits.
        np.testing.assert_array_equal(fixed, generic)
    assert np.count_nonzero(generic[0:3]) > 0 or name == "no drag, no gravity"


def test_kinds_are_read_from_the_parameters() -> None:
    names = [name for name, _ in kind_lines(standard_model)]
    assert names == ["six", "akind", "gkind", "wkind", "dkind", "thrusting"]
    p = StandardModel(
        mass=1.0, gravity="j2", atmosphere="ussa76", cd=MACH_CD, wind=(1.0, 0.0, 0.0), thrust=THRUST
    ).vector()
    # StandardModel's encodings: USSA76 1, J2 3, constant wind 1, Mach table 2, a thrust table.
    assert kinds_of(standard_model, p, True) == (True, 1.0, 3.0, 1.0, 2.0, True)
    assert kinds_of(standard_model, np.vstack((p, p)), False) == (False, 1.0, 3.0, 1.0, 2.0, True)


def test_bodies_of_different_kinds_run_the_generic_model() -> None:
    constant = StandardModel(mass=1.0, cd=0.3, area=0.01).vector()
    table = StandardModel(mass=1.0, cd=MACH_CD, area=0.01).vector()
    from rigidmotion.compiled import pad_parameters

    assert specialised(standard_model, pad_parameters([constant, table]), False) is standard_model
    assert specialised(standard_model, np.zeros(3), False) is standard_model  # too short: as given
    same = pad_parameters([constant, StandardModel(mass=2.0, cd=0.5, area=0.02).vector()])
    assert specialised(standard_model, same, False) is specialised(standard_model, constant, False)


def test_each_set_of_kinds_is_its_own_module_and_engine_key() -> None:
    constant = StandardModel(mass=1.0, cd=0.3, area=0.01).vector()
    table = StandardModel(mass=1.0, cd=MACH_CD, area=0.01).vector()
    a, b = specialised(standard_model, constant, False), specialised(standard_model, table, False)
    assert a.py_func.__module__ != b.py_func.__module__
    assert specialised(standard_model, constant, True).py_func.__module__ != a.py_func.__module__
    # The kinds are text of the model module, which the engine key hashes: never another's code.
    stems = {engine_source(m, False)[0] for m in (a, b, standard_model)}
    assert len(stems) == 3
    text = specialised_source(standard_model, kinds_of(standard_model, table, False))
    assert "    dkind = 2.0  # kind fixed at compile time: p[_DKIND]\n" in text
    module = sys.modules[b.py_func.__module__]
    assert module.__kinds__ == kinds_of(standard_model, table, False)
    assert specialised(b, table, False) is b  # a specialised model is not specialised again


def _typed_afresh(model):
    """A copy of ``model`` compiled now, not loaded from numba's cache (a cached function's callees
    are not typed again, so their dispatchers would show no signatures whatever was pruned)."""
    return njit(cache=False)(model.py_func)


def test_only_the_blocks_of_the_kinds_are_compiled() -> None:
    p = StandardModel(mass=1.0, cd=MACH_CD, area=0.01).vector()
    model = specialised(standard_model, p, False)
    _typed_afresh(model)(0.0, np.array([0.0, 0.0, 10.0, 5.0, 0.0, 20.0]), p, np.zeros(24))
    module = sys.modules[model.py_func.__module__]
    # Pruned before typing: the table look-ups of the kinds not used were never compiled.
    for name in ("_air_table", "_wind_table", "_thrust_table"):
        assert getattr(module, name).signatures == [], name
    assert module._drag_table.signatures != []  # the one the kinds use was


@pytest.mark.parametrize("six_dof", [False, True])
def test_a_batch_of_one_structure_runs_specialised_and_equals_runs_alone(six_dof: bool) -> None:
    """The batch takes the specialised model (fixed step, in lockstep), each run alone the generic one."""
    rng = np.random.default_rng(3)
    n = 11
    masses, cds = rng.uniform(1.0, 3.0, n), rng.uniform(0.002, 0.01, n)
    if six_dof:  # every block of the standard model but gravity's other kinds
        rich = {
            "inertia": (0.1, 0.0, 0.0, 1.0, 0.0, 1.0),
            "cd": MACH_CD,
            "area": 0.01,
            "length": 0.2,
            "damping": (-0.1, -5.0, -4.0),
            "atmosphere": "ussa76",
            "thrust": THRUST,
            "propellant": 0.3,
            "wind": ([0.0, 500.0, 3000.0], [1.0, 4.0, 9.0], [0.0, -2.0, 3.0]),
        }
        params = np.array([StandardModel(mass=m, **rich).vector() for m in masses])
    else:  # the bodies of benchmarks/bench_batch.py
        params = np.array(
            [StandardModel(mass=m, cd=c, area=1.0).vector() for m, c in zip(masses, cds, strict=True)]
        )
    states = _states(six_dof, n, False)
    states[:, 3:6] = rng.normal([20.0, 0.0, 80.0], 10.0, (n, 3))
    options = {"six_dof": six_dof, "method": "RK4", "dt": 0.01, "events": [GROUND_IMPACT], "progress": False}
    batch = simulate_batch(standard_model, states, params, 3.0, **options)
    for i in range(n):
        alone = simulate_compiled(standard_model, states[i], params[i], 3.0, **options)
        np.testing.assert_array_equal(batch.result(i).states, alone.states)
        np.testing.assert_array_equal(batch.result(i).t, alone.t)


# ---------------------------------------------------------------------------- the scenario model
def _scenario_bodies(tmp_path):
    """Bodies of every block, mass, atmosphere, wind, gravity and altitude kind (test_twin's), the
    built-in scenarios (their parachutes, rails and stages) and a parachute on a point mass."""
    from importlib.resources import files

    from rigidmotion import RigidBody3DoF, RigidBodyState3DoF, Vector
    from rigidmotion.environment import Environment
    from rigidmotion.forcemodels import CompositeForces, Drag, Parachute
    from rigidmotion.scenario import load_scenario

    from .test_twin import _six_dof_bodies, _three_dof_bodies

    bodies = [(body, ()) for body, _, _ in _six_dof_bodies(tmp_path)]
    bodies += [(body, ()) for body, _, _ in _three_dof_bodies()]
    chute = CompositeForces(
        [Drag(0.5, 0.01), Parachute(1.2, deploy_time=0.5, inflation_time=1.0)], Environment()
    )
    state = RigidBodyState3DoF(Vector(0.0, 0.0, 900.0), Vector(30.0, 0.0, -5.0))
    bodies.append((RigidBody3DoF(state, chute, 2.0, gravity=Vector(0.0, 0.0, -9.8)), ()))
    for path in sorted(files("rigidmotion.examples").iterdir()):
        if path.name.endswith(".toml"):
            run = load_scenario(path).build()
            sims = [run.simulation] if run.flight is None else [run.flight.first_simulation()]
            bodies += [(sim.body, sim.probes) for sim in sims]
    return bodies


def test_specialised_scenario_model_is_bit_identical(tmp_path) -> None:
    from rigidmotion.compiled.twin import MODEL_OUTPUTS, compile_plan

    kinds_seen = set()
    for body, probes in _scenario_bodies(tmp_path):
        plan = compile_plan(body, (), probes or ("altitude", "mach", "dynamic_pressure", "mass", "thrust"))
        model = specialised(plan.model, plan.params, plan.six_dof)
        probe_function = specialised(plan.probes_function, plan.params, plan.six_dof)
        assert model is not plan.model and probe_function.py_func.__module__ == model.py_func.__module__
        kinds = kinds_of(plan.model, plan.params, plan.six_dof)
        kinds_seen.update(kinds[5:])  # the block kinds among them
        rng = np.random.default_rng(1)
        s0 = plan.state
        generic, fixed = np.zeros(MODEL_OUTPUTS), np.zeros(MODEL_OUTPUTS)
        values, fixed_values = np.zeros(len(plan.probe_names)), np.zeros(len(plan.probe_names))
        for t in (plan.t0, plan.t0 + 0.05, plan.t0 + 0.55, plan.t0 + 1.2, plan.t0 + 2.6, plan.t0 + 20.0):
            for _ in range(4):
                s = s0.copy()
                s[0:3] += rng.uniform(-50.0, 2000.0, 3) * [0.1, 0.1, 1.0]
                s[3:6] += rng.normal(0.0, 100.0, 3)
                if plan.six_dof:
                    q = s[6:10] + rng.normal(0.0, 0.3, 4)
                    s[6:10] = q / np.linalg.norm(q)
                    s[10:13] += rng.normal(0.0, 1.0, 3)
                generic[:], fixed[:] = np.nan, np.nan
                plan.model(t, s, plan.params, generic)
                model(t, s, plan.params, fixed)
                # Only untaken branches are removed and the blocks summed in the same order: same bits.
                np.testing.assert_array_equal(fixed, generic)
                plan.probes_function(t, s, plan.params, values)
                probe_function(t, s, plan.params, fixed_values)
                np.testing.assert_array_equal(fixed_values, values)
    from rigidmotion.compiled import scenario_model as sm

    every = {
        sm.CONSTANT_FORCE,
        sm.CONSTANT_MOMENT,
        sm.DRAG,
        sm.NORMAL_FORCE,
        sm.DAMPING,
        sm.THRUST,
        sm.PARACHUTE,
    }
    assert every <= kinds_seen


def test_scenario_kinds_and_the_unrolled_blocks(tmp_path) -> None:
    from rigidmotion.compiled import scenario_model as sm
    from rigidmotion.compiled.twin import compile_plan

    body = _scenario_bodies(tmp_path)[0][0]  # 6-DoF, 11 blocks
    plan = compile_plan(body)
    kinds = kinds_of(plan.model, plan.params, True)
    names = [name for name, _ in kind_lines(plan.model)]
    assert names[:4] == ["kind", "kind", "kind", "kind"]  # atmosphere, wind, gravity, mass
    assert names[4:8] == ["six", "conditions", "cg_kind", "rail"]
    assert kinds[4:8] == (True, True, 1.0, False)
    n = 11
    blocks = [float(plan.params[int(plan.params[int(plan.params[sm.H_BLOCKS]) + b])]) for b in range(n)]
    assert kinds[8:10] == (float(n), blocks[0]) and kinds[8 : 9 + n] == (float(n), *blocks)
    text = specialised_source(plan.model, kinds)
    for b in range(n):
        assert f"        kind_b{b} = {blocks[b]!r}  # kind fixed at compile time:" in text
    # A body per row, the offsets read from p: evaluated body by body, the same kinds.
    assert kinds_of(plan.model, np.vstack((plan.params, plan.params)), True) == kinds
    other = plan.params.copy()
    other[int(other[int(other[sm.H_BLOCKS])])] = sm.DRAG if blocks[0] != sm.DRAG else sm.THRUST
    assert kinds_of(plan.model, np.vstack((plan.params, other)), True) is None


def test_only_the_scenario_blocks_used_are_compiled() -> None:
    from rigidmotion import RigidBody3DoF, RigidBodyState3DoF, Vector
    from rigidmotion.compiled.twin import MODEL_OUTPUTS, compile_plan
    from rigidmotion.forcemodels import CompositeForces, ConstantForce

    forces = CompositeForces([ConstantForce(Vector(0.0, 0.0, 3.0), frame="global")])
    body = RigidBody3DoF(RigidBodyState3DoF(Vector(0.0, 0.0, 10.0), Vector(1.0, 0.0, 0.0)), forces, 2.0)
    plan = compile_plan(body)
    model = specialised(plan.model, plan.params, False)
    _typed_afresh(model)(0.0, plan.state, plan.params, np.zeros(MODEL_OUTPUTS))
    module = sys.modules[model.py_func.__module__]
    # Pruned before typing: no conditions (no air data), constant mass, no rail, one constant force.
    for name in ("_conditions", "_burning", "_interpolated", "_rail", "_drag_block", "_parachute_block",
                 "_global_thrust", "_constant_block", "_damping_block"):  # fmt: skip
        assert getattr(module, name).signatures == [], name
    assert module._gravity.signatures != []  # what the body uses was compiled
