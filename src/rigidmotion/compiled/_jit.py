"""The one module that touches numba (private).

It registers the plain-float functions of :data:`_PLAIN` (the kernels, the force
formulas, the step-control core, the body layout and chart, the controllers'
``filter_factor`` ...) with numba's ``register_jitable``, so that compiled code
calls the very same Python source (one definition per formula), and provides
:func:`njit`, numba's ``njit`` with ``cache=True``. The Python path never imports
this module, so it keeps working without numba.

:data:`_PLAIN` is the one list: :func:`_register` registers it and the engine
cache key (:mod:`rigidmotion.compiled.engine`) hashes the files of
:func:`plain_modules`, because numba's on-disk cache is invalidated only when the
file of the *compiled* function changes, not when a function it inlines does.
"""

from __future__ import annotations

import contextlib
import contextvars
import functools
import hashlib
import inspect
import math
import os
import sys
import sysconfig
from collections.abc import Iterable, Iterator, Mapping
from pathlib import Path
from types import MappingProxyType, ModuleType
from typing import Any

from ..errors import InvalidTypeError, InvalidValueError, RigidMotionError

try:
    import numba
    import numpy as np
    from numba.core import event, sigutils, types
    from numba.core.caching import FunctionCache
    from numba.core.errors import ForceLiteralArg, TypingError
    from numba.core.registry import CPUDispatcher
    from numba.core.targetconfig import ConfigStack
    from numba.core.typing.templates import infer, infer_global, make_overload_template
except ImportError:  # pragma: no cover - exercised only without numba
    numba = None

__all__ = [
    "HAVE_NUMBA", "compiled_dependencies", "engine_module", "installed_versions", "njit", "plain_modules",
    "require_numba", "source_key", "source_modules",
]  # fmt: skip

HAVE_NUMBA = numba is not None


def require_numba() -> None:
    """Raise a clear error when numba is missing."""
    if not HAVE_NUMBA:  # pragma: no cover - numba is a test dependency
        raise RigidMotionError("the compiled engine needs numba: pip install 'rigidmotion[compiled]'")


if HAVE_NUMBA:

    class _Dispatcher(CPUDispatcher):
        """numba's CPU dispatcher, except that a call from compiled code is typed on plain types first.

        numba types a constant argument of a call between jitted functions as its value
        (``Literal[int](27)``) and compiles one copy of the callee per value: measured
        on the standard model's cold compile, 11 copies of ``models._table`` (one per
        table slot and column) and two of ``evaluate``, ``push`` and ``grow`` (row 0 or
        1), about 3 of its 40 CPU seconds. Typed as ``int64``, each is compiled once;
        a callee that needs the value (a literal tuple index, ``numba.literally``)
        fails to type on the plain types and is typed on the literals, as numba does.
        """

        def get_call_template(self, args: Any, kws: Any) -> Any:
            plain = tuple(types.unliteral(a) for a in args)
            plain_kws = {k: types.unliteral(v) for k, v in kws.items()}
            if plain != tuple(args) or plain_kws != kws:
                try:
                    return super().get_call_template(plain, plain_kws)
                except (TypingError, ForceLiteralArg):  # numba.literally asks for the literal
                    pass
            return super().get_call_template(args, kws)

        def enable_caching(self) -> None:
            """numba's disk cache, keyed also on the sources the function can run (:class:`_SourceCache`)."""
            self._cache = _SourceCache(self.py_func)

        def announce(self, line: str) -> None:
            """Say ``line`` on standard error when the next :meth:`compile` compiles; that compile drops it
            either way (found compiled in this process or in the disk cache, the line is not said, and
            not by a later compile either).

            numba signals a compile (``numba:compile``, :mod:`numba.core.event`) only once its disk
            cache has missed, whatever the reason (no entry yet, an entry under another key, a stale
            index, a new signature), so the line is said exactly when the minutes of compiling begin.
            """
            self._notice = line

        #: numba's LLVM options for this function's compiles and those they start (``njit(llvm=...)``).
        llvm: Mapping[str, Any] = MappingProxyType({})

        def compile(self, sig: Any) -> Any:
            """numba's ``compile``, with the LLVM options :attr:`llvm` (:func:`llvm_options`); says the line
            of :meth:`announce` if it compiles."""
            notice, self._notice = getattr(self, "_notice", None), None
            token = _ANNOUNCED.set([self, notice]) if notice is not None else None
            try:
                with llvm_options(self.llvm):
                    return super().compile(sig)
            finally:
                if token is not None:
                    _ANNOUNCED.reset(token)

    class _CompileNotice(event.Listener):
        """The listener of numba's compile events that says :meth:`_Dispatcher.announce`'s line."""

        def on_start(self, ev: Any) -> None:
            announced = _ANNOUNCED.get()
            if announced and announced[1] is not None and (ev.data or {}).get("dispatcher") is announced[0]:
                print(announced[1], file=sys.stderr)
                announced[1] = None

        def on_end(self, ev: Any) -> None:
            pass

    # [dispatcher, line] while that dispatcher's compile() runs with a line to say (see announce).
    _ANNOUNCED: contextvars.ContextVar[list[Any] | None] = contextvars.ContextVar(
        "rigidmotion_compile_notice", default=None
    )
    event.register("numba:compile", _CompileNotice())

    class _InternalDispatcher(_Dispatcher):
        """A dispatcher compiled without entry wrappers: compiled code calls it, Python cannot."""

        def __call__(self, *args: Any, **kwargs: Any) -> Any:
            raise RigidMotionError(
                f"{self.py_func.__module__}.{self.py_func.__qualname__} has no Python entry (only compiled "
                "code calls it); call the engine's entry points"
            )


