"""Monte Carlo ensembles: reproducibility across executors, resume, failed runs, statistics."""

from __future__ import annotations

import argparse
import json
import math

import numpy as np
import pandas as pd
import pytest

pytest.importorskip("pyarrow")

from rigidmotion.errors import InvalidValueError, ScenarioError
from rigidmotion.montecarlo import (
    InProcessExecutor,
    Normal,
    ProcessExecutor,
    TruncatedNormal,
    Uniform,
    UserSampler,
    add_parser,
    apply_dispersions,
    dispersion_ellipse,
    read_results,
    run_ensemble,
    run_from_args,
    run_one,
    summarize,
)
from rigidmotion.scenario import parse_scenario

from .samplers import flaky_mass

SCENARIO = """
[body]
kind = "3dof"
mass = 2.0
[initial]
velocity = [40.0, 5.0, 60.0]
[environment.wind]
model = "constant"
velocity = [3.0, 1.0, 0.0]
[[forces]]
type = "drag"
reference_area = 0.01
cd = 0.5
[integrator]
method = "RK45"
rtol = 1e-8
atol = 1e-8
[end]
t_end = 100.0
"""
DISPERSIONS = {
    "body.mass": TruncatedNormal(0.2, 1.5, 2.5),
    "initial.velocity.2": Normal(2.0),
    "initial.velocity.0": Uniform(35.0, 45.0),
}
RUNS = 8


@pytest.fixture(scope="module")
def scenario():
    return parse_scenario(SCENARIO, "throw.toml")


@pytest.fixture(scope="module")
def reference(scenario, tmp_path_factory):
    path = tmp_path_factory.mktemp("ref") / "ref.parquet"
    return run_ensemble(scenario, DISPERSIONS, RUNS, 42, path, executor="inprocess")


def test_results_do_not_depend_on_the_executor(scenario, reference, tmp_path) -> None:
    expected = read_results(reference)
    assert list(expected["run"]) == list(range(RUNS)) and set(expected["status"]) == {"ok"}
    with ProcessExecutor(2) as pool:
        two = run_ensemble(scenario, DISPERSIONS, RUNS, 42, tmp_path / "two.parquet", executor=pool)
    pd.testing.assert_frame_equal(read_results(two), expected)  # identical, value for value
    distributed = pytest.importorskip("dask.distributed")
    from rigidmotion.montecarlo import DaskExecutor

    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
    )
    with cluster, distributed.Client(cluster) as client:
        dask = run_ensemble(scenario, DISPERSIONS, RUNS, 42, tmp_path / "dask.parquet",
                            executor=DaskExecutor(client))  # fmt: skip
    pd.testing.assert_frame_equal(read_results(dask), expected)


def test_a_run_is_reproducible_alone(scenario, reference) -> None:
    expected = read_results(reference)
    row = run_one(scenario, DISPERSIONS, seed=42, index=5)
    for key, value in row.items():
        assert expected.loc[5, key] == value or (value is None and pd.isna(expected.loc[5, key]))
    # The draws come from SeedSequence(42).spawn(RUNS)[5], whatever RUNS is.
    rng = np.random.default_rng(np.random.SeedSequence(42).spawn(RUNS)[5])
    _, values = apply_dispersions(scenario.data, DISPERSIONS, rng)
    assert values == {k[len("value:") :]: v for k, v in row.items() if k.startswith("value:")}


def test_interrupted_then_resumed_gives_the_same_file(scenario, reference, tmp_path) -> None:
    out = tmp_path / "resumed.parquet"
    seen = []

    def stop_after_three(row: dict) -> None:
        seen.append(row["run"])
        if len(seen) == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_ensemble(scenario, DISPERSIONS, RUNS, 42, out, executor=InProcessExecutor(), flush_every=2,
                     chunk_size=1, progress=stop_after_three)  # fmt: skip
    assert not out.exists()
    assert sorted(read_results(out)["run"]) == [0, 1, 2]  # every finished run was kept
    resumed = []
    run_ensemble(
        scenario,
        DISPERSIONS,
        RUNS,
        42,
        out,
        executor="inprocess",
        progress=lambda r: resumed.append(r["run"]),
    )
    assert resumed == list(range(3, RUNS))  # nothing is redone
    assert out.read_bytes() == reference.read_bytes()


