"""The switch that runs MAPLEAF's own simulator on this layer, with no edit to MAPLEAF's files.

Call :func:`install` before anything imports MAPLEAF::

    import rigidmotion.mapleaf
    rigidmotion.mapleaf.install()

From then on ``MAPLEAF.Motion`` and its submodules (``Integration``, ``Interpolation``,
``RigidBodies``, ``RigidBodyStates``, ``inertia``, ``forceMomentSystem``,
``AeroParameters``) resolve to this layer, through entries in :data:`sys.modules`.

MAPLEAF's compiled modules are met at their boundary, not replaced:

- ``MAPLEAF.Motion.CythonVector`` (and ``CythonQuaternion``, ``CythonAngularVelocity``)
  stay MAPLEAF's own compiled classes, found in MAPLEAF's ``Motion`` folder: a compiled
  module that ``cimport``-s them checks their C layout when it is imported.
- ``MAPLEAF.Rocket.CythonFinFunctions`` (whose functions take typed Cython vectors) is
  loaded as it is and wrapped: every argument that is a Vector of this layer is
  converted to MAPLEAF's Cython ``Vector`` at the call, and every Cython ``Vector``
  in the result back to this layer's.

:func:`uninstall` removes the entries again (MAPLEAF modules already imported keep the
objects they imported).
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import sys
import types
from pathlib import Path
from typing import Any

from ..errors import RigidMotionError
from .vectors import AngularVelocity, Vector

__all__ = [
    "CYTHON_CLIENTS",
    "LAYER_SUBMODULES",
    "VECTOR_ARGUMENTS",
    "InstallError",
    "install",
    "installed",
    "uninstall",
]

LAYER_SUBMODULES = (
    "AeroParameters",
    "Integration",
    "Interpolation",
    "RigidBodies",
    "RigidBodyStates",
    "forceMomentSystem",
    "inertia",
)
"""MAPLEAF's ``Motion`` submodules that resolve to this layer's modules of the same name."""

CYTHON_CLIENTS = ("MAPLEAF.Rocket.CythonFinFunctions",)
"""MAPLEAF's compiled modules whose functions take MAPLEAF's Cython ``Vector``."""

VECTOR_ARGUMENTS = {
    "getFinSliceAngleOfAttack": (1, 2, 3, 4),
    "getFinSliceForce_Supersonic": (),
    "getSubsonicFinNormalForce": (0, 1, 2, 3),
    "getSupersonicFinNormalForce": (0, 1, 2, 4),
}
"""The positions of the ``Vector`` parameters of MAPLEAF 0.8.16's Cython fin functions
(``MAPLEAF/Rocket/CythonFinFunctions.pyx``, whose results are C doubles; a function of
numbers only is not wrapped); every other function of :data:`CYTHON_CLIENTS` is wrapped
generally."""

_MOTION = "MAPLEAF.Motion"


def _mapleaf_version() -> str | None:
    """The installed MAPLEAF distribution's version, None if it is not installed as one."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("MAPLEAF")
    except PackageNotFoundError:
        return None


class InstallError(RigidMotionError, RuntimeError):
    """:func:`install` was called too late, or MAPLEAF is not importable."""


def _proxy(name: str, real: types.ModuleType, path: list[str] | None = None) -> types.ModuleType:
    """A module named ``name`` showing ``real``'s public names (and any other on access)."""
    module = types.ModuleType(name, real.__doc__)
    for key, value in vars(real).items():
        if not key.startswith("__"):
            setattr(module, key, value)
    module.__all__ = list(getattr(real, "__all__", ()))
    module.__getattr__ = lambda attribute: getattr(real, attribute)  # PEP 562
    module.__rigidmotion_layer__ = real.__name__
    if path is not None:
        module.__path__ = path
    return module


def _mapleaf_motion_folder() -> list[str]:
    try:
        spec = importlib.util.find_spec("MAPLEAF")
    except (ImportError, ValueError):
        spec = None
    if spec is None or not spec.submodule_search_locations:
        return []
    return [str(Path(location) / "Motion") for location in spec.submodule_search_locations]