# (module name, entry point names) of the engine module being imported (see engine_module).
_ENGINE: contextvars.ContextVar[tuple[str, frozenset[str]] | None] = contextvars.ContextVar(
    "rigidmotion_engine_module", default=None
)


@contextlib.contextmanager
def engine_module(name: str, entry_points: Any) -> Iterator[None]:
    """While importing the module ``name``, its functions other than ``entry_points`` get no entry wrappers.

    numba builds a Python and a C entry wrapper for every function it compiles
    (boxing and unboxing each argument, records of arrays included), and then
    optimizes and emits them again inside every caller they are linked into; the
    functions of an engine module other than its entry points are called only from
    compiled code, so :func:`njit` compiles them without (a call from Python raises
    instead of reaching the missing wrapper).
    """
    token = _ENGINE.set((name, frozenset(entry_points)))
    try:
        yield
    finally:
        _ENGINE.reset(token)


#: The LLVM options :func:`llvm_options` may set: numba's documented environment variables
#: ``NUMBA_OPT``, ``NUMBA_LOOP_VECTORIZE`` and ``NUMBA_SLP_VECTORIZE``, as ``numba.config`` holds them.
LLVM_OPTIONS = ("OPT", "LOOP_VECTORIZE", "SLP_VECTORIZE")


def _check_llvm(options: Any) -> None:
    unknown = sorted(set(options) - set(LLVM_OPTIONS)) if isinstance(options, Mapping) else [repr(options)]
    if unknown:
        names = ", ".join(LLVM_OPTIONS)
        raise InvalidTypeError(f"llvm options must be a mapping of {names}, got {', '.join(unknown)}")
    for name, value in options.items():
        allowed = (0, 1, 2, 3) if name == "OPT" else (False, True)
        if type(value) not in (int, bool) or value not in allowed:
            raise InvalidValueError(f"llvm option {name} must be one of {allowed}, got {value!r}")


