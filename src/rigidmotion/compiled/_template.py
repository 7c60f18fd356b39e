"""Template of the generated engine modules (private): edit here, never the generated files.

:func:`rigidmotion.compiled.engine.make_engine` copies this file into the engine
cache folder once per (model, probes, kind), replacing each line marked ``# @model``,
``# @probes`` and ``# @six_dof`` exactly once, so that numba caches the whole loop
on disk with the model inlined (numba cannot cache a function that receives a
jitted function as an argument). The step control is the core's
(:mod:`rigidmotion.integrate.control`), the layout and chart the bodies'
(:mod:`rigidmotion.bodies.layout`); this file holds only the stepper (stage sums
as scalar loops) and the driver loop. Numba-compiled code: arguments are untyped.
"""

from __future__ import annotations

import math

import numpy as np
from numba import prange
from numba.typed import List

from rigidmotion.bodies.kernels import angular_acceleration, chart_rate, inverse_symmetric, rotate
from rigidmotion.bodies.layout import begin_step, chart_from_physical, physical_from_chart
from rigidmotion.compiled._jit import njit
from rigidmotion.compiled._loop import INFO_SIZE, bracket, crossing, grow, stage_sum
from rigidmotion.compiled.models import no_probes as probes  # @probes
from rigidmotion.compiled.models import standard_model as model  # @model
from rigidmotion.integrate.control import (
    Status,
    accept_factor,
    brent_next,
    brent_start,
    brent_update,
    clip_step,
    dense_coefficients,
    dense_value,
    error_norm,
    first_step,
    first_step_trial,
    next_step,
    retry_step,
)

six_dof = True  # @six_dof
N = 12 if six_dof else 6  # integration array
NP = 13 if six_dof else 6  # physical state
MODEL_OUTPUTS = 24
_FAULT = 22
_EPS = float(np.finfo(np.float64).eps)


@njit(inline="always")
def rhs(t, y, q0, p, s, out, dy):
    """``dy = f(t, y)`` in the chart of ``q0``; returns the model's fault code (0: none)."""
    if six_dof:
        physical_from_chart(y, q0, s)
        model(t, s, p, out)
        j = (out[10], out[11], out[12], out[13], out[14], out[15])
        j_dot = (out[16], out[17], out[18], out[19], out[20], out[21])
        j_inv = inverse_symmetric(out[10], out[11], out[12], out[13], out[14], out[15])
        gfx, gfy, gfz = rotate(s[6], s[7], s[8], s[9], out[0], out[1], out[2])
        wx, wy, wz = y[9], y[10], y[11]
        dwx, dwy, dwz = angular_acceleration(j, j_inv, j_dot, wx, wy, wz, out[3], out[4], out[5])
        dtx, dty, dtz = chart_rate(y[6], y[7], y[8], wx, wy, wz)
        inv_m = 1.0 / out[9]
        dy[3], dy[4], dy[5] = gfx * inv_m + out[6], gfy * inv_m + out[7], gfz * inv_m + out[8]
        dy[6], dy[7], dy[8] = dtx, dty, dtz
        dy[9], dy[10], dy[11] = dwx, dwy, dwz
    else:
        for i in range(6):
            s[i] = y[i]
        model(t, s, p, out)
        inv_m = 1.0 / out[9]
        dy[3], dy[4], dy[5] = out[0] * inv_m + out[6], out[1] * inv_m + out[7], out[2] * inv_m + out[8]
    dy[0], dy[1], dy[2] = y[3], y[4], y[5]
    return out[_FAULT]


@njit
def physical(y, q0, s):
    """The physical state ``s`` of the integration array ``y`` (chart centre ``q0``)."""
    if six_dof:
        physical_from_chart(y, q0, s)
    else:
        for i in range(6):
            s[i] = y[i]


@njit
def attempt(t, h, y, q0, p, s, out, k, a, c, first, last, ytmp):
    """Stages ``first .. last - 1`` of a step of ``h`` from ``(t, y)``; returns ``(fault, t_fault)``."""
    for i in range(first, last):
        stage_sum(y, h, a[i], k, i, ytmp)
        t_stage = t + c[i] * h
        fault = rhs(t_stage, ytmp, q0, p, s, out, k[i])
        if fault != 0.0:
            return fault, t_stage
    return 0.0, t


