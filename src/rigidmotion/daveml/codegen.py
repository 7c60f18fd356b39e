"""Generated code for a DAVE-ML model: one Python function of floats, run as it is or by numba.

:func:`model_source` writes the text of a function ``f(in_1, ..., in_n) -> (out_1, ...)``
that computes the chosen outputs of a :class:`~rigidmotion.daveml.DaveModel` in its
evaluation order, straight-line: constants as literals, MathML calculations through
:func:`~rigidmotion.daveml.mathml.math_source`, table look-ups as calls of the table
kernel :func:`~rigidmotion.daveml.tables.grid_lookup` on the coordinates (clamped to the
``independentVarRef`` limits), ``minValue``/``maxValue`` as the same limits the
model applies (NaN kept). Only the variables the outputs depend on are computed.

:func:`scalar_function` executes that one source twice over if asked: as plain Python
(the tables as lists), or compiled by numba (``jit=True``: the helpers of
:mod:`rigidmotion.daveml.scalar` and the kernel compiled from their own source, the tables
as arrays). The generated code is the single source of both; a test checks both against
:meth:`~rigidmotion.daveml.DaveModel.evaluate` on the files' check cases.

With ``jit=True`` the source is written, with its tables as array literals, into a module
in the compiled engine's cache folder (:func:`~rigidmotion.compiled.engine.cache_folder`,
``$RIGIDMOTION_CACHE_DIR``), named by a digest of its text and of the kernel modules it
calls, and compiled there with numba's on-disk cache: a process that needs the same model
loads the machine code instead of compiling it again (:func:`cached_module`).

Ungridded tables (SciPy's triangulation) have no scalar kernel: :func:`model_source`
refuses them with :class:`~rigidmotion.errors.NotCompilable`.

>>> from rigidmotion.daveml import parse_model
>>> m = parse_model('''<DAVEfunc>
...   <variableDef name="x" varID="x" units="ft" maxValue="10"><isInput/></variableDef>
...   <variableDef name="y" varID="y" units="ft2">
...     <calculation><math><apply><times/><ci>x</ci><ci>x</ci></apply></math></calculation>
...   </variableDef>
... </DAVEfunc>''')
>>> f = scalar_function(m, ["x"], ["y"])
>>> f(3.0), f(12.0)
((9.0,), (100.0,))
"""

from __future__ import annotations

import importlib.util
import math
import os
import re
import sys
from collections.abc import Callable, Sequence
from types import ModuleType
from typing import Any

from ..errors import InvalidTypeError, NotCompilable, RigidMotionError
from . import scalar
from .errors import DaveMLError
from .mathml import SCALAR_HELPERS, float_literal, identifier, math_source
from .model import DaveModel
from .tables import GriddedTable, grid_lookup

__all__ = ["cached_module", "model_source", "scalar_function", "use_jit"]

_IMPORTS = re.compile(r"^from (rigidmotion(?:\.\w+)+) import ", re.MULTILINE)


def _needed(model: DaveModel, outputs: Sequence[str]) -> set[str]:
    needed: set[str] = set()
    stack = [model.var_id(o) for o in outputs]
    while stack:
        var_id = stack.pop()
        if var_id not in needed:
            needed.add(var_id)
            stack.extend(model.dependencies(var_id))
    return needed


def _clamp(name: str, lo: float | None, hi: float | None) -> list[str]:
    lines = []
    if lo is not None:
        lines.append(f"    if {name} < {float_literal(lo)}:\n        {name} = {float_literal(lo)}")
    if hi is not None:
        lines.append(f"    if {name} > {float_literal(hi)}:\n        {name} = {float_literal(hi)}")
    return lines


