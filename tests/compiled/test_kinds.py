"""Models specialised to their block kinds (rigidmotion.compiled.kinds) equal the generic model."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("numba")

from rigidmotion.compiled import (
    StandardModel,
    standard_model,
)
from rigidmotion.compiled.engine import engine_source
from rigidmotion.compiled.kinds import kind_lines, kinds_of, specialised, specialised_source

from .test_batch_engine import COLD_COMPILE_WALL_S, child_environment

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


def _compiled_functions(body: str, tmp_path: Path) -> dict[str, bool]:
    """Run ``body`` (it defines ``model``, a specialised model, and ``call(fresh)``, which calls
    a freshly compiled copy of it) in a new process with an empty engine cache, and return for
    every dispatcher of the model's module whether it was compiled.

    A new process: in this one, other tests may have compiled the same specialised module's other
    functions (its probes reach ``_conditions``), and a model loaded from numba's cache never
    types its callees, so the signatures here would show what was pruned in neither case. The
    copy is compiled with ``cache=False`` for the second reason.
    """
    code = "\n".join([
        "import json, sys",
        "import numpy as np",
        "from numba.core.registry import CPUDispatcher",
        "from rigidmotion.compiled import njit",
        textwrap.dedent(body),
        "call(njit(cache=False)(model.py_func))",
        "module = sys.modules[model.py_func.__module__]",
        "print(json.dumps({k: bool(v.signatures) for k, v in vars(module).items()",
        "                  if isinstance(v, CPUDispatcher) and v.py_func.__module__ == module.__name__}))",
    ])  # fmt: skip
    env = {**child_environment(), "RIGIDMOTION_CACHE_DIR": str(tmp_path)}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                          timeout=COLD_COMPILE_WALL_S)  # fmt: skip
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_only_the_blocks_of_the_kinds_are_compiled(tmp_path: Path) -> None:
    compiled = _compiled_functions(f"""
        from rigidmotion.compiled import StandardModel, standard_model
        from rigidmotion.compiled.kinds import specialised
        p = StandardModel(mass=1.0, cd={MACH_CD!r}, area=0.01).vector()
        model = specialised(standard_model, p, False)
        def call(fresh):
            fresh(0.0, np.array([0.0, 0.0, 10.0, 5.0, 0.0, 20.0]), p, np.zeros(24))
    """, tmp_path)  # fmt: skip
    # Pruned before typing: the table look-ups of the kinds not used were never compiled.
    for name in ("_air_table", "_wind_table", "_thrust_table"):
        assert compiled[name] is False, name
    assert compiled["_drag_table"] is True  # the one the kinds use was


def test_only_the_scenario_blocks_used_are_compiled(tmp_path: Path) -> None:
    compiled = _compiled_functions("""
        from rigidmotion import RigidBody3DoF, RigidBodyState3DoF, Vector
        from rigidmotion.compiled.kinds import specialised
        from rigidmotion.compiled.twin import MODEL_OUTPUTS, compile_plan
        from rigidmotion.forcemodels import CompositeForces, ConstantForce
        forces = CompositeForces([ConstantForce(Vector(0.0, 0.0, 3.0), frame="global")])
        body = RigidBody3DoF(RigidBodyState3DoF(Vector(0.0, 0.0, 10.0), Vector(1.0, 0.0, 0.0)), forces, 2.0)
        plan = compile_plan(body)
        model = specialised(plan.model, plan.params, False)
        def call(fresh):
            fresh(0.0, plan.state, plan.params, np.zeros(MODEL_OUTPUTS))
    """, tmp_path)  # fmt: skip
    # Pruned before typing: no conditions (no air data), constant mass, no rail, one constant force.
    for name in ("_conditions", "_burning", "_interpolated", "_rail", "_drag_block", "_parachute_block",
                 "_global_thrust", "_constant_block", "_damping_block"):  # fmt: skip
        assert compiled[name] is False, name
    assert compiled["_gravity"] is True  # what the body uses was compiled


USER_MODEL = '''
from rigidmotion.compiled import njit


@njit
def model(t, s, p, out):
    k = p[0]  # @kind
    if k == 0.0:
        out[0] = {value}
    else:
        out[0] = -1.0
'''


def test_a_reloaded_model_is_specialised_from_its_new_code_and_an_unreloaded_edit_not_at_all(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # Before, the plan was memoized by module name and the generated module found by name, so a
    # model edited and reloaded (Jupyter's autoreload) was specialised from its old text: batches
    # ran the old code, single runs the new.
    import importlib

    path = tmp_path / "rm_user_kinds.py"
    path.write_text(USER_MODEL.format(value="1.0"))
    monkeypatch.syspath_prepend(str(tmp_path))
    module = importlib.import_module("rm_user_kinds")
    try:
        p = np.zeros(1)
        first = specialised(module.model, p, False)
        assert first is not module.model and "out[0] = 1.0" in specialised_source(module.model, kinds_of(
            module.model, p, False))  # fmt: skip
        path.write_text(USER_MODEL.format(value="100.0"))
        importlib.reload(module)
        second = specialised(module.model, p, False)
        assert second is not first
        assert "out[0] = 100.0" in sys.modules[second.py_func.__module__].__loader__.get_source(
            second.py_func.__module__)  # fmt: skip
        path.write_text(USER_MODEL.format(value="5.0"))
        importlib.reload(module)
        path.write_text(USER_MODEL.format(value="7.0"))  # edited, not reloaded: the module runs 5.0
        assert specialised(module.model, p, False) is module.model  # the generic model, as it runs
    finally:
        sys.modules.pop("rm_user_kinds", None)


UNROLLED_MODEL = '''
from rigidmotion.compiled import njit


@njit
def model(t, s, p, out):
    total = 0.0
    for b in range(int(p[0])):  # @unroll
        k = p[1 + b]  # @kind
{body}
    out[0] = total
'''
# A loop inside the unrolled body may break ("break" in a string or a comment is no statement).
NESTED_BREAK = '''\
        label = "break"  # continue
        for j in range(10):
            if j > k:
                break
            total += j
'''
LEAVES_THE_LOOP = {
    "break": "        if k == 2.0:\n            break\n        total += k\n",
    "continue": "        try:\n            total += k\n        except Exception:\n            continue\n",
}


def _user_module(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, name: str, text: str):
    import importlib

    (tmp_path / f"{name}.py").write_text(text)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, name, raising=False)
    return importlib.import_module(name)


def test_an_unrolled_loop_may_hold_a_loop_that_breaks(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    module = _user_module(tmp_path, monkeypatch, "rm_unroll_nested",
                          UNROLLED_MODEL.format(body=NESTED_BREAK))  # fmt: skip
    p = np.array([2.0, 3.0, 1.0])
    fixed = specialised(module.model, p, False)
    assert fixed is not module.model
    generic, out = np.zeros(1), np.zeros(1)
    module.model(0.0, np.zeros(6), p, generic)
    fixed(0.0, np.zeros(6), p, out)
    # Block 0 (k = 3) adds 0 + 1 + 2 + 3, block 1 (k = 1) adds 0 + 1: the inner loop's break
    # works in each copy as in the loop.
    assert out[0] == generic[0] == 7.0


@pytest.mark.parametrize("word", list(LEAVES_THE_LOOP))
def test_an_unrolled_loop_that_breaks_or_continues_is_rejected(
    word: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # Its copies would not run as the loop: a break in a copy leaves an enclosing loop (or the
    # generated module does not compile). Before, the regex-based unrolling copied it silently.
    from rigidmotion.errors import InvalidValueError

    name = f"rm_unroll_{word}"
    module = _user_module(tmp_path, monkeypatch, name, UNROLLED_MODEL.format(body=LEAVES_THE_LOOP[word]))
    text = UNROLLED_MODEL.format(body=LEAVES_THE_LOOP[word]).splitlines()
    loop_line = 1 + next(i for i, line in enumerate(text) if "@unroll" in line)
    word_line = 1 + next(i for i, line in enumerate(text) if line.strip() == word)
    message = rf"{name}, line {loop_line}: the loop marked '# @unroll' .* has a '{word}' of its own"
    message += rf" on line {word_line}"
    with pytest.raises(InvalidValueError, match=message):
        specialised(module.model, np.array([2.0, 3.0, 1.0]), False)


def test_an_unrolled_loop_with_an_else_clause_is_rejected(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from rigidmotion.errors import InvalidValueError

    text = UNROLLED_MODEL.format(body="        total += k\n    else:\n        total = -1.0\n")
    module = _user_module(tmp_path, monkeypatch, "rm_unroll_else", text)
    else_line = 1 + text.splitlines().index("    else:")
    with pytest.raises(InvalidValueError, match=rf"has an 'else' clause on line {else_line}"):
        kinds_of(module.model, np.array([1.0, 3.0]), False)
