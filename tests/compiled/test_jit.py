"""The compiled engine's dispatchers: one copy of a callee per argument type, not per constant
value; an engine module's internal functions have no Python entry and say so when called."""

from __future__ import annotations

import sys
import types

import pytest

pytest.importorskip("numba")

from numba import literally

from rigidmotion.compiled import engine
from rigidmotion.compiled._jit import engine_module, njit
from rigidmotion.errors import RigidMotionError

from .user_models import spring

# cache=False throughout: these small functions are compiled in memory, never into a cache folder.


@njit(cache=False)
def _scaled(x, k):
    return x * k


@njit(cache=False)
def _two_constants(x):
    return _scaled(x, 2) + _scaled(x, 3)


@njit(cache=False)
def _item(pair, k):
    return pair[k]  # a heterogeneous tuple: the index must be a compile-time literal


@njit(cache=False)
def _both_items(x):
    return _item((x, 2), 0) + _item((x, 2), 1)


def test_constant_arguments_compile_one_copy() -> None:
    # numba alone types the constants 2 and 3 as Literal[int](2) and Literal[int](3): two copies.
    assert _two_constants(1.5) == 1.5 * 2 + 1.5 * 3
    assert [str(sig) for sig in _scaled.signatures] == ["(float64, int64)"]


def test_a_callee_that_needs_the_literal_still_gets_it() -> None:
    assert _both_items(1.5) == 3.5
    assert len(_item.signatures) == 2  # one per literal index, as numba types it


@njit(cache=False)
def _wants_literal(n):
    return literally(n)


@njit(cache=False)
def _calls_literally():
    return _wants_literal(3)


def test_a_callee_that_asks_for_the_literal_with_literally_gets_it() -> None:
    # numba.literally raises ForceLiteralArg on the plain types: the literal typing follows.
    assert _calls_literally() == 3


_FAKE_ENGINE = """
from rigidmotion.compiled._jit import njit


@njit(cache=False)
def helper(x):
    return x + 1.0


@njit(cache=False)
def entry(x):
    return 2.0 * helper(x)
"""


def test_internal_functions_have_no_python_entry() -> None:
    name = "rm_test_fake_engine"
    module = types.ModuleType(name)
    sys.modules[name] = module
    try:
        with engine_module(name, ("entry",)):
            exec(compile(_FAKE_ENGINE, name, "exec"), module.__dict__)  # our own source, as the engine loader
        assert module.entry(1.0) == 4.0  # compiled code calls the helper
        assert module.helper.targetoptions["no_cpython_wrapper"] is True
        assert "no_cpython_wrapper" not in module.entry.targetoptions
        with pytest.raises(RigidMotionError, match=r"rm_test_fake_engine\.helper has no Python entry"):
            module.helper(1.0)  # without the guard, numba would jump into the missing wrapper
    finally:
        del sys.modules[name]


def test_engine_internals_have_no_python_entry() -> None:
    module = engine.make_engine(spring, False, progress=False)
    for name in engine.ENTRY_POINTS:
        assert "no_cpython_wrapper" not in getattr(module, name).targetoptions
    assert module.after_step.targetoptions["no_cpython_wrapper"] is True
    with pytest.raises(RigidMotionError, match="has no Python entry"):
        module.after_step()


def _half(x):
    return x / 2.0


def test_a_signature_compiles_that_signature_at_once_and_no_other() -> None:
    import numba

    for signature in ("f8(f8)", numba.float64(numba.float64), ["f8(f8)"]):
        half = njit(signature, cache=False)(_half)
        assert [tuple(map(str, s)) for s in half.signatures] == [("float64",)]  # compiled when decorated
        assert half(3.0) == 1.5
        assert half(3) == 1.5  # an int argument converts to the compiled float64, as numba.njit does
        assert len(half.overloads) == 1  # and compiles no int64 copy
    both = njit(["f8(f8)", "i8(i8)"], cache=False)(_half)
    assert sorted(str(s[0]) for s in both.signatures) == ["float64", "int64"]
    with pytest.raises(TypeError, match="No matching definition"):
        both("text")


