"""Template of the generated engine modules (private): edit here, never the generated files.

:func:`rigidmotion.compiled.engine.make_engine` copies this file, followed by the batch
entry points of :mod:`rigidmotion.compiled._template_batch`, into the engine
cache folder once per (model, probes, kind, features), replacing each line marked
``# @model``, ``# @probes``, ``# @six_dof`` and ``# @features`` exactly once, so that
numba caches the whole loop on disk with the model inlined (numba cannot cache a
function that receives a jitted function as an argument). The features
(:class:`~rigidmotion.compiled._loop.Features`) are module constants tested alone in
an ``if`` (``if EVENTS:``), which numba's dead-branch pruning resolves before type
inference: the code of a part that is off is never typed nor compiled. The step control is the core's
(:mod:`rigidmotion.integrate.control`), the layout and chart the bodies'
(:mod:`rigidmotion.bodies.layout`); this file holds only the stepper (stage sums
as scalar loops) and the driver loop of one body. Numba-compiled code: arguments are untyped.
"""

from __future__ import annotations

import math

import numpy as np

from rigidmotion.bodies.kernels import angular_acceleration, chart_rate, inverse_symmetric, rotate
from rigidmotion.bodies.layout import begin_step, chart_from_physical, physical_from_chart
from rigidmotion.compiled._jit import njit
from rigidmotion.compiled._loop import (
    RunSpec,
    TableauRecord,
    borrowed,
    bracket,
    crossing,
    error_norm_into,
    grow,
    inlined,
    keep_alive,
    part,
    scratch,
)
from rigidmotion.compiled.models import no_probes as probes  # @probes
from rigidmotion.compiled.models import standard_model as model  # @model
from rigidmotion.integrate.control import (
    Status,
    StepConfig,
    accept_factor,
    brent_next,
    brent_start,
    brent_update,
    clip_step,
    dense_coefficients,
    dense_value,
    first_step,
    first_step_trial,
    next_step,
    retry_step,
)

model, probes = inlined(model), inlined(probes)  # their bodies in the loop: no call, no counts
six_dof = True  # @six_dof
ADAPTIVE, EVENTS, OUTPUT_TIMES = True, True, True  # @features
DENSE = EVENTS or OUTPUT_TIMES  # the dense output is needed by one or the other
N = 12 if six_dof else 6  # integration array
NP = 13 if six_dof else 6  # physical state
MODEL_OUTPUTS = 24
_FAULT = 22
_EPS = float(np.finfo(np.float64).eps)


@njit(inline="always")
def rhs(t, y, q0, p, k, row):
    """``k[row] = f(t, y)`` in the chart of ``q0``; returns the model's fault code (0: none).

    Inlined (into :func:`evaluate` and the stage loop only); it writes a row of ``k``
    by index rather than through a view, so the hot loop passes no array to a call.
    The physical state ``s`` and the model's outputs ``out`` are :func:`scratch` buffers
    on the stack of the function this is inlined into, zeroed on every entry to that
    function (not between the calls inside it: the model writes every entry it uses, as
    ``out`` always required); with the model inlined, the compiler keeps them in registers.
    """
    s, out = scratch(NP), scratch(MODEL_OUTPUTS)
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
        k[row, 3], k[row, 4], k[row, 5] = gfx * inv_m + out[6], gfy * inv_m + out[7], gfz * inv_m + out[8]
        k[row, 6], k[row, 7], k[row, 8] = dtx, dty, dtz
        k[row, 9], k[row, 10], k[row, 11] = dwx, dwy, dwz
    else:
        for i in range(6):
            s[i] = y[i]
        model(t, s, p, out)
        inv_m = 1.0 / out[9]
        k[row, 3], k[row, 4] = out[0] * inv_m + out[6], out[1] * inv_m + out[7]
        k[row, 5] = out[2] * inv_m + out[8]
    k[row, 0], k[row, 1], k[row, 2] = y[3], y[4], y[5]
    return out[_FAULT]


@njit
def evaluate(t, y, q0, p, k, row):
    """:func:`rhs` as a called function, for the evaluations outside the stage loop."""
    return rhs(t, y, q0, p, k, row)


@njit
def physical(y, q0, s):
    """The physical state ``s`` of the integration array ``y`` (chart centre ``q0``)."""
    if six_dof:
        physical_from_chart(y, q0, s)
    else:
        for i in range(6):
            s[i] = y[i]