@contextlib.contextmanager
def llvm_options(options: Mapping[str, Any]) -> Iterator[None]:
    """numba's LLVM options ``options`` (names of :data:`LLVM_OPTIONS`) while the block compiles, then
    the user's again.

    numba reads them from ``numba.config`` each time it builds an LLVM pass pipeline (every function's
    passes and every library's module passes), so a compile in the block, with every callee it
    compiles in turn, runs them; the block holds numba's compiler lock, so no other thread's compile
    runs meanwhile, and the user's own code never compiles with them. (The target machine's
    code generation level is fixed when numba starts: ``NUMBA_OPT`` set in the environment still
    sets it.)
    """
    _check_llvm(options)
    if not options:
        yield
        return
    from numba.core import config
    from numba.core.compiler_lock import global_compiler_lock

    with global_compiler_lock:
        # numba re-reads its configuration from the environment at the start of each compile
        # (CompilerBase.__init__ -> reload_config) if the environment changed since it last did,
        # which would put back the user's values; reading it now makes that a no-op in the block.
        config.reload_config()
        saved = {name: getattr(config, name) for name in options}
        try:
            for name, value in options.items():
                setattr(config, name, type(saved[name])(value))  # OPT is numba's int subclass _OptLevel
            yield
        finally:
            for name, value in saved.items():
                setattr(config, name, value)


def njit(signature_or_function: Any = None, **options: Any) -> Any:
    """``numba.njit`` with ``cache=True`` and ``error_model='numpy'`` (no ZeroDivision checks).

    Called as numba's is: ``@njit``, ``@njit(**options)``, ``njit(function)``, or with a
    signature or a list of signatures (``@njit("f8(f8)")``), which compiles them at once
    and no others, as numba does. ``locals`` (the types of local variables) and
    ``pipeline_class`` go to the dispatcher, ``llvm`` (numba's LLVM options for the
    function's compiles and those they start, see :func:`llvm_options`) to its
    :meth:`~_Dispatcher.compile`; the other options are numba's target options.

    The dispatcher compiles one copy of a callee per argument type, not per constant
    value (see :class:`_Dispatcher`); inside :func:`engine_module`, the module's
    internal functions get no entry wrappers. Its disk cache is keyed also on the source
    of every module the function can run (:func:`source_modules`; see :class:`_SourceCache`).
    """
    require_numba()
    cache = options.pop("cache", True)
    llvm = options.pop("llvm", None) or {}
    _check_llvm(llvm)
    dispatcher_args = {"locals": dict(options.pop("locals", {}))}
    if options.get("pipeline_class") is not None:
        dispatcher_args["pipeline_class"] = options.pop("pipeline_class")
    options.pop("pipeline_class", None)
    options.setdefault("error_model", "numpy")
    options.setdefault("boundscheck", None)  # as numba.njit sets it, so that options compare equal
    options["nopython"] = True
    if signature_or_function is None:
        function, signatures = None, None
    elif isinstance(signature_or_function, list):
        function, signatures = None, signature_or_function
    elif sigutils.is_signature(signature_or_function):
        function, signatures = None, [signature_or_function]
    else:
        function, signatures = signature_or_function, None

    def decorate(func: Any) -> Any:
        if numba.config.DISABLE_JIT:
            return func
        if not inspect.isfunction(func):
            raise InvalidTypeError(f"njit decorates a Python function (def), got {func!r}")
        engine = _ENGINE.get()
        internal = engine is not None and func.__module__ == engine[0] and func.__name__ not in engine[1]
        kind = _InternalDispatcher if internal else _Dispatcher
        targetoptions = dict(options, no_cpython_wrapper=True, no_cfunc_wrapper=True) if internal else options
        dispatcher = kind(py_func=func, targetoptions=targetoptions, **dispatcher_args)
        if llvm:
            dispatcher.llvm = MappingProxyType(dict(llvm))
        if cache:
            dispatcher.enable_caching()
        if signatures is not None:
            from numba.core import typeinfer

            with typeinfer.register_dispatcher(dispatcher):  # as numba.njit: a recursive call is typed
                for signature in signatures:
                    dispatcher.compile(signature)
                dispatcher.disable_compile()
        return dispatcher

    return decorate if function is None else decorate(function)


