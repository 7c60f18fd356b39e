"""DAVE-ML reading: MathML operators, evaluation semantics, safety and error messages."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rigidmotion.daveml import DaveMLError, parse_model
from rigidmotion.errors import InvalidValueError


def model_of(body: str, header: str = "") -> object:
    return parse_model(f'{header}<DAVEfunc xmlns="http://daveml.org/2010/DAVEML">{body}</DAVEfunc>')


def calc(expression: str, inputs: str = "x y") -> float:
    """Evaluate one MathML expression of the inputs x = 2.5, y = -1.5."""
    defs = "".join(
        f'<variableDef name="{n}" varID="{n}" units="nd"><isInput/></variableDef>' for n in inputs.split()
    )
    body = (
        f'{defs}<variableDef name="out" varID="out" units="nd"><calculation>'
        f'<math xmlns="http://www.w3.org/1998/Math/MathML">{expression}</math></calculation></variableDef>'
    )
    return model_of(body).evaluate({"x": 2.5, "y": -1.5})["out"]


X, Y = "<ci>x</ci>", "<ci>y</ci>"
ATAN2 = (
    '<csymbol definitionURL="http://daveml.org/function_spaces.html#atan2" encoding="text">atan2</csymbol>'
)


@pytest.mark.parametrize(
    ("expression", "expected"),
    [
        (f"<apply><plus/>{X}{Y}<cn>1</cn></apply>", 2.0),
        (f"<apply><minus/>{X}{Y}</apply>", 4.0),
        (f"<apply><minus/>{X}</apply>", -2.5),
        (f"<apply><times/>{X}{Y}<cn>2</cn></apply>", -7.5),
        (f"<apply><divide/>{X}{Y}</apply>", 2.5 / -1.5),
        (f"<apply><power/>{X}<cn>2</cn></apply>", 6.25),
        (f"<apply><abs/>{Y}</apply>", 1.5),
        (f"<apply><sin/>{X}</apply>", math.sin(2.5)),
        (f"<apply><cos/>{X}</apply>", math.cos(2.5)),
        (f"<apply><tan/>{X}</apply>", math.tan(2.5)),
        ("<apply><arcsin/><cn>0.5</cn></apply>", math.asin(0.5)),
        ("<apply><arccos/><cn>0.5</cn></apply>", math.acos(0.5)),
        (f"<apply><arctan/>{X}</apply>", math.atan(2.5)),
        (f"<apply>{ATAN2}{Y}{X}</apply>", math.atan2(-1.5, 2.5)),
        (f"<apply><exp/>{X}</apply>", math.exp(2.5)),
        (f"<apply><ln/>{X}</apply>", math.log(2.5)),
        ("<apply><log/><cn>1000</cn></apply>", 3.0),
        ("<apply><log/><logbase><cn>2</cn></logbase><cn>8</cn></apply>", 3.0),
        (f"<apply><floor/>{Y}</apply>", -2.0),
        (f"<apply><ceiling/>{Y}</apply>", -1.0),
        (f"<apply><min/>{X}{Y}<cn>0</cn></apply>", -1.5),
        (f"<apply><max/>{X}{Y}<cn>0</cn></apply>", 2.5),
        ("<apply><quotient/><cn>-7</cn><cn>2</cn></apply>", -3.0),
        ("<apply><rem/><cn>-7</cn><cn>2</cn></apply>", -1.0),
        ("<apply><root/><cn>16</cn></apply>", 4.0),
        ("<apply><root/><degree><cn>3</cn></degree><cn>-8</cn></apply>", -2.0),
        ("<pi/>", math.pi),
        ("<exponentiale/>", math.e),
        ('<cn type="e-notation">1.5<sep/>3</cn>', 1500.0),
        ('<cn type="rational">1<sep/>4</cn>', 0.25),
        (f"<apply><gt/>{X}{Y}</apply>", 1.0),
        (f"<apply><lt/>{X}{Y}</apply>", 0.0),
        (f"<apply><leq/>{Y}<cn>-1.5</cn>{X}</apply>", 1.0),
        (f"<apply><eq/>{X}<cn>2.5</cn></apply>", 1.0),
        (f"<apply><neq/>{X}<cn>2.5</cn></apply>", 0.0),
        (f"<apply><and/><true/><apply><geq/>{X}{Y}</apply></apply>", 1.0),
        ("<apply><or/><false/><false/></apply>", 0.0),
        ("<apply><not/><false/></apply>", 1.0),
        (
            f"<piecewise><piece>{Y}<apply><lt/>{X}<cn>0</cn></apply></piece><otherwise>{X}</otherwise></piecewise>",
            2.5,
        ),
        (f"<apply><piecewise><piece>{Y}<apply><gt/>{X}<cn>0</cn></apply></piece></piecewise></apply>", -1.5),
    ],
)
def test_mathml_operators(expression: str, expected: float) -> None:
    # Each expression is at most a few roundings from the math-library value: 4 ulps.
    assert calc(expression) == pytest.approx(expected, rel=4 * np.finfo(float).eps, abs=1e-300)


def test_piecewise_without_a_true_piece_is_nan() -> None:
    assert math.isnan(calc(f"<piecewise><piece>{X}<false/></piece></piecewise>"))


def test_vectorized_evaluation_matches_pointwise() -> None:
    body = (
        '<variableDef name="x" varID="x" units="nd"><isInput/></variableDef>'
        '<variableDef name="y" varID="y" units="nd" maxValue="3.0"><calculation><math><piecewise>'
        "<piece><apply><times/><cn>2</cn><ci>x</ci></apply><apply><gt/><ci>x</ci><cn>0</cn></apply></piece>"
        "<otherwise><apply><divide/><cn>1</cn><ci>x</ci></apply></otherwise></piecewise></math></calculation>"
        "</variableDef>"
    )
    model = model_of(body)
    xs = np.array([-2.0, 0.0, 1.0, 4.0])
    batch = model.evaluate({"x": xs})["y"]
    assert (
        batch.tolist() == [model.evaluate({"x": x})["y"] for x in xs] == [-0.5, 3.0, 2.0, 3.0]
    )  # 1/0 = inf, limited by maxValue


TABLE = """
<variableDef name="alpha" varID="alpha" units="deg"><isInput/></variableDef>
<variableDef name="c" varID="c" units="nd"/>
<breakpointDef bpID="A"><bpVals>0, 10, 20</bpVals></breakpointDef>
<function name="cfn">
  <independentVarRef varID="alpha" min="-5" max="30" extrapolate="both"/>
  <dependentVarRef varID="c"/>
  <functionDefn><griddedTableDef gtID="T"><breakpointRefs><bpRef bpID="A"/></breakpointRefs>
    <dataTable>0, 1, 4</dataTable></griddedTableDef></functionDefn>