@njit(inline="always")
def combine(start, h, weights, k, m, out):
    """``out = start + sum_{l<m} (h weights[l]) k[l]``, term by term (the stage sums: :func:`stage_state`)."""
    combine_rows(start, h, weights, k, m, out, N)


@njit(inline="always")
def combine_rows(start, h, weights, k, m, out, width):
    """:func:`combine` over rows of ``width`` entries: each entry gets the same operations in the
    same order whatever the width, so a row that holds several bodies' states side by side
    (the lanes of :func:`lane_block`) gives each body what :func:`combine` gives it alone.

    Each entry is ``(((start + w_0 k_0) + w_1 k_1) + ...)`` with ``w_l = h weights[l]``, rounded
    after every product and every sum, left to right (numba contracts no multiply-add without
    fastmath). The terms are added up to four per pass over the row (:func:`add_terms`), so that
    an entry is loaded and stored once per four terms instead of once per term; the operations
    and their order are those of adding one term per pass (measured on the lanes of a batch, RK4:
    half the time of the stage sums).
    """
    if m == 0:
        for j in range(width):
            out[j] = start[j]
        return
    add_terms(start, h, weights, k, 0, min(m, 4), out, width)
    for col in range(4, m, 4):
        add_terms(out, h, weights, k, col, min(m - col, 4), out, width)


@njit(inline="always")
def add_terms(src, h, weights, k, col, count, out, width):
    """``out = src + (h weights[col]) k[col] + ...``: the ``count`` (1 to 4) terms from ``col``, added
    left to right in one pass over the row (``out`` may be ``src``; see :func:`combine_rows`)."""
    w0 = h * weights[col]
    if count == 1:
        for j in range(width):
            out[j] = src[j] + w0 * k[col, j]
        return
    w1 = h * weights[col + 1]
    if count == 2:
        for j in range(width):
            out[j] = (src[j] + w0 * k[col, j]) + w1 * k[col + 1, j]
        return
    w2 = h * weights[col + 2]
    if count == 3:
        for j in range(width):
            out[j] = ((src[j] + w0 * k[col, j]) + w1 * k[col + 1, j]) + w2 * k[col + 2, j]
        return
    w3 = h * weights[col + 3]
    for j in range(width):
        out[j] = (((src[j] + w0 * k[col, j]) + w1 * k[col + 1, j]) + w2 * k[col + 2, j]) + w3 * k[col + 3, j]


@njit(inline="always")
def estimate(h, weights, k, m, out):
    """``out = sum_{l<m} (h weights[l]) k[l]`` (the error estimate; ``0 + x == x``, so this equals
    summing onto an array of zeros)."""
    for j in range(N):
        out[j] = 0.0
    for col in range(m):
        w = h * weights[col]
        for j in range(N):
            out[j] += w * k[col, j]


@njit(inline="always")
def evaluations(first, n_stages, stage):
    """Derivative evaluations an attempt counts: ``f(t, y)`` unless ``first`` (it is in ``k[0]``),
    and the other ``n_stages - 1`` unless stage 0 faulted (``stage`` the faulting stage, -1: none)."""
    return (1 - first) + (n_stages - 1 if stage != 0 else 0)


@njit(inline="always")
def solution(y, h, k, tab, ytmp, ynew, width):
    """``ynew``, the solution at the end of a step of ``h`` whose stages are in ``k``: the last
    stage's state ``ytmp`` for an FSAL method, else ``y + sum (h b) k`` (rows of ``width``)."""
    if tab.fsal:
        for j in range(width):
            ynew[j] = ytmp[j]
    else:
        combine_rows(y, h, tab.b, k, tab.stages, ynew, width)


@njit(inline="always")
def finite_end(ynew, k_last):
    """Whether the new state ``ynew`` and the last stage's derivative ``k_last`` are finite."""
    total = 0.0
    for i in range(N):
        total += ynew[i] + k_last[i]
    return math.isfinite(total)


@njit(inline="always")
def new_state(y, h, k, tab, ytmp, ynew):
    """:func:`solution` into ``ynew``; returns :func:`finite_end` of it."""
    solution(y, h, k, tab, ytmp, ynew, N)
    return finite_end(ynew, k[tab.stages - 1])


@njit(inline="always")
def stage_state(t, h, y, k, tab, i, ytmp):
    """The state ``ytmp = y + sum_{l<i} (h a[i, l]) k[l]`` and the time ``t + c[i] h`` of stage ``i``
    of a step of ``h`` (stage 0: ``y`` itself at ``t``); returns the time. Term by term, as
    :func:`combine` (one vector loop over the row per term)."""
    combine(y, h, tab.a[i], k, i, ytmp)
    return t + tab.c[i] * h


