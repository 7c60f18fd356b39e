"""The jitted twin of a body built from the library's blocks (numba code; see :mod:`.twin`).

:func:`scenario_model` and :func:`scenario_probes` interpret the parameter vector
``p`` that :func:`rigidmotion.compiled.twin.compile_plan` packs: an environment
(altitude model, atmosphere, wind), the body's gravity option, its mass model, the
composite's CG and a list of force blocks, each a record of floats. Every formula
is a plain-float function of the Python path (registered in :mod:`._jit`); this
module only dispatches on the records and sums in the Python path's order, so the
two agree to round-off (bit for bit wherever the same operations run).

Every kind it dispatches on (atmosphere, wind, gravity, mass model, CG, rail, 6-DoF, and
the kind of each force block) is read on a line of its own marked ``# @kind``, and the
loops over the blocks are marked ``# @unroll``: :mod:`rigidmotion.compiled.kinds` makes a
batch's copy of this module with those kinds fixed (each loop one copy of its body per
block), whose untaken branches numba removes before typing.
Numba-compiled code: arguments are untyped on purpose.
"""

from __future__ import annotations

import math

from ..aero import air_speed, dynamic_pressure_of, plane_angle, total_angle
from ..bodies.kernels import holding_moment, rail_acceleration, rotate, rotate_inverse
from ..environment.atmosphere import table_atmosphere_properties
from ..environment.conditions import flat_earth_altitude, spherical_earth_altitude
from ..environment.gravity import j2_acceleration, point_mass_acceleration
from ..environment.ussa76 import ussa76_properties
from ..environment.wind import profile_wind
from ..forcemodels.formulas import (
    air_data,
    arm_moment,
    axis_damping,
    drag_force,
    impulse_and_thrust,
    lookup,
    normal_force,
    parachute_drag_area,
    thrust_along_velocity,
)  # fmt: skip
from ..forcemodels.mass import about_cg, add_grain, interpolated_properties, remaining_fraction
from ..quaternion import quaternion_rotate
from ._jit import njit

__all__ = [
    "FAULT_ALTITUDE",
    "FAULT_GRAVITY",
    "FAULT_TABLE",
    "MODEL_OUTPUTS",
    "OUT_FAULT",
    "OUT_FORCE",
    "OUT_GRAVITY",
    "OUT_MASS",
    "OUT_MOMENT",
    "OUT_TENSOR",
    "OUT_TENSOR_RATE",
    "scenario_model",
    "scenario_probes",
]

#: Layout of the model's output buffer ``out`` (see :mod:`rigidmotion.compiled.twin`).
MODEL_OUTPUTS = 24
OUT_FORCE, OUT_MOMENT, OUT_GRAVITY, OUT_MASS, OUT_TENSOR, OUT_TENSOR_RATE, OUT_FAULT = 0, 3, 6, 9, 10, 16, 22
#: Fault codes in ``out[OUT_FAULT]``: outside an atmosphere or wind table under
#: ``outside="raise"`` (values held at the end); a non-finite altitude; gravity of a
#: point mass or J2 at the centre. The Python path raises in each case.
FAULT_TABLE, FAULT_ALTITUDE, FAULT_GRAVITY = 1.0, 2.0, 3.0

# Header of p (float-encoded integers for kinds and offsets).
H_ALT_KIND, H_ALT = 0, 1  # 0 flat (elevation), 1 spherical (radius)
H_ATM_KIND, H_ATM_RAISE, H_ATM_LO, H_ATM_HI = 2, 3, 4, 5  # 0 constant, 1 USSA76, 2 table
H_ATM_VALUES, H_ATM_GAS, H_ATM_TABLE = 6, 11, 13  # (T, p, rho, a, mu); (R, gamma); table offset
H_WIND_KIND, H_WIND, H_WIND_RAISE, H_WIND_TABLE = 14, 15, 18, 19  # 0 constant (3), 1 profile
H_G_KIND, H_G = 20, 21  # 0 constant (3), 1 point mass (mu), 2 J2 (mu, R, J2)
H_M_KIND, H_M_DATA = 24, 25  # 0 constant, 1 burning, 2 interpolated; offset of the data
H_CG_KIND, H_CG = 26, 27  # 0 constant (3), 1 the body's mass model
H_CONDITIONS, H_NBLOCKS, H_BLOCKS, H_NPROBES, H_PROBES = 30, 31, 32, 33, 34
H_RAIL = 35  # offset of the rail record (direction 3, origin 3, friction), 0: no rail
HEADER = 36