# The plain-float functions compiled into models: (module, names). A module with no
# names listed contributes the functions of its ``__all__``.
_PLAIN = (
    ("rigidmotion.bodies.kernels", ()),
    ("rigidmotion.forcemodels.formulas", ()),
    ("rigidmotion.parallel_axis", ()),  # re-exported by formulas, registered once, here
    ("rigidmotion.integrate.controllers", ("filter_factor",)),
    ("rigidmotion.integrate.control", ()),
    ("rigidmotion.bodies.layout", ()),
    ("rigidmotion.vector", ("vector_angle", "_rescaled", "_difference_of_products")),
    ("rigidmotion.quaternion", ("quaternion_rotate", "quaternion_multiply", "quaternion_to_euler",
                                "_wrap_angle")),
    ("rigidmotion.earth.frames", ("ecef_to_eci_rotation", "rotate_eci_to_ecef", "rotate_ecef_to_eci",
                                  "ned_to_ecef_rotation", "earth_rotation_velocity")),
    ("rigidmotion.earth.geodetic", ("vermeille", "latitude_altitude")),
    ("rigidmotion.earth.navigation", ("rhumb_line_offset",)),
    ("rigidmotion.aero", ("air_speed", "dynamic_pressure_of", "plane_angle", "total_angle", "aircraft_angles",
                          "equivalent_airspeed")),
    ("rigidmotion.interpolation", ("segment_weights",)),
    ("rigidmotion.environment.gravity", ("point_mass_acceleration", "j2_acceleration")),
    ("rigidmotion.environment.conditions", ("flat_earth_altitude", "spherical_earth_altitude")),
    ("rigidmotion.environment.atmosphere", ("sutherland_law", "table_atmosphere_properties")),
    ("rigidmotion.environment.ussa76", ("ussa76_properties", "_molecular_weight_ratio")),
    ("rigidmotion.environment.wind", ("profile_wind",)),
    ("rigidmotion.forcemodels.mass", ("remaining_fraction", "add_grain", "about_cg",
                                      "interpolated_properties")),
    ("rigidmotion.forcemodels.thrust", ("burnt_fraction",)),
    ("rigidmotion.daveml.tables", ("grid_lookup", "grid_lookup_many")),
    ("rigidmotion.daveml.scalar", ()),
)


def plain_modules() -> tuple[str, ...]:
    """The modules whose plain-float functions compiled code inlines (for cache keys)."""
    return tuple(module for module, _ in _PLAIN)


# Options of the compiled copies of the plain functions: compiled code alone calls them, so they
# have neither a Python nor a C entry wrapper (numba's overloads skip only the Python one).
_PLAIN_OPTIONS = {"no_cpython_wrapper": True, "no_cfunc_wrapper": True, "nopython": True}
_WRAPPERS = ("no_cpython_wrapper", "no_cfunc_wrapper")


if HAVE_NUMBA:

    def _callee_flags(flags: Any) -> Any:
        """The caller's compile flags as far as they can change a callee's code: without the
        wrapper flags, which only say whether the caller gets entry wrappers of its own."""
        if flags is None:
            return None
        flags = flags.copy()
        for name in _WRAPPERS:
            flags.discard(name)
        return flags

    def _shared_get_impl(self: Any, args: Any, kws: Any) -> Any:
        """numba's ``_OverloadFunctionTemplate._get_impl``, with the caller's flags in the key reduced
        to :func:`_callee_flags`.

        numba keys the compiled copy of an overload on the caller's full compile flags, since a
        callee inherits some of them (``error_model``, ``fastmath``, ``nrt``, ``forceinline``: the
        ``inherit_if_not_set`` options of numba's CPU target). An engine's entry points and its
        internal functions differ only in the wrapper flags (see :func:`engine_module`), which no
        callee inherits, so numba compiled every plain function that both call twice (measured
        on the first ``rigidmotion run``: 19 functions, about 4 of its 47 CPU seconds).
        """
        key = self.context, tuple(args), tuple(kws.items()), _callee_flags(ConfigStack.top_or_none())
        try:
            return self._impl_cache[key]
        except KeyError:
            pass
        return self._build_impl(key, args, kws)


