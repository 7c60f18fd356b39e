"""The dispersion plan: draws mapped to the compiled parameters give the full path's rows, bit for bit."""

from __future__ import annotations

import copy

import pytest

pytest.importorskip("pyarrow")

from rigidmotion.examples import load_example
from rigidmotion.montecarlo import ChunkTask, Normal, Uniform, read_results, run_chunk, run_ensemble
from rigidmotion.montecarlo.chunks import run_scenarios, validated_scenario
from rigidmotion.montecarlo.ensemble import snapshot
from rigidmotion.montecarlo.fingerprint import scenario_files
from rigidmotion.montecarlo.plan import dispersion_plan
from rigidmotion.scenario import Scenario, parse_scenario
from rigidmotion.simulation.engines import compiled_unavailable

pytestmark = pytest.mark.skipif(compiled_unavailable() is not None, reason="a plan needs the compiled engine")

#: Every way the plan maps a draw: copies into p (wind, drag table, area, damping), the start state
#: (attitude, velocity), and the mass record (dry mass, CG, inertia, propellant).
DISPERSIONS = {
    "body.mass": Normal(0.2),
    "body.cg.2": Normal(0.02),
    "body.inertia.2": Normal(0.001),  # the axial moment: I1 + I2 >= I3 holds for any draw near it
    "forces.0.propellant_mass": Normal(0.1),
    "forces.0.propellant_cg.2": Normal(0.01),
    "initial.euler_deg.1": Uniform(3.0, 5.0),
    "initial.velocity.0": Normal(0.5),
    "environment.wind.velocities.2.0": Normal(2.0),
    "forces.1.cd.values.3": Normal(0.02),
    "forces.2.reference_area": Normal(1e-4),
    "forces.3.cmq": Normal(100.0),
    "environment.elevation": Uniform(0.0, 1500.0),  # also the altitude model of the rows
}


def _snapshot(name: str = "sounding-rocket") -> Scenario:
    scenario = load_example(name)
    return snapshot(scenario, scenario_files(scenario.data, scenario.source))


def _rows(scenario: Scenario, dispersions: dict, indices: range, plan) -> list[dict]:
    task = ChunkTask(data=scenario.data, source=scenario.source, dispersions=dispersions, seed=7,
                     indices=tuple(indices), runner=run_scenarios, plan=plan)
    nominal = copy.deepcopy(task.data)
    rows = run_chunk(task)
    assert task.data == nominal  # the runs' copies left the nominal data alone
    return rows


def test_planned_rows_are_the_full_paths_rows_bit_for_bit() -> None:
    scenario = _snapshot()
    plan, why = dispersion_plan(scenario, DISPERSIONS, "test-1")
    assert plan is not None, why
    assert plan.state_from_initial and plan.mass_region is not None and plan.rebuild_environment
    assert {t.path for t in plan.targets if t.copies} >= {"environment.wind.velocities.2.0", "forces.3.cmq"}
    planned = _rows(scenario, DISPERSIONS, range(6), plan)
    full = _rows(scenario, DISPERSIONS, range(6), None)  # validated, built and compiled per run
    assert [r["status"] for r in planned] == ["ok"] * 6
    assert planned == full  # every column equal (floats compared exactly)
    assert len({r["apogee_altitude_asl_m"] for r in planned}) == 6  # the draws really differ


def test_out_of_range_and_unphysical_draws_get_the_full_validations_error() -> None:
    scenario = _snapshot()
    dispersions = {
        "body.mass": Normal(12.0),  # mass > 0 (schema bound): about 18% of the draws fail it
        "body.inertia.2": Uniform(12.0, 12.8),  # I1 + I2 >= I3 = 12.4 (physics check): half fail it
        "initial.position.2": Uniform(-0.5, 1.5),  # a start below the ground (physics check)
    }
    plan, why = dispersion_plan(scenario, dispersions, "test-2")
    assert plan is not None, why
    planned = _rows(scenario, dispersions, range(24), plan)
    full = _rows(scenario, dispersions, range(24), None)
    assert planned == full
    errors = " ".join(r["error"] for r in planned)
    assert "body.mass: must be > 0" in errors and "physical inertia tensor" in errors
    assert "starts below the ground" in errors
    assert {r["status"] for r in planned} == {"ok", "invalid"}


