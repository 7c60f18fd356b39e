"""Lazy package attributes (PEP 562): a package's public names, imported on first access.

A package lists where each of its public names lives; :func:`lazy_exports` gives it the
module ``__getattr__`` and ``__dir__`` that import that module the first time the name
is read (``rigidmotion.RigidBody``, ``from rigidmotion import RigidBody``), so that
importing the package, or one of its modules, costs only what is used: the
``montecarlo`` command does not import the NASA check-cases, the plots or pandas.

A name is imported once: its value is then stored in the package's namespace, and
reads are plain attribute reads. An error raised while importing the module that holds
a name propagates unchanged (its type and message), except an ``AttributeError``, which
Python would otherwise turn into a misleading "cannot import name" (or which
``hasattr`` would swallow): it is raised as an ``ImportError`` carrying the original
message, chained to it.

First accesses are serialised by one lock. The package's modules import each other in
cycles; two threads entering a cycle at different modules at once (one reads
``rigidmotion.Integrator``, another ``rigidmotion.RigidBody``) would otherwise be handed
each other's half-initialised modules by Python's import deadlock breaker ("cannot import
name ... from partially initialized module"), which an eager ``__init__`` never did.

>>> import rigidmotion
>>> from rigidmotion.vector import Vector
>>> rigidmotion.Vector is Vector, "Vector" in dir(rigidmotion)
(True, True)
"""

from __future__ import annotations

import importlib
import sys
import threading
from collections.abc import Callable, Iterable, Mapping
from typing import Any

__all__ = ["lazy_exports"]


def lazy_exports(package: str, exports: Mapping[str, Iterable[str]], submodules: Iterable[str] = (),
                 computed: Mapping[str, Callable[[], Any]] | None = None,
                 ) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:  # fmt: skip
    """``(__getattr__, __dir__)`` of the package named ``package``.

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    exports : mapping of str to names
        Module (relative to ``package``, ``".bodies"``, or absolute) -> the public names it
        holds; each name in one module only.
    submodules : names
        Subpackages and modules read as attributes (``rigidmotion.compiled``), imported on
        first access.
    computed : mapping of str to callable, optional
        Names whose value a function computes on first access (``__version__``).
    """
    where: dict[str, str] = {}
    for module, names in exports.items():
        for name in names:
            if name in where:
                raise ValueError(f"{package}: {name!r} is exported by both {where[name]!r} and {module!r}")
            where[name] = module
    modules = frozenset(submodules)
    functions = dict(computed or {})
    listed = sorted(set(where) | modules | set(functions))

    def attribute(name: str) -> Any:
        if name in functions:
            value = functions[name]()
        elif name in where:
            value = getattr(_imported(where[name], package), name, _MISSING)
            if value is _MISSING:
                raise ImportError(f"{package}: {where[name]} does not define {name!r}, which it exports")
        elif name in modules:
            value = _imported(f".{name}", package)
        else:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        setattr(sys.modules[package], name, value)  # later reads: a plain attribute
        return value

    def names() -> list[str]:
        return sorted(set(vars(sys.modules[package])) | set(listed))

    return attribute, names


_MISSING = object()
#: Held while a first access imports its module (re-entrant: that import's own first accesses).
_IMPORT_LOCK = threading.RLock()


def _imported(module: str, package: str) -> Any:
    """``importlib.import_module(module, package)``, an AttributeError inside it raised as an ImportError."""
    try:
        with _IMPORT_LOCK:
            return importlib.import_module(module, package)
    except AttributeError as exc:
        raise ImportError(f"importing {module!r} of {package!r} failed: AttributeError: {exc}") from exc