</function>"""


def test_function_limits_its_input_then_extrapolates() -> None:
    model = model_of(TABLE)
    assert model.inputs == ("alpha",)
    values = [model.evaluate({"alpha": a})["c"] for a in (-50.0, 5.0, 25.0, 99.0)]
    assert values == [-0.5, 0.5, 5.5, 7.0]  # clipped to [-5, 30], then linear beyond the grid


def test_simple_function_with_inline_points_and_ungridded_table() -> None:
    body = (
        '<variableDef name="x" varID="x" units="nd"><isInput/></variableDef>'
        '<variableDef name="y" varID="y" units="nd"><isInput/></variableDef>'
        '<variableDef name="f" varID="f" units="nd"/><variableDef name="g" varID="g" units="nd"/>'
        '<function name="F"><independentVarPts varID="x" extrapolate="max">0 1</independentVarPts>'
        '<dependentVarPts varID="f">1 3</dependentVarPts></function>'
        '<function name="G"><independentVarRef varID="x"/><independentVarRef varID="y"/>'
        '<dependentVarRef varID="g"/><functionDefn><ungriddedTableDef utID="U">'
        "<dataPoint>0 0 0</dataPoint><dataPoint>1 0 1</dataPoint><dataPoint>0 1 2</dataPoint>"
        "<dataPoint>1 1 3</dataPoint></ungriddedTableDef></functionDefn></function>"
    )
    out = model_of(body).evaluate({"x": 2.0, "y": 0.2})
    assert out["f"] == 5.0
    assert out["g"] == 1.0  # (2, 0.2) is outside the hull: the value of the nearest point, (1, 0)


def test_inputs_by_name_defaults_and_errors() -> None:
    body = (
        '<variableDef name="cgPosition" varID="CG" units="pct" initialValue="35"><isInput/></variableDef>'
        '<variableDef name="speed" varID="V" units="ft_s"><isInput/></variableDef>'
        '<variableDef name="k" varID="K" units="nd" initialValue="2"/>'
    )
    model = model_of(body)
    assert model.evaluate({"speed": 1.0})["CG"] == 35.0
    with pytest.raises(DaveMLError, match=r"input variableDef varID='V' \(speed, 'ft_s'\) was not given"):
        model.evaluate({})
    with pytest.raises(DaveMLError, match=r"varID='K' is a constant, not an input"):
        model.evaluate({"V": 1.0, "K": 3.0})
    with pytest.raises(DaveMLError, match="no variableDef has varID or name 'W'"):
        model.evaluate({"W": 1.0})


def var(var_id: str, math_body: str = "", extra: str = "") -> str:
    calculation = f"<calculation><math>{math_body}</math></calculation>" if math_body else ""
    return f'<variableDef name="{var_id}" varID="{var_id}" units="nd" {extra}>{calculation}</variableDef>'


@pytest.mark.parametrize(
    ("body", "message"),
    [
        (
            var("a", "<ci>nothere</ci>"),
            r"varID='a': the calculation refers to unknown variable\(s\) \['nothere'\]",
        ),
        (
            var("a", "<apply><sinc/><cn>1</cn></apply>"),
            r"variableDef varID='a': unsupported MathML operator <sinc/>",
        ),
        (var("a", "<matrix/>"), r"variableDef varID='a': unsupported MathML element <matrix>"),
        (var("a", "<apply><divide/><cn>1</cn></apply>"), r"<divide/> takes 2 argument\(s\), got 1"),
        (
            var("a", "<ci>b</ci>") + var("b", "<ci>c</ci>") + var("c", "<ci>a</ci>"),
            "cyclic dependency.*a -> b -> c -> a",
        ),
        (var("a", extra='initialValue="(2/5)pi"'), r"variableDef varID='a': initialValue must be a number"),
        (var("a") + var("a"), "duplicate variableDef varID='a'"),
        (
            TABLE.replace('bpID="A"/>', 'bpID="B"/>'),
            r"griddedTableDef gtID='T': unknown breakpoint set bpRef bpID='B'",
        ),
        (
            TABLE.replace("0, 1, 4", "0, 1"),
            r"gtID='T': table size mismatch: breakpoints 3 need 3 values, the dataTable holds 2",
        ),
        (
            TABLE.replace("0, 10, 20", "0, 20, 10"),
            r"breakpointDef bpID='A': breakpoints must be strictly increasing",
        ),
        (
            TABLE.replace('extrapolate="both"', 'interpolate="cubicSpline"'),
            "interpolate='cubicSpline' is not supported",
        ),
        (
            TABLE.replace('<dependentVarRef varID="c"/>', '<dependentVarRef varID="d"/>'),
            "unknown dependentVarRef varID='d'",
        ),
        (
            TABLE.replace('<variableDef name="c" varID="c" units="nd"/>', var("c", "<cn>1</cn>")),
            "varID='c': has a calculation and is the output of function 'cfn'",
        ),
    ],
)
def test_malformed_files_name_the_element(body: str, message: str) -> None:
    with pytest.raises(DaveMLError, match=message):
        model_of(body)


def test_entity_declarations_are_refused() -> None:
    bomb = '<!DOCTYPE DAVEfunc [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;&a;">]>'
    with pytest.raises(DaveMLError, match="refusing an internal DTD subset"):
        model_of(var("a", extra='initialValue="1"'), header=bomb)
    external = '<!DOCTYPE DAVEfunc SYSTEM "x.dtd">'  # an external DTD alone is fine: never fetched
    assert model_of(var("a", extra='initialValue="1"'), header=external).evaluate()["a"] == 1.0


def test_not_xml_and_wrong_root() -> None:
    with pytest.raises(DaveMLError, match="not well-formed XML"):
        parse_model("<DAVEfunc>")
    with pytest.raises(DaveMLError, match="the root element is <html>, expected <DAVEfunc>"):
        parse_model("<html/>")
    assert issubclass(DaveMLError, InvalidValueError)
