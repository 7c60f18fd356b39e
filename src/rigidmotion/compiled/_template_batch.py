"""Second part of the engine template (private): the batch entry points. Edit here, never the
generated files.

:func:`rigidmotion.compiled.engine.engine_source` appends what follows the ``# @batch`` line
below to :mod:`rigidmotion.compiled._template`, so that the generated engine module holds the
single-body loop and its batches (numba caches one module with the model inlined); the lines
above it, this docstring and the imports of names from the first part, are for readers and
linters only and are not in the engine. The batches run the single-body loop's own functions:
:func:`integrate` for every body (:func:`integrate_batch`), or its stage sum, right-hand side,
loop control and step end for blocks of bodies in lockstep (:func:`integrate_lanes`).
Numba-compiled code: arguments are untyped.
"""

from __future__ import annotations

import numpy as np

from rigidmotion.bodies.layout import begin_step
from rigidmotion.compiled._jit import njit
from rigidmotion.compiled._loop import borrowed, keep_alive, part
from rigidmotion.compiled._template import (
    NP,
    N,
    after_step,
    bounded_step,
    carried_stage,
    combine_rows,
    evaluate,
    evaluations,
    finite_end,
    integrate,
    local_records,
    quiet_step,
    rhs,
    six_dof,
    solution,
    start,
    start_step,
    step_limit,
)
from rigidmotion.integrate.control import Status

# isort: split
# @batch
from numba import prange
from numba.typed import List

from rigidmotion.compiled._loop import INFO_SIZE


@njit
def _stacked(parts, width):
    """``parts`` (a typed list of (n_i, width) arrays) stacked into one (sum n_i, width) array, and the
    start row of every part (``starts[i]:starts[i + 1]``); one serial copy."""
    starts = np.zeros(len(parts) + 1, dtype=np.int64)
    for i in range(len(parts)):
        starts[i + 1] = starts[i] + parts[i].shape[0]
    flat = np.empty((starts[-1], width))
    for i in range(len(parts)):
        part_i = parts[i]
        for r in range(part_i.shape[0]):
            for c in range(width):
                flat[starts[i] + r, c] = part_i[r, c]
    return flat, starts


@njit
def batch_results(n):
    """The per-body results a batch fills in: typed lists of ``n`` rows and events arrays (set by
    each body's thread) and the ``(n, INFO_SIZE)`` info."""
    rows, events = List(), List()
    for _ in range(n):
        rows.append(np.empty((0, 0)))
        events.append(np.empty((0, 0)))
    return rows, events, np.empty((n, INFO_SIZE))


@njit
def stacked_results(rows, events, info, spec):
    """A batch's return value from :func:`batch_results` once filled (see :func:`integrate_batch`)."""
    flat_rows, row_starts = _stacked(rows, 1 + NP + spec.n_probes)
    flat_events, event_starts = _stacked(events, 2 + NP + spec.n_probes)
    return flat_rows, row_starts, flat_events, event_starts, info


@njit(parallel=True)
def integrate_batch(states, params, spec, config, tab):
    """:func:`integrate` for every row of ``states``/``params``, in parallel over the bodies.

    Returns ``(rows, row_starts, events, event_starts, info)``: every body's recorded rows
    stacked into one array, body ``i``'s being ``rows[row_starts[i]:row_starts[i + 1]]``
    (``events`` likewise), and the ``(N, INFO_SIZE)`` info: a few arrays to return, where a
    typed list of 2 N arrays cost more to read in Python than the integration (measured:
    0.24 s to list 10,000 rows, and as much again to make the results).
    """
    n = states.shape[0]
    rows, events, info = batch_results(n)
    for i in prange(n):
        r, e, body_info = integrate(states[i], params[i], spec, config, tab)
        rows[i] = r
        events[i] = e
        for j in range(INFO_SIZE):
            info[i, j] = body_info[j]
    return stacked_results(rows, events, info, spec)


# -- lanes: a block of bodies in lockstep (fixed-step batches) --------------------------------
#
# One body's step is a chain of dependent operations (each stage needs the one before), and
# its stage sums are short loops over one body's N components. The bodies of a fixed-step
# batch share their steps (the same t0, dt and t_end), so a thread can advance a block of
# them in lockstep (:func:`lane_block`), the layout of :mod:`rigidmotion.compiled.blocked`:
# the block's states and stages are stored component-major with the body (lane) innermost,
# ``y[j * m + lane]``, so that each stage sum is one :func:`combine_rows` over the whole
# block (one vector loop), and the model is evaluated for each lane in turn, the lanes'
# independent chains interleaved in one loop. Every body's work is the single-body loop's
# own code: :func:`combine_rows` (the one stage sum), :func:`rhs` (on strided views of its
# lane), :func:`finite_end`, ``begin_step``, and for records, output times and events
# :func:`after_step` on a copy of its rows in the single-body layout; each entry gets the
# float operations it gets alone, so the results are bit-identical. This is the one lane
# loop; an adaptive run (a step size per body) takes :func:`integrate_batch`.


