"""The default batch runner: compiled-capable runs of a chunk share one batch call, bit for bit."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from rigidmotion.examples import load_example
from rigidmotion.montecarlo.batching import run_batched
from rigidmotion.montecarlo.chunks import validated_scenario
from rigidmotion.simulation.engines import compiled_unavailable

pytestmark = pytest.mark.skipif(compiled_unavailable() is not None, reason="the compiled engine needs numba")


def _variants(name: str, edits: list[dict]) -> list:
    base = load_example(name)
    out = []
    for edit in edits:
        data = copy.deepcopy(base.data)
        for path, value in edit.items():
            table, key = path.rsplit(".", 1)
            node = data
            for part in table.split("."):
                node = node[part]
            node[key] = value
        out.append(validated_scenario(data, base.source))
    return out


def _same(a, b) -> bool:
    """Bit-identical trajectories (every column, probe and event)."""
    ta, tb = a.trajectory, b.trajectory
    arrays = [(ta.t, tb.t), (ta.position, tb.position), (ta.velocity, tb.velocity)]
    arrays += [(ta.probes[k], tb.probes[k]) for k in ta.probes]
    if ta.kind == "6dof":
        arrays += [(ta.quaternion, tb.quaternion), (ta.angular_velocity, tb.angular_velocity)]
    return all(np.array_equal(x, y) for x, y in arrays) and a.events == b.events and a.reason == b.reason


@pytest.mark.parametrize(
    ("name", "edits"),
    [
        ("ballistic", [{"initial.velocity": [100.0, 0.0, v]} for v in (150.0, 160.0, 170.0)]),
        ("sounding-rocket", [{"body.mass": m} for m in (10.5, 11.0, 11.5)]),
    ],
)
def test_batched_runs_equal_each_run_alone_bit_for_bit(name, edits):
    scenarios = _variants(name, edits)
    batched = run_batched(scenarios)
    alone = [s.run() for s in scenarios]
    assert [r.engine for r in batched] == ["compiled"] * len(scenarios)
    assert all(_same(a, b) for a, b in zip(batched, alone, strict=True))
    assert len({r.trajectory.t[-1] for r in batched}) == len(scenarios)  # the draws really differ


def test_mixed_chunks_group_by_options_and_keep_the_order():
    edits = [{}, {"integrator.engine": "python"}, {"integrator.rtol": 1e-6}]
    fast, python, tight = _variants("falling-sphere", edits)
    results = run_batched([fast, python, tight, fast])
    assert [r.engine for r in results] == ["compiled", "python", "compiled", "compiled"]
    assert _same(results[0], results[3])
    assert results[2].steps != results[0].steps  # another tolerance: its own batch call
    assert _same(results[2], tight.run()) and _same(results[1], python.run())


def test_a_failing_run_is_returned_as_its_exception():
    good, bad = _variants("ballistic", [{}, {"integrator.max_steps": 2}])
    results = run_batched([good, bad])
    assert results[0].engine == "compiled"
    assert isinstance(results[1], Exception) and "max_steps=2" in str(results[1])
