"""Generated code of DAVE-ML models (daveml.codegen): the values of DaveModel.evaluate, exactly,
as plain Python and compiled by numba."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from rigidmotion.daveml import DaveMLError, load_model, parse_model, scalar
from rigidmotion.daveml.codegen import model_source, scalar_function
from rigidmotion.daveml.f16 import PACKAGE_DIR
from rigidmotion.daveml.mathml import identifier
from rigidmotion.errors import NotCompilable

_SPECIAL = [0.0, -0.0, 1.0, -1.0, 2.5, -2.5, 0.5, -8.0, 1e300, -1e300, math.inf, -math.inf, math.nan]


def _same(a: float, b: float) -> bool:
    """Equal with the same sign, or both NaN."""
    return (a == b and math.copysign(1.0, a) == math.copysign(1.0, b)) or (a != a and b != b)


@pytest.mark.parametrize(
    ("helper", "reference"),
    [
        (scalar.s_div, np.divide), (scalar.s_pow, np.power), (scalar.s_rem, np.fmod),
        (scalar.s_min, np.minimum), (scalar.s_max, np.maximum),
        (scalar.s_quotient, lambda a, b: np.trunc(np.divide(a, b))),
    ],
)  # fmt: skip
def test_binary_helpers_are_numpy_on_floats(helper, reference) -> None:  # type: ignore[no-untyped-def]
    with np.errstate(all="ignore"):
        for a in _SPECIAL:
            for b in _SPECIAL:
                expected = float(reference(np.float64(a), np.float64(b)))
                assert _same(helper(a, b), expected), (helper.__name__, a, b, helper(a, b), expected)


@pytest.mark.parametrize(
    ("helper", "reference"),
    [
        (scalar.s_ln, np.log),
        (scalar.s_asin, np.arcsin),
        (scalar.s_acos, np.arccos),
        (scalar.s_floor, np.floor),
        (scalar.s_ceil, np.ceil),
    ],
)
def test_unary_helpers_are_numpy_on_floats(helper, reference) -> None:  # type: ignore[no-untyped-def]
    with np.errstate(all="ignore"):
        for a in _SPECIAL:
            assert _same(helper(a), float(reference(np.float64(a)))), (helper.__name__, a)


def test_log_and_root() -> None:
    assert scalar.s_log(1000.0, 10.0) == pytest.approx(3.0, rel=4 * np.finfo(float).eps)
    # an odd degree takes the real root
    assert scalar.s_root(-8.0, 3.0) == pytest.approx(-2.0, rel=4 * np.finfo(float).eps)
    assert math.isnan(scalar.s_root(-4.0, 2.0))


def test_identifiers_never_collide() -> None:
    names = ["a.b", "a_2eb", "a__b", "a_b", "a-b", "ab"]
    assert len({identifier(n) for n in names}) == len(names)
    assert all(identifier(n).isidentifier() for n in names)


def _check_points(model, inputs, rng, n=300):  # type: ignore[no-untyped-def]
    """Random points over (and beyond) each input's table range or a broad interval."""
    points = []
    for _ in range(n):
        points.append([float(rng.uniform(-60.0, 60.0)) for _ in inputs])
    return points


@pytest.mark.parametrize("name", ["F16_aero.dml", "F16_prop.dml", "F16_inertia.dml", "F16_control.dml",
                                  "F16_gnc.dml"])  # fmt: skip
def test_generated_python_equals_evaluate_exactly(name: str) -> None:
    model = load_model(PACKAGE_DIR / name)
    inputs = list(model.inputs)
    outputs = list(model.outputs)
    function = scalar_function(model, inputs, outputs)
    rng = np.random.default_rng(7)
    shots = [[float(s) for s in shot_inputs] for shot_inputs in _shot_inputs(model, inputs)]
    for point in shots + _check_points(model, inputs, rng):
        reference = model.evaluate(dict(zip(inputs, point, strict=True)))
        got = function(*point)
        for output, value in zip(outputs, got, strict=True):
            assert _same(value, reference[output]), (name, output, point, value, reference[output])


def _shot_inputs(model, inputs):  # type: ignore[no-untyped-def]
    """The inputs of the file's checkData static shots (varIDs or names), in ``inputs`` order."""
    points = []
    for shot in model.check_cases:
        given = {model.var_id(s.key): s.value for s in shot.inputs}
        points.append([given.get(i, model.variables[i].initial_value or 0.0) for i in inputs])
    return points


def test_compiled_function_is_bit_identical() -> None:
    pytest.importorskip("numba")
    model = load_model(PACKAGE_DIR / "F16_aero.dml")
    inputs, outputs = list(model.inputs), ["cx", "cy", "cz", "cl", "cm", "cn"]
    python = scalar_function(model, inputs, outputs)
    compiled = scalar_function(model, inputs, outputs, jit=True)
    rng = np.random.default_rng(11)
    for point in _shot_inputs(model, inputs) + _check_points(model, inputs, rng, 200):
        point = [float(v) for v in point]
        assert python(*point) == compiled(*point)


def test_ungridded_tables_are_not_compilable() -> None:
    model = parse_model(
        '<DAVEfunc><variableDef name="x" varID="x" units="nd"><isInput/></variableDef>'
        '<variableDef name="y" varID="y" units="nd"><isInput/></variableDef>'
        '<variableDef name="g" varID="g" units="nd"/>'
        '<function name="G"><independentVarRef varID="x"/><independentVarRef varID="y"/>'
        '<dependentVarRef varID="g"/><functionDefn><ungriddedTableDef utID="U">'
        "<dataPoint>0 0 0</dataPoint><dataPoint>1 0 1</dataPoint><dataPoint>0 1 2</dataPoint>"
        "</ungriddedTableDef></functionDefn></function></DAVEfunc>"
    )
    with pytest.raises(NotCompilable, match="ungridded table 'G'"):
        model_source(model, ["x", "y"], ["g"])