# Force block kinds (first float of a block record).
CONSTANT_FORCE, CONSTANT_MOMENT, DRAG, NORMAL_FORCE, DAMPING, THRUST = 1.0, 2.0, 3.0, 4.0, 5.0, 6.0
PARACHUTE = 7.0
# Probe codes (first float of a probe record).
PROBE_CODES = {"altitude": 0.0, "airspeed": 1.0, "mach": 2.0, "dynamic_pressure": 3.0, "density": 4.0,
               "total_angle_of_attack": 5.0, "angle_of_attack": 6.0, "sideslip": 7.0, "mass": 8.0,
               "thrust": 9.0, "radial_velocity": 10.0, "height": 11.0, "vertical_velocity": 12.0}  # fmt: skip


@njit
def _altitude(kind, value, x, y, z):
    if kind == 0.0:
        return flat_earth_altitude(z, value)
    return spherical_earth_altitude(x, y, z, value)


@njit
def _atmosphere(p, h):
    """``(rho, a, fault)`` at altitude ``h`` with the atmosphere's range policy."""
    fault = 0.0
    lo, hi = p[H_ATM_LO], p[H_ATM_HI]
    if not lo <= h <= hi:
        if not math.isfinite(h):
            return math.nan, math.nan, FAULT_ALTITUDE
        if p[H_ATM_RAISE] != 0.0:
            fault = FAULT_TABLE
        h = min(max(h, lo), hi)
    kind = p[H_ATM_KIND]  # @kind
    if kind == 0.0:
        return p[H_ATM_VALUES + 2], p[H_ATM_VALUES + 3], fault
    if kind == 1.0:
        values = ussa76_properties(h)
        return values[2], values[3], fault
    o = int(p[H_ATM_TABLE])
    n, nr, na, nm = int(p[o]), int(p[o + 1]), int(p[o + 2]), int(p[o + 3])
    k = o + 4
    keys, t, logp = p[k : k + n], p[k + n : k + 2 * n], p[k + 2 * n : k + 3 * n]
    k += 3 * n
    logr, a, mu = p[k : k + nr], p[k + nr : k + nr + na], p[k + nr + na : k + nr + na + nm]
    values = table_atmosphere_properties(keys, t, logp, logr, a, mu, p[H_ATM_GAS], p[H_ATM_GAS + 1], h)
    return values[2], values[3], fault


@njit
def _wind(p, h):
    """``(wx, wy, wz, fault)`` at altitude ``h``."""
    kind = p[H_WIND_KIND]  # @kind
    if kind == 0.0:
        return p[H_WIND], p[H_WIND + 1], p[H_WIND + 2], 0.0
    o = int(p[H_WIND_TABLE])
    n = int(p[o])
    keys = p[o + 1 : o + 1 + n]
    fault = FAULT_TABLE if p[H_WIND_RAISE] != 0.0 and not keys[0] <= h <= keys[n - 1] else 0.0
    wx, wy, wz = profile_wind(keys, p[o + 1 + n : o + 1 + 2 * n], p[o + 1 + 2 * n : o + 1 + 3 * n],
                              p[o + 1 + 3 * n : o + 1 + 4 * n], h)  # fmt: skip
    return wx, wy, wz, fault


@njit
def _conditions(p, s):
    """``(rho, a, wx, wy, wz, fault)``: the Environment's local conditions the blocks read."""
    h = _altitude(p[H_ALT_KIND], p[H_ALT], s[0], s[1], s[2])
    rho, a, fault = _atmosphere(p, h)
    wx, wy, wz, wind_fault = _wind(p, h)
    return rho, a, wx, wy, wz, max(fault, wind_fault)


@njit
def _gravity(p, x, y, z):
    kind = p[H_G_KIND]  # @kind
    if kind == 0.0:
        return p[H_G], p[H_G + 1], p[H_G + 2], 0.0
    fault = FAULT_GRAVITY if x == 0.0 and y == 0.0 and z == 0.0 else 0.0
    if kind == 1.0:
        gx, gy, gz = point_mass_acceleration(p[H_G], x, y, z)
    else:
        gx, gy, gz = j2_acceleration(p[H_G], p[H_G + 1], p[H_G + 2], x, y, z)
    return gx, gy, gz, fault


@njit
def _curve(p, o):
    """``(times, thrusts, cumulative, end)`` of the curve record ``n, t, T, I`` at ``o``."""
    n = int(p[o])
    return p[o + 1 : o + 1 + n], p[o + 1 + n : o + 1 + 2 * n], p[o + 1 + 2 * n : o + 1 + 3 * n], o + 1 + 3 * n


