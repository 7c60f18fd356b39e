"""Models specialised to one set of block kinds: the switches of a model resolved at compile time.

The library's compiled models (:func:`~rigidmotion.compiled.standard_model`) read the kind
of each of their blocks (which atmosphere, gravity, wind, drag; thrust or not; 6-DoF or
3-DoF) from the parameter vector and switch on it at every evaluation. The bodies of a
batch usually share one structure and differ only in their values, so
:func:`specialised` gives the batch a copy of the model in which each kind is a constant:

- in the model's source every kind is read on a line of its own marked ``# @kind``
  (``akind = p[_AKIND]  # @kind``), and the model tests only those names; a loop over a
  list of blocks whose kinds differ is marked ``# @unroll`` (``for b in range(n):  # @unroll``);
- the specialised model is a module generated from that very source, with each marked
  line's right-hand side replaced by its value on the batch's parameters (the one value
  every body has) and each marked loop replaced by one copy of its body per block (the
  names its kind lines assign suffixed per copy, ``kind_b0``), written to the engine cache
  folder (:func:`~rigidmotion.compiled.engine.cache_folder`) under a name derived from its text;
- numba's dead-branch pruning resolves the tests of constants before type inference (as
  for :class:`~rigidmotion.compiled.Features`), so the blocks not used are neither typed,
  compiled nor run, and the switches cost nothing per evaluation.

The specialised model computes the same float operations in the same order as the
generic one on every parameter vector of those kinds (only untaken branches are
removed), so results are bit-identical. An engine's cache key covers the model module's
source (:func:`~rigidmotion.compiled._jit.compiled_dependencies`), and that source holds
the kinds: two sets of kinds never share an engine or its machine code.

How many engines: one model module per set of kinds a process runs, each with the
engines of its features (up to 8, :class:`~rigidmotion.compiled.Features`); for the
standard model at most 2 x 4 x 3 x 3 x 2 x 2 = 288 sets (atmosphere, gravity, wind, drag,
thrust, 6-DoF), of which a user compiles those the batches run; for the scenario model
one per body structure (the environment's and mass model's kinds and the sequence of
block kinds) that is batched. A batch whose bodies have different kinds, and a model
without ``# @kind`` lines, run the generic model; so does
:func:`~rigidmotion.compiled.simulate_compiled` (one engine for every structure).
"""

from __future__ import annotations

import ast
import hashlib
import importlib.util
import inspect
import re
import sys
import threading
from types import ModuleType
from typing import Any

import numpy as np

from ..errors import InvalidValueError, RigidMotionError
from .engine import cache_folder, write_checked

__all__ = ["kind_lines", "kinds_of", "specialised", "specialised_source"]

#: A line that reads one kind: ``<indent><name> = <expression>  # @kind``.
_KIND_LINE = re.compile(r"^(?P<indent>[ \t]*)(?P<name>\w+) = (?P<expr>.+?)  # @kind$")
#: A loop over the blocks, one copy of its body per block: ``for <var> in range(<count>):  # @unroll``.
_UNROLL_LINE = re.compile(r"^(?P<indent>[ \t]*)for (?P<var>\w+) in range\((?P<expr>.+)\):  # @unroll$")
_FIXED = "  # kind fixed at compile time: "
_MODELS: dict[tuple[Any, bool, tuple[Any, ...]], Any] = {}  # (model, six_dof, kinds) -> specialised model
_PLANS: dict[tuple[str, Any], tuple[Any, ...]] = {}  # (module name, model) -> its plan (see _plan)
_LOCK = threading.RLock()


class _NoKindsError(Exception):
    """The bodies' values of a kind differ (or a kind does not evaluate): no specialisation."""


def _module_of(model: Any) -> ModuleType | None:
    func = getattr(model, "py_func", None)
    module = sys.modules.get(getattr(func, "__module__", ""))
    return module if module is not None and getattr(module, func.__name__, None) is model else None


def _indent(line: str) -> int:
    return len(line) - len(line.lstrip())