@pytest.mark.parametrize("path", ["integrator.rtol", "end.t_end", "initial.time", "integrator.max_steps"])
def test_draws_the_plan_cannot_map_take_the_full_path(path, tmp_path) -> None:
    scenario = _snapshot()
    dispersions = {"body.mass": Normal(0.1), path: Normal(0.0)}  # the nominal value itself
    plan, why = dispersion_plan(scenario, dispersions, "test-3")
    assert plan is None and why.startswith(f"{path}: ")  # the loop options, t0; an integer key
    out = run_ensemble(scenario, dispersions, 2, 0, tmp_path / "mc.parquet", executor="inprocess")
    rows = read_results(out)
    # A float drawn for an integer key is refused by the full validation, as without a plan.
    expected = "invalid" if path == "integrator.max_steps" else "ok"
    assert list(rows["status"]) == [expected] * 2


def test_an_ensemble_with_a_plan_builds_the_scenario_a_fixed_number_of_times(tmp_path, monkeypatch) -> None:
    scenario = load_example("sounding-rocket")
    dispersions = {"body.mass": Normal(0.2), "initial.euler_deg.1": Uniform(3.0, 5.0)}
    builds = []
    original = Scenario.build
    monkeypatch.setattr(Scenario, "build", lambda self: builds.append(1) or original(self))
    counts = []
    for runs in (4, 20):
        builds.clear()
        out = tmp_path / f"mc{runs}.parquet"
        out = run_ensemble(scenario, dispersions, runs, 3, out, executor="inprocess")
        assert set(read_results(out)["status"]) == {"ok"}
        counts.append(len(builds))
    # The plan's probes and one nominal build per worker, whatever the number of runs (without a
    # plan every run is validated and built: 4 and 20 builds more).
    assert counts[0] == counts[1]


BOOSTED_THROW = """
[body]
kind = "3dof"
mass = 2.0
[initial]
position = [0.0, 0.0, 1.0]
velocity = [3.0, 0.0, 10.0]
[environment.atmosphere]
model = "constant"
temperature = 280.0
pressure = 90000.0
[[forces]]
type = "thrust"
time = [0.0, 0.1, 1.0, 1.2]
thrust = [0.0, 50.0, 40.0, 0.0]
propellant_mass = 0.2
[[forces]]
type = "drag"
reference_area = 0.01
cd = 0.5
[end]
t_end = 60.0
"""


def test_a_3dof_burning_mass_is_mapped_and_other_formulas_are_not() -> None:
    scenario = parse_scenario(BOOSTED_THROW, "boost.toml")
    dispersions = {"body.mass": Normal(0.1), "forces.0.propellant_mass": Normal(0.02),
                   "forces.0.ignition_time": Uniform(0.0, 0.5), "forces.1.cd": Normal(0.05)}  # fmt: skip
    plan, why = dispersion_plan(scenario, dispersions, "test-4")
    assert plan is not None and plan.mass_region is not None, why  # the point mass of a burning motor
    assert _rows(scenario, dispersions, range(6), plan) == _rows(scenario, dispersions, range(6), None)
    # The gas constants give the density (p / (R T)) and a thrust entry the impulse table: no plan.
    for path in ("environment.atmosphere.temperature", "forces.0.thrust.2"):
        plan, why = dispersion_plan(scenario, {path: Normal(0.1)}, "test-5")
        assert plan is None
        assert why == f"{path}: packed into the parameters through a formula the plan does not rebuild"


def test_a_worker_does_not_reuse_another_scenarios_nominal_run_under_the_same_token() -> None:
    # The token is the caller's: two plans that share one (here the rocket, and the rocket
    # stopped at 20 s) must each fly their own nominal loop options and events, not the first's.
    scenario = _snapshot()
    data = copy.deepcopy(scenario.data)
    data["end"]["t_end"] = 20.0
    short = validated_scenario(data, scenario.source)
    dispersions = {"body.mass": Normal(0.1)}
    first, why = dispersion_plan(scenario, dispersions, "shared")
    second, why2 = dispersion_plan(short, dispersions, "shared")
    assert first is not None and second is not None, (why, why2)
    assert {r["status"] for r in _rows(scenario, dispersions, range(2), first)} == {"ok"}
    planned = _rows(short, dispersions, range(2), second)
    assert planned == _rows(short, dispersions, range(2), None)
    assert {r["reason"] for r in planned} == {"end_time"}


