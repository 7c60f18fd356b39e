"""The summary of a scenario run: apogee, speeds, flight time, impact point, attitude.

>>> from rigidmotion.examples import load_example
>>> scenario = load_example("ballistic")
>>> run = scenario.build()
>>> summary = summarize(run.run(), run, scenario)
>>> round(summary["apogee_altitude_m"], 6), round(summary["apogee_time_s"], 6)   # vz^2/2g, vz/g
(1305.236753, 16.315459)
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..aero import AIRCRAFT_AXES, MAPLEAF_AXES
from ..interpolation import cubic_hermite
from ..vector import Vector

__all__ = ["format_summary", "position_at", "summarize"]


def _event(events: list[dict[str, Any]], name: str) -> dict[str, Any] | None:
    """The first located event called ``name`` (time, and the position and velocity there), or None."""
    return next((e for e in events if e["name"] == name), None)


def position_at(traj: Any, t: float) -> Vector:
    """The position at ``t`` by cubic Hermite interpolation of the samples (positions and velocities).

    Exact for motion at constant acceleration, error O(h^4) otherwise: much closer
    near an apogee than linear interpolation between samples.
    """
    times = traj.t
    i = int(np.searchsorted(times, t, side="right")) - 1
    i = min(max(i, 0), len(times) - 2)
    if len(times) < 2 or times[i + 1] == times[i]:
        return Vector(*traj.position[i])
    t0, t1 = float(times[i]), float(times[i + 1])
    p0, p1 = traj.position[i].tolist(), traj.position[i + 1].tolist()
    v0, v1 = traj.velocity[i].tolist(), traj.velocity[i + 1].tolist()
    return Vector(*(cubic_hermite(t, t0, t1, p0[k], p1[k], v0[k], v1[k]) for k in range(3)))


def summarize(result: Any, run: Any, scenario: Any) -> dict[str, Any]:
    """A JSON-serialisable summary of a run's ``result`` (a SimulationResult)."""
    traj = result.trajectory
    altitude = run.environment.altitude
    t = traj.t
    heights = np.array([altitude(Vector(*p)) for p in traj.position.tolist()])
    summary: dict[str, Any] = {
        "scenario": scenario.name,
        "body_kind": scenario.kind,
        "method": traj.metadata.get("method"),
        "termination": result.reason,
        "steps": result.steps,
        "evaluations": result.nfev,
        "start_time_s": float(t[0]),
        "end_time_s": float(t[-1]),
        "flight_time_s": float(t[-1] - t[0]),
        "samples": len(traj),
    }
    summary["engine"] = getattr(result, "engine", "python")
    summary["engine_reason"] = getattr(result, "engine_reason", "")
    apogee = _event(result.events, "apogee")
    if apogee is not None:
        summary["apogee_time_s"] = float(apogee["time"])
        where = Vector(*apogee["position"]) if "position" in apogee else position_at(traj, apogee["time"])
        summary["apogee_altitude_m"] = altitude(where)
        summary["apogee_from"] = "event"
    else:
        i = int(np.argmax(heights))
        summary.update(apogee_time_s=float(t[i]), apogee_altitude_m=float(heights[i]), apogee_from="samples")
    speed = traj.speed
    i = int(np.argmax(speed))
    summary.update(max_speed_m_s=float(speed[i]), max_speed_time_s=float(t[i]))
    mach = traj.probes.get("mach")
    if mach is not None:
        j = int(np.argmax(mach))
        summary.update(max_mach=float(mach[j]), max_mach_time_s=float(t[j]))
    x, y, z = traj.position[-1].tolist()
    summary.update(final_position_m=[x, y, z], final_altitude_m=float(heights[-1]),
                   final_speed_m_s=float(speed[-1]))  # fmt: skip
    if result.reason == "ground_impact":
        summary["impact_point_m"] = [x, y]
        start = traj.position[0]
        summary["impact_distance_m"] = math.hypot(x - start[0], y - start[1])
    if traj.kind == "6dof":
        state = traj.state_at(len(traj) - 1)
        summary["final_euler_deg"] = [math.degrees(a) for a in state.euler_angles()]
        nose = state.orientation.rotate(_forward(scenario))
        summary["final_nose_elevation_deg"] = math.degrees(math.asin(max(-1.0, min(1.0, nose.z))))
    return summary


def _forward(scenario: Any) -> Vector:
    """The nose direction of the scenario's body axes (body frame)."""
    return (AIRCRAFT_AXES if scenario.data["body"]["axes"] == "aircraft" else MAPLEAF_AXES).forward


def _vector(values: list[float], digits: int = 1) -> str:
    return "(" + ", ".join(f"{v:.{digits}f}" for v in values) + ")"


def _engine_line(summary: dict[str, Any]) -> str:
    engine, reason = summary.get("engine", "python"), summary.get("engine_reason", "")
    return f"{engine} ({reason})" if reason else engine


def format_summary(summary: dict[str, Any]) -> str:
    """The summary as an aligned two-column text table."""
    note = " (highest sample)" if summary["apogee_from"] == "samples" else ""
    rows = [
        ("scenario", f"{summary['scenario']} ({summary['body_kind']}, {summary['method']})"),
        ("stopped by", f"{summary['termination']} after {summary['steps']} steps"),
        ("engine", _engine_line(summary)),
        ("apogee", f"{summary['apogee_altitude_m']:.1f} m at t = {summary['apogee_time_s']:.3f} s{note}"),
        ("max speed", f"{summary['max_speed_m_s']:.1f} m/s at t = {summary['max_speed_time_s']:.3f} s"),
    ]
    if "max_mach" in summary:
        rows.append(("max Mach", f"{summary['max_mach']:.3f} at t = {summary['max_mach_time_s']:.3f} s"))
    rows.append(("flight time", f"{summary['flight_time_s']:.3f} s"))
    if "impact_point_m" in summary:
        x, y = summary["impact_point_m"]
        distance = summary["impact_distance_m"]
        rows.append(("impact point", f"x = {x:.1f} m, y = {y:.1f} m ({distance:.1f} m from the start)"))
    else:
        rows.append(("final position", _vector(summary["final_position_m"]) + " m"))
    rows.append(("final speed", f"{summary['final_speed_m_s']:.1f} m/s"))
    if "final_euler_deg" in summary:
        rows.append(
            (
                "final attitude",
                f"roll, pitch, yaw = {_vector(summary['final_euler_deg'])} deg; "
                f"nose {summary['final_nose_elevation_deg']:.1f} deg above the horizon",
            )
        )
    width = max(len(name) for name, _ in rows)
    return "\n".join(f"  {name:<{width}}  {value}" for name, value in rows)
