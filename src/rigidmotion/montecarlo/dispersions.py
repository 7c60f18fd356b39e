"""Dispersions: random draws of scenario parameters and initial conditions.

A dispersion is a small frozen object with ``sample(rng, nominal) -> float``.
:func:`apply_dispersions` draws every dispersion, in the order given, from one
``numpy.random.Generator`` and writes the values into a copy of the scenario data at
dotted paths: ``"body.mass"``, ``"initial.euler_deg.1"`` (list index),
``"forces.1.cd.values.3"``. The nominal value (the one in the scenario) is the default
centre of :class:`Normal` and :class:`TruncatedNormal`.

>>> import numpy as np
>>> data = {"body": {"mass": 2.0}}
>>> new, values = apply_dispersions(data, {"body.mass": Uniform(1.0, 3.0)}, np.random.default_rng(0))
>>> 1.0 <= new["body.mass".split(".")[0]]["mass"] <= 3.0, data["body"]["mass"]
(True, 2.0)
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validation import finite_float, positive_float
from ..errors import InvalidTypeError, InvalidValueError, ScenarioError

__all__ = [
    "Dispersion",
    "Normal",
    "TruncatedNormal",
    "Uniform",
    "UserSampler",
    "apply_dispersions",
    "dispersion_from_dict",
    "draw_value",
    "get_path",
    "set_path",
]

# Rejection sampling of a truncated normal accepts with probability P(low < X < high);
# below 1e-6 it would take millions of draws: such a window is an input mistake.
_MAX_REJECTIONS = 1_000_000


class Dispersion:
    """Base class: ``sample(rng, nominal)`` returns one draw (a float)."""

    def sample(self, rng: np.random.Generator, nominal: float) -> float:  # pragma: no cover - abstract
        raise NotImplementedError


@dataclass(frozen=True)
class Normal(Dispersion):
    """``N(mean, std^2)``; ``mean`` defaults to the nominal value.

    >>> Normal(0.0, mean=5.0).sample(np.random.default_rng(1), 1.0)
    5.0
    """

    std: float
    mean: float | None = None

    def __post_init__(self) -> None:
        std = finite_float(self.std, "std")
        if std < 0.0:
            raise InvalidValueError(f"std must be >= 0, got {std!r}")
        object.__setattr__(self, "std", std)

    def sample(self, rng: np.random.Generator, nominal: float) -> float:
        centre = nominal if self.mean is None else self.mean
        return float(centre + self.std * rng.standard_normal())


@dataclass(frozen=True)
class Uniform(Dispersion):
    """Uniform on ``[low, high)``.

    >>> 0.0 <= Uniform(0.0, 1.0).sample(np.random.default_rng(1), 7.0) < 1.0
    True
    """

    low: float
    high: float

    def __post_init__(self) -> None:
        if not finite_float(self.low, "low") < finite_float(self.high, "high"):
            raise InvalidValueError(f"need low < high, got low={self.low!r}, high={self.high!r}")

    def sample(self, rng: np.random.Generator, nominal: float) -> float:
        return float(self.low + (self.high - self.low) * rng.random())


@dataclass(frozen=True)
class TruncatedNormal(Dispersion):
    """``N(mean, std^2)`` restricted to ``[low, high]`` (rejection sampling).

    ``mean`` defaults to the nominal value.

    >>> x = TruncatedNormal(1.0, -0.5, 0.5).sample(np.random.default_rng(2), 0.0)
    >>> -0.5 <= x <= 0.5
    True
    """

    std: float
    low: float
    high: float
    mean: float | None = None

    def __post_init__(self) -> None:
        positive_float(self.std, "std")
        if not finite_float(self.low, "low") < finite_float(self.high, "high"):
            raise InvalidValueError(f"need low < high, got low={self.low!r}, high={self.high!r}")

    def sample(self, rng: np.random.Generator, nominal: float) -> float:
        centre = nominal if self.mean is None else self.mean
        for _ in range(_MAX_REJECTIONS):
            x = centre + self.std * rng.standard_normal()
            if self.low <= x <= self.high:
                return float(x)
        raise InvalidValueError(
            f"truncated normal N({centre!r}, {self.std!r}^2) on [{self.low!r}, {self.high!r}] has almost no "
            "probability mass; widen the interval or move the mean"
        )


@dataclass(frozen=True)
class UserSampler(Dispersion):
    """A user function ``function(rng, nominal) -> float`` (module level, so that workers can import it)."""

    function: Callable[[np.random.Generator, float], float]

    def __post_init__(self) -> None:
        if not callable(self.function):
            raise InvalidTypeError(
                f"function must be callable as function(rng, nominal), got {self.function!r}"
            )

    def sample(self, rng: np.random.Generator, nominal: float) -> float:
        value = self.function(rng, nominal)
        out = finite_float(value, "sampled value")
        return out


def _segments(path: str) -> list[str | int]:
    if not isinstance(path, str) or not path:
        raise InvalidTypeError(f"a dispersion path must be a dotted string like 'body.mass', got {path!r}")
    return [int(p) if p.isdigit() else p for p in path.split(".")]


def get_path(data: Any, path: str) -> Any:
    """The value at dotted ``path`` (integers index lists).

    >>> get_path({"a": [{"b": 3}]}, "a.0.b")
    3
    """
    node = data
    for seg in _segments(path):
        try:
            node = node[seg]
        except (KeyError, IndexError, TypeError):
            raise ScenarioError(f"{path}: no such scenario value (stopped at {seg!r})") from None
    return node


def set_path(data: Any, path: str, value: Any) -> None:
    """Replace the value at an existing dotted ``path``."""
    *head, last = _segments(path)
    node = get_path(data, ".".join(str(s) for s in head)) if head else data
    try:
        node[last]
    except (KeyError, IndexError, TypeError):
        raise ScenarioError(f"{path}: no such scenario value") from None
    node[last] = value


def apply_dispersions(
    data: Mapping[str, Any], dispersions: Mapping[str, Dispersion], rng: np.random.Generator
) -> tuple[dict[str, Any], dict[str, float]]:
    """A dispersed copy of ``data`` and the drawn values, in the order of ``dispersions``."""
    out = copy.deepcopy(dict(data))
    values: dict[str, float] = {}
    for path, dispersion in dispersions.items():
        value = draw_value(path, dispersion, get_path(out, path), rng)
        set_path(out, path, value)
        values[path] = value
    return out, values


def draw_value(path: str, dispersion: Dispersion, nominal: Any, rng: np.random.Generator) -> float:
    """One draw of ``dispersion`` around the scenario's value ``nominal`` at ``path`` (checked finite)."""
    if not isinstance(dispersion, Dispersion):
        raise InvalidTypeError(f"dispersion of {path!r} must be a Dispersion, got {dispersion!r}")
    if isinstance(nominal, bool) or not isinstance(nominal, int | float):
        raise ScenarioError(f"{path}: only numbers can be dispersed, got {nominal!r}")
    value = dispersion.sample(rng, float(nominal))
    if not math.isfinite(value):
        raise InvalidValueError(f"{path}: the dispersion drew a non-finite value {value!r}")
    return value


_KINDS = {"normal": Normal, "uniform": Uniform, "truncated_normal": TruncatedNormal}


def dispersion_from_dict(spec: Mapping[str, Any]) -> Dispersion:
    """A dispersion from a table such as ``{"kind": "normal", "std": 0.1}`` (TOML files).

    >>> dispersion_from_dict({"kind": "uniform", "low": 0, "high": 2})
    Uniform(low=0, high=2)
    """
    spec = dict(spec)
    kind = spec.pop("kind", None)
    if kind not in _KINDS:
        raise InvalidValueError(f"dispersion kind must be one of {sorted(_KINDS)}, got {kind!r}")
    try:
        return _KINDS[kind](**spec)
    except TypeError as exc:
        raise InvalidValueError(f"bad parameters for a {kind} dispersion: {exc}") from None
