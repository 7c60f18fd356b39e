"""The NESC study's DAVE-ML models: every checkData static shot, the brick, the cannonball, the F-16."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from rigidmotion.daveml import F16, load_model

MODELS = Path(__file__).resolve().parents[3] / "shared" / "reference" / "nesc" / "models"
F16_DIR = MODELS / "F16_package" / "F16_S119_source"

pytestmark = pytest.mark.skipif(not MODELS.is_dir(), reason="the NESC reference models are not present")

F16_FILES = ["F16_aero.dml", "F16_prop.dml", "F16_inertia.dml", "F16_control.dml", "F16_gnc.dml"]


@pytest.mark.parametrize("name", F16_FILES)
def test_f16_files_load(name: str) -> None:
    model = load_model(F16_DIR / name)
    assert model.variables and model.order


@pytest.mark.parametrize(("name", "shots"), [("F16_aero.dml", 16), ("F16_prop.dml", 9)])
def test_every_static_shot_is_within_the_file_tolerance(name: str, shots: int) -> None:
    model = load_model(F16_DIR / name)
    results = model.verify()
    assert len(results) == shots
    for result in results:
        # checkData gives a tolerance per output signal: |actual - expected| <= tol.
        assert result.passed, [s for s in result.outputs if not s.passed]
        assert all(s.tol is not None for s in result.outputs)


def test_aero_internal_values_match() -> None:
    # The internalValues carry no tolerance; they are printed with up to 16 digits, and
    # the tightest output tolerance of the file (1e-6) is the bar used here.
    for result in load_model(F16_DIR / "F16_aero.dml").verify():
        assert result.internal
        assert max(s.error for s in result.internal) <= 1e-6, result.name


def test_brick_damping_moments() -> None:
    brick = load_model(MODELS / "brick_aero.dml")
    v, p, q, r = 100.0, 0.3, -0.2, 0.1
    out = brick.evaluate({"VRW": v, "PB": p, "QB": q, "RB": r})
    b, c = 0.33333, 0.66667
    # Cl = Clp p b / 2V, Cm = Cmq q c / 2V, Cn = Cnr r b / 2V with all three -1/rad; a
    # handful of roundings each: 8 ulps.
    assert out["Cl"] == pytest.approx(-p * b / (2 * v), rel=8 * np.finfo(float).eps)
    assert out["Cm"] == pytest.approx(-q * c / (2 * v), rel=8 * np.finfo(float).eps)
    assert out["Cn"] == pytest.approx(-r * b / (2 * v), rel=8 * np.finfo(float).eps)
    assert (out["CD"], out["SWING"]) == (0.01, 0.22222)
    inertia = load_model(MODELS / "brick_inertia.dml").evaluate()
    assert (inertia["XMASS"], inertia["XIXX"], inertia["XIYY"], inertia["XIZZ"]) == (
        0.155404754,
        0.00189422,
        0.006211019,
        0.007194665,
    )


def test_cannonball() -> None:
    aero = load_model(MODELS / "cannonball_aero.dml")
    assert set(aero.outputs) >= {"CD"} and aero.units("SWING") == "ft2"
    inertia = load_model(MODELS / "cannonball_inertia.dml").evaluate()
    assert inertia["XMASS"] == 1.0 and inertia["XIXX"] == inertia["XIYY"] == inertia["XIZZ"] == 3.6


def test_units_are_those_of_the_file() -> None:
    aero = load_model(F16_DIR / "F16_aero.dml")
    assert [aero.units(k) for k in ("vt", "alpha", "p", "cx")] == ["ft_s", "deg", "rad_s", "nd"]
    assert aero.units("angleOfAttack") == "deg"


def test_vectorized_aero_equals_pointwise() -> None:
    aero = load_model(F16_DIR / "F16_aero.dml")
    rng = np.random.default_rng(3)
    n = 50
    inputs = {
        "vt": rng.uniform(200, 900, n),
        "alpha": rng.uniform(-15, 50, n),
        "beta": rng.uniform(-35, 35, n),
        "p": rng.normal(size=n),
        "q": rng.normal(size=n),
        "r": rng.normal(size=n),
        "el": rng.uniform(-30, 30, n),
        "ail": rng.uniform(-25, 25, n),
        "rdr": rng.uniform(-35, 35, n),
    }
    batch = aero.evaluate(inputs)
    for k in range(0, n, 7):
        point = aero.evaluate({key: value[k] for key, value in inputs.items()})
        for name in ("cx", "cy", "cz", "cl", "cm", "cn"):
            assert batch[name][k] == point[name]


@pytest.fixture(scope="module")
def f16() -> F16:
    return F16.load(F16_DIR)


def test_f16_mass_properties(f16: F16) -> None:
    m = f16.mass_properties(25.0)
    assert (m["mass_slug"], m["Ixx_slugft2"], m["Iyy_slugft2"], m["Izz_slugft2"], m["Ixz_slugft2"]) == (
        637.1595,
        9496.0,
        55814.0,
        63100.0,
        982.0,
    )
    # DXCG = 0.01 cbar (35 - 25): the CG is 1.132 ft forward of the MRC (a few roundings).
    assert m["cg_forward_of_mrc_ft"] == pytest.approx(1.132, rel=4 * np.finfo(float).eps)
    tensor = f16.inertia_tensor_slugft2()
    assert tensor[0][2] == tensor[2][0] == -982.0


def test_f16_thrust_corners(f16: F16) -> None:
    assert f16.thrust_lbf(0.0, 0.0, 0.0) == 1060.0
    assert f16.thrust_lbf(50.0, 0.0, 0.0) == 12680.0
    assert f16.thrust_lbf(100.0, 50000.0, 1.0) == 5057.0


def test_f16_loads_transfer_moments_to_the_cg(f16: F16) -> None:
    state = {
        "vt_ft_s": 565.6854,
        "alpha_deg": 2.6538,
        "beta_deg": 1.0,
        "p_rad_s": 0.01,
        "q_rad_s": 0.02,
        "r_rad_s": -0.01,
        "elevator_deg": -3.241,
        "aileron_deg": 0.5,
        "rudder_deg": -1.0,
        "power_pct": 13.9019,
        "altitude_ft": 10013.0,
        "mach": 0.52,
        "qbar_lbf_ft2": 287.0,
    }
    loads = f16.loads(**state)
    c = loads.coefficients
    qs, cbar, b = 287.0 * 300.0, 11.32, 30.0
    # Stevens & Lewis' transfer from 35 % to 25 % MAC: Cm + 0.1 Cz, Cn - 0.1 (cbar / b) Cy,
    # Cl unchanged (the offset is along x): equal to a few roundings of the moments (~1e5 ft lbf).
    tol = 1e-9 * qs * cbar
    assert loads.moment_cg_ftlbf[1] == pytest.approx(qs * cbar * (c["cm"] + 0.1 * c["cz"]), abs=tol)
    assert loads.moment_cg_ftlbf[2] == pytest.approx(qs * (b * c["cn"] - 0.1 * cbar * c["cy"]), abs=tol)
    assert loads.moment_cg_ftlbf[0] == pytest.approx(qs * b * c["cl"], abs=tol)
    thrust = f16.thrust_lbf(13.9019, 10013.0, 0.52)
    assert loads.force_body_lbf[0] == pytest.approx(qs * c["cx"] + thrust, abs=1e-9 * qs)
    assert math.isfinite(sum(loads.force_body_lbf))