@njit(inline="always")
def lane_work(store, m, n_stages, n_probes, n_events):
    """The work arrays of ``m`` lanes as borrowed views of ``store``: the block's states
    ``yb, ytb, ynb (N, m)`` and stages ``kb (stages, N, m)`` (lane innermost; ``yb[:, lane]``
    is a lane's state, a strided view made without the division that slicing a flat row by
    ``m`` would need), and one row per lane in the single-body layout, ``k (m, n_stages, N),
    y, ynew (m, N), q0 (m, 4), s (m, NP), vals (m, n_probes), g (m, 2, n_events),
    hits (m, n_events), counts (m, 3)``."""
    w = N * m
    yb, ytb, ynb = part(store, 0, (N, m)), part(store, w, (N, m)), part(store, 2 * w, (N, m))
    kb = part(store, 3 * w, (n_stages, N, m))
    base = 3 * w + n_stages * w
    k = part(store, base, (m, n_stages, N))
    base += n_stages * w
    y, ynew = part(store, base, (m, N)), part(store, base + w, (m, N))
    base += 2 * w
    q0, s = part(store, base, (m, 4)), part(store, base + 4 * m, (m, NP))
    base += m * (4 + NP)
    vals, g = part(store, base, (m, n_probes)), part(store, base + m * n_probes, (m, 2, n_events))
    base += m * (n_probes + 2 * n_events)
    hits, counts = part(store, base, (m, n_events)), part(store, base + m * n_events, (m, 3))
    return yb, ytb, ynb, kb, k, y, ynew, q0, s, vals, g, hits, counts


@njit(inline="always")
def lane_size(m, n_stages, n_probes, n_events):
    """Entries of the store of :func:`lane_work`."""
    return 3 * N * m + 2 * n_stages * N * m + 2 * N * m + m * (4 + NP + n_probes + 3 * n_events + 3)


@njit(inline="always")
def to_lane(yb, kb, lane, y, k, rows):
    """Copy lane ``lane`` of the block's ``yb`` and stage rows ``0 .. rows - 1`` of ``kb`` into the
    single-body layout ``y``, ``k``."""
    for j in range(N):
        y[j] = yb[j, lane]
    for r in range(rows):
        for j in range(N):
            k[r, j] = kb[r, j, lane]