@njit(inline="always")
def end_attempt(t, h, h_try, y, k, tab, config, ytmp, ynew, err_vec, work, adaptive, first, fault,
                t_fault, stage, counts):  # fmt: skip
    """What an attempt of ``h_try`` whose stages ``first ..`` are in ``k`` comes to (``fault`` the
    model's fault code at stage ``stage``, time ``t_fault``; 0: none): ``(h, err, status, t_fail,
    retry)``, ``ynew`` the new integration array.

    ``counts``: [n_rejected, nfev, fault code] (updated); nfev counts ``f(t, y)`` unless ``first``
    and the other ``stages - 1`` unless stage 0 faulted. A rejected attempt (step control only)
    gives the core's :func:`retry_step` as ``h`` and ``retry`` True. Holds no model
    evaluation: :func:`integrate` evaluates the stages itself, so that the model is inlined
    once and its copy is not nested in several inlined functions (numba copies an inlined
    function's IR at every level of nesting, in time quadratic in its size).
    """
    counts[1] += evaluations(first, tab.stages, stage)
    if fault != 0.0:
        counts[2] = fault
        return h, math.inf, int(Status.MODEL_FAULT.value), t_fault, False
    finite = new_state(y, h_try, k, tab, ytmp, ynew)
    err = 0.0
    if ADAPTIVE and adaptive:  # a module constant first: pruned when off (see the module docstring)
        m = tab.stages
        estimate(h_try, tab.e, k, m, err_vec)
        if tab.has_low:
            estimate(h_try, tab.e_low, k, m, ytmp)
        # The core's error_norm, written into buffers (see _loop.error_norm_into and its test).
        err = error_norm_into(err_vec, y, ynew, config, work[0], work[1], ytmp, tab.has_low)
    if not finite:
        return h, err, int(Status.NON_FINITE.value), t, False
    if err <= 1.0:  # always without step control (err = 0)
        return h, err, 0, t, False
    if ADAPTIVE:
        counts[0] += 1
        h, status = retry_step(t, h_try, err, config)
        if status != Status.OK:
            return h, err, int(status.value), t, False
    return h, err, 0, t, True


@njit(inline="always")
def carried_stage(tab, dense_valid):
    """The stage whose derivative is ``f(t_new, y_new)``, the next step's ``k[0]``: the last one
    of an FSAL method, else the dense output's end stage when ``dense_valid`` (its stages were
    evaluated); -1: none (the next step evaluates ``f``). :func:`integrate` and
    :func:`lane_block` carry it alike."""
    if tab.fsal:
        return tab.stages - 1
    if dense_valid and tab.end_stage >= 0:
        return tab.end_stage
    return -1


@njit(inline="always")
def step_limit(n_acc, spec):
    """``MAX_STEPS`` once ``n_acc`` accepted steps reach ``spec.max_steps`` (checked before each
    step), else 0."""
    return int(Status.MAX_STEPS.value) if n_acc >= spec.max_steps else 0


@njit(inline="always")
def bounded_step(t, h, t_end):
    """The core's :func:`clip_step` of ``h`` at ``t_end``: ``(h_try, t_new, status)``, ``status``
    ``STALLED`` when the step does not advance ``t`` (``t + h_try == t``), else 0."""
    h_try, t_new = clip_step(t, h, t_end)
    return h_try, t_new, int(Status.STALLED.value) if t_new == t else 0


@njit(inline="always")
def start_step(t, t_end, y, q0, p, k, config, ytmp, spec, counts):
    """The signed first step: ``spec.first_step`` or the core's automatic first step."""
    direction = 1.0 if t_end > t else -1.0
    if not ADAPTIVE or spec.first_step > 0.0:  # fixed steps: the step is given (prepare checks it)
        return math.copysign(spec.first_step, direction)
    span = min(config.max_step, abs(t_end - t))
    h0 = first_step_trial(y, k[0], config, span)
    for i in range(N):
        ytmp[i] = y[i] + (h0 * direction) * k[0, i]
    evaluate(t + h0 * direction, ytmp, q0, p, k, 1)  # adaptive methods have >= 2 stages
    counts[1] += 1
    return math.copysign(first_step(y, k[0], k[1], h0, config, span), direction)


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
def dense_stages(t, h, y, q0, p, k, tab, counts):
    """The step's continuous extension: extra stages, then the coefficients ``Q`` (core).

    The extra stages call :func:`evaluate` (not the inlined model: one copy fewer to compile;
    they run only at the steps that need the dense output)."""
    ytmp = np.empty(N)
    for i in range(tab.stages, tab.total_stages):
        t_stage = stage_state(t, h, y, k, tab, i, ytmp)
        fault = evaluate(t_stage, ytmp, q0, p, k, i)
        if fault != 0.0:
            counts[2] = fault
            break
    counts[1] += tab.total_stages - tab.stages
    return dense_coefficients(tab.dense_pt, k, h)


