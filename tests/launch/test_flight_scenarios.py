"""Launch sites, launch angles, flight columns and flight summaries of scenario runs, on both engines.

Closed forms: a drag-free shot from the pad at speed v, elevation theta and azimuth psi
reaches its apogee v^2 sin^2(theta) / 2g above the pad at v sin(theta) / g, lands at
2 v sin(theta) / g, v^2 sin(2 theta) / g away along psi, and its flight-path angle is
atan2(v sin(theta) - g t, v cos(theta)). RK45 integrates this quadratic motion exactly
(and its dense output and the located events reproduce it), so only round-off
remains: a few ulps per step.
"""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ElementTree

import numpy as np
import pytest

from rigidmotion import Quaternion, Vector
from rigidmotion.aero import AIRCRAFT_AXES
from rigidmotion.cli import main
from rigidmotion.errors import ScenarioError
from rigidmotion.examples import example_names, load_example
from rigidmotion.launch import nose_angles
from rigidmotion.scenario import parse_scenario
from rigidmotion.simulation import Trajectory
from rigidmotion.simulation.engines import compiled_unavailable

EPS = np.finfo(float).eps
G = 9.80665
ENGINES = [
    "python",
    pytest.param("compiled", marks=pytest.mark.skipif(compiled_unavailable() is not None,
                                                      reason="the compiled engine needs numba")),
]  # fmt: skip

SHOT = """
[scenario]
name = "shot"
[body]
kind = "6dof"
mass = 2.0
inertia = [0.5, 0.5, 0.01]
[environment]
elevation = 1401.0
latitude_deg = 32.99
longitude_deg = -106.97
[initial]
position = [0.0, 0.0, 0.0]
velocity = {velocity}
elevation_deg = 60.0
azimuth_deg = 30.0
[integrator]
rtol = 1e-10
atol = 1e-10
[end]
t_end = 100.0
[output]
formats = ["csv", "kml"]
plots = []
probes = ["altitude"]
"""
SPEED, ELEVATION, AZIMUTH = 120.0, math.radians(60.0), math.radians(30.0)
VELOCITY = [SPEED * math.cos(ELEVATION) * math.sin(AZIMUTH), SPEED * math.cos(ELEVATION) * math.cos(AZIMUTH),
            SPEED * math.sin(ELEVATION)]  # fmt: skip
# The CG starts on the pad moving upwards, which the ground-impact check allows.


def shot():
    return parse_scenario(SHOT.format(velocity=VELOCITY), "shot.toml")


def run_on(scenario, engine):
    run = scenario.build()
    run.simulation.engine = engine
    return run.run()