def test_locals_type_the_local_variables_and_are_not_target_options() -> None:
    import numba
    import numpy as np

    def rounded(x):
        y = x
        return y

    single = njit(locals={"y": numba.float32}, cache=False)(rounded)
    assert single(0.1) == float(np.float32(0.1)) != 0.1  # y held as float32
    assert "locals" not in single.targetoptions
    assert single.locals == {"y": numba.float32}


def _doubled(x):
    return 2.0 * x


_SHARED_CALLEE = """
from rigidmotion.compiled._jit import njit


@njit(cache=False)
def helper(x):
    return _doubled(x) + 1.0


@njit(cache=False)
def entry(x):
    return _doubled(x) + helper(x)
"""


def test_a_plain_function_called_by_an_entry_point_and_an_internal_function_compiles_once() -> None:
    # The two callers' flags differ in the wrapper flags only; numba alone compiled _doubled for each.
    from numba.core import event

    from rigidmotion.compiled._jit import register_jitable

    register_jitable(_doubled)
    compiled = []

    class Count(event.Listener):
        def on_start(self, ev):
            if getattr((ev.data or {}).get("dispatcher"), "py_func", None) is _doubled:
                compiled.append(str(ev.data.get("args")))

        def on_end(self, ev):
            pass

    name = "rm_test_shared_callee"
    module = types.ModuleType(name)
    sys.modules[name] = module
    module._doubled = _doubled
    listener = Count()
    event.register("numba:compile", listener)
    try:
        with engine_module(name, ("entry",)):
            exec(compile(_SHARED_CALLEE, name, "exec"), module.__dict__)
        assert module.entry(1.5) == 3.0 + 4.0
        assert module.helper.targetoptions["no_cpython_wrapper"] is True  # the two callers' flags differ
        assert len(compiled) == 1, compiled
    finally:
        event.unregister("numba:compile", listener)
        del sys.modules[name]


_CACHED = """
from rigidmotion.compiled._jit import njit


@njit
def half(x):
    return x / 2.0
"""


def test_an_announced_line_is_said_by_the_next_compile_only_and_only_if_it_compiles(tmp_path, capsys) -> None:
    import importlib

    said = "compiling the test function once"
    (tmp_path / "rm_test_cached.py").write_text(_CACHED)
    sys.path.insert(0, str(tmp_path))
    try:
        module = importlib.import_module("rm_test_cached")
        module.half.announce(said)
        assert module.half(3.0) == 1.5  # compiled, and written to numba's disk cache beside the file
        assert capsys.readouterr().err.count(said) == 1
        module = importlib.reload(module)  # a new dispatcher, as in a new process
        module.half.announce(said)
        assert module.half(5.0) == 2.5  # loaded from the disk cache: nothing to say, and the line is dropped
        assert module.half(5) == 2.5  # a new signature compiles later: the line was for the call above
        assert len(module.half.overloads) == 2
        assert said not in capsys.readouterr().err
    finally:
        sys.path.remove(str(tmp_path))
        sys.modules.pop("rm_test_cached", None)


_TUNED_ENGINE = """
from rigidmotion.compiled._jit import njit


@njit(cache=False)
def helper(x):
    return x + 1.0


@njit(cache=False, llvm={"OPT": 1, "LOOP_VECTORIZE": 0})
def entry(x):
    return 2.0 * helper(x)
"""


