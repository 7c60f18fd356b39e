"""Every compiled-engine option is checked before compiled code runs; failures raise library errors;
the engine cache is checked, keyed and kept in the test session's folder."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

pytest.importorskip("numba")

from rigidmotion.compiled import (
    Features,
    StandardModel,
    engine,
    simulate_batch,
    simulate_compiled,
    standard_model,
)
from rigidmotion.errors import (
    IntegrationError,
    InvalidTypeError,
    InvalidValueError,
    RigidMotionError,
    StepSizeError,
    UnknownNameError,
)
from rigidmotion.integrate.controllers import ConstantController, Controller, PIController, PIDController

from .user_models import faulty, spring

STATE = [0.0, 0.0, 10.0, 30.0, 0.0, 40.0]
P = StandardModel(mass=1.0).vector()

BAD = [
    ({"rtol": math.nan}, InvalidValueError, "rtol must be finite"),
    ({"rtol": -1.0}, InvalidValueError, "rtol must be >= 0"),
    ({"atol": 0.0}, InvalidValueError, "atol must be > 0"),
    ({"atol": 5e-324}, InvalidValueError, "atol must be at least"),
    ({"atol": [1e-9] * 5}, InvalidValueError, r"atol must be a scalar or have shape \(6,\)"),
    ({"rtol": {"spin": 1e-6}}, InvalidValueError, "unknown state group"),
    ({"norm": "l1"}, UnknownNameError, "unknown error norm"),
    ({"min_step": 1.0, "max_step": 0.5}, InvalidValueError, "min_step <= max_step"),
    ({"min_step": -1.0}, InvalidValueError, "min_step"),
    ({"max_step": 0.0}, InvalidValueError, "max_step > 0"),
    ({"controller": "PI"}, InvalidTypeError, "controller must be"),
    ({"method": "rk99"}, UnknownNameError, "rk99"),
    ({"method": "RK4"}, InvalidValueError, "needs dt"),
    ({"method": "RK4", "dt": -0.1}, InvalidValueError, "dt must be > 0"),
    ({"dt": math.inf}, InvalidValueError, "dt must be finite"),
    ({"max_steps": 0}, InvalidValueError, "max_steps must be an integer >= 1"),
    ({"max_steps": 2.5}, InvalidValueError, "max_steps must be an integer"),
    ({"n_probes": -1}, InvalidValueError, "n_probes must be an integer >= 0"),
    ({"t0": math.nan}, InvalidValueError, "t0 must be finite"),
    ({"t0": 5.0}, InvalidValueError, "t_end must differ from t0"),
    ({"output_times": [1.0, math.inf]}, InvalidValueError, "output_times must be finite"),
    ({"output_times": [6.0]}, InvalidValueError, "lie outside the run"),
    ({"events": [[1.0, 2.0, 0.0]]}, InvalidValueError, r"finite \(n_events, 5\) table"),
    ({"events": [[3.0, 2.0, 0.0, 0.0, 1.0]]}, InvalidValueError, "kind must be"),
    ({"events": [[1.0, 6.0, 0.0, 0.0, 1.0]]}, InvalidValueError, r"index must be an integer in \[0, 6\)"),
    ({"events": [[2.0, 0.0, 0.0, 0.0, 1.0]]}, InvalidValueError, r"index must be an integer in \[0, 0\)"),
    ({"events": [[1.0, 2.0, 0.0, 2.0, 1.0]]}, InvalidValueError, "direction must be -1, 0 or 1"),
    ({"events": [[1.0, 2.0, 0.0, 0.0, -1.0]]}, InvalidValueError, "terminal must be a count"),
    ({"events": [[1.0, 2.0, math.nan, 0.0, 1.0]]}, InvalidValueError, "finite"),
]


@pytest.mark.parametrize(("options", "error", "match"), BAD)
def test_bad_options_raise_before_compiled_code(options: dict, error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        simulate_compiled(standard_model, STATE, P, 5.0, six_dof=False, progress=False, **options)


def test_bad_states_params_and_models() -> None:
    with pytest.raises(InvalidValueError, match=r"state must have shape \(13,\)"):
        simulate_compiled(standard_model, STATE, P, 5.0, progress=False)
    with pytest.raises(InvalidValueError, match="state must be finite"):
        simulate_compiled(standard_model, [math.nan] * 6, P, 5.0, six_dof=False, progress=False)
    with pytest.raises(InvalidValueError, match="unit quaternion"):
        simulate_compiled(standard_model, [0.0] * 6 + [0.7071, 0.0, -0.7071, 0.0] + [0.0] * 3, P, 5.0,
                          progress=False)  # fmt: skip
    with pytest.raises(InvalidValueError, match="params must be finite"):
        simulate_compiled(standard_model, STATE, [math.inf], 5.0, six_dof=False, progress=False)
    with pytest.raises(InvalidTypeError, match="numba-jitted function"):
        simulate_compiled(lambda t, s, p, out: None, STATE, P, 1.0, six_dof=False)
    with pytest.raises(InvalidTypeError, match="probes must be a numba-jitted function"):
        simulate_compiled(standard_model, STATE, P, 1.0, six_dof=False, probes=print)
    with pytest.raises(InvalidValueError, match=r"states must have shape \(N, 13\)"):
        simulate_batch(standard_model, [STATE], P, 5.0)
    with pytest.raises(InvalidValueError, match="params must have shape"):
        simulate_batch(standard_model, [STATE, STATE], [P, P, P], 5.0, six_dof=False)


@pytest.mark.parametrize(
    "controller",
    [None, ConstantController(), Controller.from_preset("PI42"), Controller.from_preset("H211PI"),
     PIController(), PIDController()],
)  # fmt: skip
def test_every_controller_meets_the_tolerance(controller: object) -> None:
    # x'' = -4 x from x = 1: x(2) = cos(4); global error <= steps sqrt(6) (atol + rtol) (growth 1).
    res = simulate_compiled(spring, [1.0, 0, 0, 0, 0, 0], [4.0, 1.0], 2.0, six_dof=False, rtol=1e-9,
                            atol=1e-9,
                            controller=controller, norm="max", progress=False)  # fmt: skip
    assert abs(res.states[-1, 0] - math.cos(4.0)) <= res.n_accepted * math.sqrt(6.0) * 2e-9


def test_failures_raise_with_context() -> None:
    # k = 1e6, m = 1: w = 1000 rad/s; RK4 at dt = 0.01 (w dt = 10) is unstable and overflows.
    with pytest.raises(IntegrationError, match="non-finite state"):
        simulate_compiled(spring, [1.0, 0, 0, 0, 0, 0], [1e6, 1.0], 50.0, six_dof=False, method="RK4",
                          dt=0.01, progress=False)  # fmt: skip
    with pytest.raises(StepSizeError, match="cannot meet the tolerance at min_step"):
        simulate_compiled(spring, [1.0, 0, 0, 0, 0, 0], [1e6, 1.0], 1.0, six_dof=False, min_step=0.05,
                          progress=False)  # fmt: skip
    with pytest.raises(IntegrationError, match=r"reached max_steps=3 at t=.*; raise max_steps"):
        simulate_compiled(spring, [1.0, 0, 0, 0, 0, 0], [4.0, 1.0], 10.0, six_dof=False, max_steps=3,
                          progress=False)  # fmt: skip
    with pytest.raises(StepSizeError, match="does not advance time"):
        simulate_compiled(spring, [1.0, 0, 0, 0, 0, 0], [4.0, 1.0], 1e20 + 1e5, t0=1e20, six_dof=False,
                          method="RK4", dt=1.0, progress=False)  # fmt: skip
    # faulty faults once t > 0.5: the first such stage is the step from 0.5's midpoint, 0.625.
    with pytest.raises(RigidMotionError, match=r"fault code 1 \(outside a table.*at t=0\.625"):
        simulate_compiled(faulty, [0.0] * 6, [1.0, 0.5], 2.0, six_dof=False, method="RK4", dt=0.25,
                          progress=False)  # fmt: skip


def test_engines_live_in_the_session_cache(engine_cache: Path) -> None:
    module = engine.make_engine(spring, False)
    assert Path(module.__file__).parent == engine_cache
    assert Path(module.__file__).read_text().startswith("# rigidmotion engine key: ")
    assert engine.make_engine(spring, False) is module  # memoized


def test_compile_line_only_when_numba_must_compile(capsys: pytest.CaptureFixture[str]) -> None:
    # spring's single-run engine is compiled (and on disk) by the first run; the batch entry
    # point is compiled separately, on its first batch run.
    engine.forget_engines()  # nothing loaded: the run gets the engine of exactly its features
    simulate_compiled(spring, [1.0] + [0.0] * 5, [1.0, 0.5], 0.5, six_dof=False, method="RK4", dt=0.25,
                      progress=False)  # fmt: skip
    engine.forget_engines()  # a new process: the engine is loaded from disk, not compiled
    engine.make_engine(spring, False, needs=Features(adaptive=False, events=False, output_times=False))
    assert "compiling" not in capsys.readouterr().err
    names = "'integrate', 'integrate_batch', 'integrate_lanes'"
    with pytest.raises(InvalidValueError, match=f"entry must be one of {names}, got 'run'"):
        engine.make_engine(spring, False, entry="run")


def test_cached_file_is_checked_and_rewritten(tmp_path: Path) -> None:
    stem, text = engine.engine_source(spring, False)
    assert stem.endswith(text.splitlines()[0].split()[-1][:16])  # the file name carries its key
    path = engine.write_checked(tmp_path, stem, text)
    assert path.read_text() == text
    path.write_text(text.replace("six_dof = False", "six_dof = True"))  # stale or tampered with
    assert engine.write_checked(tmp_path, stem, text).read_text() == text


def test_template_markers_are_checked() -> None:
    with pytest.raises(RigidMotionError, match="'model' marker line exactly once, found 0"):
        engine._substitute("six_dof = True  # @six_dof\n", {"model": "", "probes": "", "six_dof": ""})