@pytest.mark.parametrize("engine", ENGINES)
def test_a_vacuum_shot_matches_the_closed_forms(engine):
    result = run_on(shot(), engine)
    assert result.engine == engine
    traj = result.trajectory
    s = traj.summary()
    vz, vh = SPEED * math.sin(ELEVATION), SPEED * math.cos(ELEVATION)
    # Located events, exact motion: round-off only (1e-12 relative, as the ballistic example's test).
    assert s.apogee_time_s == pytest.approx(vz / G, rel=1e-12)
    assert s.apogee_altitude_agl_m == pytest.approx(vz**2 / (2 * G), rel=1e-12)
    assert s.apogee_altitude_asl_m == s.apogee_altitude_agl_m + 1401.0
    assert s.landing_time_s == pytest.approx(2 * vz / G, rel=1e-12)
    reach = SPEED**2 * math.sin(2 * ELEVATION) / G
    assert s.landing_distance_m == pytest.approx(reach, rel=1e-12)
    assert s.landing_east_m == pytest.approx(reach * math.sin(AZIMUTH), rel=1e-12)
    assert s.landing_north_m == pytest.approx(reach * math.cos(AZIMUTH), rel=1e-12)
    assert s.landing_speed_m_s == pytest.approx(SPEED, rel=1e-12)
    assert s.max_acceleration_m_s2 == pytest.approx(G, rel=1e-9)  # Hermite: exact for constant a
    # Columns: ASL = AGL + the pad's altitude, and the environment's own altitude (the probe,
    # z + elevation, computed by each engine's altitude model) is that same number.
    np.testing.assert_array_equal(traj.altitude_asl, traj.altitude_agl + 1401.0)
    np.testing.assert_array_equal(traj.altitude_agl, traj.position[:, 2])
    np.testing.assert_allclose(traj.probes["altitude"], traj.altitude_asl, rtol=0, atol=4 * EPS * 2000.0)
    # Flight-path angle against the closed form at every sample. The recorded velocity is
    # exact to round-off, a few ulps per step: angle error <= steps * 8 eps * |v| / vh rad.
    gamma = np.degrees(np.arctan2(vz - G * traj.t, vh))
    bound = math.degrees(result.steps * 8 * EPS * SPEED / vh)
    np.testing.assert_allclose(traj.flight_path_angle_deg, gamma, rtol=0, atol=bound)
    np.testing.assert_allclose(traj.velocity_azimuth_deg, 30.0, rtol=0, atol=bound)
    # No torque, no rates: the nose keeps pointing where it was launched (launch tests' 1e-6 deg).
    np.testing.assert_allclose(traj.nose_elevation_deg, 60.0, rtol=0, atol=1e-6)
    np.testing.assert_allclose(traj.nose_azimuth_deg, 30.0, rtol=0, atol=1e-6)
    # It lands 60 m ... 1.3 km from the pad: at the site's latitude and longitude to first order.
    assert abs(s.landing_latitude_deg - 32.99) < 2 * reach / 111e3 and s.landing_latitude_deg > 32.99
    assert s.landing_longitude_deg > -106.97


def test_flight_columns_are_in_the_files_and_recomputed_on_load(tmp_path):
    traj = run_on(shot(), "python").trajectory
    path = traj.to_csv(tmp_path / "shot.csv")
    header = path.read_text().splitlines()[0].split(",")
    for name in ("altitude_agl_m", "altitude_asl_m", "latitude_deg", "longitude_deg", "flight_path_angle_deg",
                 "velocity_azimuth_deg", "nose_elevation_deg", "nose_azimuth_deg"):  # fmt: skip
        assert name in header
    loaded = Trajectory.load(path)
    assert loaded == traj
    np.testing.assert_array_equal(loaded.latitude_deg, traj.latitude_deg)
    frame = traj.to_dataframe()
    np.testing.assert_array_equal(frame["altitude_asl_m"].to_numpy(), traj.altitude_asl)


def test_run_writes_the_kml_ground_track_and_the_flight_summary(tmp_path, capsys):
    scenario_file = tmp_path / "shot.toml"
    scenario_file.write_text(SHOT.format(velocity=VELOCITY))
    assert main(["run", str(scenario_file), "--output", str(tmp_path / "out"), "--engine", "python"]) == 0
    printed = capsys.readouterr().out
    assert "flight of shot:" in printed and "AGL" in printed and "ASL" in printed
    root = ElementTree.parse(tmp_path / "out" / "ground_track.kml").getroot()
    rows = root.find(".//{http://www.opengis.net/kml/2.2}coordinates").text.split()
    first = [float(v) for v in rows[0].split(",")]
    last = [float(v) for v in rows[-1].split(",")]
    assert first == pytest.approx([-106.97, 32.99, 1401.0], abs=1e-9)
    # The landing point is on the ground: z = 0 to round-off (the located impact), so 1401 m ASL.
    assert last[2] == pytest.approx(1401.0, abs=1e-6)
    flight = json.loads((tmp_path / "out" / "summary.json").read_text())["flight"]["shot"]
    assert flight["apogee_altitude_asl_m"] == flight["apogee_altitude_agl_m"] + 1401.0
    assert flight["rail_exit_speed_m_s"] is None and flight["burnout_time_s"] is None


