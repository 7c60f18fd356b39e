"""Models specialised to their block kinds (rigidmotion.compiled.kinds) equal the generic model."""

from __future__ import annotations

import sys

import numpy as np
import pytest

pytest.importorskip("numba")

from rigidmotion.compiled import (
    GROUND_IMPACT,
    StandardModel,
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


def test_only_the_blocks_of_the_kinds_are_compiled() -> None:
    p = StandardModel(mass=1.0, cd=0.3, area=0.01).vector()
    model = specialised(standard_model, p, False)
    model(0.0, np.array([0.0, 0.0, 10.0, 5.0, 0.0, 20.0]), p, np.zeros(24))
    module = sys.modules[model.py_func.__module__]
    # Pruned before typing: the table look-ups of the kinds not used were never compiled.
    for name in ("_air_table", "_wind_table", "_drag_table", "_thrust_table"):
        assert getattr(module, name).signatures == [], name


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