def _plan(lines: list[str], where: str = "<model>", first: int = 1) -> tuple[Any, ...]:
    """The module's text as segments: ``("text", line)``, ``("kind", indent, name, expr, code)``
    and ``("unroll", indent, var, expr, code, body indent, body plan)``. ``where`` names the
    module and ``first`` is the line number of ``lines[0]`` in it, for errors."""
    plan: list[Any] = []
    i = 0
    while i < len(lines):
        line = lines[i]
        kind, unroll = _KIND_LINE.match(line), _UNROLL_LINE.match(line)
        i += 1
        if kind:
            code = compile(kind["expr"], "<kind>", "eval")
            plan.append(("kind", kind["indent"], kind["name"], kind["expr"], code))
        elif unroll:
            indent, start = unroll["indent"], i
            while i < len(lines) and (not lines[i].strip() or _indent(lines[i]) > len(indent)):
                i += 1
            body = lines[start:i]
            inner = min(_indent(b) for b in body if b.strip()) - len(indent)
            _check_unrolled(lines, start - 1, i, len(indent) + inner, where, first)
            code = compile(unroll["expr"], "<kind>", "eval")
            plan.append(("unroll", indent, unroll["var"], unroll["expr"], code, inner,
                         _plan(body, where, first + start)))  # fmt: skip
        else:
            plan.append(("text", line))
    return tuple(plan)


def _check_unrolled(lines: list[str], head: int, end: int, body_indent: int, where: str, first: int) -> None:
    """Reject a loop marked ``# @unroll`` (``lines[head]``, its body ``lines[head + 1:end]``, indented
    by ``body_indent``) that its copies would not run as the loop runs: a ``break`` or ``continue``
    of the loop itself (in a copy of its body it would break or continue an enclosing loop, or
    not compile), or an ``else`` clause (the unrolled copies have none). The body is parsed
    (:mod:`ast`), so a ``break`` of a loop inside the body, or the word in a string or a
    comment, is allowed."""
    loop = f"{where}, line {first + head}: the loop marked '# @unroll' ({lines[head].strip()!r})"
    tail = "is copied once per block, so it cannot be left early: test a flag in the body instead"
    body = "\n".join(b[min(body_indent, _indent(b)) :] for b in lines[head + 1 : end])
    try:
        tree = ast.parse(body)
    except SyntaxError as error:
        raise InvalidValueError(f"{loop} has a body that does not parse on its own: {error}") from None
    found = _loop_exit(tree)
    if found is not None:
        word = "break" if isinstance(found, ast.Break) else "continue"
        raise InvalidValueError(f"{loop} has a '{word}' of its own on line {first + head + found.lineno}; "
                                f"its body {tail}")  # fmt: skip
    after = lines[end] if end < len(lines) else ""
    if _indent(after) == _indent(lines[head]) and re.match(r"else\s*:", after.strip()):
        raise InvalidValueError(f"{loop} has an 'else' clause on line {first + end}; its body {tail}")


def _loop_exit(node: ast.AST) -> ast.AST | None:
    """The first ``break`` or ``continue`` under ``node`` that is not inside a loop, function or
    class under it (a loop's ``else`` clause is outside that loop)."""
    for child in ast.iter_child_nodes(node):
        if isinstance(child, (ast.Break, ast.Continue)):
            return child
        if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef, ast.Lambda)):
            continue
        if isinstance(child, (ast.For, ast.AsyncFor, ast.While)):
            found = _loop_exit(ast.Module(body=child.orelse, type_ignores=[]))
        else:
            found = _loop_exit(child)
        if found is not None:
            return found
    return None


def _module_plan(model: Any) -> tuple[Any, ...]:
    """The plan of ``model``'s module (empty: no kinds, or already specialised), memoized."""
    module = _module_of(model)
    if module is None or getattr(module, "__kinds__", None) is not None:
        return ()  # not a module-level model, or already specialised
    memo = (module.__name__, model)  # a reloaded module's model is another object: read again
    plan = _PLANS.get(memo)
    if plan is None:
        try:
            text = inspect.getsource(module)
        except (OSError, TypeError):
            text = ""
        plan = _plan(text.splitlines(), module.__name__) if _is_running(module, text) else ()
        if not any(segment[0] != "text" for segment in plan):
            plan = ()
        _PLANS[memo] = plan
    return plan


