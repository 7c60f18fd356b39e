"""The compiled integrator: one jitted explicit Runge-Kutta loop for any registered tableau.

The loop (:mod:`rigidmotion.compiled._template`) is the Python path's engine written
for numba: its step control is the core's (:mod:`rigidmotion.integrate.control`:
error norm, controller factors, retry, clipping, first step, dense output, Brent's
event search), its state layout and attitude chart the bodies'
(:mod:`rigidmotion.bodies.layout`), its equations the kernels of
:mod:`rigidmotion.bodies.kernels`; only the stage sums are its own scalar loops.

A *model* is a jitted function ``model(t, s, p, out)`` (see :mod:`rigidmotion.compiled.models`):
``s`` the physical state (13 values ``r, v, q, w`` for 6-DoF, 6 values ``r, v`` for
3-DoF), ``p`` the float64 parameter vector of the body, and ``out`` a float64
buffer of :data:`MODEL_OUTPUTS` values that the model fills. *Probes* are a jitted
``probes(t, s, p, values)`` filling ``values[0:n_probes]`` at every recorded sample.

Engines are generated source files in :func:`cache_folder`, one per (model,
probes, kind, features), so that numba caches them on disk with the model compiled in.
The features (:class:`~rigidmotion.compiled._loop.Features`: step control, events,
output times) are constants of the generated module: a run gets the engine of the
parts it needs (or one already loaded that covers them), so a fixed-step run without
events compiles neither step control nor the event search. The
file name and its first line carry a key derived from every source compiled into
the engine (the template, the modules registered in :mod:`rigidmotion.compiled._jit`,
and the modules of the model and probes with every module they reach that is not the
standard library or installed in site-packages: see
:func:`~rigidmotion.compiled._jit.source_modules`); a cached file is checked against the
expected text before it is imported.
"""

from __future__ import annotations

import contextlib
import importlib.util
import os
import sys
import threading
import uuid
from pathlib import Path
from types import ModuleType
from typing import Any

from ..errors import InvalidTypeError, InvalidValueError, RigidMotionError
from ._jit import (
    compiled_dependencies,
    engine_module,
    installed_versions,
    require_numba,
    source_key,
)
from ._loop import ALL_FEATURES, Features

__all__ = [
    "MODEL_OUTPUTS", "STATUS", "cache_folder", "compiled_dependencies", "engine_source",
    "forget_engines", "installed_versions", "make_engine", "source_key", "write_checked",
]  # fmt: skip

#: Length of the model's output buffer: force (3), moment about the CG (3), gravity
#: acceleration (3, global), mass, tensor about the CG (6: xx, xy, xz, yy, yz, zz),
#: its rate (6), a fault code (0: none) and one reserved entry.
MODEL_OUTPUTS = 24

#: Reasons of the :class:`~rigidmotion.integrate.control.Status` codes a run ends with.
STATUS = {0: "t_end", 1: "event", 2: "max_steps", 3: "min_step", 4: "underflow", 5: "non_finite",
          6: "stalled", 7: "model_fault", 8: "stiff"}  # fmt: skip

_HERE = Path(__file__).resolve().parent
_MARKERS = {
    "model": "from rigidmotion.compiled.models import standard_model as model  # @model",
    "probes": "from rigidmotion.compiled.models import no_probes as probes  # @probes",
    "six_dof": "six_dof = True  # @six_dof",
    "features": ALL_FEATURES.line() + "  # @features",
}
_KEY_LINE = "# rigidmotion engine key: "
#: The engine module's functions that Python calls; the others are compiled without entry wrappers.
ENTRY_POINTS = ("integrate", "integrate_batch", "integrate_lanes")
_ENGINES: dict[tuple[Any, Any, bool, Features], ModuleType] = {}
# (model, probes, six_dof, needs, entry) -> the engine chosen for it (announced or known compiled).
_CHOSEN: dict[tuple[Any, Any, bool, Features, str], ModuleType] = {}
_LOCK = threading.RLock()  # guards _ENGINES, _CHOSEN and the import of an engine module
# What the first-compile message quotes: the CPU time of cold compiles that
# benchmarks/bench_compiled.py --start-only measured (docs/compiled.md, branch cold3: 12.8 and 12.0 s for
# the standard model's fixed-step 6-DoF and 3-DoF engines, 28.9 s for its engine of every feature, 42.7 s
# for the built-in scenario's; at load 9 on 2 cores, where the wall times were 108-386 s).
_COMPILE_MEASURED = "12-43 s of CPU time measured, from a fixed-step run to the built-in scenario"