def test_elevation_and_azimuth_give_the_launch_attitude():
    text = SHOT.format(velocity=[0.0, 0.0, 1.0]).replace("elevation_deg = 60.0", "elevation_deg = 85.0")
    text = text.replace("azimuth_deg = 30.0", "azimuth_deg = 90.0")
    q = parse_scenario(text).build().body.state.orientation
    # Rocket axes, 5 degrees off vertical towards the east: the Euler pitch of 5 degrees.
    euler = Quaternion.from_euler(0.0, math.radians(5.0), 0.0)
    assert max(abs(a - b) for a, b in zip(q, euler, strict=True)) < 8 * EPS
    vertical = text.replace("elevation_deg = 85.0", "elevation_deg = 90.0")
    vertical = vertical.replace("azimuth_deg = 90.0\n", "")
    assert parse_scenario(vertical).build().body.state.orientation == Quaternion(1.0, 0.0, 0.0, 0.0)


def test_elevation_and_azimuth_point_an_aircraft_nose():
    text = SHOT.format(velocity=[0.0, 0.0, 1.0]).replace('kind = "6dof"', 'kind = "6dof"\naxes = "aircraft"')
    text = text.replace("elevation_deg = 60.0", "elevation_deg = 20.0")
    text = text.replace("azimuth_deg = 30.0", "azimuth_deg = 45.0")
    q = parse_scenario(text).build().body.state.orientation
    elevation, azimuth = nose_angles(q, AIRCRAFT_AXES)
    # Round-off of the rotation (launch tests: 1e-6 degrees bounds it with a wide margin).
    assert (elevation, azimuth) == (pytest.approx(20.0, abs=1e-6), pytest.approx(45.0, abs=1e-6))
    assert abs(q.rotate(Vector(0.0, 1.0, 0.0)).z) < 8 * EPS  # wings level


def test_validate_prints_where_the_nose_points(tmp_path, capsys):
    path = tmp_path / "flat.toml"
    text = SHOT.format(velocity=[0.0, 0.0, 1.0]).replace("elevation_deg = 60.0\nazimuth_deg = 30.0\n",
                                                         "euler_deg = [0.0, 85.0, 0.0]\n")  # fmt: skip
    path.write_text(text)
    assert main(["validate", str(path)]) == 0
    expected = "initial nose: elevation 5.00 deg above the horizontal, azimuth 90.00 deg"
    assert expected in capsys.readouterr().out


BAD = [
    ({"initial": "euler_deg = [0.0, 5.0, 0.0]\n"},
     "initial.euler_deg: give the attitude once: elevation_deg and azimuth_deg (the launch direction), "
     "or euler_deg, not both"),
    ({"drop": "elevation_deg = 60.0\n"}, "initial.elevation_deg: missing required value: azimuth_deg needs "
                                         "elevation_deg"),
    ({"drop": "azimuth_deg = 30.0\n"}, "initial.azimuth_deg: missing required value: elevation_deg = 60.0 "
                                       "(not vertical) needs azimuth_deg"),
    ({"swap": ("elevation_deg = 60.0", "elevation_deg = 95.0")},
     "initial.elevation_deg: must be <= 90, got 95"),
    ({"swap": ("latitude_deg = 32.99", "latitude = 32.99")},
     "environment.latitude: unknown key 'latitude'; did you mean 'latitude_deg'?"),
    ({"drop": "longitude_deg = -106.97\n"},
     "environment.longitude_deg: missing required value: give the pad's latitude_deg and "
     "longitude_deg together"),
    ({"swap": ("longitude_deg = -106.97", "longitude_deg = -106.97\n[environment.gravity]\nmodel = \"j2\""),
      "drop": "formats = [\"csv\", \"kml\"]\n"},
     "environment.latitude_deg: applies to the flat-Earth frame (environment.gravity.model = 'uniform')"),
    ({"drop": "latitude_deg = 32.99\n", "drop2": "longitude_deg = -106.97\n"},
     "output.formats[1]: 'kml' (the ground track) needs the pad's environment.latitude_deg and "
     "longitude_deg"),
    ({"swap": ("kind = \"6dof\"", "kind = \"3dof\""), "drop": "inertia = [0.5, 0.5, 0.01]\n"},
     "initial.elevation_deg: applies only to a 6dof body (body.kind = '3dof')"),
]  # fmt: skip