class _CythonBoundary:
    """Converts between this layer's vectors and MAPLEAF's compiled ``Vector``."""

    def __init__(self) -> None:
        self._cython_vector: Any = None

    def cython_vector(self) -> Any:
        if self._cython_vector is None:
            self._cython_vector = importlib.import_module(f"{_MOTION}.CythonVector").Vector
        return self._cython_vector

    def to_cython(self, value: Any) -> Any:
        if isinstance(value, Vector):
            return self.cython_vector()(value.X, value.Y, value.Z)
        return value

    def from_cython(self, value: Any) -> Any:
        kind = type(value)
        if kind is float or kind is int or value is None:
            return value
        if isinstance(value, self.cython_vector()):
            return Vector(value.X, value.Y, value.Z)
        if kind is tuple:
            if all(type(item) is float for item in value):
                return value
            return tuple(self.from_cython(item) for item in value)
        return value

    def wrap(self, function: Any) -> Any:
        """``function`` taking and returning this layer's vectors where it takes MAPLEAF's Cython ones.

        MAPLEAF 0.8.16's fin functions (:data:`VECTOR_ARGUMENTS`, in a module of
        :data:`CYTHON_CLIENTS`) get a wrapper that converts exactly their vector parameters
        and returns their float results as they are; any other function, or a function of
        another MAPLEAF version (whose signatures may differ), the general one (every
        argument and result examined).
        """
        known = getattr(function, "__module__", None) in CYTHON_CLIENTS and _mapleaf_version() == "0.8.16"
        positions = VECTOR_ARGUMENTS.get(getattr(function, "__name__", None)) if known else None
        if positions == ():
            return function  # numbers only: nothing to convert
        if positions is not None:
            return self._wrap_known(function, positions)
        return self._wrap_general(function)

    def _wrap_known(self, function: Any, positions: tuple[int, ...]) -> Any:
        """The wrapper of a fin function whose parameters at ``positions`` are Cython vectors.

        Called some 10^5 times per simulation with positional arguments: the vector
        arguments are converted inline (a layer Vector or AngularVelocity, or a subclass,
        becomes a Cython Vector; anything else is passed on for the Cython type check
        to judge). Its results are C doubles (a float or a tuple of floats), returned
        as they are. Keyword arguments take the general wrapper.
        """
        general = self._wrap_general(function)
        boundary = self
        layer_vector = Vector
        if positions == (0, 1, 2, 3):

            def converted(a: Any, b: Any, c: Any, d: Any, *rest: Any, **kwargs: Any) -> Any:
                if kwargs:
                    return general(a, b, c, d, *rest, **kwargs)
                cv = boundary._cython_vector or boundary.cython_vector()
                return function(
                    cv(a.X, a.Y, a.Z) if isinstance(a, layer_vector) else a,
                    cv(b.X, b.Y, b.Z) if isinstance(b, layer_vector) else b,
                    cv(c.X, c.Y, c.Z) if isinstance(c, layer_vector) else c,
                    cv(d.X, d.Y, d.Z) if isinstance(d, layer_vector) else d,
                    *rest,
                )

        elif positions == (1, 2, 3, 4):

            def converted(k: Any, a: Any, b: Any, c: Any, d: Any, *rest: Any, **kwargs: Any) -> Any:
                if kwargs:
                    return general(k, a, b, c, d, *rest, **kwargs)
                cv = boundary._cython_vector or boundary.cython_vector()
                return function(
                    k,
                    cv(a.X, a.Y, a.Z) if isinstance(a, layer_vector) else a,
                    cv(b.X, b.Y, b.Z) if isinstance(b, layer_vector) else b,
                    cv(c.X, c.Y, c.Z) if isinstance(c, layer_vector) else c,
                    cv(d.X, d.Y, d.Z) if isinstance(d, layer_vector) else d,
                    *rest,
                )

        else:

            def converted(*args: Any, **kwargs: Any) -> Any:
                if kwargs:
                    return general(*args, **kwargs)
                cv = boundary._cython_vector or boundary.cython_vector()
                args = list(args)
                for i in positions:
                    if i < len(args) and isinstance(args[i], layer_vector):
                        a = args[i]
                        args[i] = cv(a.X, a.Y, a.Z)
                return function(*args)

        return self._named(converted, function)

    @staticmethod
    def _named(converted: Any, function: Any) -> Any:
        converted.__name__ = getattr(function, "__name__", "function")
        converted.__doc__ = getattr(function, "__doc__", None)
        converted.__wrapped__ = function
        return converted

    def _wrap_general(self, function: Any) -> Any:
        boundary = self

        def converted(*args: Any, **kwargs: Any) -> Any:
            cython_vector = boundary._cython_vector or boundary.cython_vector()
            given, args = args, []
            for a in given:  # a loop, not a comprehension: called some 10^5 times per simulation
                kind = type(a)
                if kind is Vector or kind is AngularVelocity:
                    a = cython_vector(a.X, a.Y, a.Z)
                args.append(a)
            if kwargs:
                kwargs = {key: boundary.to_cython(value) for key, value in kwargs.items()}
            result = function(*args, **kwargs)
            kind = type(result)
            if kind is float:
                return result
            if kind is tuple:  # e.g. (normal force, moment): floats are returned as they are
                for item in result:
                    if type(item) is not float:
                        return boundary.from_cython(result)
                return result
            return boundary.from_cython(result)

        return self._named(converted, function)