@njit(inline="always")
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


@njit(inline="always")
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


@njit(inline="always")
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


@njit(inline="always")
def any_crossing(t_new, ynew, q0, p, s, vals, spec, g):
    """Event values at the step end into ``g[1]``; whether any event crosses zero in the step."""
    events = spec.events
    sample(t_new, ynew, q0, p, s, vals, spec.n_probes)
    g_values(events, t_new, s, vals, g[1])
    for e in range(events.shape[0]):
        if crossing(events[e, 3], g[0, e], g[1, e]):
            return True
    for e in range(events.shape[0]):
        g[0, e] = g[1, e]
    return False


@njit(inline="always")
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
            if t_e != t_new:
                y_e = dense_value(y, coef, (t_e - t_old) / (t_new - t_old))
                for j in range(N):
                    ynew[j] = y_e[j]
            return ev, n_ev, t_e, True
    for e in range(spec.events.shape[0]):
        g[0, e] = g[1, e]
    return ev, n_ev, t_new, False


@njit(inline="always")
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


@njit(inline="always")
def needs_dense(t_old, t_new, spec, pending, tab):
    """Whether the step needs its dense output whatever its events do: an output time inside, or
    events with a method whose dense output's end stage becomes the next step's first (not FSAL,
    see :func:`carried_stage`): that stage costs no evaluation more, and carrying it at every step
    of a run with events keeps the results of such runs as they were, bit for bit. Otherwise a
    step with events needs it only where an event crosses (:func:`after_step`), as the Python
    path's lazy dense output: an FSAL method's run with events that do not fire evaluates no
    extra stage (DOP853: 3 per step) and gives the same states."""
    if output_inside(t_old, t_new, spec, pending):
        return True
    return EVENTS and spec.events.shape[0] > 0 and not tab.fsal and tab.end_stage >= 0


@njit(inline="always")
def output_inside(t_old, t_new, spec, pending):
    """Whether the next output time (index ``pending``) lies in the step ``(t_old, t_new]``."""
    if OUTPUT_TIMES and pending < spec.output_times.shape[0]:
        t = spec.output_times[pending]
        return (t_old < t <= t_new) if t_new > t_old else (t_new <= t < t_old)
    return False


@njit
def after_step(t_old, t_new, h, y, ynew, q0, p, s, vals, k, tab, spec, g, hits, rows, ev, cnt,
               counts):  # fmt: skip
    """Events, output times and the record of an accepted step; returns ``(rows, ev, t_stop, status)``.

    ``cnt``: [n_rows, n_events found, next output time, end stage valid] (updated).
    """
    crossed = False
    if EVENTS:
        crossed = spec.events.shape[0] > 0 and any_crossing(t_new, ynew, q0, p, s, vals, spec, g)
    t_stop, status = t_new, 0
    cnt[3] = 0
    if DENSE and (crossed or needs_dense(t_old, t_new, spec, cnt[2], tab)):
        coef = dense_stages(t_old, h, y, q0, p, k, tab, counts)
        if counts[2] != 0.0:
            return rows, ev, t_old, int(Status.MODEL_FAULT.value)
        cnt[3] = 1
        if EVENTS and crossed:
            ev, cnt[1], t_stop, stopped = record_events(t_old, t_new, y, ynew, coef, q0, p, s, vals, spec, g,
                                                        hits, ev, cnt[1])  # fmt: skip
            status = int(Status.EVENT.value) if stopped else 0
        if OUTPUT_TIMES:
            rows, cnt[0], cnt[2] = record_outputs(t_old, t_stop, t_new, y, coef, q0, p, s, vals, spec, rows,
                                                  cnt[0], cnt[2])  # fmt: skip
    if status or ((spec.record_steps or t_new == spec.t_end) and rows[cnt[0] - 1, 0] != t_new):
        sample(t_stop, ynew, q0, p, s, vals, spec.n_probes)
        rows = push(rows, cnt[0], -1.0, t_stop, s, vals, spec.n_probes)
        cnt[0] += 1
    return rows, ev, t_stop, status