def test_failed_runs_are_recorded_and_the_rest_complete(scenario, tmp_path) -> None:
    dispersions = {"body.mass": UserSampler(flaky_mass)}
    path = run_ensemble(scenario, dispersions, 12, 3, tmp_path / "flaky.parquet", executor="inprocess")
    df = read_results(path)
    failed = df[df["status"] == "invalid"]
    assert 0 < len(failed) < 12 and set(df.loc[df["status"] == "ok", "reason"]) == {"ground_impact"}
    assert set(df["status"]) == {"ok", "invalid"}
    assert all("sampled value must be finite" in e for e in failed["error"])
    assert set(failed["seed"]) == {3}
    again = run_one(scenario, dispersions, 3, int(failed["run"].iloc[0]))
    assert again["status"] == "invalid" and again["error"] == failed["error"].iloc[0]
    summary = summarize(df)
    assert summary["invalid"] == len(failed) and summary["failed"] == 0 and summary["runs"] == 12


def test_dispersion_ellipse_holds_its_probability() -> None:
    rng = np.random.default_rng(5)
    cov = np.array([[4.0, 1.5], [1.5, 2.0]])
    pts = rng.multivariate_normal([10.0, -3.0], cov, size=20000)
    e = dispersion_ellipse(pts, 0.9)
    c, s = math.cos(e["angle_rad"]), math.sin(e["angle_rad"])
    d = pts - [e["centre_x"], e["centre_y"]]
    u, v = d @ [c, s], d @ [-s, c]
    inside = np.mean((u / e["semi_major"]) ** 2 + (v / e["semi_minor"]) ** 2 <= 1.0)
    # Binomial standard error sqrt(0.9 * 0.1 / 20000) = 0.0021; 4 sigma, plus the
    # (smaller) error of the fitted covariance.
    assert abs(inside - 0.9) < 0.009


def test_dispersion_errors() -> None:
    with pytest.raises(ScenarioError, match="no such scenario value"):
        apply_dispersions({"body": {"mass": 1.0}}, {"body.masss": Normal(1.0)}, np.random.default_rng(0))
    with pytest.raises(InvalidValueError, match="need low < high"):
        Uniform(2.0, 1.0)
    with pytest.raises(InvalidValueError, match="almost no probability mass"):
        TruncatedNormal(1e-3, 5.0, 5.0 + 1e-9).sample(np.random.default_rng(0), 0.0)
    x = [TruncatedNormal(1.0, -0.1, 0.2).sample(np.random.default_rng(i), 0.0) for i in range(50)]
    assert min(x) >= -0.1 and max(x) <= 0.2


def test_command_line(tmp_path, capsys) -> None:
    scenario_file = tmp_path / "s.toml"
    scenario_file.write_text(SCENARIO)
    disp = tmp_path / "d.toml"
    disp.write_text('["body.mass"]\nkind = "normal"\nstd = 0.1\n')
    root = argparse.ArgumentParser()
    add_parser(root.add_subparsers(dest="command"))
    out = tmp_path / "mc.parquet"
    args = root.parse_args(["montecarlo", str(scenario_file), "--runs", "4", "--dispersions", str(disp),
                            "--executor", "inprocess", "-o", str(out)])  # fmt: skip
    assert run_from_args(args) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["runs"] == 4 and summary["failed"] == 0 and out.exists()
    args = root.parse_args(["montecarlo", str(scenario_file), "--runs", "4", "--executor", "dask"])
    assert run_from_args(args) == 2
    assert "needs --scheduler" in capsys.readouterr().err


def test_plot_ensemble_writes_a_png_and_leaves_the_backend_alone(reference, tmp_path) -> None:
    matplotlib = pytest.importorskip("matplotlib")
    from rigidmotion.montecarlo import plot_ensemble

    backend = matplotlib.get_backend()
    png = tmp_path / "mc.png"
    fig = plot_ensemble(read_results(reference), path=png)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert matplotlib.get_backend() == backend
    impact_axes = fig.axes[0]
    assert impact_axes.get_xlabel() == "x (east), m"
    assert any(p.__class__.__name__ == "Ellipse" for p in impact_axes.patches)
