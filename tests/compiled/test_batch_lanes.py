"""Fixed-step batches advance blocks of bodies in lockstep; every body's result is bit-identical
to running it alone.

Why bit-identical and not merely close: each body's stage sums, model evaluation, new
state, record and event search in a block is the single-body loop's own code
(``combine_rows``, ``rhs``, ``finite_end``, ``begin_step``, ``after_step`` of the engine
template) on that body's entries of the block, with the same float operations in the same
order, and numba contracts no multiply-add without fastmath; so any difference at all is a
defect (a lane reading another lane's entries, a step counted twice, a stopped body stepping
on). Widths 1 (no lockstep) to more than the batch compare the grouping itself.

Each test starts with no engine loaded, so that a batch and its bodies alone run on the engine
of the features the run needs (the pruned one a fresh process uses), not on an engine with
more parts that another test loaded (which covers the run and would be taken instead).
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("numba")

from rigidmotion import Quaternion, Vector
from rigidmotion.compiled import (
    GROUND_IMPACT,
    Features,
    StandardModel,
    make_engine,
    pad_parameters,
    simulate_batch,
    simulate_compiled,
    standard_model,
)
from rigidmotion.compiled.batch import LANES
from rigidmotion.compiled.engine import forget_engines

from .user_models import faulty

N_BODIES = LANES + 5  # a full block and a partial one


@pytest.fixture(autouse=True)
def no_engine_loaded() -> None:
    forget_engines()


def _run_engine(model, options, entry: str = "integrate"):
    """The engine a run of ``options`` (a batch's) uses: that of its features, which must be the
    pruned engine of exactly those features (no other is loaded in this test)."""
    needs = Features.of(options.spec)
    engine = make_engine(model, options.state.shape[-1] == 13, progress=False, entry=entry, needs=needs)
    assert engine.__name__.split("_")[-2][1:] == needs.code()
    return engine


def _bodies(n: int, six_dof: bool) -> tuple[np.ndarray, np.ndarray]:
    """Bodies with different states and parameter vectors: mass, tensor, drag constant or
    Mach-tabulated, constant atmosphere or USSA76 table, damping."""
    rng = np.random.default_rng(11)
    states, params = [], []
    for i in range(n):
        v = [rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(20, 80)]
        if six_dof:
            q = Quaternion.from_axis_angle(Vector(*rng.normal(size=3)), rng.uniform(0, 3))
            states.append([0.0, 0.0, 1.0, *v, *q, *rng.normal(size=3)])
        else:
            states.append([0.0, 0.0, 1.0, *v])
        cd = 0.3 + 0.05 * i if i % 2 else ([0.0, 1.0, 2.0], [0.3, 0.5 + 0.01 * i, 0.4])
        inertia = (rng.uniform(0.05, 0.2), 0.0, 0.0, rng.uniform(0.5, 2.0), 0.0, rng.uniform(0.5, 2.0))
        params.append(StandardModel(mass=rng.uniform(1, 3), inertia=inertia, cd=cd, area=0.01, length=0.1,
                                    damping=(-0.1, -rng.uniform(1, 9), -5.0),
                                    atmosphere="ussa76" if i % 3 == 0 else "constant").vector())  # fmt: skip
    return np.array(states), pad_parameters(params)


def _assert_same(one, single) -> None:
    np.testing.assert_array_equal(one.t, single.t)
    np.testing.assert_array_equal(one.states, single.states)
    np.testing.assert_array_equal(one.probes, single.probes)
    assert one.events == single.events
    np.testing.assert_array_equal(one.event_states, single.event_states)
    assert (one.reason, one.n_accepted, one.n_rejected, one.nfev) == (
        single.reason,
        single.n_accepted,
        single.n_rejected,
        single.nfev,
    )


@pytest.mark.parametrize(
    ("six_dof", "method", "dt", "record_steps"),
    [(False, "RK4", 0.02, True), (False, "RK3", 0.05, False), (True, "RK4", 0.02, True)],
)
def test_lockstep_equals_one_by_one(six_dof: bool, method: str, dt: float, record_steps: bool) -> None:
    states, params = _bodies(N_BODIES, six_dof)
    options = {"six_dof": six_dof, "method": method, "dt": dt, "record_steps": record_steps}
    options["progress"] = False
    # Ground impact ends the bodies at different steps (the others go on); the output times
    # make the steps around them compute the dense output, whose end stage then starts the
    # next step (a lane whose f(t, y) is known beside lanes that evaluate it).
    options |= {"events": [GROUND_IMPACT, (1.0, 5.0, 0.0, -1.0, 0.0)], "output_times": [0.31, 1.0, 2.5]}
    batch = simulate_batch(standard_model, states, params, 30.0, **options)
    _run_engine(standard_model, batch.options)  # the batch's engine: that of its features
    assert batch.reasons == ["event"] * N_BODIES
    assert len(set(batch.end_times.tolist())) > 1  # they stop at different times
    for i in range(N_BODIES):
        single = simulate_compiled(standard_model, states[i], params[i], 30.0, **options)
        _assert_same(batch.result(i), single)


def _run(model, states, params, t_end, **options):
    return simulate_batch(model, states, params, t_end, six_dof=False, progress=False, **options)


def _assert_same_as_alone(batch, model, params: np.ndarray) -> None:
    """Every body of ``batch`` equals its run alone through the engine's single-run entry
    (``integrate``, which returns failures in its info instead of raising)."""
    o = batch.options
    engine = _run_engine(model, o)
    for i in range(len(batch)):
        rows, found, info = engine.integrate(o.state[i], params[i], o.spec, o.config, o.tableau)
        (r0, r1), (e0, e1) = batch.row_starts[i : i + 2], batch.event_starts[i : i + 2]
        np.testing.assert_array_equal(batch.rows[r0:r1], rows)
        np.testing.assert_array_equal(batch.event_rows[e0:e1], found)
        np.testing.assert_array_equal(batch.info[i], info)


def test_a_body_that_faults_leaves_the_block_and_the_others_go_on() -> None:
    n = N_BODIES
    states = np.zeros((n, 6))
    states[:, 2] = 100.0
    # faulty reports code p[0] once t > p[1]: bodies fault at different stages and steps
    # (0.1 is inside a step of 0.04, 0.12 on a step boundary), some at their first
    # evaluation (t > -1), some never (code 0).
    # (The 13 cases repeated to fill the bodies: a full block and a partial one.)
    codes = np.resize([3.0, 0.0, 7.0, 3.0, 0.0, 5.0, 2.0, 0.0, 4.0, 9.0, 0.0, 6.0, 1.0], n).tolist()
    times = np.resize([0.1, 0.0, 0.12, -1.0, 0.0, 0.5, 0.33, 0.0, 0.13, 0.02, 0.0, 0.9, 0.41], n).tolist()
    params = np.array([codes, times]).T.copy()
    batch = _run(faulty, states, params, 1.0, method="RK4", dt=0.04, record_steps=True)
    expected = ["model_fault" if c else "t_end" for c in codes]
    assert batch.reasons == expected
    _assert_same_as_alone(batch, faulty, params)
    # Free fall from rest with RK4: z = 100 - g t^2 / 2, exact but for round-off (RK4 integrates
    # a quadratic exactly): at most a few eps of |z| ~ 100 per step, 4 eps x 25 steps relative.
    # Every body that did not fault reaches it whatever the others in its block did.
    bound = 4 * 25 * np.finfo(float).eps
    for i in np.flatnonzero(np.array(codes) == 0.0):
        assert batch.final_states[i, 2] == pytest.approx(100.0 - 9.80665 / 2, rel=bound)


def test_non_finite_and_max_steps_stop_lanes_as_alone() -> None:
    states, params = _bodies(N_BODIES, False)
    params = params.copy()
    # Zero mass: 1/m is infinite, the state non-finite after the first step. (Bodies 1 and 5 have
    # a constant drag coefficient and atmosphere: no table is looked up at a non-finite value.)
    params[[1, 5], 0] = 0.0
    batch = _run(standard_model, states, params, 5.0, method="RK4", dt=0.01, record_steps=False)
    assert [batch.reasons[i] for i in (1, 5)] == ["non_finite"] * 2
    assert batch.reasons.count("t_end") == N_BODIES - 2
    _assert_same_as_alone(batch, standard_model, params)
    limited = _run(standard_model, states, params, 5.0, method="RK4", dt=0.01, max_steps=7)
    assert limited.reasons.count("max_steps") == N_BODIES - 2
    _assert_same_as_alone(limited, standard_model, params)


@pytest.mark.parametrize("width", [1, 3, LANES, 2 * N_BODIES])
def test_block_width_does_not_change_results(width: int) -> None:
    states, params = _bodies(N_BODIES, False)
    batch = _run(standard_model, states, params, 30.0, method="RK4", dt=0.02,
                 events=[GROUND_IMPACT], output_times=[0.5, 1.5])  # fmt: skip
    o = batch.options
    engine = _run_engine(standard_model, o, entry="integrate_lanes")
    rows, row_starts, events, event_starts, info = engine.integrate_lanes(o.state, params, o.spec, o.config,
                                                                          o.tableau, width)  # fmt: skip
    np.testing.assert_array_equal(rows, batch.rows)
    np.testing.assert_array_equal(row_starts, batch.row_starts)
    np.testing.assert_array_equal(events, batch.event_rows)
    np.testing.assert_array_equal(event_starts, batch.event_starts)
    np.testing.assert_array_equal(info, batch.info)


def test_adaptive_runs_keep_one_body_per_thread() -> None:
    # The fallback: adaptive steps differ per body (no lockstep), and each body's run is the
    # single-run loop's.
    states, params = _bodies(N_BODIES, False)
    batch = _run(standard_model, states, params, 30.0, method="RK45", rtol=1e-7, atol=1e-7,
                 events=[GROUND_IMPACT], output_times=[0.5])  # fmt: skip
    assert len({r.n_accepted for r in batch.results}) > 1
    _assert_same_as_alone(batch, standard_model, params)


@pytest.mark.parametrize("width", [6, 21 * 6])
def test_stage_sum_adds_the_terms_left_to_right_as_one_term_per_pass(width: int) -> None:
    # combine_rows adds up to four terms per pass over the row; every entry must still be
    # ((start + w0 k0) + w1 k1) + ..., each product and sum rounded, which NumPy's elementwise
    # operations compute one term at a time (the reference). Bit for bit: the single-body engine
    # and the lanes both sum this way, so any difference changes every trajectory. Values of
    # mixed magnitudes (1e-8 to 1e8) make a reordered or contracted sum round differently.
    from rigidmotion.compiled._jit import njit

    engine = make_engine(standard_model, False, progress=False, entry="integrate",
                         needs=Features(False, False, False))  # fmt: skip
    combine_rows = njit(cache=False)(engine.combine_rows.py_func)  # the engine's code, with a Python entry
    rng = np.random.default_rng(3)
    for m in range(10):  # no term, 1 to 4 in the first pass, then the continuation passes
        start = rng.normal(size=width) * 10.0 ** rng.integers(-8, 9, width)
        k = rng.normal(size=(max(m, 1), width)) * 10.0 ** rng.integers(-8, 9, (max(m, 1), width))
        weights, h = rng.normal(size=max(m, 1)), 0.0123
        out = np.empty(width)
        combine_rows(start, h, weights, k, m, out, width)
        expected = start.copy()
        for col in range(m):
            expected += (h * weights[col]) * k[col]
        np.testing.assert_array_equal(out, expected)