@njit(inline="always")
def start(state0, p, spec, tab, k, y, q0, s, vals, g):
    """Set up the run at ``t0``: chart, first record, event values; returns the records ``rows``."""
    if six_dof:
        chart_from_physical(state0, y, q0)
    else:
        for i in range(6):
            y[i] = state0[i]
    cap = 64 if spec.record_steps else spec.output_times.shape[0] + 2
    rows = np.empty((cap, 1 + NP + spec.n_probes))
    sample(spec.t0, y, q0, p, s, vals, spec.n_probes)
    rows = push(rows, 0, -1.0, spec.t0, s, vals, spec.n_probes)
    if EVENTS:
        g_values(spec.events, spec.t0, s, vals, g[0])
    return rows


@njit
def local_records(p, spec, config, tab):
    """Borrowed views (no reference counts, see :func:`~rigidmotion.compiled._loop.borrowed`) of
    the run's arrays, which the caller owns for the whole run: the records the loop passes
    around, and in a batch the arrays every thread shares, are never reference-counted."""
    spec = RunSpec(spec.t0, spec.t_end, spec.first_step, spec.adaptive, spec.max_steps, spec.record_steps,
                   borrowed(spec.output_times), borrowed(spec.events), spec.n_probes)  # fmt: skip
    config = StepConfig(borrowed(config.rtol), borrowed(config.atol), config.norm, config.error_order,
                        config.min_step, config.max_step, config.beta1, config.beta2, config.beta3,
                        config.safety, config.min_factor, config.max_factor, config.reject_max)  # fmt: skip
    tab = TableauRecord(borrowed(tab.a), borrowed(tab.b), borrowed(tab.c), borrowed(tab.e),
                        borrowed(tab.e_low), borrowed(tab.dense_pt), tab.stages, tab.total_stages, tab.fsal,
                        tab.has_low, tab.end_stage)  # fmt: skip
    return borrowed(p), spec, config, tab


@njit
def work_size(n_stages, n_probes, n_events):
    """Entries of the store that holds a run's work arrays (see :func:`work_arrays`)."""
    return n_stages * N + 6 * N + 4 + NP + n_probes + 3 * n_events + 3


@njit
def work_arrays(store, n_stages, n_probes, n_events):
    """The run's work arrays as borrowed views of ``store`` (which the caller keeps alive):
    ``k, y, ytmp, ynew, err_vec, work (2, N), q0, s, vals, g (2, n_events), hits, counts``."""
    base = n_stages * N
    k = part(store, 0, (n_stages, N))
    y, ytmp = part(store, base, (N,)), part(store, base + N, (N,))
    ynew, err_vec = part(store, base + 2 * N, (N,)), part(store, base + 3 * N, (N,))
    work = part(store, base + 4 * N, (2, N))
    base += 6 * N
    q0, s = part(store, base, (4,)), part(store, base + 4, (NP,))
    base += 4 + NP
    vals = part(store, base, (n_probes,))
    base += n_probes
    g, hits = part(store, base, (2, n_events)), part(store, base + 2 * n_events, (n_events,))
    counts = part(store, base + 3 * n_events, (3,))
    return k, y, ytmp, ynew, err_vec, work, q0, s, vals, g, hits, counts


@njit(inline="always")
def quiet_step(t_old, t_new, spec, pending):
    """Whether an accepted step needs nothing of :func:`after_step` (no events, no output time
    inside, no record): the common step of a run that records only its end."""
    if spec.record_steps or t_new == spec.t_end or (EVENTS and spec.events.shape[0] > 0):
        return False
    return not output_inside(t_old, t_new, spec, pending)


