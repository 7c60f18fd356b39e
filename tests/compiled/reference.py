"""Python-path twins of the compiled standard model, written with the same formulas.

They drive the library's own RigidBody / RigidBody3DoF (the Python integrator), so
comparing them with the compiled engine checks the engine loop, the jitted kernels
and the model composition against the Python path.
"""

from __future__ import annotations

import math

from rigidmotion import ForceMomentSystem, Inertia, Vector
from rigidmotion.bodies.kernels import rotate_inverse
from rigidmotion.compiled.blocks import atmosphere_table
from rigidmotion.forcemodels.formulas import damping_moment, drag_force, impulse_and_thrust, lookup

G = (0.0, 0.0, -9.80665)
J6 = (0.05, 0.001, -0.002, 2.0, 0.003, 2.04)
THRUST = ([0.0, 0.1, 1.5, 2.0], [0.0, 300.0, 250.0, 0.0])


def cumulative(times: list[float], thrusts: list[float]) -> list[float]:
    out = [0.0]
    for i in range(len(times) - 1):
        out.append(out[-1] + 0.5 * (times[i + 1] - times[i]) * (thrusts[i] + thrusts[i + 1]))
    return out


class SixDoFReference:
    """Constant air, constant Cd, constant wind, damping, thrust along body +z with mass depletion."""

    def __init__(self, mass: float, propellant: float, cd: float, area: float, length: float,
                 damping: tuple[float, float, float], wind: tuple[float, float, float],
                 thrust: bool = True) -> None:  # fmt: skip
        self.mass, self.propellant, self.cd, self.area, self.length = mass, propellant, cd, area, length
        self.damping, self.wind, self.thrust = damping, wind, thrust
        self.times, self.thrusts = THRUST
        self.cumulative = cumulative(*THRUST)

    def thrust_mass(self, t: float) -> tuple[float, float]:
        if not self.thrust:
            return 0.0, self.mass
        impulse, thrust = impulse_and_thrust(self.times, self.thrusts, self.cumulative, t)
        return thrust, self.mass - self.propellant * impulse / self.cumulative[-1]

    def forces(self, t: float, s: tuple) -> ForceMomentSystem:
        rho = 1.225
        ux, uy, uz = self.wind[0] - s[3], self.wind[1] - s[4], self.wind[2] - s[5]
        bx, by, bz = rotate_inverse(s[6], s[7], s[8], s[9], ux, uy, uz)
        fx, fy, fz = drag_force(rho, bx, by, bz, self.cd * self.area)
        speed = math.sqrt(bx * bx + by * by + bz * bz)
        clp, cmq, cnr = self.damping
        moment = Vector(
            damping_moment(rho, speed, self.area, self.length, clp, s[10]),
            damping_moment(rho, speed, self.area, self.length, cmq, s[11]),
            damping_moment(rho, speed, self.area, self.length, cnr, s[12]),
        )
        return ForceMomentSystem(Vector(fx, fy, fz + self.thrust_mass(t)[0]), moment=moment)

    def inertia(self, t: float, s: tuple) -> Inertia:
        xx, xy, xz, yy, yz, zz = J6
        return Inertia(self.thrust_mass(t)[1], Vector(0, 0, 0), ((xx, xy, xz), (xy, yy, yz), (xz, yz, zz)))


class ThreeDoFReference:
    """USSA76 table, Mach-table Cd, wind profile, no thrust."""

    def __init__(self, mass: float, area: float, mach: list[float], cd: list[float],
                 wind: tuple[list[float], list[float], list[float]]) -> None:  # fmt: skip
        z, rho, a = atmosphere_table()
        self.z, self.rho, self.a = z.tolist(), rho.tolist(), a.tolist()
        self.mass, self.area, self.mach, self.cd, self.wind = mass, area, mach, cd, wind

    def forces(self, t: float, s: tuple) -> Vector:
        rho = lookup(self.z, self.rho, s[2])
        sound = lookup(self.z, self.a, s[2])
        alt, east, north = self.wind
        ux, uy, uz = lookup(alt, east, s[2]) - s[3], lookup(alt, north, s[2]) - s[4], 0.0 - s[5]
        mach = math.sqrt(ux * ux + uy * uy + uz * uz) / sound
        return Vector(*drag_force(rho, ux, uy, uz, lookup(self.mach, self.cd, mach) * self.area))
