"""The compiled F-16 (verify.compiled_f16) and F16Flight.run's engine choice: one engine.

The engine is chosen by the library's :func:`~rigidmotion.simulation.engines.choose_engine`
(its names and its one-line reasons), a fault is the same library error on both engines, and
the control law's generated code takes its constants as arguments, so one compiled module
serves every design point (trim) on the Python path as on the compiled one.
"""

from __future__ import annotations

import math
import sys

import pytest

from rigidmotion.earth import FT
from rigidmotion.errors import InvalidValueError, NotCompilable, RigidMotionError
from rigidmotion.simulation import engines
from rigidmotion.vector import Vector
from rigidmotion.verify.aircraft import F16Flight
from rigidmotion.verify.autopilot import F16ControlLaw
from rigidmotion.verify.f16cases import f16_check_case, packaged_f16
from rigidmotion.verify.flight import GeodeticInitialState


def _at_rest_in_the_air() -> F16Flight:
    """Case 13.1's aircraft and law, but at rest relative to the Earth: zero airspeed in still air.

    At t = 0 the ECI velocity is omega x r exactly (the ECEF-to-ECI turn is the identity), and
    so is the air's: the velocity relative to the air is exactly 0.
    """
    case = f16_check_case("13.1")
    trim = case.trim()
    start = GeodeticInitialState(latitude=math.radians(case.latitude_deg),
                                 longitude=math.radians(case.longitude_deg), altitude=case.altitude_ft * FT,
                                 velocity_ned=Vector(0.0, 0.0, 0.0))  # fmt: skip
    return F16Flight(case.earth, packaged_f16(), start, case.controller(trim))


def test_zero_airspeed_is_the_same_error_on_both_engines() -> None:
    pytest.importorskip("numba")
    flight = _at_rest_in_the_air()
    messages = []
    for engine in ("python", "compiled"):
        with pytest.raises(InvalidValueError, match="non-zero airspeed") as caught:
            flight.run(0.1, engine=engine)
        messages.append(str(caught.value))
    # the same error, at the same time: the first stage of the first step, t = 0
    assert messages[0] == messages[1] == "the F-16 model needs a non-zero airspeed; at t = 0.0 s it is 0"


def test_the_engine_choice_is_the_librarys_with_its_reason() -> None:
    pytest.importorskip("numba")
    case = f16_check_case("13.1")
    flight = case.flight()
    assert flight.run(0.1, engine="python").metadata["engine_reason"] == "engine='python' was asked for"
    compiled = flight.run(0.1, engine="auto").metadata
    assert (compiled["engine"], compiled["engine_reason"]) == ("compiled", "numba")
    trim = case.trim()
    windy = F16Flight(
        case.earth, packaged_f16(), trim.initial, case.controller(trim), wind_ned=Vector(0.0, 6.0, 0.0)
    )
    fallback = windy.run(0.1, engine="auto").metadata
    assert fallback["engine"] == "python"
    assert fallback["engine_reason"].startswith("not compilable: the compiled F-16 flies in still air")
    with pytest.raises(NotCompilable, match="still air"):
        windy.run(0.1, engine="compiled")
    with pytest.raises(InvalidValueError, match="engine must be one of auto, python, compiled"):
        flight.run(0.1, engine="numba")


def test_without_the_compiled_engine_the_reason_is_the_simulations(monkeypatch) -> None:
    # compiled_unavailable is the one test of the installation (numba importable, files on disk)
    monkeypatch.setattr(engines, "compiled_unavailable", lambda: "numba is not available (test)")
    flight = f16_check_case("11").flight()
    assert flight.run(0.1, engine="auto").metadata["engine_reason"] == "numba is not available (test)"
    with pytest.raises(
        RigidMotionError, match=r"^engine='compiled' cannot run: numba is not available \(test\)$"
    ):
        flight.run(0.1, engine="compiled")


def test_one_generated_module_serves_every_design_point() -> None:
    # The law's constants are arguments of its generated code: a law at another design point
    # (trimmedAlpha moved by 0.5 deg) loads no new module, and its controls move with the constant
    # exactly as the plain (uncompiled) generated code's do.
    pytest.importorskip("numba")
    case = f16_check_case("13.1")
    flight = case.flight()
    law = flight.forces.controller
    condition = flight.forces.condition(0.0, flight.initial_state())
    before = law.controls(0.0, condition)
    modules = {name for name in sys.modules if name.startswith("rm_daveml_")}
    alpha = law.model.variables["trimmedAlpha"].initial_value
    moved_model = law.model.with_constants({"trimmedAlpha": alpha + 0.5})
    moved = F16ControlLaw(moved_model, law.commands, law.course_line)
    after = moved.controls(0.0, condition)
    assert {name for name in sys.modules if name.startswith("rm_daveml_")} == modules
    assert moved.constant_values[moved.constant_names.index("trimmedAlpha")] == alpha + 0.5
    plain = F16ControlLaw(moved_model, law.commands, law.course_line, jit=False).controls(0.0, condition)
    assert after == plain  # numba and the plain code run one source: the same bits (test_f16)
    assert after.elevator_deg != before.elevator_deg  # the pitch loop reads trimmedAlpha