@pytest.mark.parametrize("environment_changed", [False, True], ids=["same-environment", "changed"])
def test_a_function_compiles_with_its_llvm_options_and_the_users_are_restored(monkeypatch,
                                                                              environment_changed) -> None:
    # The options hold for the entry's compile and the compiles it starts (its internal helper),
    # not for a compile outside it, and numba.config is the user's again afterwards. They are read
    # where LLVM reads them, when a pass pipeline is built, and hold also after a NUMBA_ variable
    # changed since numba last read its environment (numba re-reads it at each compile's start,
    # which put the user's values back inside the block in review).
    from numba.core import codegen, config, event

    if environment_changed:
        flipped = "0" if config.DISABLE_PERFORMANCE_WARNINGS else "1"
        monkeypatch.setenv("NUMBA_DISABLE_PERFORMANCE_WARNINGS", flipped)
    built: list[int] = []
    original = codegen.CPUCodegen._pass_builder

    def spy(self, **kwargs):
        built.append(int(config.OPT))
        return original(self, **kwargs)

    monkeypatch.setattr(codegen.CPUCodegen, "_pass_builder", spy)
    seen = {}

    class Watch(event.Listener):
        def on_start(self, ev):
            func = getattr((ev.data or {}).get("dispatcher"), "py_func", None)
            seen[getattr(func, "__name__", "?")] = (int(config.OPT), int(config.LOOP_VECTORIZE))

        def on_end(self, ev):
            pass

    before = (int(config.OPT), int(config.LOOP_VECTORIZE))
    assert before != (1, 0)  # else the check below could not fail
    name = "rm_test_tuned_engine"
    module = types.ModuleType(name)
    sys.modules[name] = module
    listener = Watch()
    event.register("numba:compile", listener)
    try:
        with engine_module(name, ("entry",)):
            exec(compile(_TUNED_ENGINE, name, "exec"), module.__dict__)
        assert module.entry(1.0) == 4.0
        inside, built[:] = list(built), []
        outside = njit(cache=False)(_half)
        assert outside(1.0) == 0.5
    finally:
        event.unregister("numba:compile", listener)
        del sys.modules[name]
    assert seen["entry"] == seen["helper"] == (1, 0)
    assert seen["_half"] == before == (int(config.OPT), int(config.LOOP_VECTORIZE))
    assert inside and set(inside) == {1}
    assert built and set(built) == {before[0]}


def test_llvm_options_are_numbas_documented_ones() -> None:
    from rigidmotion.compiled._jit import llvm_options
    from rigidmotion.errors import InvalidTypeError, InvalidValueError

    unknown = llvm_options({"OPTIMIZE": 1})
    with pytest.raises(InvalidTypeError, match="llvm options must be a mapping of OPT"), unknown:
        pass
    with pytest.raises(InvalidTypeError, match="llvm options must be a mapping of OPT"):
        njit(cache=False, llvm={"opt": 1})(_half)
    for bad in ({"OPT": 4}, {"OPT": 1.0}, {"LOOP_VECTORIZE": 2}):
        with pytest.raises(InvalidValueError, match=f"llvm option {next(iter(bad))} must be one of"):
            njit(cache=False, llvm=bad)(_half)


def test_a_function_cached_at_other_llvm_options_is_compiled_again_not_loaded(tmp_path) -> None:
    # A callee compiled inside an entry point's llvm block is saved to the disk cache under those
    # options; a compile at the user's options (a batch engine's) must not load that machine code.
    import importlib

    from rigidmotion.compiled._jit import llvm_options

    (tmp_path / "rm_test_cached_llvm.py").write_text(_CACHED)
    sys.path.insert(0, str(tmp_path))
    try:
        module = importlib.import_module("rm_test_cached_llvm")
        with llvm_options({"OPT": 1}):
            assert module.half(3.0) == 1.5  # compiled at level 1 and saved
        module = importlib.reload(module)  # a new dispatcher, as in a new process
        assert module.half(3.0) == 1.5
        assert module.half.stats.cache_hits.get(module.half.signatures[0], 0) == 0  # compiled, not loaded
        module = importlib.reload(module)
        with llvm_options({"OPT": 1}):
            assert module.half(3.0) == 1.5
        assert sum(module.half.stats.cache_hits.values()) == 1  # level 1 again: loaded
    finally:
        sys.path.remove(str(tmp_path))
        sys.modules.pop("rm_test_cached_llvm", None)