@njit
def try_step(t, h, y, q0, p, s, out, k, tab, config, ytmp, ynew, err_vec, adaptive):
    """One attempt of ``h``: ``(err, fault, t_fault, finite)``; ``ynew`` the new integration array."""
    fault, t_fault = attempt(t, h, y, q0, p, s, out, k, tab.a, tab.c, 1, tab.stages, ytmp)
    if fault != 0.0:
        return math.inf, fault, t_fault, True
    if tab.fsal:
        ynew[:] = ytmp
    else:
        stage_sum(y, h, tab.b, k, tab.stages, ynew)
    total = 0.0
    for i in range(N):
        total += ynew[i] + k[tab.stages - 1, i]
    if not adaptive:
        return 0.0, 0.0, t, math.isfinite(total)
    stage_sum(np.zeros(N), h, tab.e, k, tab.stages, err_vec)
    if tab.has_low:
        stage_sum(np.zeros(N), h, tab.e_low, k, tab.stages, ytmp)
        err = error_norm(err_vec, y, ynew, config, ytmp)
    else:
        err = error_norm(err_vec, y, ynew, config)
    return err, 0.0, t, math.isfinite(total)


@njit
def take_step(t, h, t_end, y, q0, p, s, out, k, tab, config, ytmp, ynew, err_vec, adaptive, counts):
    """One accepted step from ``t`` trying ``h`` first: ``(h, h_try, t_new, err, rejected, status, t_fault)``
    with ``h`` the last proposal (``h_try`` is it clipped at ``t_end``).

    ``counts``: [n_rejected, nfev, fault code] (updated). Rejected attempts retry with
    the core's :func:`retry_step`; a step that does not advance ``t`` is refused.
    """
    if adaptive:
        h = math.copysign(min(max(abs(h), config.min_step), config.max_step), h)
    rejected = 0
    while True:
        h_try, t_new = clip_step(t, h, t_end)
        if t_new == t:
            return h, h_try, t_new, 0.0, rejected, int(Status.STALLED.value), t
        err, fault, t_fault, finite = try_step(t, h_try, y, q0, p, s, out, k, tab, config, ytmp, ynew,
                                               err_vec, adaptive)  # fmt: skip
        counts[1] += tab.stages - 1
        if fault != 0.0:
            counts[2] = fault
            return h, h_try, t_new, err, rejected, int(Status.MODEL_FAULT.value), t_fault
        if not finite:
            return h, h_try, t_new, err, rejected, int(Status.NON_FINITE.value), t
        if err <= 1.0:
            return h, h_try, t_new, err, rejected, 0, t
        rejected += 1
        counts[0] += 1
        h, status = retry_step(t, h_try, err, config)
        if status != Status.OK:
            return h, h_try, t_new, err, rejected, int(status.value), t


@njit
def start_step(t, t_end, y, q0, p, s, out, k, config, ytmp, ynew, spec, counts):
    """The signed first step: ``spec.first_step`` or the core's automatic first step."""
    direction = 1.0 if t_end > t else -1.0
    if spec.first_step > 0.0:
        return math.copysign(spec.first_step, direction)
    span = min(config.max_step, abs(t_end - t))
    h0 = first_step_trial(y, k[0], config, span)
    for i in range(N):
        ytmp[i] = y[i] + (h0 * direction) * k[0, i]
    rhs(t + h0 * direction, ytmp, q0, p, s, out, ynew)
    counts[1] += 1
    return math.copysign(first_step(y, k[0], ynew, h0, config, span), direction)


@njit
def sample(t, y, q0, p, s, vals, n_probes):
    """Physical state (into ``s``) and probe values (into ``vals``) at ``(t, y)``."""
    physical(y, q0, s)
    if n_probes:
        probes(t, s, p, vals)


@njit
def push(rows, n, lead, t, s, vals, n_probes):
    """Append ``[lead?] t, s, vals`` as row ``n`` (``lead < 0``: no lead column); returns ``rows``."""
    rows = grow(rows, n)
    col = 0
    if lead >= 0.0:
        rows[n, 0] = lead
        col = 1
    rows[n, col] = t
    for i in range(NP):
        rows[n, col + 1 + i] = s[i]
    for i in range(n_probes):
        rows[n, col + 1 + NP + i] = vals[i]
    return rows


