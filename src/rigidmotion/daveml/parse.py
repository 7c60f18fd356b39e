"""Read the elements of a DAVE-ML ``DAVEfunc`` document into plain data.

The reader checks what can be checked element by element (numbers, sizes, monotonic
breakpoints, references between tables, breakpoints and variables) and raises
:class:`~rigidmotion.daveml.errors.DaveMLError` naming the element, its identifier
and the problem. Putting the pieces together (dependency order, evaluation) is
:mod:`rigidmotion.daveml.model`'s job.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import numpy as np

from ..errors import TableError
from .errors import DaveMLError
from .mathml import Expression, compile_math
from .tables import EXTRAPOLATE_CODES, INTERPOLATE_CODES, GriddedTable
from .ungridded import UngriddedTable

__all__ = ["CheckSignal", "FunctionDef", "ParsedFile", "StaticShot", "VariableDef", "parse_document"]

_SPLIT = re.compile(r"[\s,]+")


@dataclass(frozen=True)
class VariableDef:
    """One ``variableDef``: its identity, units, flags, limits and calculation."""

    var_id: str
    name: str
    units: str
    initial_value: float | None = None
    min_value: float | None = None
    max_value: float | None = None
    is_input: bool = False
    is_output: bool = False
    is_state: bool = False
    is_state_deriv: bool = False
    is_std_aiaa: bool = False
    sign: str = ""
    axis_system: str = ""
    description: str = ""
    calculation: Expression | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class FunctionInput:
    """One ``independentVarRef`` (or ``independentVarPts``): input, range limits, rules."""

    var_id: str
    minimum: float | None
    maximum: float | None
    extrapolate: str
    interpolate: str


@dataclass(frozen=True)
class FunctionDef:
    """One ``function``: its inputs in table order, the output varID and the table."""

    name: str
    inputs: tuple[FunctionInput, ...]
    output: str
    table: GriddedTable | UngriddedTable = field(compare=False, repr=False)


@dataclass(frozen=True)
class CheckSignal:
    """A ``signal`` of a check case: by ``signalName`` (a variable's name) or by ``varID``."""

    key: str
    value: float
    units: str = ""
    tol: float | None = None
    by_name: bool = True


@dataclass(frozen=True)
class StaticShot:
    """One ``staticShot`` of ``checkData``: inputs, expected outputs, internal values."""

    name: str
    inputs: tuple[CheckSignal, ...]
    outputs: tuple[CheckSignal, ...]
    internal: tuple[CheckSignal, ...] = ()


@dataclass(frozen=True)
class ParsedFile:
    """The contents of one ``DAVEfunc`` document."""

    name: str
    variables: tuple[VariableDef, ...]
    functions: tuple[FunctionDef, ...]
    check_cases: tuple[StaticShot, ...]


def _where(element: ET.Element) -> str:
    for key in ("varID", "bpID", "gtID", "utID", "name"):
        if element.get(key) is not None:
            return f"{element.tag} {key}={element.get(key)!r}"
    return element.tag


def _float(text: str | None, where: str, what: str) -> float:
    try:
        value = float((text or "").strip())
    except ValueError:
        raise DaveMLError(f"{where}: {what} must be a number, got {text!r}") from None
    return value


def _optional_float(element: ET.Element, attribute: str) -> float | None:
    text = element.get(attribute)
    return None if text is None else _float(text, _where(element), attribute)


def _numbers(element: ET.Element, where: str) -> np.ndarray:
    """The comma- or white-space-separated numbers of an element (comments are skipped)."""
    tokens = [t for t in _SPLIT.split("".join(element.itertext())) if t]
    try:
        values = np.array([float(t) for t in tokens], dtype=np.float64)
    except ValueError:
        bad = next(t for t in tokens if not _is_number(t))
        raise DaveMLError(f"{where}: <{element.tag}> holds {bad!r}, not a number") from None
    if not np.all(np.isfinite(values)):
        raise DaveMLError(f"{where}: <{element.tag}> holds a non-finite value")
    return values


def _is_number(token: str) -> bool:
    try:
        float(token)
    except ValueError:
        return False
    return True


def _text(element: ET.Element, tag: str) -> str:
    child = element.find(tag)
    return " ".join("".join(child.itertext()).split()) if child is not None else ""


def _variable(element: ET.Element) -> VariableDef:
    var_id = element.get("varID")
    if not var_id:
        raise DaveMLError(f"variableDef name={element.get('name')!r}: missing varID")
    where = _where(element)
    calculation = None
    calc = element.find("calculation")
    if calc is not None:
        math_element = calc.find("math")
        if math_element is None:
            raise DaveMLError(f"{where}: <calculation> holds no <math> element")
        calculation = compile_math(math_element, where)

    def flag(tag: str) -> bool:
        return element.find(tag) is not None

    return VariableDef(
        var_id=var_id,
        name=element.get("name", var_id),
        units=element.get("units", ""),
        initial_value=_optional_float(element, "initialValue"),
        min_value=_optional_float(element, "minValue"),
        max_value=_optional_float(element, "maxValue"),
        is_input=flag("isInput"),
        is_output=flag("isOutput"),
        is_state=flag("isState"),
        is_state_deriv=flag("isStateDeriv"),
        is_std_aiaa=flag("isStdAIAA"),
        sign=element.get("sign", ""),
        axis_system=element.get("axisSystem", ""),
        description=_text(element, "description"),
        calculation=calculation,
    )


def _breakpoints(root: ET.Element) -> dict[str, np.ndarray]:
    sets: dict[str, np.ndarray] = {}
    for element in root.iter("breakpointDef"):
        where = _where(element)
        bp_id = element.get("bpID")
        if not bp_id:
            raise DaveMLError(f"{where}: missing bpID")
        values_element = element.find("bpVals")
        if values_element is None:
            raise DaveMLError(f"{where}: missing <bpVals>")
        values = _numbers(values_element, where)
        if values.size == 0:
            raise DaveMLError(f"{where}: <bpVals> is empty")
        if np.any(np.diff(values) <= 0.0):
            raise DaveMLError(f"{where}: breakpoints must be strictly increasing, got {values.tolist()}")
        sets[bp_id] = values
    return sets


def _gridded(element: ET.Element, breakpoints: dict[str, np.ndarray]) -> tuple[list[np.ndarray], np.ndarray]:
    where = _where(element)
    refs = element.find("breakpointRefs")
    if refs is None:
        raise DaveMLError(f"{where}: missing <breakpointRefs>")
    sets = []
    for ref in refs.iter("bpRef"):
        bp_id = ref.get("bpID", "")
        if bp_id not in breakpoints:
            raise DaveMLError(f"{where}: unknown breakpoint set bpRef bpID={bp_id!r}")
        sets.append(breakpoints[bp_id])
    data = element.find("dataTable")
    if data is None or not sets:
        raise DaveMLError(f"{where}: needs <bpRef> elements and a <dataTable>")
    values = _numbers(data, where)
    expected = math.prod(s.size for s in sets)
    if values.size != expected:
        shape = "x".join(str(s.size) for s in sets)
        raise DaveMLError(
            f"{where}: table size mismatch: breakpoints {shape} need {expected} "
            f"values, the dataTable holds {values.size}"
        )
    return sets, values


def _ungridded(element: ET.Element) -> np.ndarray:
    where = _where(element)
    rows = [_numbers(point, where) for point in element.iter("dataPoint")]
    if not rows or len({r.size for r in rows}) != 1 or rows[0].size < 2:
        raise DaveMLError(f"{where}: needs <dataPoint> rows of equal length (coordinates, then value)")
    return np.vstack(rows)


def _rule(element: ET.Element, attribute: str, default: str, codes: dict[str, int]) -> str:
    value = element.get(attribute, default)
    if value not in codes:
        allowed = sorted(codes) + (["quadraticSpline", "cubicSpline"] if attribute == "interpolate" else [])
        hint = " (splines are not supported)" if value.endswith("Spline") else ""
        raise DaveMLError(
            f"{_where(element)}: {attribute}={value!r} is not supported{hint}; expected one of {allowed}"
        )
    return value


def _function_input(element: ET.Element) -> FunctionInput:
    var_id = element.get("varID")
    if not var_id:
        raise DaveMLError(f"{element.tag}: missing varID")
    minimum, maximum = _optional_float(element, "min"), _optional_float(element, "max")
    if minimum is not None and maximum is not None and minimum > maximum:
        raise DaveMLError(f"{_where(element)}: min {minimum} is larger than max {maximum}")
    return FunctionInput(
        var_id,
        minimum,
        maximum,
        _rule(element, "extrapolate", "neither", EXTRAPOLATE_CODES),
        _rule(element, "interpolate", "linear", INTERPOLATE_CODES),
    )


class _Tables:
    """The file's shared tables (``griddedTableDef``/``ungriddedTableDef`` with an ID)."""

    def __init__(self, root: ET.Element, breakpoints: dict[str, np.ndarray]) -> None:
        self.breakpoints = breakpoints
        self.gridded = {e.get("gtID"): e for e in root.iter("griddedTableDef") if e.get("gtID")}
        self.ungridded = {e.get("utID"): e for e in root.iter("ungriddedTableDef") if e.get("utID")}

    def resolve(self, definition: ET.Element, where: str) -> ET.Element:
        for tag, table in (("griddedTableRef", self.gridded), ("ungriddedTableRef", self.ungridded)):
            ref = definition.find(tag)
            if ref is not None:
                key = ref.get("gtID" if tag == "griddedTableRef" else "utID", "")
                if key not in table:
                    raise DaveMLError(f"{where}: unknown table {tag} {key!r}")
                return table[key]
        for tag in ("griddedTableDef", "ungriddedTableDef"):
            found = definition.find(tag)
            if found is not None:
                return found
        raise DaveMLError(
            f"{where}: <functionDefn> holds no table (expected a griddedTableDef/Ref "
            "or an ungriddedTableDef/Ref)"
        )


def _function(element: ET.Element, tables: _Tables) -> FunctionDef:
    where = f"function name={element.get('name', '')!r}"
    pts = element.findall("independentVarPts")
    if pts:  # the simple form: breakpoints and values inline
        inputs = tuple(_function_input(p) for p in pts)
        dependent = element.find("dependentVarPts")
        if dependent is None or not dependent.get("varID"):
            raise DaveMLError(f"{where}: independentVarPts need a dependentVarPts with a varID")
        sets = [_numbers(p, where) for p in pts]
        for p, s in zip(pts, sets, strict=True):
            if s.size == 0 or np.any(np.diff(s) <= 0.0):
                raise DaveMLError(
                    f"{where}: independentVarPts varID={p.get('varID')!r} must be "
                    f"strictly increasing, got {s.tolist()}"
                )
        values, output = _numbers(dependent, where), dependent.get("varID", "")
        expected = math.prod(s.size for s in sets)
        if values.size != expected:
            raise DaveMLError(
                f"{where}: table size mismatch: {expected} breakpoint combinations, "
                f"dependentVarPts holds {values.size} values"
            )
        return FunctionDef(element.get("name", output), inputs, output, _grid(sets, values, inputs, where))
    inputs = tuple(_function_input(r) for r in element.findall("independentVarRef"))
    dependent, definition = element.find("dependentVarRef"), element.find("functionDefn")
    if not inputs or dependent is None or not dependent.get("varID") or definition is None:
        raise DaveMLError(f"{where}: needs independentVarRef, dependentVarRef and functionDefn elements")
    output = dependent.get("varID", "")
    table_element = tables.resolve(definition, where)
    table_where = f"{where} {_where(table_element)}"
    if table_element.tag == "griddedTableDef":
        sets, values = _gridded(table_element, tables.breakpoints)
        if len(sets) != len(inputs):
            raise DaveMLError(
                f"{table_where}: {len(sets)} breakpoint sets for {len(inputs)} independentVarRef inputs"
            )
        table = _grid(sets, values, inputs, table_where)
    else:
        points = _ungridded(table_element)
        if points.shape[1] != len(inputs) + 1:
            raise DaveMLError(
                f"{table_where}: dataPoints have {points.shape[1] - 1} coordinates for "
                f"{len(inputs)} independentVarRef inputs"
            )
        try:
            rules = (inputs[0].extrapolate, inputs[0].interpolate) if len(inputs) == 1 else ()
            table = UngriddedTable(points[:, :-1], points[:, -1], *rules)
        except TableError as error:
            raise DaveMLError(f"{table_where}: {error}") from None
    return FunctionDef(element.get("name", output), inputs, output, table)


def _grid(
    sets: list[np.ndarray], values: np.ndarray, inputs: tuple[FunctionInput, ...], where: str
) -> GriddedTable:
    try:
        return GriddedTable(sets, values, [i.extrapolate for i in inputs], [i.interpolate for i in inputs])
    except TableError as error:  # pragma: no cover - checked above
        raise DaveMLError(f"{where}: {error}") from None


def _signals(parent: ET.Element | None, where: str, with_tol: bool) -> tuple[CheckSignal, ...]:
    if parent is None:
        return ()
    signals = []
    for signal in parent.iter("signal"):
        name = _text(signal, "signalName")
        key = name or _text(signal, "varID") or _text(signal, "signalID")
        if not key:
            raise DaveMLError(f"{where}: a <signal> needs a signalName or varID")
        value = _float(_text(signal, "signalValue"), where, f"signalValue of {key!r}")
        tol_text = _text(signal, "tol")
        tol = _float(tol_text, where, f"tol of {key!r}") if with_tol and tol_text else None
        signals.append(CheckSignal(key, value, _text(signal, "signalUnits"), tol, bool(name)))
    return tuple(signals)


def _check_cases(root: ET.Element) -> tuple[StaticShot, ...]:
    shots = []
    for check in root.iter("checkData"):
        for number, shot in enumerate(check.iter("staticShot")):
            name = shot.get("name", f"staticShot {number}")
            where = f"staticShot name={name!r}"
            shots.append(
                StaticShot(
                    name,
                    _signals(shot.find("checkInputs"), where, False),
                    _signals(shot.find("checkOutputs"), where, True),
                    _signals(shot.find("internalValues"), where, False),
                )
            )
    return tuple(shots)


def parse_document(root: ET.Element, source: str) -> ParsedFile:
    """Read a ``DAVEfunc`` root element (namespaces stripped) into a :class:`ParsedFile`."""
    if root.tag != "DAVEfunc":
        raise DaveMLError(f"{source}: the root element is <{root.tag}>, expected <DAVEfunc>")
    try:
        variables = tuple(_variable(e) for e in root.iter("variableDef"))
        tables = _Tables(root, _breakpoints(root))
        functions = tuple(_function(e, tables) for e in root.iter("function"))
        checks = _check_cases(root)
    except DaveMLError as error:
        raise DaveMLError(f"{source}: {error}") from None
    header = root.find("fileHeader")
    name = header.get("name", source) if header is not None else source
    return ParsedFile(name, variables, functions, checks)