def test_only_what_the_outputs_need_is_computed() -> None:
    model = load_model(PACKAGE_DIR / "F16_aero.dml")
    source, tables = model_source(model, list(model.inputs), ["cx"])
    assert "v_cn =" not in source and "v_cx =" in source
    assert len(tables) < len(model.functions)


def test_with_constants_changes_only_constants() -> None:

    model = load_model(PACKAGE_DIR / "F16_control.dml")
    changed = model.with_constants({"trimmedTheta": 2.6389})
    assert changed.variables["trimmedTheta"].initial_value == 2.6389
    assert model.variables["trimmedTheta"].initial_value == 2.653813535191715  # the original is unchanged
    with pytest.raises(DaveMLError, match="'alpha' is a input, not a constant"):
        model.with_constants({"alpha": 1.0})
    with pytest.raises(DaveMLError, match="must be finite"):
        model.with_constants({"trimmedTheta": math.nan})


def test_non_finite_limits_and_constants_are_valid_source() -> None:
    # repr(inf) is "inf", not Python source: limits and constants must use math.inf / math.nan
    # (DAVE-ML allows INF bounds), and the generated function must equal evaluate().
    model = parse_model(
        '<DAVEfunc><variableDef name="x" varID="x" units="nd" maxValue="INF" minValue="-1">'
        "<isInput/></variableDef>"
        '<variableDef name="k" varID="k" units="nd" initialValue="inf"/>'
        '<variableDef name="y" varID="y" units="nd"><calculation><math><apply><min/><ci>x</ci>'
        "<ci>k</ci></apply></math></calculation></variableDef></DAVEfunc>"
    )
    function = scalar_function(model, ["x"], ["y"])
    for x in (-5.0, 0.5, 1e300):
        assert function(x) == (model.evaluate({"x": x})["y"],)


def test_compiled_code_lives_in_a_cache_file_named_by_its_content() -> None:
    pytest.importorskip("numba")
    from rigidmotion.compiled.engine import cache_folder
    from rigidmotion.daveml.codegen import cached_module

    def square(limit: str):  # type: ignore[no-untyped-def]
        return parse_model(
            f'<DAVEfunc><variableDef name="x" varID="x" units="ft" maxValue="{limit}">'
            "<isInput/></variableDef>"
            '<variableDef name="y" varID="y" units="ft2"><calculation><math><apply><times/><ci>x</ci>'
            "<ci>x</ci></apply></math></calculation></variableDef></DAVEfunc>"
        )

    first = cached_module([(square("10"), ["x"], ["y"])])
    assert cached_module([(square("10"), ["x"], ["y"])]) is first  # the same text: the same module
    assert first.f_0(3.0) == (9.0,) and first.f_0(12.0) == (100.0,)  # maxValue held
    path = Path(first.__file__)
    assert path.parent == cache_folder() and path.read_text().startswith('"""Generated from DAVE-ML')
    other = cached_module([(square("20"), ["x"], ["y"])])  # another limit: another file
    assert Path(other.__file__) != path and other.f_0(12.0) == (144.0,)


def test_a_constant_named_as_an_input_is_an_argument() -> None:
    # A design point that changes between runs without changing the generated text
    model = parse_model(
        '<DAVEfunc><variableDef name="x" varID="x" units="nd"><isInput/></variableDef>'
        '<variableDef name="k" varID="k" units="nd" initialValue="2" maxValue="10"/>'
        '<variableDef name="y" varID="y" units="nd"><calculation><math><apply><times/><ci>k</ci>'
        "<ci>x</ci></apply></math></calculation></variableDef></DAVEfunc>"
    )
    f = scalar_function(model, ["x", "k"], ["y"])
    assert f(3.0, 5.0) == (15.0,) and f(3.0, 20.0) == (30.0,)  # the file's maxValue still applies
    assert scalar_function(model, ["x"], ["y"])(3.0) == (6.0,)  # not named: the literal
    with pytest.raises(DaveMLError, match="'y' is a calculation, not an input or a constant"):
        model_source(model, ["x", "y"], ["y"])


def test_an_edit_to_a_module_the_generated_code_calls_changes_its_file(tmp_path, monkeypatch) -> None:
    # numba's cache checks only the generated file: the code it calls (here through `extra`)
    # must be part of the file's name, or an edited kernel would keep its old machine code.
    pytest.importorskip("numba")
    import importlib
    import sys

    from rigidmotion.daveml.codegen import cached_module

    kernel = tmp_path / "kernel.py"
    kernel.write_text("def g(x):\n    return x\n")
    spec = importlib.util.spec_from_file_location("rigidmotion._extra_kernel_test", kernel)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    monkeypatch.setitem(sys.modules, "rigidmotion._extra_kernel_test", module)
    model = parse_model(
        '<DAVEfunc><variableDef name="x" varID="x" units="ft"><isInput/></variableDef>'
        '<variableDef name="y" varID="y" units="ft"><calculation><math><apply><plus/><ci>x</ci>'
        "<cn>1</cn></apply></math></calculation></variableDef></DAVEfunc>"
    )
    extra = "from rigidmotion._extra_kernel_test import g\n"
    first = Path(cached_module([(model, ["x"], ["y"])], extra=extra).__file__)
    kernel.write_text("def g(x):\n    return 2.0 * x\n")
    second = Path(cached_module([(model, ["x"], ["y"])], extra=extra).__file__)
    assert first.read_text() == second.read_text() and first != second
