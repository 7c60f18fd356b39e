"""Models specialised to one set of block kinds: the switches of a model resolved at compile time.

The library's compiled models (:func:`~rigidmotion.compiled.standard_model`) read the kind
of each of their blocks (which atmosphere, gravity, wind, drag; thrust or not; 6-DoF or
3-DoF) from the parameter vector and switch on it at every evaluation. The bodies of a
batch usually share one structure and differ only in their values, so
:func:`specialised` gives the batch a copy of the model in which each kind is a constant:

- in the model's source every kind is read on a line of its own marked ``# @kind``
  (``akind = p[_AKIND]  # @kind``), and the model tests only those names;
- the specialised model is a module generated from that very source, with each marked
  line's right-hand side replaced by its value on the batch's parameters (the one value
  every body has), written to the engine cache folder (:func:`~rigidmotion.compiled.engine.cache_folder`)
  under a name derived from its text;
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
thrust, 6-DoF), of which a user compiles those the batches run. A batch whose bodies have
different kinds, and a model without ``# @kind`` lines, run the generic model.
"""

from __future__ import annotations

import hashlib
import importlib.util
import inspect
import re
import sys
import threading
from types import ModuleType
from typing import Any

import numpy as np

from ..errors import RigidMotionError
from .engine import cache_folder, write_checked

__all__ = ["kind_lines", "kinds_of", "specialised", "specialised_source"]

#: A line that reads one kind: ``<indent><name> = <expression>  # @kind``.
_KIND_LINE = re.compile(r"^(?P<indent>[ \t]*)(?P<name>\w+) = (?P<expr>.+?)  # @kind$", re.MULTILINE)
_FIXED = "  # kind fixed at compile time: "
_MODELS: dict[tuple[Any, bool, tuple[Any, ...]], Any] = {}  # (model, six_dof, kinds) -> specialised model
_KIND_LINES: dict[str, tuple[tuple[str, str], ...]] = {}  # module -> its (name, expression) kind lines
_LOCK = threading.RLock()


def _module_of(model: Any) -> ModuleType | None:
    func = getattr(model, "py_func", None)
    module = sys.modules.get(getattr(func, "__module__", ""))
    return module if module is not None and getattr(module, func.__name__, None) is model else None


def kind_lines(model: Any) -> tuple[tuple[str, str], ...]:
    """``(name, expression)`` of every line of ``model``'s module marked ``# @kind`` (empty: none).

    >>> from rigidmotion.compiled import standard_model
    >>> kind_lines(standard_model)[1]
    ('akind', 'p[_AKIND]')
    """
    module = _module_of(model)
    if module is None or getattr(module, "__kinds__", None) is not None:
        return ()  # not a module-level model, or already specialised
    lines = _KIND_LINES.get(module.__name__)
    if lines is None:
        try:
            text = inspect.getsource(module)
        except (OSError, TypeError):
            text = ""
        lines = tuple((m["name"], m["expr"]) for m in _KIND_LINE.finditer(text))
        _KIND_LINES[module.__name__] = lines
    return lines


def kinds_of(model: Any, params: np.ndarray, six_dof: bool) -> tuple[Any, ...] | None:
    """The value of each kind line of ``model`` on ``params`` (shape (P,) or (N, P)), or None
    when the model has none or the bodies' values differ.

    Each expression is evaluated once on all bodies at once: ``p`` is ``params`` transposed
    (``p[i]`` is entry ``i`` of every body) and ``s`` a state of the run's size. An expression
    that does not evaluate (a vector too short for the model) also gives None.

    >>> from rigidmotion.compiled import StandardModel, standard_model
    >>> kinds_of(standard_model, StandardModel(mass=1.0, cd=0.3, area=0.1).vector(), False)
    (False, 0.0, 1.0, 0.0, 1.0, False)
    """
    lines = kind_lines(model)
    if not lines:
        return None
    p = np.asarray(params, dtype=np.float64)
    namespace = dict(vars(_module_of(model)), p=p.T, s=np.zeros(13 if six_dof else 6))
    values = []
    for _, expression in lines:
        try:
            value = np.asarray(eval(expression, namespace))  # the model module's own source text
        except Exception:  # e.g. a vector too short for the model: the generic model, as given
            return None
        first = value.flat[0]
        if value.size > 1 and not np.all(value == first):
            return None  # the bodies differ: the generic model
        values.append(bool(first) if value.dtype == np.bool_ else float(first))
    return tuple(values)


def specialised_source(model: Any, kinds: tuple[Any, ...]) -> str:
    """The source of ``model``'s module with each ``# @kind`` line's value fixed to ``kinds``."""
    module = _module_of(model)
    lines = kind_lines(model)
    if module is None or len(lines) != len(kinds):
        raise RigidMotionError(f"{model!r} has {len(lines)} kind lines, got {len(kinds)} kinds")
    values = iter(kinds)

    def fix(match: re.Match[str]) -> str:
        return f"{match['indent']}{match['name']} = {next(values)!r}{_FIXED}{match['expr']}"

    text = _KIND_LINE.sub(fix, inspect.getsource(module))
    return f"{text}\n__kinds__ = {tuple(kinds)!r}\n"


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