def cache_folder() -> Path:
    """Folder of the generated engine modules and their numba cache.

    ``$RIGIDMOTION_CACHE_DIR`` if set, else ``~/.cache/rigidmotion/engines``.
    """
    folder = os.environ.get("RIGIDMOTION_CACHE_DIR") or os.path.join(
        os.path.expanduser("~"), ".cache", "rigidmotion", "engines"
    )
    return Path(folder)


def _origin(function: Any, what: str, signature: str) -> tuple[str, str]:
    func = getattr(function, "py_func", None)
    if func is None:
        raise InvalidTypeError(f"{what} must be a numba-jitted function {signature}, got {function!r}")
    module, name = func.__module__, func.__qualname__
    defined = getattr(sys.modules.get(module), name, None) is function
    if module == "__main__" or "<locals>" in name or not defined:
        raise InvalidTypeError(
            f"{what} {name!r} must be defined at module level in an importable module "
            f"(got module {module!r}), so that every process can import it and its compiled code is cached"
        )
    return module, name


def _substitute(template: str, replacements: dict[str, str]) -> str:
    for marker, line in _MARKERS.items():
        count = template.count(line)
        if count != 1:
            raise RigidMotionError(
                f"the engine template must contain the {marker!r} marker line exactly once, found {count}"
            )
        template = template.replace(line, replacements[marker])
    return template


#: The line of :mod:`~rigidmotion.compiled._template_batch` after which its text is the engine's.
_BATCH_MARKER = "\n# @batch\n"


def template_text() -> str:
    """The engine template: :mod:`~rigidmotion.compiled._template` (one body) followed by the part of
    :mod:`~rigidmotion.compiled._template_batch` (the batches) after its ``# @batch`` line."""
    first = (_HERE / "_template.py").read_text()
    _, marker, batch = (_HERE / "_template_batch.py").read_text().partition(_BATCH_MARKER)
    if not marker or _BATCH_MARKER in batch:
        raise RigidMotionError("the engine template's batch part must hold the '# @batch' line exactly once")
    return f"{first.rstrip()}\n\n\n{batch}"


def engine_source(model: Any, six_dof: bool, probes: Any = None,
                  features: Features = ALL_FEATURES) -> tuple[str, str]:  # fmt: skip
    """``(stem, text)`` of the engine module of ``model`` and ``probes`` compiled with ``features``;
    the text starts with its key (which covers the features: they are a line of the text)."""
    module, name = _origin(model, "model", "model(t, s, p, out)")
    if probes is None:
        from .models import no_probes as probes
    p_module, p_name = _origin(probes, "probes", "probes(t, s, p, values)")
    text = _substitute(template_text(), {
        "model": f"from {module} import {name} as model",
        "probes": f"from {p_module} import {p_name} as probes",
        "six_dof": f"six_dof = {bool(six_dof)}",
        "features": Features(*features).line(),
    })  # fmt: skip
    key = source_key(text, compiled_dependencies(module, p_module))
    stem = f"rm_engine_{name}_{p_name}_{'6' if six_dof else '3'}{Features(*features).code()}_{key[:16]}"
    return stem, f"{_KEY_LINE}{key}\n{text}"


