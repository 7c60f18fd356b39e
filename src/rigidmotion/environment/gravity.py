"""Gravity models: uniform, inverse-square (point mass) and J2 (oblate Earth).

Each model returns the gravitational acceleration (m/s^2) at a position as a
:class:`~rigidmotion.vector.Vector` in the frame the position is given in, and
turns it into a force on a body:

* :meth:`GravityModel.force` -- the global-frame force ``m g`` (for 3-DoF bodies,
  whose force callbacks return global-frame forces);
* :meth:`GravityModel.force_body` -- a body-frame
  :class:`~rigidmotion.forces.ForceMomentSystem` applied at the CG,
  ``q.rotate_inverse(m g)``, for 6-DoF force callbacks (gravity has no moment
  about the CG).

Frames
------
:class:`UniformGravity` works in a flat-Earth global frame; its default vector is
``(0, 0, -g0)``, i.e. the frame's z axis points up. :class:`PointMassGravity` and
:class:`J2Gravity` work in an Earth-centred frame whose origin is the centre of mass
and whose z axis is the rotation (polar) axis; they give the *gravitational*
acceleration only (no centrifugal term: add it yourself in a rotating frame).

Constants
---------
WGS-84, from NIMA TR8350.2, *Department of Defense World Geodetic System 1984*,
3rd edition, amendment 1 (2000), chapter 3: GM = 3.986004418e14 m^3/s^2 and
a = 6 378 137 m; J2 = -sqrt(5) C20 with the normalized second-degree zonal
coefficient C20 = -0.484166774985e-3, so J2 = 1.08262982131e-3.
g0 = 9.80665 m/s^2 is the standard acceleration of gravity (CGPM 1901).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import Any

from .._validation import finite_float, positive_float
from ..errors import InvalidTypeError, InvalidValueError
from ..forces import ForceMomentSystem
from ..vector import Vector, as_vector

__all__ = [
    "STANDARD_GRAVITY",
    "WGS84_GM",
    "WGS84_J2",
    "WGS84_SEMI_MAJOR_AXIS",
    "GravityModel",
    "J2Gravity",
    "PointMassGravity",
    "UniformGravity",
    "j2_acceleration",
    "point_mass_acceleration",
]

STANDARD_GRAVITY = 9.80665
WGS84_GM = 3.986004418e14
WGS84_SEMI_MAJOR_AXIS = 6378137.0
WGS84_J2 = -math.sqrt(5.0) * -0.484166774985e-3

_new = tuple.__new__
_sqrt = math.sqrt


def _mass_and_cg(mass: Any) -> tuple[float, Vector]:
    """(mass, body-frame CG) from a number or anything with ``.mass`` and ``.cg``."""
    if hasattr(mass, "mass") and hasattr(mass, "cg"):
        return positive_float(mass.mass, "mass"), as_vector(mass.cg, "cg")
    return positive_float(mass, "mass"), Vector.zero()


def point_mass_acceleration(mu: float, x: float, y: float, z: float) -> tuple[float, float, float]:
    """``g = -mu r / |r|^3`` (plain floats; the formula of :class:`PointMassGravity`)."""
    r2 = x * x + y * y + z * z
    k = -mu / (r2 * _sqrt(r2))
    return k * x, k * y, k * z


def j2_acceleration(
    mu: float, radius: float, j2: float, x: float, y: float, z: float
) -> tuple[float, float, float]:
    """Point mass plus the J2 zonal term (plain floats; the formula of :class:`J2Gravity`)."""
    r2 = x * x + y * y + z * z
    k = -mu / (r2 * _sqrt(r2))
    c = 1.5 * j2 * radius * radius / r2
    s = 5.0 * z * z / r2
    equatorial = k * (1.0 + c * (1.0 - s))
    return equatorial * x, equatorial * y, k * (1.0 + c * (3.0 - s)) * z


class GravityModel(ABC):
    """Base class: :meth:`acceleration` at a position, and the force on a body."""

    __slots__ = ()

    @abstractmethod
    def acceleration(self, position: Vector) -> Vector:
        """Gravitational acceleration at ``position`` (m), m/s^2, same frame."""

    __call__ = acceleration

    def force(self, mass: Any, state: Any) -> Vector:
        """Global-frame gravity force ``m g(state.position)``, N.

        ``mass`` is a number (kg) or an object with ``.mass`` (e.g. an Inertia).

        >>> from rigidmotion.states import RigidBodyState3DoF
        >>> UniformGravity().force(2.0, RigidBodyState3DoF())
        Vector(0.0, 0.0, -19.6133)
        """
        m, _ = _mass_and_cg(mass)
        return self.acceleration(state.position) * m

    def force_body(self, mass: Any, state: Any) -> ForceMomentSystem:
        """Body-frame gravity force at the CG, for a 6-DoF force callback.

        The global force ``m g`` is rotated into body axes with the state's
        orientation, ``q.rotate_inverse(F)``, and applied at the CG: taken from
        ``mass.cg`` when ``mass`` is an Inertia, else the body origin. So it adds
        no moment about the CG.

        >>> import math
        >>> from rigidmotion.quaternion import Quaternion
        >>> from rigidmotion.states import RigidBodyState
        >>> pitched = Quaternion.from_axis_angle(Vector(0, 1, 0), math.pi / 2)  # body x points down
        >>> f = UniformGravity(Vector(0, 0, -10.0)).force_body(1.0, RigidBodyState(orientation=pitched))
        >>> tuple(round(c, 9) + 0.0 for c in f.force), f.location
        ((10.0, 0.0, 0.0), Vector(0.0, 0.0, 0.0))
        """
        m, cg = _mass_and_cg(mass)
        try:
            orientation = state.orientation
        except AttributeError:
            raise InvalidTypeError(
                f"force_body needs a state with an orientation (6-DoF), got {type(state).__name__}; "
                "use force() for a 3-DoF state"
            ) from None
        force_global = self.acceleration(state.position) * m
        return ForceMomentSystem(orientation.rotate_inverse(force_global), location=cg)


class UniformGravity(GravityModel):
    """The same acceleration everywhere (flat Earth).

    Parameters
    ----------
    acceleration : Vector
        m/s^2 in the global frame; default ``(0, 0, -9.80665)`` (z up).

    Examples
    --------
    >>> UniformGravity().acceleration(Vector(0, 0, 1000))
    Vector(0.0, 0.0, -9.80665)
    """

    __slots__ = ("_g",)

    def __init__(self, acceleration: Vector = Vector(0.0, 0.0, -STANDARD_GRAVITY)) -> None:
        self._g = as_vector(acceleration, "acceleration")

    @property
    def vector(self) -> Vector:
        """The acceleration, m/s^2."""
        return self._g

    def acceleration(self, position: Vector) -> Vector:
        return self._g

    __call__ = acceleration

    def __repr__(self) -> str:
        return f"UniformGravity({self._g!r})"


class PointMassGravity(GravityModel):
    """Inverse-square gravity of a point mass (or sphere) at the frame origin.

    ``g = -mu r / |r|^3``.

    Parameters
    ----------
    mu : float
        Gravitational parameter GM, m^3/s^2 (default: WGS-84 Earth).

    Examples
    --------
    >>> g = PointMassGravity().acceleration(Vector(WGS84_SEMI_MAJOR_AXIS, 0, 0))
    >>> round(g.x, 6)
    -9.798285
    """

    __slots__ = ("_mu",)

    def __init__(self, mu: float = WGS84_GM) -> None:
        self._mu = positive_float(mu, "mu")

    @property
    def mu(self) -> float:
        """GM, m^3/s^2."""
        return self._mu

    def acceleration(self, position: Vector) -> Vector:
        x, y, z = position
        r2 = x * x + y * y + z * z
        if r2 == 0.0:
            raise InvalidValueError("gravity of a point mass is undefined at its centre (position 0, 0, 0)")
        return _new(Vector, point_mass_acceleration(self._mu, x, y, z))

    __call__ = acceleration

    def __repr__(self) -> str:
        return f"PointMassGravity(mu={self._mu!r})"


class J2Gravity(GravityModel):
    """Gravity of an oblate planet to the J2 zonal harmonic, Earth-centred frame.

    From the potential ``U = -(mu/r) [1 - J2 (R/r)^2 (3 sin^2(lat) - 1)/2]`` with
    ``sin(lat) = z/r``, ``g = -grad U`` gives::

        g_x = -mu x / r^3 [1 + 3/2 J2 (R/r)^2 (1 - 5 z^2/r^2)]
        g_y = -mu y / r^3 [1 + 3/2 J2 (R/r)^2 (1 - 5 z^2/r^2)]
        g_z = -mu z / r^3 [1 + 3/2 J2 (R/r)^2 (3 - 5 z^2/r^2)]

    Parameters
    ----------
    mu : float
        GM, m^3/s^2 (default WGS-84).
    radius : float
        Reference (equatorial) radius R, m (default WGS-84 semi-major axis).
    j2 : float
        Unnormalized J2 (default WGS-84, 1.08262982131e-3); 0 gives inverse-square.

    Examples
    --------
    >>> g = J2Gravity().acceleration(Vector(WGS84_SEMI_MAJOR_AXIS, 0, 0))
    >>> round(g.x, 6)  # equator: stronger than the point mass by 3/2 J2
    -9.814197
    """

    __slots__ = ("_j2", "_mu", "_radius")

    def __init__(self, mu: float = WGS84_GM, radius: float = WGS84_SEMI_MAJOR_AXIS, j2: float = WGS84_J2):
        self._mu = positive_float(mu, "mu")
        self._radius = positive_float(radius, "radius")
        self._j2 = finite_float(j2, "j2")

    @property
    def mu(self) -> float:
        """GM, m^3/s^2."""
        return self._mu

    @property
    def radius(self) -> float:
        """Reference radius, m."""
        return self._radius

    @property
    def j2(self) -> float:
        """The J2 coefficient."""
        return self._j2

    def acceleration(self, position: Vector) -> Vector:
        x, y, z = position
        r2 = x * x + y * y + z * z
        if r2 == 0.0:
            raise InvalidValueError("J2 gravity is undefined at the planet's centre (position 0, 0, 0)")
        return _new(Vector, j2_acceleration(self._mu, self._radius, self._j2, x, y, z))

    __call__ = acceleration

    def __repr__(self) -> str:
        return f"J2Gravity(mu={self._mu!r}, radius={self._radius!r}, j2={self._j2!r})"