@njit
def dense_stages(t, h, y, q0, p, s, out, k, tab, counts):
    """The step's continuous extension: extra stages, then the coefficients ``Q`` (core)."""
    fault, _ = attempt(t, h, y, q0, p, s, out, k, tab.a, tab.c, tab.stages, tab.total_stages, np.empty(N))
    counts[1] += tab.total_stages - tab.stages
    if fault != 0.0:
        counts[2] = fault
    return dense_coefficients(tab.dense_pt, k, h)


@njit
def dense_sample(t, t_old, t_new, y, coef, q0, p, s, vals, n_probes):
    """Sample the step's dense output at ``t`` (physical state in ``s``)."""
    span = t_new - t_old
    theta = (t - t_old) / span if span != 0.0 else 0.0
    sample(t, dense_value(y, coef, theta), q0, p, s, vals, n_probes)


@njit
def g_values(events, t, s, vals, g):
    """``g = quantity - value`` of every event row at the sampled point."""
    for e in range(events.shape[0]):
        kind, index = events[e, 0], int(events[e, 1])
        quantity = t if kind == 0.0 else (s[index] if kind == 1.0 else vals[index])
        g[e] = quantity - events[e, 2]


@njit
def locate(e, t_old, t_new, y, coef, q0, p, s, vals, spec, g_old, g_new):
    """Time of event ``e``'s zero in the step, by the core's Brent iterates on the dense output."""
    if g_new == 0.0:
        return t_new
    lo, hi, g_lo, g_hi, xtol = bracket(t_old, t_new, g_old, g_new)
    g = np.empty(spec.events.shape[0])
    state = brent_start(lo, g_lo, hi, g_hi)
    for _ in range(200):
        state, done = brent_next(state, xtol, 4.0 * _EPS)
        if done:
            break
        t = state[2]
        if t == lo:
            value = g_lo
        elif t == hi:
            value = g_hi
        else:
            dense_sample(t, t_old, t_new, y, coef, q0, p, s, vals, spec.n_probes)
            g_values(spec.events, t, s, vals, g)
            value = g[e]
        state = brent_update(state, value)
    return state[2]


@njit
def find_events(t_old, t_new, y, coef, q0, p, s, vals, spec, g, found):
    """Located crossings of the step in time order into ``found[:, 0:2]`` (time, index); returns
    their number. ``g[0]`` holds the event values at the step start, ``g[1]`` at its end."""
    events = spec.events
    n = 0
    for e in range(events.shape[0]):
        if crossing(events[e, 3], g[0, e], g[1, e]):
            found[n, 0] = locate(e, t_old, t_new, y, coef, q0, p, s, vals, spec, g[0, e], g[1, e])
            found[n, 1] = e
            n += 1
    for i in range(1, n):  # insertion sort by distance from the step start, then index
        key0, key1 = found[i, 0], found[i, 1]
        j = i - 1
        while j >= 0 and (abs(found[j, 0] - t_old), found[j, 1]) > (abs(key0 - t_old), key1):
            found[j + 1, 0], found[j + 1, 1] = found[j, 0], found[j, 1]
            j -= 1
        found[j + 1, 0], found[j + 1, 1] = key0, key1
    return n


@njit
def any_crossing(t_new, ynew, q0, p, s, vals, spec, g):
    """Event values at the step end into ``g[1]``; whether any event crosses zero in the step."""
    events = spec.events
    sample(t_new, ynew, q0, p, s, vals, spec.n_probes)
    g_values(events, t_new, s, vals, g[1])
    for e in range(events.shape[0]):
        if crossing(events[e, 3], g[0, e], g[1, e]):
            return True
    g[0, :] = g[1, :]
    return False


