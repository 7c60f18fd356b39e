"""Engines compiled with only the features a run needs: pruning, cache keys, identical results.

An engine's features (step control, events, output times) are constants of its generated
module; numba's dead-branch pruning removes a part that is off before type inference. The
pruned engine must give the very arrays of the engine with every feature for a run that
uses no pruned part: the pruned code is code that run never entered, and the one change of
order (without step control, ``f(t0, y0)`` is evaluated as the first step's stage 0 rather
than before it) evaluates the same function at the same arguments. So the comparisons are
exact (``array_equal``), not within a tolerance.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("numba")

import numba
from numba.core.errors import TypingError

from rigidmotion.compiled import (
    ALL_FEATURES,
    GROUND_IMPACT,
    Features,
    StandardModel,
    engine_of_run,
    make_engine,
    standard_model,
)
from rigidmotion.compiled._options import prepare
from rigidmotion.compiled.engine import engine_source, forget_engines
from rigidmotion.compiled.models import no_probes
from rigidmotion.errors import RigidMotionError

from .user_models import faulty

_OFF, _ON = False, True  # module constants, as in a generated engine


def _untypeable(x: float) -> float:  # a plain Python function: numba cannot type a call to it
    return x


def _pruned_patterns(x: float) -> float:
    """The template's three forms of a feature test, each guarding code numba cannot type."""
    total = 0.0
    if _OFF and x > 0.0:  # `FEATURE and runtime`
        total += _untypeable(x)
    if not _OFF or x > 0.0:  # `not FEATURE or runtime` (the body always runs when off)
        total += 1.0
    else:
        total += _untypeable(x)
    if _OFF:  # `FEATURE` alone
        total += _untypeable(x)
    return total


def _unpruned_pattern(x: float) -> float:
    if _ON and x > 0.0:
        return _untypeable(x)
    return 0.0


def test_numba_prunes_a_module_constant_before_typing() -> None:
    # Compiles only if the guarded calls are removed before type inference ...
    assert numba.njit(_pruned_patterns)(2.0) == 1.0
    # ... and the same call under a constant that is on fails to type: the check can fail.
    with pytest.raises(TypingError):
        numba.njit(_unpruned_pattern)(2.0)


def test_features_of_a_run_and_covering() -> None:
    fixed = prepare([0.0] * 6, 1.0, six_dof=False, n_probes=0, events=None, output_times=None,
                    record_steps=True, t0=0.0, method="RK4", dt=0.1, rtol=1e-6, atol=1e-9, norm="rms",
                    min_step=0.0, max_step=np.inf, controller=None, max_steps=10)  # fmt: skip
    assert Features.of(fixed.spec) == Features(False, False, False)
    both = prepare([0.0] * 6, 1.0, six_dof=False, n_probes=0, events=[GROUND_IMPACT], output_times=[0.5],
                   record_steps=True, t0=0.0, method="RK45", dt=None, rtol=1e-6, atol=1e-9, norm="rms",
                   min_step=0.0, max_step=np.inf, controller=None, max_steps=10)  # fmt: skip
    assert Features.of(both.spec) == ALL_FEATURES
    sets = [Features(*bits) for bits in itertools.product((False, True), repeat=3)]
    for a, b in itertools.product(sets, sets):  # covers: every part b needs is on in a
        assert a.covers(b) == all(x >= y for x, y in zip(a, b, strict=True))
    assert Features(True, False, True).code() == "a-o"


def test_each_feature_set_is_its_own_engine_file_and_key() -> None:
    sets = [Features(*bits) for bits in itertools.product((False, True), repeat=3)]
    sources = [engine_source(standard_model, True, no_probes, features) for features in sets]
    assert len({stem for stem, _ in sources}) == len(sets)
    assert len({text.splitlines()[0] for _, text in sources}) == len(sets)  # the key line differs
    for features, (stem, text) in zip(sets, sources, strict=True):
        assert f"_6{features.code()}_" in stem
        assert text.count(features.line()) == 1