def _is_running(module: ModuleType, text: str) -> bool:
    """Whether ``text`` (the module's file now) is the code ``module`` runs: each function it
    defines at module level compiles to the code object (bytecode, constants, names, line
    numbers) of the module's function of that name (a jitted one's ``py_func``). A file
    edited but not reloaded is not: specialising it would run the new code in batches and the
    old one everywhere else, so the generic model runs."""
    try:  # dont_inherit: the flags of the module's own future imports, not this module's
        code = compile(text, getattr(module, "__file__", None) or "<module>", "exec", dont_inherit=True)
    except (SyntaxError, ValueError):
        return False
    defined = [c for c in code.co_consts if hasattr(c, "co_code") and c.co_name != "<lambda>"]
    for const in defined:
        live = getattr(vars(module).get(const.co_name), "py_func", vars(module).get(const.co_name))
        live_code = getattr(live, "__code__", None)
        if live_code is not None and live_code != const:  # bytecode, constants, names, lines
            return False
    return bool(defined)


def kind_lines(model: Any) -> tuple[tuple[str, str], ...]:
    """``(name, expression)`` of the lines of ``model``'s module marked ``# @kind``, and of its loops
    marked ``# @unroll`` (name ``"for <var>"``, the count), in order (empty: none).

    >>> from rigidmotion.compiled import standard_model
    >>> kind_lines(standard_model)[1]
    ('akind', 'p[_AKIND]')
    """

    def walk(plan: tuple[Any, ...]) -> Any:
        for segment in plan:
            if segment[0] == "kind":
                yield segment[2], segment[3]
            elif segment[0] == "unroll":
                yield f"for {segment[2]}", segment[3]
                yield from walk(segment[6])

    return tuple(walk(_module_plan(model)))


class _Bodies:
    """The parameter vectors of all bodies as the ``p`` of a kind expression: ``p[i]`` is entry ``i``
    of every body (an array over the bodies), and an array of indices, one per body, reads each
    body's own entry (an offset held in ``p``, such as a block record's)."""

    def __init__(self, params: np.ndarray) -> None:
        self.columns = params.T
        self.bodies = np.arange(params.shape[0])

    def __getitem__(self, index: Any) -> np.ndarray:
        if isinstance(index, np.ndarray):
            return self.columns[index, self.bodies]
        return self.columns[index]


def _int(value: Any) -> Any:
    """``int`` of a kind expression, applied to each body's value."""
    return value.astype(np.int64) if isinstance(value, np.ndarray) else int(value)


def _values(plan: tuple[Any, ...], namespace: dict[str, Any], out: list[Any]) -> None:
    """Append the value of every kind of ``plan`` evaluated in ``namespace`` (loops unrolled) to ``out``."""
    for segment in plan:
        if segment[0] == "text":
            continue
        try:
            value = np.asarray(eval(segment[4], namespace))  # the model module's own source text
        except Exception:  # e.g. a vector too short for the model: the generic model, as given
            raise _NoKindsError from None
        first = value.flat[0]
        if value.size > 1 and not np.all(value == first):
            raise _NoKindsError  # the bodies differ: the generic model
        value = bool(first) if value.dtype == np.bool_ else float(first)
        out.append(value)
        if segment[0] == "unroll":
            var = segment[2]
            for b in range(int(value)):
                namespace[var] = b
                _values(segment[6], namespace, out)


def kinds_of(model: Any, params: np.ndarray, six_dof: bool) -> tuple[Any, ...] | None:
    """The value of each kind of ``model`` on ``params`` (shape (P,) or (N, P)), in the order of
    its module's text with the loops unrolled, or None when the model has none or the bodies'
    values differ.

    Each expression is evaluated once on all bodies at once: ``p[i]`` is entry ``i`` of every
    body, ``int`` applies to each body's value and an index per body reads each body's entry
    (:class:`_Bodies`); ``s`` is a state of the run's size. An expression that does not
    evaluate (a vector too short for the model) also gives None.

    >>> from rigidmotion.compiled import StandardModel, standard_model
    >>> kinds_of(standard_model, StandardModel(mass=1.0, cd=0.3, area=0.1).vector(), False)
    (False, 0.0, 1.0, 0.0, 1.0, False)
    """
    plan = _module_plan(model)
    if not plan:
        return None
    p = np.asarray(params, dtype=np.float64)
    if p.ndim == 1:
        p = p[None, :]
    namespace = dict(vars(_module_of(model)), p=_Bodies(p), int=_int, s=np.zeros(13 if six_dof else 6))
    values: list[Any] = []
    try:
        _values(plan, namespace, values)
    except _NoKindsError:
        return None
    return tuple(values)