@njit
def record_events(t_old, t_new, y, ynew, coef, q0, p, s, vals, spec, g, hits, ev, n_ev):
    """Count and record the step's events; returns ``(ev, n_ev, t_stop, stopped)``.

    A terminal event (its count reached) cuts the step: ``ynew`` becomes the state there.
    """
    found = np.empty((spec.events.shape[0], 2))
    n = find_events(t_old, t_new, y, coef, q0, p, s, vals, spec, g, found)
    for i in range(n):
        t_e, e = found[i, 0], int(found[i, 1])
        hits[e] += 1
        if t_e == t_new:
            sample(t_e, ynew, q0, p, s, vals, spec.n_probes)
        else:
            dense_sample(t_e, t_old, t_new, y, coef, q0, p, s, vals, spec.n_probes)
        ev = push(ev, n_ev, float(e), t_e, s, vals, spec.n_probes)
        n_ev += 1
        terminal = spec.events[e, 4]
        if terminal > 0.0 and hits[e] >= terminal:
            span = t_new - t_old
            ynew[:] = dense_value(y, coef, (t_e - t_old) / span) if t_e != t_new else ynew
            return ev, n_ev, t_e, True
    g[0, :] = g[1, :]
    return ev, n_ev, t_new, False


@njit
def record_outputs(t_old, t_stop, t_new, y, coef, q0, p, s, vals, spec, rows, n_rows, pending):
    """Record the output times in ``(t_old, t_stop]`` from the dense output; returns
    ``(rows, n_rows, pending)`` with ``pending`` the index of the next output time."""
    times = spec.output_times
    forward = t_stop > t_old
    while pending < times.shape[0]:
        t = times[pending]
        if not ((t_old < t <= t_stop) if forward else (t_stop <= t < t_old)):
            break
        dense_sample(t, t_old, t_new, y, coef, q0, p, s, vals, spec.n_probes)
        rows = push(rows, n_rows, -1.0, t, s, vals, spec.n_probes)
        n_rows += 1
        pending += 1
    return rows, n_rows, pending


@njit
def needs_dense(t_old, t_new, spec, pending):
    """Whether the step needs its dense output (events to check, or an output time inside)."""
    if spec.events.shape[0]:
        return True
    if pending < spec.output_times.shape[0]:
        t = spec.output_times[pending]
        return (t_old < t <= t_new) if t_new > t_old else (t_new <= t < t_old)
    return False


@njit
def after_step(t_old, t_new, h, y, ynew, q0, p, s, out, vals, k, tab, spec, g, hits, rows, ev, cnt,
               counts):  # fmt: skip
    """Events, output times and the record of an accepted step; returns ``(rows, ev, t_stop, status)``.

    ``cnt``: [n_rows, n_events found, next output time, end stage valid] (updated).
    """
    crossed = spec.events.shape[0] > 0 and any_crossing(t_new, ynew, q0, p, s, vals, spec, g)
    t_stop, status = t_new, 0
    cnt[3] = 0
    if crossed or needs_dense(t_old, t_new, spec, cnt[2]):
        coef = dense_stages(t_old, h, y, q0, p, s, out, k, tab, counts)
        if counts[2] != 0.0:
            return rows, ev, t_old, int(Status.MODEL_FAULT.value)
        cnt[3] = 1
        if crossed:
            ev, cnt[1], t_stop, stopped = record_events(t_old, t_new, y, ynew, coef, q0, p, s, vals, spec, g,
                                                        hits, ev, cnt[1])  # fmt: skip
            status = int(Status.EVENT.value) if stopped else 0
        rows, cnt[0], cnt[2] = record_outputs(t_old, t_stop, t_new, y, coef, q0, p, s, vals, spec, rows,
                                              cnt[0], cnt[2])  # fmt: skip
    if status or ((spec.record_steps or t_new == spec.t_end) and rows[cnt[0] - 1, 0] != t_new):
        sample(t_stop, ynew, q0, p, s, vals, spec.n_probes)
        rows = push(rows, cnt[0], -1.0, t_stop, s, vals, spec.n_probes)
        cnt[0] += 1
    return rows, ev, t_stop, status


@njit
def start(state0, p, spec, tab, k, y, q0, s, out, vals, g):
    """Set up the run at ``t0``: chart, first record, event values, ``f(t0, y0)``; returns
    ``(rows, fault)``."""
    if six_dof:
        chart_from_physical(state0, y, q0)
    else:
        for i in range(6):
            y[i] = state0[i]
    cap = 64 if spec.record_steps else spec.output_times.shape[0] + 2
    rows = np.empty((cap, 1 + NP + spec.n_probes))
    sample(spec.t0, y, q0, p, s, vals, spec.n_probes)
    rows = push(rows, 0, -1.0, spec.t0, s, vals, spec.n_probes)
    g_values(spec.events, spec.t0, s, vals, g[0])
    return rows, rhs(spec.t0, y, q0, p, s, out, k[0])