def test_the_engine_is_the_template_followed_by_its_batch_part(monkeypatch: pytest.MonkeyPatch) -> None:
    from rigidmotion.compiled import _template, _template_batch, engine

    _, text = engine_source(standard_model, True, no_probes, ALL_FEATURES)
    for name in ("integrate", "after_step", "lane_block", "integrate_batch", "integrate_lanes"):
        assert text.count(f"\ndef {name}(") == 1
    # The batch part's header (its docstring and the imports of the first part's names, for
    # readers and linters) is not in the engine: the engine defines those names itself.
    assert _template_batch.__doc__.splitlines()[0] not in text
    assert "from rigidmotion.compiled._template import" not in text
    compile(text, "engine", "exec")  # one valid module
    assert text.index("\ndef integrate(") < text.index("\ndef integrate_batch(")
    assert _template.__doc__.splitlines()[0] in text
    batch = Path(_template_batch.__file__).read_text()
    monkeypatch.setattr(Path, "read_text", lambda self, *a, **k: batch.replace("# @batch", "# batch")
                        if self.name == "_template_batch.py" else Path.read_bytes(self).decode())  # fmt: skip
    with pytest.raises(RigidMotionError, match="'# @batch' line exactly once"):
        engine.template_text()

_P6 = StandardModel(
    mass=12.0,
    inertia=(0.5, 0.01, 0.0, 4.0, 0.02, 4.2),
    atmosphere="ussa76",
    cd=([0.0, 0.8, 1.2, 3.0], [0.4, 0.45, 0.6, 0.35]),
    area=0.008,
    length=0.1,
    damping=(-5.0, -300.0, -300.0),
    wind=([0.0, 500.0, 3000.0], [2.0, 5.0, 9.0], [0.0, 1.0, 3.0]),
    thrust=([0.0, 0.5, 2.0, 2.5], [0.0, 900.0, 800.0, 0.0]),
    propellant=3.0,
).vector()
_TILT = math.radians(5.0)  # the nose 5 degrees off the vertical
_S6 = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, math.cos(_TILT / 2), 0.0, math.sin(_TILT / 2), 0.0, 0.0, 0.0, 0.0]
_S3 = [0.0, 0.0, 10.0, 30.0, 0.0, 40.0]


def _both(model: object, state: list, p: np.ndarray, t_end: float, **options: object) -> tuple:
    """The ``integrate`` arrays of the run on the engine of exactly its features and on the full one."""
    six_dof = len(state) == 13
    arguments = {"n_probes": 0, "events": None, "output_times": None, "record_steps": True, "t0": 0.0,
                 "dt": None, "rtol": 1e-7, "atol": 1e-9, "norm": "rms", "min_step": 0.0, "max_step": np.inf,
                 "controller": None, "max_steps": 100_000, **options}  # fmt: skip
    forget_engines()  # nothing loaded: the run gets the engine of exactly its features
    pruned = engine_of_run(model, state, p, t_end, six_dof=six_dof, progress=False, **arguments)
    full = make_engine(model, six_dof, needs=ALL_FEATURES, progress=False)
    assert pruned is not full and full.EVENTS and full.ADAPTIVE and full.OUTPUT_TIMES
    run = prepare(state, t_end, six_dof=six_dof, **arguments)
    p = np.ascontiguousarray(p, dtype=np.float64)
    results = [engine.integrate(run.state, p, run.spec, run.config, run.tableau) for engine in (pruned, full)]
    forget_engines()
    return pruned, results


def _assert_identical(results: list) -> None:
    (rows_a, ev_a, info_a), (rows_b, ev_b, info_b) = results
    assert rows_a.shape == rows_b.shape and np.array_equal(rows_a, rows_b)
    assert ev_a.shape == ev_b.shape and np.array_equal(ev_a, ev_b)
    assert np.array_equal(info_a, info_b)