def model_source(model: DaveModel, inputs: Sequence[str], outputs: Sequence[str],
                 name: str = "evaluate") -> tuple[str, dict[str, GriddedTable]]:  # fmt: skip
    """The source of the function and the tables it reads (global name -> table).

    ``inputs`` are the arguments, in order (varIDs or unique names); model inputs left out
    take their ``initialValue`` (an error if they have none). A constant named in ``inputs``
    is an argument too, instead of its literal (a design point that changes from run to run
    without changing the text, so that compiled code is reused; the file's limits still apply).
    """
    input_ids = [model.var_id(i) for i in inputs]
    for var_id in input_ids:
        if model.kind(var_id) not in ("input", "constant"):
            kind = model.kind(var_id)
            raise DaveMLError(f"{model.source}: {var_id!r} is a {kind}, not an input or a constant")
    output_ids = [model.var_id(o) for o in outputs]
    needed = _needed(model, output_ids)
    lines = [f"def {name}({', '.join(identifier(i) for i in input_ids)}):"]
    tables: dict[str, GriddedTable] = {}
    for var_id in model.order:
        if var_id not in needed:
            continue
        v, kind, target = model.variables[var_id], model.kind(var_id), identifier(var_id)
        where = f"{model.source}: variableDef varID={var_id!r}"
        if kind == "input" and var_id not in input_ids:
            if v.initial_value is None:
                raise DaveMLError(f"{where}: an input that is not an argument needs an initialValue")
            lines.append(f"    {target} = {float_literal(v.initial_value)}")
        elif kind == "constant" and var_id not in input_ids:
            lines.append(f"    {target} = {float_literal(v.initial_value)}")  # type: ignore[arg-type]
        elif kind == "calculation":
            lines.append(f"    {target} = float({math_source(v.calculation, where)})")  # type: ignore[arg-type]
        elif kind == "function":
            function = model.producer(var_id)
            if not isinstance(function.table, GriddedTable):  # type: ignore[union-attr]
                raise NotCompilable(f"{where}: ungridded table {function.name!r} has no scalar kernel")  # type: ignore[union-attr]
            table_name = f"T_{len(tables)}"
            tables[table_name] = function.table  # type: ignore[union-attr]
            coordinates = []
            for k, item in enumerate(function.inputs):  # type: ignore[union-attr]
                coordinate = f"x_{len(tables)}_{k}"
                lines.append(f"    {coordinate} = {identifier(item.var_id)}")
                lines.extend(_clamp(coordinate, item.minimum, item.maximum))
                coordinates.append(coordinate)
            point = "(" + ", ".join(coordinates) + ",)"
            lines.append(f"    {target} = grid_lookup({table_name}[0], {table_name}[1], {table_name}[2], "
                         f"{table_name}[3], {table_name}[4], {point})")  # fmt: skip
        lines.extend(_clamp(target, v.min_value, v.max_value))
    lines.append(f"    return ({', '.join(identifier(o) for o in output_ids)},)")
    return "\n".join(lines) + "\n", tables


def _namespace(tables: dict[str, GriddedTable], jit: bool) -> dict[str, Any]:
    # The helpers and the kernel are the plain functions in both cases: the compiled engine's
    # numba module registers them (register_jitable), so compiled code calls their own source.
    helpers = {h: getattr(scalar, h) for h in SCALAR_HELPERS}
    if jit:
        data = {k: t.kernel_arrays() for k, t in tables.items()}
    else:
        data = {k: tuple(a.tolist() for a in t.kernel_arrays()) for k, t in tables.items()}
    return {"math": math, "grid_lookup": grid_lookup, **helpers, **data}


def _array_literal(array: Any) -> str:
    values = ", ".join(float_literal(v) if array.dtype.kind == "f" else str(int(v)) for v in array.tolist())
    return f"np.array([{values}], dtype=np.{'float64' if array.dtype.kind == 'f' else 'int64'})"


def _module_text(functions: Sequence[tuple[str, dict[str, GriddedTable]]], extra: str = "") -> str:
    helpers = ", ".join(SCALAR_HELPERS)
    lines = [
        '"""Generated from DAVE-ML models by rigidmotion.daveml.codegen.cached_module: do not edit."""',
        "import math",
        "",
        "import numpy as np",
        "",
        "from rigidmotion.compiled._jit import njit",
        "from rigidmotion.daveml.tables import grid_lookup",
        f"from rigidmotion.daveml.scalar import {helpers}" if helpers else "",
        "",
    ]
    for k, (source, tables) in enumerate(functions):
        for name, table in tables.items():
            arrays = ", ".join(_array_literal(a) for a in table.kernel_arrays())
            lines.append(f"{name}_{k} = ({arrays})")
        renamed = source
        for name in sorted(tables, key=len, reverse=True):
            renamed = renamed.replace(f"{name}[", f"{name}_{k}[")
        lines += ["", "", "@njit", renamed.replace("def evaluate(", f"def f_{k}(", 1)]
    return "\n".join(lines) + "\n" + extra