class _CythonClientLoader:
    """Loads a compiled MAPLEAF module as it is, and returns it wrapped (see the module docstring)."""

    def __init__(self, real_spec: importlib.machinery.ModuleSpec, boundary: _CythonBoundary) -> None:
        self.real_spec = real_spec
        self.boundary = boundary

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> types.ModuleType:
        real = importlib.util.module_from_spec(self.real_spec)
        self.real_spec.loader.exec_module(real)
        module = types.ModuleType(spec.name, real.__doc__)
        for key, value in vars(real).items():
            if key.startswith("__"):
                continue
            is_function = callable(value) and not isinstance(value, type)
            setattr(module, key, self.boundary.wrap(value) if is_function else value)
        module.__rigidmotion_wrapped__ = real
        return module

    def exec_module(self, module: types.ModuleType) -> None:
        """Nothing to run: :meth:`create_module` built the module."""


class _CythonClientFinder:
    """A meta-path finder for :data:`CYTHON_CLIENTS`."""

    def __init__(self) -> None:
        self.boundary = _CythonBoundary()

    def find_spec(self, fullname: str, path: Any = None, target: Any = None) -> Any:
        if fullname not in CYTHON_CLIENTS:
            return None
        real_spec = importlib.machinery.PathFinder.find_spec(fullname, path)
        if real_spec is None or not isinstance(real_spec.loader, importlib.machinery.ExtensionFileLoader):
            return real_spec  # a pure-Python build takes whatever it is given
        return importlib.util.spec_from_loader(fullname, _CythonClientLoader(real_spec, self.boundary))


def installed() -> bool:
    """Whether ``MAPLEAF.Motion`` currently resolves to this layer."""
    module = sys.modules.get(_MOTION)
    return getattr(module, "__rigidmotion_layer__", None) == "rigidmotion.mapleaf"


def install() -> None:
    """Make ``MAPLEAF.Motion`` (and its submodules) resolve to this layer.

    Call it before anything imports MAPLEAF's simulator; calling it again is harmless.

    Raises
    ------
    InstallError
        When MAPLEAF's own ``MAPLEAF.Motion`` has already been imported (its objects
        are then held by MAPLEAF's modules, and a switch now would mix the two).
    """
    if installed():
        return
    if _MOTION in sys.modules:
        raise InstallError(
            "MAPLEAF.Motion was already imported: call rigidmotion.mapleaf.install() before importing "
            "MAPLEAF's simulator (e.g. first thing in your script)"
        )
    layer = importlib.import_module("rigidmotion.mapleaf")
    for name in LAYER_SUBMODULES:
        real = importlib.import_module(f"rigidmotion.mapleaf.{name}")
        sys.modules[f"{_MOTION}.{name}"] = _proxy(f"{_MOTION}.{name}", real)
    # __path__ is MAPLEAF's own Motion folder, so that the compiled CythonVector,
    # CythonQuaternion and CythonAngularVelocity are MAPLEAF's.
    motion = _proxy(_MOTION, layer, path=_mapleaf_motion_folder())
    for name in LAYER_SUBMODULES:
        setattr(motion, name, sys.modules[f"{_MOTION}.{name}"])
    sys.modules[_MOTION] = motion
    if motion.__path__:  # MAPLEAF is installed: bind MAPLEAF.Motion (its __init__ imports nothing)
        importlib.import_module("MAPLEAF").Motion = motion
    if not any(isinstance(finder, _CythonClientFinder) for finder in sys.meta_path):
        sys.meta_path.insert(0, _CythonClientFinder())


def uninstall() -> None:
    """Undo :func:`install` (modules that already imported from the layer keep its objects)."""
    for name in [_MOTION, *(f"{_MOTION}.{n}" for n in LAYER_SUBMODULES)]:
        module = sys.modules.get(name)
        if getattr(module, "__rigidmotion_layer__", None) is not None:
            del sys.modules[name]
    for name in (f"{_MOTION}.CythonVector", *CYTHON_CLIENTS):
        sys.modules.pop(name, None)
    sys.meta_path[:] = [finder for finder in sys.meta_path if not isinstance(finder, _CythonClientFinder)]
    parent = sys.modules.get("MAPLEAF")
    if parent is not None and getattr(getattr(parent, "Motion", None), "__rigidmotion_layer__", None):
        del parent.Motion
