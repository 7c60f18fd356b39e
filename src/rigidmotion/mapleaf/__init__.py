"""MAPLEAF-compatible API: ``from rigidmotion.mapleaf import *`` in place of ``from MAPLEAF.Motion import *``.

A thin layer over the main API with MAPLEAF's names, signatures and semantics
(MAPLEAF 0.8.16's ``Motion`` package). Every computation is the main API's: the value
classes convert to the immutable core values, the integrators run on
:class:`rigidmotion.integrate.Integrator`, the bodies on the core equations of motion.
Where MAPLEAF has a defect this layer behaves correctly; where MAPLEAF made a
deliberate API choice (mutable ``X/Y/Z``, in-place ``Quaternion.normalize``,
``slerp`` returning a relative rotation, ``Quaternion * AngularVelocity``, state
arithmetic ``state + derivative * dt``, roll angle in degrees) this layer keeps it.
``docs/migrating-from-mapleaf.md`` lists every difference.

:func:`install` makes ``MAPLEAF.Motion`` resolve to this layer, so that MAPLEAF's own
simulator runs on it unchanged (``docs/migrating-from-mapleaf.md``).

``AeroParameters`` is a submodule, as in MAPLEAF: ``from rigidmotion.mapleaf import
AeroParameters``. :func:`to_core` and :func:`from_core` convert values between this
layer and the main API.

>>> from rigidmotion.mapleaf import *
>>> v = Vector(1, 2, 3)
>>> v.X = 0.0
>>> Quaternion(axisOfRotation=Vector(0, 0, 1), angle=0.0).rotate(v)
Vector(0.0, 2.0, 3.0)
"""

from __future__ import annotations

from typing import Any

from ..errors import InvalidTypeError
from ..forces import ForceMomentSystem as _CoreForceMomentSystem
from ..inertia import Inertia as _CoreInertia
from ..quaternion import Quaternion as _CoreQuaternion
from ..states import RigidBodyState as _CoreState
from ..states import RigidBodyState3DoF as _CoreState3DoF
from ..vector import AngularVelocity as _CoreAngularVelocity
from ..vector import Vector as _CoreVector
from . import AeroParameters
from .environment import EnvironmentalConditions
from .forceMomentSystem import ForceMomentSystem
from .inertia import Inertia
from .install import install, installed, uninstall
from .Integration import AdaptiveIntegrator, ClassicalIntegrator, IntegrationResult, integratorFactory
from .Interpolation import (
    NoNaNLinearNDInterpolator,
    calculateCubicInterpCoefficients,
    cubicInterp,
    linInterp,
    linInterpWeights,
)
from .quaternion import Quaternion
from .RigidBodies import RigidBody, RigidBody_3DoF, StatefulRigidBody
from .RigidBodyStates import (
    RigidBodyState,
    RigidBodyState_3DoF,
    RigidBodyStateDerivative,
    RigidBodyStateDerivative_3DoF,
    StateList,
    core_state,
    from_core_state,
    interpolateRigidBodyStates,
)
from .vectors import AngularVelocity, Vector

__all__ = [
    "AdaptiveIntegrator",
    "AeroParameters",
    "AngularVelocity",
    "ClassicalIntegrator",
    "EnvironmentalConditions",
    "ForceMomentSystem",
    "Inertia",
    "IntegrationResult",
    "NoNaNLinearNDInterpolator",
    "Quaternion",
    "RigidBody",
    "RigidBodyState",
    "RigidBodyStateDerivative",
    "RigidBodyStateDerivative_3DoF",
    "RigidBodyState_3DoF",
    "RigidBody_3DoF",
    "StateList",
    "StatefulRigidBody",
    "Vector",
    "calculateCubicInterpCoefficients",
    "cubicInterp",
    "from_core",
    "install",
    "installed",
    "integratorFactory",
    "interpolateRigidBodyStates",
    "linInterp",
    "linInterpWeights",
    "to_core",
    "uninstall",
]


def to_core(value: Any) -> Any:
    """The main-API value of a value of this layer (Vector, AngularVelocity, Quaternion,
    Inertia, ForceMomentSystem, RigidBodyState or RigidBodyState_3DoF).

    >>> to_core(AngularVelocity(0, 0, 1))
    AngularVelocity(0.0, 0.0, 1.0)
    """
    if isinstance(value, AngularVelocity):
        return _CoreAngularVelocity(*value._core())
    if isinstance(value, Vector | Quaternion | Inertia | ForceMomentSystem):
        return value._core()
    if isinstance(value, RigidBodyState | RigidBodyState_3DoF):
        return core_state(value)
    raise InvalidTypeError(
        f"to_core needs a value of rigidmotion.mapleaf, got {value!r} ({type(value).__name__})"
    )


def from_core(value: Any) -> Any:
    """The value of this layer for a main-API value (the inverse of :func:`to_core`).

    >>> from rigidmotion import Vector as CoreVector
    >>> from_core(CoreVector(1, 2, 3))
    Vector(1.0, 2.0, 3.0)
    """
    if isinstance(value, _CoreAngularVelocity):
        return AngularVelocity._fromCore(value)
    kinds = (
        (_CoreVector, Vector),
        (_CoreQuaternion, Quaternion),
        (_CoreInertia, Inertia),
        (_CoreForceMomentSystem, ForceMomentSystem),
    )
    for core_kind, kind in kinds:
        if isinstance(value, core_kind):
            return kind._fromCore(value)
    if isinstance(value, _CoreState | _CoreState3DoF):
        return from_core_state(value)
    raise InvalidTypeError(f"from_core needs a rigidmotion value, got {value!r} ({type(value).__name__})")