@njit
def lane_block(states, params, lo, hi, spec, config, tab, rows, events, info):
    """Bodies ``lo .. hi - 1`` of a fixed-step batch in lockstep (see above): each one's rows
    into ``rows[i]``, events into ``events[i]`` and info into ``info[i]``, as :func:`integrate`
    returns them for it alone. A body that stops (a fault, a non-finite state, a terminal
    event) leaves the block; the others go on."""
    _, spec, config, tab = local_records(params[lo], spec, config, tab)
    states, params = borrowed(states), borrowed(params)
    m, n_stages, n_probes, n_events = hi - lo, tab.total_stages, spec.n_probes, spec.events.shape[0]
    store = np.zeros(lane_size(m, n_stages, n_probes, n_events))
    yb, ytb, ynb, kb, k, y, ynew, q0, s, vals, g, hits, counts = lane_work(store, m, n_stages, n_probes,
                                                                          n_events)  # fmt: skip
    w = N * m  # the block's rows: yb, ytb, ynb and kb as flat rows, for the stage sums
    yf, ytf, ynf = part(store, 0, (w,)), part(store, w, (w,)), part(store, 2 * w, (w,))
    kr = part(store, 3 * w, (n_stages, w))
    cnt = np.zeros((m, 4), dtype=np.int64)  # each lane's cnt of integrate()
    lanes = np.zeros((m, 3), dtype=np.int64)  # each lane's status, accepted steps, f(t, y) in k[0]
    times = np.empty(m)  # the time each body reached (or of its failure)
    t, t_end = spec.t0, spec.t_end
    h = 0.0
    running = 0
    for lane in range(m):
        body = lo + lane
        events[body] = np.empty((2, 2 + NP + n_probes))
        rows[body] = start(states[body], params[body], spec, tab, k[lane], y[lane], q0[lane], s[lane],
                           vals[lane], g[lane])  # fmt: skip
        counts[lane, 2] = evaluate(t, y[lane], q0[lane], params[body], k[lane], 0)  # f(t0, y0), step 1's k[0]
        for j in range(N):
            yb[j, lane], kb[0, j, lane] = y[lane, j], k[lane, 0, j]
        cnt[lane, 0], counts[lane, 1], times[lane], lanes[lane, 2] = 1, 1, t, 1
        lanes[lane, 0] = int(Status.MODEL_FAULT.value) if counts[lane, 2] != 0.0 else 0
        if lanes[lane, 0] == 0:
            running += 1
            h = start_step(t, t_end, y[lane], q0[lane], params[body], k[lane], config, ynew[lane], spec,
                           counts[lane])  # the fixed step, the same for every lane
    n_acc = 0
    while running > 0 and t != t_end:
        status = step_limit(n_acc, spec)  # integrate's loop control, for every lane at once
        if status:
            stop_lanes(lanes, times, status, t)
            break
        if six_dof:
            for lane in range(m):
                if lanes[lane, 0] == 0:
                    begin_step(yb[:, lane], q0[lane], kb[0, :, lane], lanes[lane, 2] == 1)
        h_try, t_new, status = bounded_step(t, h, t_end)
        if status:
            stop_lanes(lanes, times, status, t)
            break
        for i in range(tab.stages):  # each stage for every lane before the next
            # The block's stage sums: one vector loop. Stage 0's state is y itself (a sum of no
            # terms, a copy), so it is evaluated at yb: the same values.
            if i > 0:
                combine_rows(yf, h_try, tab.a[i], kr, i, ytf, w)
            at = ytb if i > 0 else yb
            t_stage = t + tab.c[i] * h_try
            for lane in range(m):
                if lanes[lane, 0] != 0 or i < lanes[lane, 2]:
                    continue
                fault = rhs(t_stage, at[:, lane], q0[lane], params[lo + lane], kb[:, :, lane], i)
                if fault != 0.0:
                    lanes[lane, 0], times[lane] = int(Status.MODEL_FAULT.value), t_stage
                    counts[lane, 2] = fault
                    counts[lane, 1] += evaluations(lanes[lane, 2], tab.stages, i)
        solution(yf, h_try, kr, tab, ytf, ynf, w)
        for lane in range(m):
            if lanes[lane, 0] != 0:
                continue
            counts[lane, 1] += evaluations(lanes[lane, 2], tab.stages, -1)
            if not finite_end(ynb[:, lane], kb[tab.stages - 1, :, lane]):
                lanes[lane, 0], times[lane] = int(Status.NON_FINITE.value), t
                continue
            t_stop = t_new
            cnt[lane, 3] = 0
            if not quiet_step(t, t_new, spec, cnt[lane, 2]):
                body = lo + lane
                to_lane(yb, kb, lane, y[lane], k[lane], tab.stages)
                to_lane(ynb, kb, lane, ynew[lane], k[lane], 0)
                rows[body], events[body], t_stop, status = after_step(
                    t, t_new, h_try, y[lane], ynew[lane], q0[lane], params[body], s[lane], vals[lane],
                    k[lane], tab, spec, g[lane], hits[lane], rows[body], events[body], cnt[lane],
                    counts[lane],
                )  # fmt: skip
                lanes[lane, 0] = status  # 0, an event that stops the body, or a fault
                if status == int(Status.MODEL_FAULT.value):
                    continue
            last = carried_stage(tab, cnt[lane, 3] == 1)
            lanes[lane, 2] = 1 if last >= 0 else 0
            if last >= 0 and cnt[lane, 3] == 1:  # after_step's copy in k holds the step's stages
                for j in range(N):
                    kb[0, j, lane] = k[lane, last, j]
            elif last >= 0:
                for j in range(N):
                    kb[0, j, lane] = kb[last, j, lane]
            times[lane] = t_stop
            lanes[lane, 1] += 1
        # The new states become the states of the next step: the two buffers swap roles (no copy;
        # the stopped lanes' entries are not used again).
        yb, ynb, yf, ynf = ynb, yb, ynf, yf
        t = t_new
        n_acc += 1
        running = 0
        for lane in range(m):
            if lanes[lane, 0] == 0:
                running += 1
    for lane in range(m):
        body = lo + lane
        info[body, 0], info[body, 1] = float(lanes[lane, 0]), float(lanes[lane, 1])
        info[body, 2] = counts[lane, 0]
        info[body, 3], info[body, 4], info[body, 5] = counts[lane, 1], times[lane], counts[lane, 2]
        rows[body] = rows[body][: cnt[lane, 0]].copy()
        events[body] = events[body][: cnt[lane, 1]].copy()
    keep_alive(store)  # the borrowed views are not used after this


@njit
def stop_lanes(lanes, times, status, t):
    """Stop every running lane with ``status`` at ``t`` (a limit all the block's bodies reach together)."""
    for lane in range(lanes.shape[0]):
        if lanes[lane, 0] == 0:
            lanes[lane, 0], times[lane] = status, t


@njit(parallel=True)
def integrate_lanes(states, params, spec, config, tab, width):
    """:func:`integrate_batch` for a fixed-step run: blocks of ``width`` bodies in lockstep
    (:func:`lane_block`), the blocks in parallel over the cores. Returns what
    :func:`integrate_batch` returns, bit for bit."""
    n = states.shape[0]
    rows, events, info = batch_results(n)
    for b in prange((n + width - 1) // width):
        lane_block(states, params, b * width, min(n, (b + 1) * width), spec, config, tab, rows, events, info)
    return stacked_results(rows, events, info, spec)