@pytest.mark.parametrize(("change", "message"), BAD)
def test_bad_launch_keys_give_clear_errors(change, message):
    text = SHOT.format(velocity=VELOCITY)
    for key, value in change.items():
        if key.startswith("drop"):
            assert value in text
            text = text.replace(value, "")
        elif key == "swap":
            assert value[0] in text
            text = text.replace(*value)
        elif key == "initial":
            text = text.replace("[initial]\n", "[initial]\n" + value)
        else:
            text += value
    with pytest.raises(ScenarioError) as error:
        parse_scenario(text, "shot.toml")
    assert f"shot.toml: {message}" in str(error.value), str(error.value)


def _prefix_bound(traj, result, scenario, t, column):
    """``2 n (atol + rtol max|y|)`` over the samples up to ``t`` (tests/simulation/test_engines.py)."""
    integrator = scenario.data["integrator"]
    upto = traj.t <= t
    n = min(int(np.count_nonzero(upto)), result.steps)
    values = np.abs(column[upto])
    return 2.0 * max(n, 1) * (integrator["atol"] + integrator["rtol"] * float(values.max()))


@pytest.mark.skipif(compiled_unavailable() is not None, reason="the compiled engine needs numba")
@pytest.mark.parametrize("name", example_names())
def test_the_builtin_scenarios_summaries_agree_on_both_engines(name):
    """The derivation of tests/simulation/test_engines.py: the engines' states differ by at most
    B = 2 n (atol + rtol max|y|) after n steps; an event's time by B_z / |vz| (+ a few ulps),
    its position by B + |v| dt, its speed by B_v + |a| dt; the dynamic pressure by its own B and
    the two stated accuracies; the Hermite acceleration, a combination (6 dp / h - 4 v0 - 2 v1) / h
    of the states, by 12 B_p / h^2 + 6 B_v / h, plus the two stated accuracies."""
    scenario = load_example(name)
    python, compiled = run_on(scenario, "python"), run_on(scenario, "compiled")
    a, b = python.trajectory.summary(), compiled.trajectory.summary()
    traj = python.trajectory
    speed = float(traj.speed.max())
    assert [f is None for f in a.to_dict().values()] == [f is None for f in b.to_dict().values()]
    for prefix in ("apogee", "landing"):
        t = getattr(a, f"{prefix}_time_s")
        if t is None:
            continue
        b_pos = _prefix_bound(traj, python, scenario, t, traj.position)
        b_vel = _prefix_bound(traj, python, scenario, t, traj.velocity)
        # The apogee is where vz = 0, so its time moves by (error of vz) / |dvz/dt|, with
        # |dvz/dt| >= 9.0 at the top (gravity 9.81 less at most a small vertical aerodynamic
        # component while vz = 0); the landing is where z = 0, so by (error of z) / |vz|.
        if prefix == "apogee":
            i = int(np.searchsorted(traj.t, t))
            rate = (traj.velocity[i - 1, 2] - traj.velocity[i, 2]) / (traj.t[i] - traj.t[i - 1])
            assert rate >= 9.0  # the bound's premise, measured over the step holding the apogee
            dt = b_vel / 9.0 + 1e-9 * abs(t)
        else:
            dt = b_pos / abs(float(traj.velocity[-1, 2])) + 1e-9 * abs(t)
        assert abs(getattr(b, f"{prefix}_time_s") - t) <= dt
        fields = ("apogee_altitude_agl_m", "apogee_altitude_asl_m") if prefix == "apogee" else (
            "landing_east_m", "landing_north_m")  # fmt: skip
        for field in fields:
            assert abs(getattr(a, field) - getattr(b, field)) <= b_pos + speed * dt, field
        if prefix == "landing":
            accel = a.max_acceleration_m_s2
            assert abs(a.landing_speed_m_s - b.landing_speed_m_s) <= b_vel + accel * dt
    if a.max_dynamic_pressure_pa is not None:
        q = traj.probes["dynamic_pressure"]
        b_q = _prefix_bound(traj, python, scenario, a.max_dynamic_pressure_time_s, q)
        slack = b_q + a.max_dynamic_pressure_accuracy_pa + b.max_dynamic_pressure_accuracy_pa
        assert abs(a.max_dynamic_pressure_pa - b.max_dynamic_pressure_pa) <= slack
    t = a.max_acceleration_time_s
    i = int(np.searchsorted(traj.t, t))
    steps = np.diff(traj.t[max(i - 1, 0) : i + 2])
    h = float(steps[steps > 0].min())  # the shortest interval the reported value can come from
    b_pos = _prefix_bound(traj, python, scenario, t, traj.position)
    b_vel = _prefix_bound(traj, python, scenario, t, traj.velocity)
    slack = 12 * b_pos / h**2 + 6 * b_vel / h
    slack += a.max_acceleration_accuracy_m_s2 + b.max_acceleration_accuracy_m_s2
    assert abs(a.max_acceleration_m_s2 - b.max_acceleration_m_s2) <= slack