def _overload(func: Any, overload_func: Any, jit_options: dict[str, Any]) -> None:
    """numba's ``overload(func, jit_options=...)(overload_func)``, keyed as :func:`_shared_get_impl` says."""
    base = make_overload_template(func, overload_func, {**_PLAIN_OPTIONS, **jit_options}, False, "never")
    # The re-keying uses numba's internals (numba 0.59-0.68); a numba without them keeps its own
    # keying, which compiles some plain functions twice (slower first compile, same code).
    shared = all(hasattr(base, name) for name in ("_get_impl", "_build_impl", "_impl_cache"))
    template = type(base.__name__, (base,), {"_get_impl": _shared_get_impl}) if shared else base
    infer(template)
    infer_global(func, types.Function(template))


def register_jitable(func: Any) -> Any:
    """numba's ``register_jitable(func)``: compiled code calls the Python function ``func`` compiled
    (once per argument types and inherited flags, see :func:`_shared_get_impl`, without entry
    wrappers); Python calls ``func`` itself, which is returned."""
    _overload(func, lambda *args, **kwargs: func, {})
    return func


def overload(func: Any, jit_options: dict[str, Any] | None = None) -> Any:
    """numba's ``overload`` decorator, keyed as :func:`_shared_get_impl` says."""

    def decorate(overload_func: Any) -> Any:
        _overload(func, overload_func, jit_options or {})
        return overload_func

    return decorate


def _register() -> None:
    import importlib
    import math

    for module_name, names in _PLAIN:
        module = importlib.import_module(module_name)
        for name in names or module.__all__:
            if inspect.isfunction(getattr(module, name)):  # constants, records and enums are used as they are
                register_jitable(getattr(module, name))

    from ..environment import ussa76
    from ..forcemodels import formulas
    from ..interpolation import _segment_index

    def searchsorted_segment(keys: Any, x: Any) -> Any:
        def impl(keys: Any, x: Any) -> Any:  # the Python path's bisect_right(keys, x) - 1
            return np.searchsorted(keys, x, side="right") - 1

        return impl

    overload(formulas._segment, jit_options={"cache": True})(searchsorted_segment)
    overload(_segment_index, jit_options={"cache": True})(searchsorted_segment)

    bases = ussa76._H_BASE

    @overload(ussa76._layer, jit_options={"cache": True})
    def _layer_compiled(h: Any) -> Any:
        def impl(h: Any) -> Any:  # bisect_right(_H_BASE, h) - 1 over the 7 layer bases
            b = -1
            for base in bases:
                if h >= base:
                    b += 1
            return b

        return impl

    @overload(math.cbrt, jit_options={"cache": True})
    def _cbrt(x: Any) -> Any:
        def impl(x: Any) -> Any:  # numba has no math.cbrt; np.cbrt is the same libm cbrt, bit for bit
            return np.cbrt(x)

        return impl

    @overload(math.hypot, jit_options={"cache": True})
    def _hypot3(x: Any, y: Any, z: Any) -> Any:
        def impl(x: Any, y: Any, z: Any) -> Any:
            return _vector_norm3(x, y, z)

        return impl


def _dl_mul(x: float, y: float) -> tuple[float, float]:
    """Error-free product ``x y = hi + lo`` (Dekker with Veltkamp's split)."""
    z = x * y
    t = 134217729.0 * x
    xh = t - (t - x)
    xl = x - xh
    t = 134217729.0 * y
    yh = t - (t - y)
    yl = y - yh
    return z, ((xh * yh - z) + xh * yl + xl * yh) + xl * yl


def _vector_norm3(x: float, y: float, z: float) -> float:
    """``math.hypot(x, y, z)`` as CPython computes it (``vector_norm`` of Modules/mathmodule.c).

    Numba has only the two-argument ``hypot``; this port gives CPython's correctly
    scaled, compensated result bit for bit (tests check it on random vectors).
    """
    x, y, z = abs(x), abs(y), abs(z)
    largest = max(x, max(y, z))
    if math.isinf(x) or math.isinf(y) or math.isinf(z):
        return math.inf
    if math.isnan(x) or math.isnan(y) or math.isnan(z):
        return math.nan
    if largest == 0.0:
        return largest
    if math.frexp(largest)[1] < -1023:  # subnormal: ldexp(1, -exponent) would overflow
        tiny = 2.2250738585072014e-308
        return tiny * _scaled_norm3(x / tiny, y / tiny, z / tiny, largest / tiny)
    return _scaled_norm3(x, y, z, largest)