def test_a_custom_samplers_non_float_draw_gets_the_full_paths_verdict() -> None:
    # The schema wants a number: the full path refuses an np.int64 draw ("expected a number"),
    # so the plan must not map it (rows equal, whatever the verdict).
    import numpy as np

    from rigidmotion.montecarlo.dispersions import Dispersion

    class IntegerDraw(Normal):
        def sample(self, rng, nominal):  # type: ignore[no-untyped-def]
            return np.int64(round(super().sample(rng, nominal)))

    scenario = _snapshot()
    dispersions = {"body.mass": IntegerDraw(1.0)}
    assert issubclass(IntegerDraw, Dispersion)
    plan, why = dispersion_plan(scenario, dispersions, "integer-draw")
    assert plan is not None, why
    assert _rows(scenario, dispersions, range(3), plan) == _rows(scenario, dispersions, range(3), None)


# The same throw from the surface of a point-mass Earth (radius 6371008.8 m).
ORBITAL_THROW = BOOSTED_THROW.replace("position = [0.0, 0.0, 1.0]", "position = [0.0, 0.0, 6371009.8]")
ORBITAL_THROW = ORBITAL_THROW.replace("[environment.atmosphere]",
                                      '[environment.gravity]\nmodel = "point_mass"\n[environment.atmosphere]')


def test_the_rows_rebuild_the_altitude_model_only_when_a_draw_changes_it() -> None:
    # Found by probing the build, not from a list of paths: the flat-Earth elevation and the
    # sphere's radius move the altitude the rows' apogees use; mu (parameters only) does not,
    # nor does the elevation on a spherical Earth, where altitudes are above the sphere.
    flat, spherical = parse_scenario(BOOSTED_THROW, "boost.toml"), parse_scenario(ORBITAL_THROW, "orbit.toml")
    cases = ((flat, "environment.elevation", True), (spherical, "environment.gravity.radius", True),
             (spherical, "environment.gravity.mu", False),
             (spherical, "environment.elevation", False))  # fmt: skip
    for scenario, path, rebuilds in cases:
        dispersions = {"body.mass": Normal(0.1), path: Normal(1.0)}
        plan, why = dispersion_plan(scenario, dispersions, f"altitude-{path}")
        assert plan is not None, why
        assert plan.rebuild_environment is rebuilds
        assert _rows(scenario, dispersions, range(4), plan) == _rows(scenario, dispersions, range(4), None)


def test_why_no_plan_is_used_is_said_once(tmp_path, capsys) -> None:
    scenario = parse_scenario(BOOSTED_THROW, "boost.toml")
    dispersions = {"body.mass": Normal(0.1), "integrator.rtol": Normal(0.0)}
    _, why = dispersion_plan(scenario, dispersions, "why")
    run_ensemble(scenario, dispersions, 3, 0, tmp_path / "mc.parquet", executor="inprocess", progress=True)
    err = capsys.readouterr().err
    assert err.count(f"no dispersion plan: {why})") == 1 and why.startswith("integrator.rtol: ")
    assert err.index("no dispersion plan") < err.index("montecarlo: 3/3 runs")  # before the progress lines


def test_a_targets_bounds_are_the_schemas() -> None:
    from rigidmotion.montecarlo.plan import Target
    from rigidmotion.scenario.schema import Key
    from rigidmotion.scenario.validate import range_problem

    keys = [Key("number", above=0.0), Key("number", minimum=-1.0, maximum=2.0), Key("number")]
    values = (-1.0, -0.5, 0.0, 5e-324, 1.0, 2.0, 2.0000000000000004, float("nan"))
    # Expected verdicts written out (within is range_problem itself, so comparing the two could not
    # fail): above 0 exclusive; [-1, 2] inclusive; NaN fails every bound; no bounds, nothing fails
    # (a non-finite draw takes the full path before any bound is asked).
    expected = [
        (False, False, False, True, True, True, True, False),
        (True, True, True, True, True, True, False, False),
        (True, True, True, True, True, True, True, True),
    ]
    for key, verdicts in zip(keys, expected, strict=True):
        target = Target(path="p", nominal=1.0, key=key, copies=())
        assert tuple(target.within(value) for value in values) == verdicts, key
        assert all((range_problem(v, key) == "") is ok for v, ok in zip(values, verdicts, strict=True))
    assert not Target(path="p", nominal=1.0, key=keys[0], copies=()).within(0.0)  # above is exclusive
    assert Target(path="p", nominal=1.0, key=keys[1], copies=()).within(2.0)  # maximum is inclusive