ORBITAL = """
[body]
kind = "3dof"
mass = 1.0
[initial]
position = [6471000.0, 0.0, 0.0]
velocity = [300.0, 0.0, 0.0]
[environment.gravity]
model = "point_mass"
[environment.atmosphere]
model = "constant"
[end]
t_end = 200.0
"""


def test_an_earth_centred_run_has_only_its_altitude_above_sea_level():
    scenario = parse_scenario(ORBITAL, "up.toml")
    radius = scenario.data["environment"]["gravity"]["radius"]
    traj = scenario.run().trajectory
    assert traj.altitude_agl is None and traj.flight_path_angle_deg is None and traj.latitude_deg is None
    # |r| - radius: the environment's altitude (the recorded probe), the same formula.
    np.testing.assert_allclose(traj.altitude_asl, traj.probes["altitude"], rtol=0, atol=4 * EPS * 6.5e6)
    s = traj.summary()
    assert s.apogee_altitude_agl_m is None and s.landing_east_m is None
    # Straight up at 300 m/s: the climb to apogee by energy is v^2 / 2 g(r) to first order in
    # h / r (h ~ 4.6 km, r = 6471 km: g changes by 2 h / r ~ 1.5e-3 over the climb; 3e-3 bounds it).
    g = 3.986004418e14 / 6471000.0**2
    climb = s.apogee_altitude_asl_m - (6471000.0 - radius)
    assert climb == pytest.approx(300.0**2 / (2 * g), rel=3e-3)
    assert "altitude_agl_m" not in traj.to_dataframe().columns


def test_the_angles_plot_is_in_degrees_with_its_convention(tmp_path):
    pytest.importorskip("matplotlib")
    from rigidmotion.simulation.plots import plot_angles, plot_trajectory

    traj = run_on(shot(), "python").trajectory
    figure = plot_angles(traj)
    labels = [ax.get_ylabel() for ax in figure.axes]
    assert "elevation [deg above horizontal]" in labels and "azimuth [deg clockwise from north]" in labels
    names = [p.name for p in plot_trajectory(traj, tmp_path)]
    assert "angles.png" in names


def test_the_pad_altitude_can_be_dispersed_in_an_ensemble(tmp_path):
    from rigidmotion.montecarlo import Uniform, read_results, run_ensemble

    text = """
[body]
kind = "3dof"
mass = 1.0
[environment]
elevation = 1401.0
[initial]
velocity = [30.0, 0.0, 40.0]
[end]
t_end = 100.0
"""
    scenario = parse_scenario(text, "throw.toml")
    out = run_ensemble(scenario, {"environment.elevation": Uniform(1000.0, 2000.0)}, 3, 7,
                       tmp_path / "mc.parquet", executor="inprocess")  # fmt: skip
    df = read_results(out)
    assert (df["status"] == "ok").all()
    pads = df["value:environment.elevation"]
    assert pads.nunique() == 3 and ((pads >= 1000.0) & (pads < 2000.0)).all()
    # Drag-free: the apogee above the pad is the same vz^2 / 2g for every pad altitude, and
    # above sea level it moves with the pad (round-off of adding ~2 km: 4 ulps).
    np.testing.assert_allclose(df["apogee_altitude_agl_m"], 40.0**2 / (2 * G), rtol=1e-12)
    np.testing.assert_allclose(df["apogee_altitude_asl_m"] - pads, df["apogee_altitude_agl_m"], rtol=0,
                               atol=4 * EPS * 2100.0)  # fmt: skip
