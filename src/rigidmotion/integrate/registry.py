"""The registry of Runge-Kutta methods by name.

The built-in tableaus (``rigidmotion.integrate.coefficients``) register themselves
on import; users add their own with :func:`register_tableau`. Names are exact
(case-sensitive); MAPLEAF's names (``RK45Adaptive`` ...) are registered as aliases.

>>> get_tableau("RK45Adaptive").name
'RK45'
>>> [m.name for m in methods()][:3]
['Euler', 'RK2Midpoint', 'RK2Heun']
"""

from __future__ import annotations

from typing import NamedTuple

from .._validation import did_you_mean
from ..errors import InvalidTypeError, InvalidValueError, UnknownNameError
from .tableau import ButcherTableau

__all__ = ["MethodInfo", "get_tableau", "methods", "register_tableau"]

_TABLEAUS: dict[str, ButcherTableau] = {}
_ALIASES: dict[str, str] = {}


class MethodInfo(NamedTuple):
    """One row of :func:`methods`."""

    name: str
    order: int
    embedded_order: int | None
    stages: int
    evaluations_per_step: int
    adaptive: bool
    fsal: bool
    dense_order: int
    aliases: tuple[str, ...]


def register_tableau(
    tableau: ButcherTableau, *, aliases: tuple[str, ...] | list[str] = (), replace: bool = False
) -> ButcherTableau:
    """Register ``tableau`` under its name (and ``aliases``) and return it.

    Parameters
    ----------
    tableau : ButcherTableau
        A validated tableau (validation happens when it is built).
    aliases : sequence of str
        Further names that resolve to it.
    replace : bool
        Allow replacing an existing registration of the same name; otherwise a
        name clash raises :class:`~rigidmotion.errors.InvalidValueError`.

    Examples
    --------
    >>> t = ButcherTableau("DocHeun", a=[[0, 0], [1, 0]], b=[0.5, 0.5], c=[0, 1], order=2)
    >>> register_tableau(t, aliases=("DocHeunAlias",)) is get_tableau("DocHeunAlias")
    True
    """
    if not isinstance(tableau, ButcherTableau):
        raise InvalidTypeError(f"tableau must be a ButcherTableau, got {type(tableau).__name__}")
    names = (tableau.name, *aliases)
    for name in names:
        if not isinstance(name, str) or not name:
            raise InvalidTypeError(f"method names must be non-empty strings, got {name!r}")
        existing = _TABLEAUS.get(_ALIASES.get(name, name))
        if existing is not None and not replace and existing is not tableau:
            raise InvalidValueError(
                f"a method named {name!r} is already registered ({existing!r}); "
                "pass replace=True to replace it"
            )
    _TABLEAUS[tableau.name] = tableau
    _ALIASES.pop(tableau.name, None)
    for alias in aliases:
        _ALIASES[alias] = tableau.name
    return tableau


def get_tableau(method: str | ButcherTableau) -> ButcherTableau:
    """The tableau registered as ``method`` (a name or alias); a tableau passes through.

    >>> get_tableau("RK4").order
    4
    """
    if isinstance(method, ButcherTableau):
        return method
    if not isinstance(method, str):
        raise InvalidTypeError(f"method must be a name or a ButcherTableau, got {type(method).__name__}")
    tableau = _TABLEAUS.get(_ALIASES.get(method, method))
    if tableau is None:
        valid = sorted([*_TABLEAUS, *_ALIASES])
        hint = did_you_mean(method, valid)
        names = ", ".join(valid)
        raise UnknownNameError(f"unknown integration method {method!r};{hint} valid names are {names}")
    return tableau


def methods() -> list[MethodInfo]:
    """The registered methods in registration order, with their properties.

    >>> info = {m.name: m for m in methods()}["RK45"]
    >>> info.order, info.embedded_order, info.stages, info.adaptive, info.aliases
    (5, 4, 7, True, ('RK45Adaptive', 'DOPRI5'))
    """
    aliases: dict[str, list[str]] = {}
    for alias, name in _ALIASES.items():
        aliases.setdefault(name, []).append(alias)
    return [
        MethodInfo(
            t.name,
            t.order,
            t.embedded_order,
            t.stages,
            t.evaluations_per_step,
            t.adaptive,
            t.fsal,
            t.dense_order,
            tuple(aliases.get(t.name, ())),
        )
        for t in _TABLEAUS.values()
    ]