@njit
def integrate(state0, p, spec, config, tab):
    """One body from ``spec.t0`` to ``spec.t_end`` or a terminal event.

    Returns ``(rows, events, info)``: ``rows`` (n, 1 + n_state + n_probes) the
    recorded samples ``t, s, probes``; ``events`` (m, 2 + n_state + n_probes) the
    events found ``index, t, s, probes``; ``info`` (``INFO_SIZE``) status, accepted
    and rejected steps, nfev, the time reached (or of the failure) and the fault code.
    """
    k = np.zeros((tab.total_stages, N))
    y, q0, s, out = np.zeros(N), np.zeros(4), np.zeros(NP), np.zeros(MODEL_OUTPUTS)
    vals = np.zeros(spec.n_probes)
    ytmp, ynew, err_vec = np.zeros(N), np.zeros(N), np.zeros(N)
    n_events = spec.events.shape[0]
    g, hits = np.zeros((2, n_events)), np.zeros(n_events)
    ev = np.empty((2, 2 + NP + spec.n_probes))
    cnt, counts = np.zeros(4, dtype=np.int64), np.zeros(3)
    cnt[0] = 1
    rows, counts[2] = start(state0, p, spec, tab, k, y, q0, s, out, vals, g)
    counts[1] = 1
    t, t_end = spec.t0, spec.t_end
    status = int(Status.MODEL_FAULT.value) if counts[2] != 0.0 else 0
    if status == 0:
        h = start_step(t, t_end, y, q0, p, s, out, k, config, ytmp, ynew, spec, counts)
    err1 = err2 = 1.0
    n_acc = 0
    f_valid = True
    while status == 0 and t != t_end:
        if n_acc >= spec.max_steps:
            status = int(Status.MAX_STEPS.value)
            break
        if six_dof:
            begin_step(y, q0, k[0], f_valid)
        if not f_valid:
            counts[1] += 1
            counts[2] = rhs(t, y, q0, p, s, out, k[0])
            if counts[2] != 0.0:
                status = int(Status.MODEL_FAULT.value)
                break
        h, h_try, t_new, err, rejected, status, t_fail = take_step(
            t, h, t_end, y, q0, p, s, out, k, tab, config, ytmp, ynew, err_vec, spec.adaptive, counts
        )
        if status:
            t = t_fail
            break
        if spec.adaptive:
            factor = accept_factor(err, err1, err2, config)
            err2, err1 = err1, err
            h = next_step(h, h_try, factor, rejected, config)
        rows, ev, t_stop, status = after_step(t, t_new, h_try, y, ynew, q0, p, s, out, vals, k, tab, spec, g,
                                              hits, rows, ev, cnt, counts)  # fmt: skip
        if status == int(Status.MODEL_FAULT.value):
            break
        f_valid = tab.fsal or (cnt[3] == 1 and tab.end_stage >= 0)
        if f_valid:
            k[0, :] = k[tab.stages - 1 if tab.fsal else tab.end_stage, :]
        y[:] = ynew
        t = t_stop
        n_acc += 1
    info = np.array([float(status), float(n_acc), counts[0], counts[1], t, counts[2]])
    return rows[: cnt[0]].copy(), ev[: cnt[1]].copy(), info


@njit(parallel=True)
def integrate_batch(states, params, spec, config, tab):
    """:func:`integrate` for every row of ``states``/``params``, in parallel over the bodies.

    Returns typed lists of every body's ``rows`` and ``events`` and the ``(N, INFO_SIZE)`` info.
    """
    n = states.shape[0]
    rows, events = List(), List()
    for _ in range(n):
        rows.append(np.empty((0, 0)))
        events.append(np.empty((0, 0)))
    info = np.empty((n, INFO_SIZE))
    for i in prange(n):
        r, e, body_info = integrate(states[i], params[i], spec, config, tab)
        rows[i] = r
        events[i] = e
        info[i, :] = body_info
    return rows, events, info