def _scaled_norm3(x: float, y: float, z: float, largest: float) -> float:
    """The compensated sum of squares of :func:`_vector_norm3`, for finite non-negative inputs."""
    scale = math.ldexp(1.0, -math.frexp(largest)[1])
    csum, frac1, frac2 = 1.0, 0.0, 0.0
    for v in (x, y, z):
        hi, lo = _dl_mul(v * scale, v * scale)
        total = csum + hi
        frac2 += (csum - total) + hi
        csum = total
        frac1 += lo
    h = math.sqrt(csum - 1.0 + (frac1 + frac2))
    hi, lo = _dl_mul(-h, h)
    total = csum + hi
    frac2 += (csum - total) + hi
    csum = total
    frac1 += lo
    h += (csum - 1.0 + (frac1 + frac2)) / (2.0 * h)
    return h / scale


if HAVE_NUMBA:
    _dl_mul = register_jitable(_dl_mul)
    _scaled_norm3 = register_jitable(_scaled_norm3)
    _vector_norm3 = register_jitable(_vector_norm3)
    _register()


# ---------------------------------------------------------------------------------------
# Cache keys: the sources compiled code can run.
#
# numba's disk cache checks only the file of the function it caches ("changes in symbols
# defined in a different file" are not seen, numba's "Notes on Caching"), while a cached
# function holds the machine code of every jitted function and plain function it calls.
# The keys below hash the source of every module such a function can reach instead. They
# follow modules, not functions: a module's namespace names everything its code can call
# (functions imported by name, modules imported whole, records and dispatchers), where
# hashing each callee's code would have to resolve attribute chains (``module.f``), the
# overloads registered elsewhere (``_register`` below) and the values numba freezes; an
# edit anywhere in a followed file (a comment included) changes the key, which costs a
# compile, never a stale result.

_THIRD_PARTY = frozenset({"site-packages", "dist-packages"})
_STDLIB = tuple(dict.fromkeys(Path(sysconfig.get_path(k)).resolve() for k in ("stdlib", "platstdlib")))


def _followed(name: str, roots: frozenset[str]) -> bool:
    """Whether the source of module ``name`` is hashed: the packages in ``roots`` always;
    any other module unless it is the standard library or installed (site-packages or
    dist-packages), whose files change only with their (numba-checked or installed) version."""
    module = sys.modules.get(name)
    if module is None or name == "__main__":
        return False
    top = name.partition(".")[0]
    if top in roots:
        return True
    path = getattr(module, "__file__", None)
    if top in sys.stdlib_module_names or not isinstance(path, str):
        return False
    resolved = Path(path).resolve()
    if _THIRD_PARTY.intersection(resolved.parts):
        return False
    return not any(resolved.is_relative_to(folder) for folder in _STDLIB)


def _named_modules(value: Any, depth: int = 1) -> Iterator[str]:
    """Names of the modules ``value`` (a module-level value) comes from: a module's own name;
    the ``__module__`` of a function, class, dispatcher or record; those of the callables in a
    tuple, list or dict (a table of functions) and in a function's closure cells."""
    if isinstance(value, ModuleType):
        yield value.__name__
        return
    try:
        func = getattr(value, "py_func", value)
        name = getattr(func, "__module__", None)
        cells = getattr(func, "__closure__", None) if inspect.isfunction(func) else None
    except Exception:  # an object whose attribute look-up fails names no module
        return
    if isinstance(name, str):
        yield name
    if depth <= 0:
        return
    items: Iterable[Any] = ()
    if cells:
        items = [cell.cell_contents for cell in cells if cell.cell_contents is not None]
    elif isinstance(value, (tuple, list)):
        items = value
    elif isinstance(value, dict):
        items = value.values()
    for item in items:
        if isinstance(item, ModuleType) or callable(item):
            yield from _named_modules(item, depth - 1)