def cached_module(functions: Sequence[tuple[DaveModel, Sequence[str], Sequence[str]]], *,
                  extra: str = "") -> ModuleType:  # fmt: skip
    """One generated module holding ``f_0, f_1, ...``: each ``(model, inputs, outputs)`` compiled by numba.

    ``extra`` is source appended to the module (for code that calls the functions: the
    compiled F-16 model of :mod:`rigidmotion.verify.compiled_f16`).

    The module lives in the compiled engine's cache folder, named by the key
    (:func:`~rigidmotion.compiled.engine.source_key`) of its text and of the source of every
    module its compiled code can call: those it imports and their closures, and the
    plain-float modules numba inlines (:func:`~rigidmotion.compiled.engine.compiled_dependencies`,
    as for an engine). numba's own cache checks only this file, so an edit to a kernel it
    calls must change the name. numba caches the machine code beside it, so only the first
    process compiles. A cache folder that cannot be written raises
    :class:`~rigidmotion.errors.RigidMotionError` naming it.
    """
    from ..compiled.engine import cache_folder, compiled_dependencies, source_key, write_checked

    text = _module_text([model_source(m, i, o) for m, i, o in functions], extra)
    imported = sorted(set(_IMPORTS.findall(text)))
    for name in imported:
        importlib.import_module(name)  # so that their closures (and edits to them) are seen
    stem = f"rm_daveml_{source_key(text, compiled_dependencies(*imported))[:20]}"
    loaded = sys.modules.get(stem)
    if loaded is not None:
        return loaded
    folder = cache_folder()
    try:
        path = write_checked(folder, stem, text)
    except OSError as exc:
        raise RigidMotionError(
            f"cannot write the compiled DAVE-ML module into the cache folder {str(folder)!r} ({exc}); "
            "set RIGIDMOTION_CACHE_DIR to a writable folder, or pass jit=False"
        ) from exc
    spec = importlib.util.spec_from_file_location(stem, path)
    module = importlib.util.module_from_spec(spec)  # type: ignore[arg-type]
    sys.modules[stem] = module
    spec.loader.exec_module(module)  # type: ignore[union-attr]
    return module


def use_jit(jit: bool | None) -> bool:
    """``jit`` as given, or (None) whether the compiled code can run here: numba importable
    (:func:`~rigidmotion.simulation.engines.compiled_unavailable`) and the cache folder writable.
    The default of the F-16's models."""
    if jit is None:
        from ..compiled.engine import cache_folder
        from ..simulation.engines import compiled_unavailable

        if compiled_unavailable() is not None:
            return False
        folder = cache_folder()
        try:  # the generated module must be written there for numba to cache it
            folder.mkdir(parents=True, exist_ok=True)
        except OSError:
            return False
        return os.access(folder, os.W_OK)
    if not isinstance(jit, bool):
        raise InvalidTypeError(f"jit must be True, False or None, got {jit!r}")
    return jit


def scalar_function(model: DaveModel, inputs: Sequence[str], outputs: Sequence[str], *,
                    jit: bool = False) -> Callable[..., tuple[float, ...]]:  # fmt: skip
    """The generated function, as plain Python or (``jit=True``) compiled by numba (see the notes)."""
    if jit:
        return cached_module([(model, inputs, outputs)]).f_0  # type: ignore[no-any-return]
    source, tables = model_source(model, inputs, outputs)
    namespace = _namespace(tables, jit)
    code = compile(source, f"<daveml {model.name or model.source}>", "exec")
    # Safe to execute: the text holds only our identifiers (identifier()), float literals (repr)
    # and the operators and helpers of math_source; nothing from the file is pasted in verbatim.
    exec(code, namespace)
    return namespace["evaluate"]  # type: ignore[no-any-return]