def test_fixed_step_6dof_without_events_matches_the_full_engine() -> None:
    pruned, results = _both(standard_model, _S6, _P6, 3.0, method="RK4", dt=1e-3)
    assert (pruned.ADAPTIVE, pruned.EVENTS, pruned.OUTPUT_TIMES) == (False, False, False)
    _assert_identical(results)
    assert results[0][0].shape[0] > 3000  # every step recorded (3.0 / 1e-3 steps): a real run


def test_adaptive_3dof_with_events_matches_the_full_engine() -> None:
    p = StandardModel(mass=1.0, cd=0.47, area=0.01).vector()
    pruned, results = _both(standard_model, _S3, p, 20.0, method="RK45", events=[GROUND_IMPACT])
    assert (pruned.ADAPTIVE, pruned.EVENTS, pruned.OUTPUT_TIMES) == (True, True, False)
    _assert_identical(results)
    assert results[0][2][0] == 1.0  # stopped by the ground impact


@pytest.mark.parametrize("fault_after", [-1.0, 0.3])  # at t0 (the first evaluation) and during the run
def test_fixed_step_model_fault_matches_the_full_engine(fault_after: float) -> None:
    pruned, results = _both(faulty, [0.0] * 6, np.array([5.0, fault_after]), 1.0, method="RK4", dt=0.25,
                            output_times=[0.5])  # fmt: skip
    assert (pruned.ADAPTIVE, pruned.EVENTS, pruned.OUTPUT_TIMES) == (False, False, True)
    _assert_identical(results)
    info = results[0][2]
    assert info[0] == 7.0 and info[5] == 5.0  # model_fault, with its code
    assert info[4] == (0.0 if fault_after < 0.0 else 0.375)  # t0; else the step from 0.25's midpoint


def test_a_loaded_engine_that_covers_a_run_is_reused() -> None:
    forget_engines()
    p = StandardModel(mass=1.0).vector()
    loaded = engine_of_run(standard_model, _S3, p, 1.0, six_dof=False, method="RK45", events=[GROUND_IMPACT],
                           progress=False)  # fmt: skip
    assert make_engine(standard_model, False, needs=Features(False, False, False), progress=False) is loaded
    assert make_engine(standard_model, False, needs=Features(True, True, False), progress=False) is loaded
    forget_engines()


@pytest.mark.parametrize("needs", [("a", "e", True), (True, False), 3, None])
def test_needs_that_is_not_three_bools_is_a_library_error(needs) -> None:
    # Before, a truthy non-bool was stored as an engine key, and every later make_engine call for
    # the model failed in sum(features) with a raw TypeError; a wrong length raised one at once.
    from rigidmotion.compiled.engine import make_engine
    from rigidmotion.compiled.models import standard_model
    from rigidmotion.errors import InvalidTypeError

    with pytest.raises(InvalidTypeError, match="needs must be a Features record or 3 bools"):
        make_engine(standard_model, True, progress=False, needs=needs)


def test_an_event_that_does_not_fire_costs_an_fsal_method_no_dense_output() -> None:
    # DOP853 (FSAL, 3 extra dense stages): the dense output is built where an event crosses or an
    # output time falls, as the Python path's lazy dense output, not at every step of a run with
    # events; the extra stages are not carried, so the states are the same array either way.
    from rigidmotion.compiled import simulate_compiled

    from .user_models import spring

    state, p = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0], [1.0, 0.5]
    options = {"six_dof": False, "method": "DOP853", "rtol": 1e-8, "atol": 1e-10, "progress": False}
    never = [[1.0, 0.0, 1e9, 0.0, 1.0]]  # x reaches 1e9: never (an undamped oscillation of amplitude 1)
    quiet = simulate_compiled(spring, state, p, 20.0, **options)
    watched = simulate_compiled(spring, state, p, 20.0, events=never, **options)
    assert len(watched.events) == 0 and quiet.n_accepted > 20
    assert np.array_equal(watched.t, quiet.t) and np.array_equal(watched.states, quiet.states)
    assert watched.nfev == quiet.nfev  # before: 3 more per step