def source_modules(*module_names: str) -> set[str]:
    """``module_names`` and every module their code can reach, recursively: each module named by
    a value of a followed module's namespace (see :func:`_named_modules`) that is followed
    (:func:`_followed`: rigidmotion, the packages of ``module_names``, and every module that
    is neither the standard library nor installed in site-packages). Modules must be imported."""
    roots = frozenset({"rigidmotion"} | {name.partition(".")[0] for name in module_names})
    seen: set[str] = set()
    visited: set[str] = set()  # followed or not
    todo = list(module_names)
    while todo:
        name = todo.pop()
        if name in visited:
            continue
        visited.add(name)
        if not _followed(name, roots):
            continue
        seen.add(name)
        for key, value in list(vars(sys.modules[name]).items()):
            if not key.startswith("__"):  # not __builtins__, __loader__, ...: the module's own names
                todo.extend(target for target in _named_modules(value) if target not in visited)
    return seen


def compiled_dependencies(*module_names: str) -> set[str]:
    """Every module whose source compiled code importing ``module_names`` can run: the
    plain-float modules numba inlines, the jit helpers and the loop, and
    :func:`source_modules` of the named modules (which must be imported)."""
    fixed = set(plain_modules()) | {"rigidmotion.compiled._jit", "rigidmotion.compiled._loop"}
    return fixed | source_modules(*module_names)


def source_key(text: str, modules: Iterable[str]) -> str:
    """SHA-256 of ``text``, of the source of every module in ``modules`` and of the version of
    every installed package they name (:func:`installed_versions`): the key of a generated
    module whose machine code numba caches (numba checks only the file itself).

    Values that numba freezes into machine code (module-level constants) enter the key only
    through the source text that defines them: a value read from a data file or the
    environment at import time is not part of it.
    """
    modules = sorted(modules)
    digest = hashlib.sha256(text.encode())
    for dependency in modules:
        path = getattr(sys.modules.get(dependency), "__file__", None)
        if path is not None:
            digest.update(dependency.encode() + b"\0" + Path(path).read_bytes())
    for package, version in installed_versions(modules):
        digest.update(b"\1" + package.encode() + b"\0" + version.encode())
    return digest.hexdigest()


def _installed(name: str) -> bool:
    """Whether module ``name`` is an installed package's (site-packages or dist-packages), not the
    standard library's: a module :func:`_followed` does not follow, whose code compiled code can
    still run (a jitted helper of a pip-installed package)."""
    module = sys.modules.get(name)
    path = getattr(module, "__file__", None)
    if module is None or not isinstance(path, str) or name.partition(".")[0] in sys.stdlib_module_names:
        return False
    return bool(_THIRD_PARTY.intersection(Path(path).resolve().parts))


@functools.cache
def _distribution_version(top: str) -> str:
    """The version of the distribution that installed the top-level package ``top``: looked up by
    its name (as pip normalizes it), else among the distributions of its own site folder that
    declare it (``top_level.txt`` or ``RECORD``); a package of none (copied into site-packages by
    hand) gives the digest of its file, so that a new copy is a new key."""
    from importlib import metadata

    for name in dict.fromkeys((top, top.replace("_", "-"))):
        try:
            return metadata.version(name)
        except metadata.PackageNotFoundError:
            pass
    module = sys.modules[top]
    file = getattr(module, "__file__", None)
    # A namespace package (no __init__, e.g. mpl_toolkits) has no file: its first folder instead.
    folder = Path(file).parent if isinstance(file, str) else Path(next(iter(module.__path__)))
    folder = folder.resolve()
    site = next((parent for parent in folder.parents if parent.name in _THIRD_PARTY), folder.parent)
    for dist in metadata.distributions(path=[str(site)]):
        declared = (dist.read_text("top_level.txt") or "").split()
        files = () if declared else (dist.files or ())
        if top in declared or any(file.parts[:1] == (top,) for file in files):
            return f"{dist.metadata['Name']} {dist.version}"
    if not isinstance(file, str):  # its modules are keyed by their own packages; the folder names it
        return f"namespace {folder}"
    return "file " + hashlib.sha256(Path(file).read_bytes()).hexdigest()