# LLVM's optimisation level 1 for the compile of integrate and of every function it compiles in turn
# (numba's default is 3; see _jit.llvm_options: the user's own code keeps the user's setting). Measured
# at load 3-7 (CPU s of a cold compile in a fresh process; warm time in the same process): the first
# `rigidmotion run` 61.3 -> 48.2 s with its run 11.8 -> 14.6 ms (target <= 20 ms), the fixed-step 6-DoF
# engine 14.9-15.5 -> 11.6-12.9 s at the same ns per step (1.70-1.91x the minimal loop at 3, 1.73-1.74x
# at 1), the 3-DoF one 12.1 -> 11.6 s (1.34x both). Level 0 ran 35x slower; level 2 saved 4%; loop
# vectorization off saved nothing. Level 1 changes no result: without fast-math flags LLVM keeps every
# floating-point operation as written at any level.
@njit(llvm={"OPT": 1})
def integrate(state0, p, spec, config, tab):
    """One body from ``spec.t0`` to ``spec.t_end`` or a terminal event.

    Returns ``(rows, events, info)``: ``rows`` (n, 1 + n_state + n_probes) the
    recorded samples ``t, s, probes``; ``events`` (m, 2 + n_state + n_probes) the
    events found ``index, t, s, probes``; ``info`` (``INFO_SIZE``) status, accepted
    and rejected steps, nfev, the time reached (or of the failure) and the fault code.
    """
    p, spec, config, tab = local_records(p, spec, config, tab)
    store = np.zeros(work_size(tab.total_stages, spec.n_probes, spec.events.shape[0]))
    k, y, ytmp, ynew, err_vec, work, q0, s, vals, g, hits, counts = work_arrays(
        store, tab.total_stages, spec.n_probes, spec.events.shape[0]
    )
    ev = np.empty((2, 2 + NP + spec.n_probes))
    cnt = np.zeros(4, dtype=np.int64)
    cnt[0] = 1
    rows = start(state0, p, spec, tab, k, y, q0, s, vals, g)
    t, t_end = spec.t0, spec.t_end
    status = 0
    # Without step control, f(t0, y0) is the first step's stage 0 (evaluated with first = 0: the
    # same value, count and fault report), so that the model is compiled into the stage loop only.
    f_valid = False
    if ADAPTIVE:  # the automatic first step needs f(t0, y0) before the first step
        counts[2] = evaluate(t, y, q0, p, k, 0)
        counts[1] = 1
        f_valid = True
        status = int(Status.MODEL_FAULT.value) if counts[2] != 0.0 else 0
    if status == 0:
        h = start_step(t, t_end, y, q0, p, k, config, ytmp, spec, counts)
    err1 = err2 = 1.0
    n_acc = 0
    while status == 0 and t != t_end:
        status = step_limit(n_acc, spec)
        if status:
            break
        if six_dof:
            begin_step(y, q0, k[0], f_valid)
        if ADAPTIVE and spec.adaptive:
            h = math.copysign(min(max(abs(h), config.min_step), config.max_step), h)
        first = 1 if f_valid else 0
        rejected, t_fail, err = 0, t, 0.0
        while True:  # attempts of the step from t; the stages are evaluated here (see end_attempt)
            h_try, t_new, status = bounded_step(t, h, t_end)
            if status:
                break
            fault, t_fault, stage = 0.0, t, -1
            for i in range(first, tab.stages):
                t_stage = stage_state(t, h_try, y, k, tab, i, ytmp)
                fault = rhs(t_stage, ytmp, q0, p, k, i)
                if fault != 0.0:
                    t_fault, stage = t_stage, i
                    break
            h, err, status, t_fail, retry = end_attempt(t, h, h_try, y, k, tab, config, ytmp, ynew, err_vec,
                                                        work, spec.adaptive, first, fault, t_fault, stage,
                                                        counts)  # fmt: skip
            first = 1  # f(t, y) stays in k[0] for a retry
            if not retry:
                break
            rejected += 1
        if status:
            t = t_fail
            break
        if ADAPTIVE and spec.adaptive:
            factor = accept_factor(err, err1, err2, config)
            err2, err1 = err1, err
            h = next_step(h, h_try, factor, rejected, config)
        t_stop = t_new
        cnt[3] = 0
        if not quiet_step(t, t_new, spec, cnt[2]):
            rows, ev, t_stop, status = after_step(t, t_new, h_try, y, ynew, q0, p, s, vals, k, tab, spec,
                                                  g, hits, rows, ev, cnt, counts)  # fmt: skip
            if status == int(Status.MODEL_FAULT.value):
                break
        last = carried_stage(tab, cnt[3] == 1)
        f_valid = last >= 0
        if f_valid:
            for j in range(N):
                k[0, j] = k[last, j]
        for j in range(N):
            y[j] = ynew[j]
        t = t_stop
        n_acc += 1
    info = np.array([float(status), float(n_acc), counts[0], counts[1], t, counts[2]])
    keep_alive(store)  # the borrowed views are not used after this
    return rows[: cnt[0]].copy(), ev[: cnt[1]].copy(), info