def _text(plan: tuple[Any, ...], values: Any, out: list[str], suffix: str = "", dedent: int = 0) -> None:
    """The specialised text of ``plan`` with the kinds ``values`` (an iterator) into ``out``.

    In a copy of an unrolled body, the names its kind lines assign get the suffix of the copy
    (``kind_b0``), so that each has one definition in the function: numba resolves a name to
    a constant only then.
    """
    names = [s[2] for s in plan if s[0] == "kind"] if suffix else []
    pattern = re.compile(r"\b(" + "|".join(names) + r")\b") if names else None

    def renamed(line: str) -> str:
        return pattern.sub(lambda m: m[1] + suffix, line) if pattern else line

    for segment in plan:
        if segment[0] == "text":
            out.append(renamed(segment[1][dedent:] if segment[1].strip() else segment[1]))
        elif segment[0] == "kind":
            _, indent, name, expr, _ = segment
            out.append(f"{indent[dedent:]}{renamed(name)} = {next(values)!r}{_FIXED}{expr}")
        else:
            _, indent, var, expr, _, inner, body = segment
            count = int(next(values))
            out.append(f"{indent[dedent:]}pass{_FIXED}{var} in range({expr}) unrolled, {count} copies")
            for b in range(count):
                out.append(f"{indent[dedent:]}{var} = {b}")
                _text(body, values, out, f"{suffix}_{var}{b}", dedent + inner)


def specialised_source(model: Any, kinds: tuple[Any, ...]) -> str:
    """The source of ``model``'s module with its kinds fixed to ``kinds`` (as :func:`kinds_of` gives them)."""
    plan = _module_plan(model)
    if not plan:
        raise RigidMotionError(f"{model!r} has no kind lines to specialise")
    out: list[str] = []
    values = iter(kinds)
    try:
        _text(plan, values, out)
    except StopIteration:
        raise RigidMotionError(f"too few kinds for {model!r}: {kinds!r}") from None
    if next(values, None) is not None:
        raise RigidMotionError(f"too many kinds for {model!r}: {kinds!r}")
    return "\n".join(out) + f"\n\n__kinds__ = {tuple(kinds)!r}\n"


def specialised(model: Any, params: Any, six_dof: bool) -> Any:
    """``model`` specialised to the kinds of ``params`` (see the module docstring), or ``model``
    itself when it has no kind lines or the bodies' kinds differ.

    Only for runs on these ``params``: the specialised model runs every parameter vector as
    one of these kinds. Memoized per process: a warm call evaluates the kind lines (a few
    NumPy operations) and looks the model up.
    """
    kinds = kinds_of(model, params, six_dof)
    if kinds is None:
        return model
    memo = (model, bool(six_dof), kinds)
    found = _MODELS.get(memo)
    if found is not None:
        return found
    with _LOCK:
        found = _MODELS.get(memo)
        if found is None:
            found = getattr(_load(model, kinds), model.py_func.__name__)
            _MODELS[memo] = found
    return found


def _load(model: Any, kinds: tuple[Any, ...]) -> ModuleType:
    """Write (if stale) and import the generated module of ``model`` with ``kinds``.

    It is imported as a module of the model's package (so that its relative imports resolve)
    under a name derived from its text: another set of kinds is another module and file.
    """
    text = specialised_source(model, kinds)
    package, _, base = model.py_func.__module__.rpartition(".")
    stem = f"rm_kinds_{base}_{hashlib.sha256(text.encode()).hexdigest()[:20]}"
    name = f"{package}.{stem}" if package else stem
    loaded = sys.modules.get(name)
    if loaded is not None:
        return loaded
    path = write_checked(cache_folder(), stem, text)
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        sys.modules.pop(name, None)
        raise
    return module