def write_checked(folder: Path, stem: str, text: str) -> Path:
    """The engine file ``folder/stem.py`` holding exactly ``text``, (re)written atomically if not."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{stem}.py"
    try:
        current = path.read_text()
    except (OSError, UnicodeDecodeError):
        current = None
    if current != text:  # missing, stale or tampered with: numba's cache keys on its mtime
        # A temporary file of its own in the same folder (so that the rename is atomic): two
        # threads or processes writing the same engine at once each rename a complete file.
        # O_EXCL on a random name, as tempfile.mkstemp does, but with the umask's permissions
        # (mkstemp's 0600 would hide the engine from the other users of a shared cache).
        tmp = folder / f".{stem}.{uuid.uuid4().hex}.tmp"
        handle = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        try:
            with os.fdopen(handle, "w") as out:
                out.write(text)
            os.replace(tmp, path)
        except BaseException:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
            raise
    return path


def make_engine(model: Any, six_dof: bool, probes: Any = None, *, progress: bool = True,
                entry: str = "integrate", needs: Features = ALL_FEATURES) -> ModuleType:  # fmt: skip
    """The engine module of ``model`` (and ``probes``) for runs that need ``needs``: its jitted
    entry points (:data:`ENTRY_POINTS`).

    The engine is one already loaded in this process whose features cover ``needs``
    (the one with the fewest parts), else the engine of exactly ``needs``; every engine
    that covers a run gives the same results. Memoized per process on the arguments: a
    warm call is one dict look-up. ``entry`` names the entry point the caller is about to
    run; when numba has to compile it (no copy in this process or in its disk cache),
    one line says so on standard error unless ``progress=False``.
    """
    if type(needs) is not Features:
        needs = _features(needs)
    chosen = (model, probes, bool(six_dof), needs, entry)
    engine = _CHOSEN.get(chosen)
    if engine is not None:
        return engine
    if entry not in ENTRY_POINTS:
        names = ", ".join(repr(name) for name in ENTRY_POINTS)
        raise InvalidValueError(f"entry must be one of {names}, got {entry!r}")
    with _LOCK:  # threads: one writer of the memo dicts, and no thread sees a half-imported engine
        loaded = [(sum(features), features) for (m, pr, six, features) in _ENGINES
                  if (m, pr, six) == chosen[:3] and features.covers(needs)]  # fmt: skip
        features = min(loaded)[1] if loaded else needs
        memo = (model, probes, bool(six_dof), features)
        engine = _ENGINES.get(memo)
        if engine is None:
            engine = _load(model, six_dof, probes, features)
            _ENGINES[memo] = engine
        dispatcher = getattr(engine, entry)
        if progress and not dispatcher.overloads:
            label = getattr(model, "__name__", repr(model))
            dispatcher.announce(f"compiling the compiled engine for {label} once (numba: "
                                  f"{_COMPILE_MEASURED}; several minutes of wall time when the cores are "
                                  f"shared; cached in {cache_folder()} for next time)")  # fmt: skip
        _CHOSEN[chosen] = engine
    return engine


def _features(needs: Any) -> Features:
    """``needs`` as a :class:`Features` record: three bools (adaptive, events, output_times)."""
    values = tuple(needs) if isinstance(needs, (tuple, list)) else None
    if values is None or len(values) != len(Features._fields) or any(type(v) is not bool for v in values):
        fields = Features._fields
        raise InvalidTypeError(f"needs must be a Features record or {len(fields)} bools {fields}, "
                               f"got {needs!r}")  # fmt: skip
    return Features(*values)


def _load(model: Any, six_dof: bool, probes: Any, features: Features) -> ModuleType:
    """Write (if stale) and import the engine module; numba compiles or loads on first call."""
    require_numba()
    stem, text = engine_source(model, six_dof, probes, features)
    path = write_checked(cache_folder(), stem, text)
    loaded = sys.modules.get(stem)
    if loaded is not None and Path(getattr(loaded, "__file__", "")) == path:
        return loaded
    spec = importlib.util.spec_from_file_location(stem, path)
    engine = importlib.util.module_from_spec(spec)
    sys.modules[stem] = engine
    try:
        with engine_module(stem, ENTRY_POINTS):  # the loop's other functions get no Python entry wrappers
            spec.loader.exec_module(engine)
    except BaseException:
        sys.modules.pop(stem, None)  # not a half-built module for the next call
        raise
    return engine


def forget_engines() -> None:
    """Forget the engines loaded in this process (the next run looks in the cache folder again).

    For a process that changes ``RIGIDMOTION_CACHE_DIR``, such as a test session.
    """
    _ENGINES.clear()
    _CHOSEN.clear()