@njit
def _ten(p, o):
    return (p[o], p[o + 1], p[o + 2], p[o + 3], p[o + 4], p[o + 5], p[o + 6], p[o + 7], p[o + 8], p[o + 9])


@njit
def _burning(p, o, t, shortcut):
    """Mass properties of a BurningMassModel record (``shortcut``: the body's constant pairs)."""
    acc = (p[o], p[o + 1], p[o + 2], p[o + 3], p[o + 4], p[o + 5], p[o + 6], p[o + 7], p[o + 8], p[o + 9],
           p[o + 10], p[o + 11], p[o + 12], p[o + 13], p[o + 14], p[o + 15], p[o + 16], p[o + 17],
           p[o + 18], p[o + 19])  # fmt: skip
    grains = int(p[o + 20])
    full_at, dry_at = o + 21, o + 31
    k = o + 41
    full = empty = steady = True
    for _ in range(grains):
        ignition = p[k]
        times, thrusts, cumulative, end = _curve(p, k + 1)
        f, g = remaining_fraction(times, thrusts, cumulative, t - ignition)
        acc = add_grain(acc, f, g, _ten(p, end))
        steady = steady and g == 0.0
        full = full and f == 1.0
        empty = empty and f == 0.0
        k = end + 10
    props = about_cg(acc)
    if shortcut and steady and (full or empty):
        return _ten(p, full_at if full else dry_at), (0.0, 0.0, 0.0, 0.0, 0.0, 0.0), props[1]
    m, cg, j, _, _, j_dot = props
    return (m, cg[0], cg[1], cg[2], j[0], j[1], j[2], j[3], j[4], j[5]), j_dot, cg


@njit
def _interpolated(p, o, t, shortcut):
    times, thrusts, cumulative, _ = _curve(p, o + 41)
    impulse, thrust = impulse_and_thrust(times, thrusts, cumulative, t - p[o + 40])
    total = cumulative[cumulative.shape[0] - 1]
    burnt, rate = impulse / total, thrust / total  # ThrustCurve.burnt_fraction_and_rate
    m, cg, j, _, _, j_dot = interpolated_properties(_ten(p, o), _ten(p, o + 10), burnt, rate)
    if shortcut and rate == 0.0 and (burnt == 0.0 or burnt == 1.0):
        return _ten(p, o + 20 if burnt == 0.0 else o + 30), (0.0, 0.0, 0.0, 0.0, 0.0, 0.0), cg
    return (m, cg[0], cg[1], cg[2], j[0], j[1], j[2], j[3], j[4], j[5]), j_dot, cg


@njit
def _mass(p, t, shortcut):
    """``((m, cg, J), J', model cg)``: the body's mass properties and the mass model's own CG."""
    kind = p[H_M_KIND]  # @kind
    o = int(p[H_M_DATA])
    if kind == 1.0:
        return _burning(p, o, t, shortcut)
    if kind == 2.0:
        return _interpolated(p, o, t, shortcut)
    return _ten(p, o), (0.0, 0.0, 0.0, 0.0, 0.0, 0.0), (p[o + 1], p[o + 2], p[o + 3])


@njit
def _coefficient(p, o, mach):
    """A MachCoefficient record ``kind, constant, n, keys, values`` at ``o``."""
    if p[o] == 0.0:
        return p[o + 1]
    n = int(p[o + 2])
    return lookup(p[o + 3 : o + 3 + n], p[o + 3 + n : o + 3 + 2 * n], mach)


@njit
def _thrust(p, o, t):
    times, thrusts, cumulative, _ = _curve(p, o + 9)
    return impulse_and_thrust(times, thrusts, cumulative, t - p[o + 8])[1]


@njit
def _chute_area(p, o, t):
    """Parachute.drag_area of the record ``kind, located, l (3), Cd S, deploy, inflation, exponent``."""
    return parachute_drag_area(p[o + 5], t - p[o + 6], p[o + 7], p[o + 8])


@njit
def _rail(p, s, inv_m, ax, ay, az):
    """LaunchRail.acceleration of the free acceleration ``a`` (record at ``p[H_RAIL]``)."""
    o = int(p[H_RAIL])
    ux, uy, uz = p[o], p[o + 1], p[o + 2]
    speed = s[3] * ux + s[4] * uy + s[5] * uz
    travel = (s[0] - p[o + 3]) * ux + (s[1] - p[o + 4]) * uy + (s[2] - p[o + 5]) * uz
    return rail_acceleration(ax, ay, az, ux, uy, uz, speed, travel, p[o + 6])


