"""Module-level samplers for the ensemble tests (workers import them by name)."""

from __future__ import annotations

import numpy as np


def flaky_mass(rng: np.random.Generator, nominal: float) -> float:
    """A mass that is NaN (the run fails) for about a third of the draws."""
    u = rng.random()
    return float("nan") if u < 0.35 else nominal * (0.9 + 0.2 * u)


#: Chunk sizes seen by :func:`recording_runner` (in-process tests only).
CHUNKS: list[int] = []


def recording_runner(scenarios):
    """A batch runner that records the size of every chunk, then runs it on the Python path."""
    from rigidmotion.montecarlo import run_scenarios

    CHUNKS.append(len(scenarios))
    return run_scenarios(scenarios)


def short_runner(scenarios):
    """A broken batch runner: one result too few."""
    return [s.run() for s in scenarios[1:]]
