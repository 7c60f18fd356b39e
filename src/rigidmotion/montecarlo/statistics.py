"""Summary statistics and plots of ensemble results: apogee and impact-point distributions.

The dispersion ellipse of the impact points is the level set of the fitted bivariate
normal that holds a fraction ``p`` of the probability: with the sample covariance
``C = V diag(l1, l2) V^T``, its semi-axes are ``k sqrt(l_i)`` along the eigenvectors,
``k = sqrt(-2 ln(1 - p))`` (the chi-square quantile with 2 degrees of freedom).

>>> import numpy as np
>>> e = dispersion_ellipse(np.array([[0.0, 0.0], [2.0, 0.0], [0.0, 1.0], [2.0, 1.0]]), 0.5)
>>> # var x = 4/3, var y = 1/3, k = sqrt(2 ln 2): semi-axes k sqrt(4/3), k sqrt(1/3)
>>> [round(v, 6) for v in (e["centre_x"], e["centre_y"], e["semi_major"], e["semi_minor"])]
[1.0, 0.5, 1.359556, 0.679778]
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import InvalidValueError

__all__ = ["dispersion_ellipse", "plot_ensemble", "summarize"]


def dispersion_ellipse(points: np.ndarray, probability: float = 0.95) -> dict[str, float]:
    """Centre, semi-axes (m) and orientation (rad from +x to the major axis) of the ellipse.

    ``points`` has shape (N, 2), N >= 3 (sample covariance with N - 1).
    """
    pts = np.asarray(points, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 2 or pts.shape[0] < 3:
        raise InvalidValueError(f"points must have shape (N, 2) with N >= 3, got shape {pts.shape}")
    if not 0.0 < probability < 1.0:
        raise InvalidValueError(f"probability must be in (0, 1), got {probability!r}")
    centre = pts.mean(axis=0)
    cov = np.cov(pts.T)
    values, vectors = np.linalg.eigh(cov)
    k = math.sqrt(-2.0 * math.log(1.0 - probability))
    major = vectors[:, 1]
    return {
        "centre_x": float(centre[0]),
        "centre_y": float(centre[1]),
        "semi_major": float(k * math.sqrt(max(values[1], 0.0))),
        "semi_minor": float(k * math.sqrt(max(values[0], 0.0))),
        "angle_rad": float(math.atan2(major[1], major[0])),
        "probability": float(probability),
    }


def _stats(values: np.ndarray) -> dict[str, float]:
    if values.size == 0:
        return {}
    return {
        "mean": float(values.mean()),
        "std": float(values.std(ddof=1)) if values.size > 1 else 0.0,
        "min": float(values.min()),
        "p05": float(np.percentile(values, 5)),
        "median": float(np.median(values)),
        "p95": float(np.percentile(values, 95)),
        "max": float(values.max()),
    }


def _column(results: Any, name: str) -> list[Any]:
    """Column ``name`` of a DataFrame or a pyarrow Table, as a list (missing values None or NaN)."""
    column = results[name]
    return column.to_pylist() if hasattr(column, "to_pylist") else column.tolist()


def summarize(results: Any, probability: float = 0.95) -> dict[str, Any]:
    """Counts, apogee and impact statistics, and the impact dispersion ellipse of ensemble results.

    ``results`` is a pandas DataFrame (:func:`~rigidmotion.montecarlo.read_results`) or a
    pyarrow Table of the same columns. Runs whose status is not ``"ok"`` (``"invalid"``
    draws, ``"failed"`` runs) are counted, not included in the statistics.

    >>> import pandas as pd
    >>> df = pd.DataFrame({"status": ["ok", "failed", "invalid"], "apogee_altitude_asl_m": [10.0, None, None],
    ...                    "apogee_altitude_agl_m": [9.0, None, None], "apogee_time_s": [1.0, None, None],
    ...                    "impact_x_m": [1.0, None, None], "impact_y_m": [2.0, None, None]})
    >>> s = summarize(df); s["runs"], s["failed"], s["invalid"], s["apogee_altitude_asl_m"]["mean"]
    (3, 1, 1, 10.0)
    """
    status = np.array(_column(results, "status"), dtype=object)
    ok = status == "ok"
    out: dict[str, Any] = {"runs": len(status), "failed": int((status == "failed").sum()),
                           "invalid": int((status == "invalid").sum())}  # fmt: skip

    def values(name: str) -> np.ndarray:  # None and NaN alike: missing
        return np.array(_column(results, name), dtype=np.float64)[ok]

    for column in ("apogee_altitude_asl_m", "apogee_altitude_agl_m", "apogee_time_s"):
        found = values(column)
        out[column] = _stats(found[~np.isnan(found)])
    impacts = np.column_stack([values("impact_x_m"), values("impact_y_m")])
    impacts = impacts[~np.isnan(impacts).any(axis=1)]
    out["impact_x_m"] = _stats(impacts[:, 0]) if impacts.size else {}
    out["impact_y_m"] = _stats(impacts[:, 1]) if impacts.size else {}
    out["impact_ellipse"] = dispersion_ellipse(impacts, probability) if len(impacts) >= 3 else None
    return out


def plot_ensemble(results: Any, probability: float = 0.95, path: Any = None) -> Any:
    """Impact points with their dispersion ellipse, and the apogee histogram (matplotlib Figure)."""
    # A Figure without pyplot: no display needed, and the user's backend is left alone.
    from matplotlib.figure import Figure
    from matplotlib.patches import Ellipse

    summary = summarize(results, probability)
    ok = results[results["status"] == "ok"]
    fig = Figure(figsize=(11, 4.5))
    ax_map, ax_hist = fig.subplots(1, 2)
    ax_map.scatter(ok["impact_x_m"], ok["impact_y_m"], s=8, alpha=0.6, label="impact points")
    e = summary["impact_ellipse"]
    if e is not None:
        ax_map.add_patch(Ellipse((e["centre_x"], e["centre_y"]), 2 * e["semi_major"], 2 * e["semi_minor"],
                                 angle=math.degrees(e["angle_rad"]), fill=False, color="C3",
                                 label=f"{probability:.0%} ellipse"))  # fmt: skip
    ax_map.set_xlabel("x (east), m")
    ax_map.set_ylabel("y (north), m")
    ax_map.set_aspect("equal", adjustable="datalim")
    ax_map.legend()
    ax_hist.hist(ok["apogee_altitude_agl_m"].dropna(), bins=30)
    ax_hist.set_xlabel("apogee above the launch site, m")
    ax_hist.set_ylabel("runs")
    fig.suptitle(f"{summary['runs']} runs, {summary['failed']} failed, {summary['invalid']} invalid draws")
    fig.tight_layout()
    if path is not None:
        fig.savefig(path)
    return fig