@njit
def _constant_block(p, o, s, kind):
    """``(fx, fy, fz, mx, my, mz)`` of a ConstantForce or ConstantMoment record (body axes)."""
    vx, vy, vz = p[o + 6], p[o + 7], p[o + 8]
    if p[o + 5] == 1.0:  # global frame
        vx, vy, vz = rotate_inverse(s[6], s[7], s[8], s[9], vx, vy, vz)
    if kind == CONSTANT_FORCE:
        return vx, vy, vz, 0.0, 0.0, 0.0
    return 0.0, 0.0, 0.0, vx, vy, vz


@njit
def _drag_block(p, o, air):
    ux, uy, uz, _, rho, mach = air
    return drag_force(rho, ux, uy, uz, _coefficient(p, o + 9, mach) * p[o + 5])


@njit
def _parachute_block(p, o, t, air):
    ux, uy, uz, _, rho, _ = air
    return drag_force(rho, ux, uy, uz, _chute_area(p, o, t))


@njit
def _normal_block(p, o, air):
    ux, uy, uz, _, rho, mach = air
    cn_area = _coefficient(p, o + 9, mach) * p[o + 5]
    return normal_force(rho, ux, uy, uz, p[o + 6], p[o + 7], p[o + 8], cn_area)


@njit
def _damping_block(p, o, s, air):
    speed, rho = air[3], air[4]
    mx = my = mz = 0.0
    for a in range(3):
        k = o + 6 + 5 * a
        dx, dy, dz = axis_damping(rho, speed, p[o + 5], p[k + 3], p[k + 4], p[k], p[k + 1], p[k + 2],
                                  s[10], s[11], s[12])  # fmt: skip
        mx += dx
        my += dy
        mz += dz
    return mx, my, mz


@njit
def _thrust_block(p, o, t):
    thrust = _thrust(p, o, t)
    return thrust * p[o + 5], thrust * p[o + 6], thrust * p[o + 7]


@njit
def _global_thrust(p, o, t, s):
    return thrust_along_velocity(_thrust(p, o, t), s[3], s[4], s[5], p[o + 5], p[o + 6], p[o + 7])


@njit
def scenario_model(t, s, p, out):
    """The model contract of :mod:`rigidmotion.compiled.twin` (6-DoF when ``s`` has 13 values)."""
    # The kinds: each line marked "@kind" is replaced by its value, and each loop marked "@unroll"
    # by one copy of its body per block, in a model specialised to one set of kinds
    # (rigidmotion.compiled.kinds), whose tests numba then resolves before typing.
    six = s.shape[0] == 13  # @kind
    conditions = p[H_CONDITIONS] != 0.0  # @kind
    cg_kind = p[H_CG_KIND]  # @kind
    rail = p[H_RAIL] != 0.0  # @kind
    fault = 0.0
    air = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    if conditions:
        rho, sound, wx, wy, wz, fault = _conditions(p, s)
        ux, uy, uz = wx - s[3], wy - s[4], wz - s[5]
        if six:
            ux, uy, uz = rotate_inverse(s[6], s[7], s[8], s[9], ux, uy, uz)
        air = air_data(ux, uy, uz, rho, sound)
    body, j_dot, model_cg = _mass(p, t, six)
    gx, gy, gz, g_fault = _gravity(p, s[0], s[1], s[2])
    fx = fy = fz = mx = my = mz = 0.0
    index = int(p[H_BLOCKS])
    if six:
        if cg_kind == 0.0:
            cx, cy, cz = p[H_CG], p[H_CG + 1], p[H_CG + 2]
        else:
            cx, cy, cz = model_cg
        for b in range(int(p[H_NBLOCKS])):  # @unroll
            o = int(p[index + b])
            kind = p[int(p[int(p[H_BLOCKS]) + b])]  # @kind
            # Body terms of the block: force, its point of application (located, l) and moment.
            bx = by = bz = ax = ay = az = 0.0
            if kind == CONSTANT_FORCE or kind == CONSTANT_MOMENT:  # noqa: SIM109 - numba prunes ==, not in
                bx, by, bz, ax, ay, az = _constant_block(p, o, s, kind)
            elif kind == DRAG:
                bx, by, bz = _drag_block(p, o, air)
            elif kind == PARACHUTE:
                bx, by, bz = _parachute_block(p, o, t, air)
            elif kind == NORMAL_FORCE:
                bx, by, bz = _normal_block(p, o, air)
            elif kind == DAMPING:
                ax, ay, az = _damping_block(p, o, s, air)
            else:
                bx, by, bz = _thrust_block(p, o, t)
            located, lx, ly, lz = p[o + 1], p[o + 2], p[o + 3], p[o + 4]
            fx += bx
            fy += by
            fz += bz
            if located != 0.0:  # CompositeForces.body_sum
                ax2, ay2, az2 = arm_moment(lx - cx, ly - cy, lz - cz, bx, by, bz)
                ax += ax2
                ay += ay2
                az += az2
            mx += ax
            my += ay
            mz += az
        rx, ry, rz = cx - body[1], cy - body[2], cz - body[3]  # SixDoFEquations: location - cg
        if rx != 0.0 or ry != 0.0 or rz != 0.0:
            ax, ay, az = arm_moment(rx, ry, rz, fx, fy, fz)
            mx += ax
            my += ay
            mz += az
    else:
        for b in range(int(p[H_NBLOCKS])):  # @unroll
            o = int(p[index + b])
            kind = p[int(p[int(p[H_BLOCKS]) + b])]  # @kind
            if kind == CONSTANT_FORCE:  # global force on a point mass
                bx, by, bz = p[o + 6], p[o + 7], p[o + 8]
            elif kind == DRAG:
                bx, by, bz = _drag_block(p, o, air)
            elif kind == PARACHUTE:
                bx, by, bz = _parachute_block(p, o, t, air)
            else:
                bx, by, bz = _global_thrust(p, o, t, s)
            fx += bx
            fy += by
            fz += bz
    if rail:  # the equations' constraint: the guided acceleration, the holding moment
        inv_m = 1.0 / body[0]
        if six:
            fx, fy, fz = rotate(s[6], s[7], s[8], s[9], fx, fy, fz)
        gx, gy, gz = _rail(p, s, inv_m, fx * inv_m + gx, fy * inv_m + gy, fz * inv_m + gz)
        fx = fy = fz = mx = my = mz = 0.0
        if six:  # the rail's reaction moment: SixDoFEquations' dw/dt = 0
            j = (body[4], body[5], body[6], body[7], body[8], body[9])
            mx, my, mz = holding_moment(j, j_dot, s[10], s[11], s[12])
    out[0], out[1], out[2] = fx, fy, fz
    out[3], out[4], out[5] = mx, my, mz
    out[6], out[7], out[8] = gx, gy, gz
    out[9] = body[0]
    for i in range(6):
        out[10 + i] = body[4 + i]
        out[16 + i] = j_dot[i]
    out[22] = max(fault, g_fault)
    out[23] = 0.0