def installed_versions(modules: Iterable[str]) -> tuple[tuple[str, str], ...]:
    """``(package, version)`` of every installed package (:func:`_installed`) that a value of one of
    ``modules``' namespaces comes from (see :func:`_named_modules`), sorted: what
    :func:`source_key` adds for the code that it does not hash, since an installed package's
    files change only with its version (``pip install -U``). numba and NumPy are among them:
    an upgrade compiles the engines again. Each version is the one found first in this process
    (the one of the code it imported, even if the package is upgraded while it runs)."""
    tops: set[str] = set()
    for name in modules:
        tops.update(_installed_named(name))
    return tuple(sorted((top, _distribution_version(top)) for top in tops if top in sys.modules))


# module name -> (size of its namespace, the installed top-level packages it names)
_INSTALLED_NAMED: dict[str, tuple[int, frozenset[str]]] = {}


def _installed_named(name: str) -> frozenset[str]:
    """The installed top-level packages that module ``name``'s namespace names, memoized per process
    (computed again when the namespace changes size, as while it is still being imported)."""
    module = sys.modules.get(name)
    if module is None:
        return frozenset()
    size = len(vars(module))
    known = _INSTALLED_NAMED.get(name)
    if known is None or known[0] != size:
        named: set[str] = set()
        for key, value in list(vars(module).items()):
            if not key.startswith("__"):
                named.update(_named_modules(value))
        known = size, frozenset(target.partition(".")[0] for target in named if _installed(target))
        _INSTALLED_NAMED[name] = known
    return known[1]


# module name -> (size of its namespace, stamps of the files hashed, the modules, their digest)
_MODULE_KEYS: dict[str, tuple[int, tuple[Any, ...], set[str], str]] = {}


def _stamps(modules: Iterable[str]) -> tuple[Any, ...]:
    """``(name, file, mtime_ns, size)`` of each module's source file: what an edit changes."""
    stamps = []
    for name in sorted(modules):
        path = getattr(sys.modules.get(name), "__file__", None)
        try:
            stat = os.stat(path) if path is not None else None
        except OSError:
            stat = None
        stamps.append((name, path, None if stat is None else (stat.st_mtime_ns, stat.st_size)))
    return tuple(stamps)


def _module_key(name: str) -> str:
    """:func:`source_key` of :func:`source_modules` of module ``name``, memoized per process:
    computed again when the module's namespace has changed size (as while it is still being
    imported) or a file of its closure has a new modification time or size (an edit followed
    by ``importlib.reload``, which keeps the names: the old digest would let numba load the old
    machine code)."""
    size = len(vars(sys.modules[name])) if name in sys.modules else -1
    known = _MODULE_KEYS.get(name)
    if known is None or known[0] != size or _stamps(known[2]) != known[1]:
        modules = source_modules(name)
        stamps = _stamps(modules)
        known = size, stamps, modules, source_key("", modules)
        _MODULE_KEYS[name] = known
    return known[3]


if HAVE_NUMBA:

    class _SourceCache(FunctionCache):
        """numba's disk cache of one function, whose entries are keyed also on :func:`_module_key`
        of the function's module: an edit to a helper in another file (which numba's own key,
        the function's file and byte code, does not see) makes the cached code a miss."""

        def _index_key(self, sig: Any, codegen: Any) -> Any:
            # numba's LLVM options of the compile (llvm_options): a callee compiled inside an entry
            # point's block is saved under them, and a compile at other options does not load it.
            from numba.core import config

            llvm = tuple(int(getattr(config, name)) for name in LLVM_OPTIONS)
            return (*super()._index_key(sig, codegen), _module_key(self._py_func.__module__), llvm)
