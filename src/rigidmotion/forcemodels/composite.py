"""Summing force models into a body's ``forces(t, state)`` callback.

:class:`CompositeForces` computes the environment's
:class:`~rigidmotion.environment.LocalConditions` once per evaluation, asks every
force model for its contribution and returns their sum:

* for a 6-DoF state, a body-frame :class:`~rigidmotion.ForceMomentSystem` at the
  CG: each force ``F`` acting at ``r`` adds ``(r - cg) x F`` to the moment, and
  couples add as they are;
* for a 3-DoF state, the global-frame force :class:`~rigidmotion.Vector`.

The conditions are computed only when some block reads them (drag, normal force,
damping): constant forces and thrust alone never touch the atmosphere.

Gravity is not summed here: give the environment's gravity model to the body
(``gravity=forces.environment.gravity``), which adds ``g`` to the acceleration
itself. The CG comes from ``mass`` (an :class:`~rigidmotion.Inertia`, a
:class:`~rigidmotion.forcemodels.MassModel`, or None for the body-frame origin);
it must be the body's own, since the body moves the result from the location it
carries to its CG.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from ..environment import Environment
from ..errors import InvalidTypeError, InvalidValueError
from ..forces import ForceMomentSystem
from ..inertia import Inertia
from ..states import RigidBodyState, RigidBodyState3DoF
from ..vector import Vector
from .base import ForceModel, air_data_body, air_data_global, rigid_values
from .formulas import arm_moment
from .mass import MassModel

__all__ = ["CompositeForces"]

_new = tuple.__new__
_ORIGIN = (0.0, 0.0, 0.0)


class CompositeForces:
    """The sum of force models, as a ``forces(t, state)`` callback for any body.

    Parameters
    ----------
    models : iterable of ForceModel
        The blocks to add (an empty list gives zero force).
    environment : Environment, optional
        Gives the local conditions (default :class:`~rigidmotion.environment.Environment`).
    mass : Inertia, MassModel or None
        Where the CG is (body frame), for blocks acting "at the CG" and for the
        point the resultant is given at. None: the body-frame origin.

    Examples
    --------
    >>> from rigidmotion import RigidBodyState
    >>> from rigidmotion.forcemodels import ConstantForce, ConstantMoment
    >>> forces = CompositeForces([ConstantForce(Vector(0, 0, 10), location=Vector(1, 0, 0)),
    ...                           ConstantMoment(Vector(0, 0, 1))])
    >>> forces(0.0, RigidBodyState())
    ForceMomentSystem(Vector(0.0, 0.0, 10.0), location=Vector(0.0, 0.0, 0.0), moment=Vector(0.0, -10.0, 1.0))
    """

    __slots__ = ("_cg_at", "_conditions", "_constant_cg", "environment", "mass", "models")

    def __init__(self, models: Iterable[ForceModel], environment: Environment | None = None,
                 mass: Inertia | MassModel | None = None) -> None:  # fmt: skip
        if isinstance(models, ForceModel) or not hasattr(models, "__iter__"):
            raise InvalidTypeError(f"models must be a sequence of ForceModel objects, got {models!r}")
        blocks = tuple(models)
        for block in blocks:
            if not isinstance(block, ForceModel):
                raise InvalidTypeError(f"CompositeForces needs ForceModel objects, got {block!r}")
        environment = Environment() if environment is None else environment
        if not isinstance(environment, Environment):
            raise InvalidTypeError(f"environment must be an Environment, got {environment!r}")
        set_ = object.__setattr__
        set_(self, "models", blocks)
        set_(self, "environment", environment)
        set_(self, "mass", mass)
        needs = any(block.needs_conditions for block in blocks)
        set_(self, "_conditions", environment.conditions if needs else _no_conditions)
        set_(self, "_cg_at", None)
        if mass is None:
            set_(self, "_constant_cg", _ORIGIN)
        elif isinstance(mass, Inertia):
            set_(self, "_constant_cg", tuple(mass.cg))
        elif isinstance(mass, MassModel):
            set_(self, "_constant_cg", None)
            set_(self, "_cg_at", mass.cg_at)
        else:
            raise InvalidTypeError(f"mass must be an Inertia, a MassModel or None, got {mass!r}")

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"CompositeForces is immutable; cannot set {name!r}")

    def __repr__(self) -> str:
        return f"CompositeForces({list(self.models)!r}, environment={self.environment!r}, mass={self.mass!r})"

    def check_kind(self, kind: str) -> None:
        """Raise unless every block works on a ``kind`` body ("6dof" or "3dof")."""
        if kind == "3dof":
            bad = [block for block in self.models if block.needs_attitude]
            if bad:
                raise InvalidValueError(f"these force models need a 6-DoF body: {bad!r}")
        elif kind != "6dof":
            raise InvalidValueError(f"kind must be '6dof' or '3dof', got {kind!r}")

    def cg(self, t: float) -> tuple[float, float, float]:
        """The body-frame CG at ``t`` (three floats), m."""
        return self._constant_cg if self._cg_at is None else self._cg_at(t)

    def __call__(self, t: float, state: Any) -> ForceMomentSystem | Vector:
        """The resultant at ``(t, state)``: body-frame system at the CG (6-DoF), global force (3-DoF)."""
        s = (
            state
            if type(state) is RigidBodyState or type(state) is RigidBodyState3DoF
            else rigid_values(state)
        )
        c = self._conditions(t, s)
        if len(s) == 6:
            return _new(Vector, self.global_sum(t, s, c))
        cg = self._constant_cg if self._cg_at is None else self._cg_at(t)
        fx, fy, fz, mx, my, mz = self.body_sum(t, s, c, cg)
        return _new(
            ForceMomentSystem, (_new(Vector, (fx, fy, fz)), _new(Vector, cg), _new(Vector, (mx, my, mz)))
        )

    def body_sum(self, t: float, s: tuple[float, ...], c: Any, cg: tuple[float, ...]) -> tuple[float, ...]:
        """``(fx, fy, fz, mx, my, mz)``: total body-frame force and moment about ``cg``.

        The air data are computed once here and shared by the blocks.
        """
        fx = fy = fz = mx = my = mz = 0.0
        cx, cy, cz = cg
        air = air_data_body(s, c)
        for block in self.models:
            bx, by, bz, location, ax, ay, az = block.body_terms(t, s, c, air)
            fx += bx
            fy += by
            fz += bz
            if location is not None:
                ax2, ay2, az2 = arm_moment(location[0] - cx, location[1] - cy, location[2] - cz, bx, by, bz)
                ax += ax2
                ay += ay2
                az += az2
            mx += ax
            my += ay
            mz += az
        return fx, fy, fz, mx, my, mz

    def global_sum(self, t: float, s: tuple[float, ...], c: Any) -> tuple[float, float, float]:
        """Total global-frame force on a point mass, N."""
        fx = fy = fz = 0.0
        air = air_data_global(s, c)
        for block in self.models:
            bx, by, bz = block.global_terms(t, s, c, air)
            fx += bx
            fy += by
            fz += bz
        return fx, fy, fz

    def conditions(self, t: float, state: Any) -> Any:
        """The environment's local conditions at ``(t, state)``."""
        return self.environment.conditions(t, rigid_values(state))

    def contributions(self, t: float, state: Any) -> dict[str, Any]:
        """Each block's own contribution (for probes and checks), keyed ``"<kind>"`` or ``"<kind>_<i>"``.

        6-DoF: body-frame ForceMomentSystems (blocks at the CG applied at the CG);
        3-DoF: global-frame Vectors.
        """
        s = rigid_values(state)
        c = self.environment.conditions(t, s)
        names = _names(self.models)
        if len(s) == 6:
            return {name: block.global_force(t, s, c) for name, block in zip(names, self.models, strict=True)}
        cg = _new(Vector, self.cg(t))
        return {name: block.contribution(t, s, c, cg) for name, block in zip(names, self.models, strict=True)}


def _no_conditions(t: float, state: Any) -> None:
    """Stands in for the environment when no block reads the local conditions."""
    return None


def _names(models: tuple[ForceModel, ...]) -> list[str]:
    kinds = [m.kind for m in models]
    return [
        kind if kinds.count(kind) == 1 else f"{kind}_{kinds[:i].count(kind)}" for i, kind in enumerate(kinds)
    ]