@njit
def _probe(p, o, t, s, rho, sound, wx, wy, wz):
    code = p[o]
    vx, vy, vz = s[3], s[4], s[5]
    if code == 0.0:
        return _altitude(p[o + 1], p[o + 2], s[0], s[1], s[2])
    if code <= 3.0:
        speed = air_speed(vx, vy, vz, wx, wy, wz)
        return speed if code == 1.0 else speed / sound if code == 2.0 else dynamic_pressure_of(rho, speed)
    if code == 4.0:
        return rho
    if code <= 7.0:  # aero.air_velocity_body: q.conjugate().rotate(wind - v)
        ux, uy, uz = quaternion_rotate(s[6], -s[7], -s[8], -s[9], wx - vx, wy - vy, wz - vz)
        uf = p[o + 1] * ux + p[o + 2] * uy + p[o + 3] * uz
        if code == 5.0:
            return total_angle(ux, uy, uz, p[o + 1], p[o + 2], p[o + 3])
        k = o + 4 if code == 6.0 else o + 7
        return plane_angle(uf, p[k] * ux + p[k + 1] * uy + p[k + 2] * uz)
    if code == 8.0:
        return p[o + 2] if p[o + 1] == 0.0 else _mass(p, t, False)[0][0]
    if code == 9.0:
        total = 0.0
        for i in range(int(p[o + 1])):
            total += _thrust(p, int(p[o + 2 + i]), t)
        return total
    if code == 10.0:
        return s[0] * vx + s[1] * vy + s[2] * vz
    k = 0 if code == 11.0 else 3
    return s[k] * p[o + 1] + s[k + 1] * p[o + 2] + s[k + 2] * p[o + 3]


@njit
def scenario_probes(t, s, p, values):
    """Fill ``values[i]`` with probe ``i`` (NaN where the Python path would raise)."""
    rho, sound, wx, wy, wz, fault = _conditions(p, s)
    index = int(p[H_PROBES])
    for i in range(int(p[H_NPROBES])):
        o = int(p[index + i])
        value = _probe(p, o, t, s, rho, sound, wx, wy, wz)
        needs_air = 1.0 <= p[o] <= 7.0
        values[i] = math.nan if fault != 0.0 and needs_air else value
