"""Checks of a scenario that span several keys or need the physics (after the schema).

They run on the normalized data of :func:`~rigidmotion.scenario.validate.check_schema`
(skipping anything the schema already rejected) and add problems for non-physical
or inconsistent values: a tensor that is not a physical inertia, two attitudes,
a fixed-step method without a step, an unknown method, a thrust curve that cannot
be read, a start below the ground or inside the planet... Files named in the
scenario are read here, once, relative to the scenario file; what they hold is
kept for building the run.
"""

from __future__ import annotations

import contextlib
import hashlib
import math
import os
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from importlib.resources import as_file
from importlib.resources.abc import Traversable
from pathlib import Path
from typing import Any

from ..environment import TableAtmosphere
from ..errors import RigidMotionError
from ..forcemodels import ThrustCurve
from ..inertia import Inertia
from ..integrate.registry import get_tableau
from ..vector import Vector
from .flight_checks import check_flight
from .schema import SIX_DOF_PROBES
from .validate import Problem, excerpt

#: Longest part of a library error about a named file that a problem quotes.
_MESSAGE_LENGTH = 300
#: The digest recorded for a data file whose readings through one source differed (matches none).
CHANGED_WHILE_READ = "changed while read"

__all__ = ["CHANGED_WHILE_READ", "Source", "check_semantics"]

#: Force types that need a 6-DoF body.
SIX_DOF_FORCES = ("constant_moment", "normal_force", "damping")
# Output times are held in memory as an array: 1e7 of them are 80 MB.
_MAX_SAMPLES = 1e7


@dataclass(frozen=True)
class Source:
    """Where a scenario came from: its name in messages and the folder of its relative paths.

    ``base`` is a directory (a :class:`pathlib.Path`, or an
    :mod:`importlib.resources` traversable for packaged examples), or None.
    """

    name: str
    base: Path | Traversable | None = None
    files: dict[tuple[str, str], Any] | None = field(default=None, compare=False, repr=False)
    """What the data files read through this source held, by (relative path, how it was read):
    filled on the first read and used instead of reading again, so that every scenario
    validated with this source (an ensemble's dispersed runs) uses the same file
    contents even if a file changes meanwhile; None (the default) reads every time.
    ``(relative path, "sha256")`` holds the SHA-256 of the very bytes that were parsed
    (:data:`CHANGED_WHILE_READ` if two readings of the file differed)."""

    @contextlib.contextmanager
    def path(self, relative: str) -> Iterator[Path]:
        """A real file path for ``relative`` (resolved against ``base``)."""
        given = Path(os.path.expanduser(relative))
        if given.is_absolute() or self.base is None:
            yield given
        elif isinstance(self.base, Path):
            yield self.base / given
        else:
            with as_file(self.base.joinpath(relative)) as real:
                yield Path(real)


def _inertia(mass: float, cg: Any, tensor: Any, key: str, add: Callable[[str, str], None]) -> Inertia | None:
    try:
        return Inertia(mass, Vector(*cg), tensor)
    except RigidMotionError as exc:
        add(key, f"{exc} (got {tensor!r}); a physical inertia tensor is symmetric, positive definite and "
                 "satisfies I1 + I2 >= I3")  # fmt: skip
        return None


def _read(source: Source, relative: str, key: str, add: Callable[[str, str], None], reader: Any,
          how: str) -> Any:  # fmt: skip
    """``reader(path, contents)`` for a scenario-relative file (``contents``: its bytes, read once and
    hashed into :attr:`Source.files`), or a problem naming the file.

    ``how`` names what ``reader`` makes of the file, with every option it applies (the key
    of :attr:`Source.files` with ``relative``): two readings that differ must differ in it.
    """
    memo = (relative, how)
    if source.files is not None and memo in source.files:
        return source.files[memo]
    value = _read_file(source, relative, key, add, reader)
    if source.files is not None and value is not None:
        source.files[memo] = value
    return value


def _read_file(source: Source, relative: str, key: str, add: Callable[[str, str], None], reader: Any) -> Any:
    name = excerpt(relative)
    try:
        with source.path(relative) as path:
            if not path.is_file():
                add(key, f"file {name} not found (looked for {excerpt(str(path))}; relative paths are "
                         "relative to the scenario file)")  # fmt: skip
                return None
            try:
                contents = path.read_bytes()
            except OSError:
                return reader(path, None)  # the reader reads it again and says why it cannot
            if source.files is not None:  # the digest of the bytes parsed, not of a later reading
                digest = hashlib.sha256(contents).hexdigest()
                known = source.files.setdefault((relative, "sha256"), digest)
                if known != digest:
                    source.files[(relative, "sha256")] = CHANGED_WHILE_READ
            return reader(path, contents)
    except (RigidMotionError, OSError, UnicodeDecodeError, ValueError) as exc:
        text = str(exc) if isinstance(exc, RigidMotionError) else type(exc).__name__
        if len(text) > _MESSAGE_LENGTH:
            text = text[: _MESSAGE_LENGTH - 3] + "..."
        add(key, f"cannot read {name}: {text}")
        return None


def _rejected(resources: dict, key: str) -> bool:
    """Whether the schema already reported ``key`` or an entry of it."""
    return any(r == key or r.startswith((f"{key}[", f"{key}.")) for r in resources["rejected"])


def check_body(data: dict, add: Callable[[str, str], None], resources: dict) -> None:
    body = data["body"]
    if body["kind"] != "6dof" or body["mass"] is None or body["cg"] is None:
        return
    if body["inertia"] is None:
        if not _rejected(resources, "body.inertia"):
            add("body.inertia", "missing required value (needed for a 6dof body: the inertia tensor about "
                                "the CG, kg m^2, 3 principal moments or a 3x3 array)")  # fmt: skip
        return
    resources["dry"] = _inertia(body["mass"], body["cg"], body["inertia"], "body.inertia", add)


def check_initial(data: dict, add: Callable[[str, str], None]) -> None:
    initial, end = data["initial"], data["end"]
    if initial["euler_deg"] is not None and initial["quaternion"] is not None:
        add("initial.quaternion", "give the attitude once: euler_deg or quaternion, not both")
    check_launch_angles(initial, add)
    if initial["angular_velocity"] is not None and initial["angular_velocity_deg"] is not None:
        add("initial.angular_velocity_deg", "give the body rates once: angular_velocity or "
                                            "angular_velocity_deg, not both")  # fmt: skip
    t0, t_end = initial["time"], end["t_end"]
    if t0 is not None and t_end is not None and not t_end > t0:
        add("end.t_end", f"must be > initial.time = {t0!r} s, got {t_end!r} s")


def check_launch_angles(initial: dict, add: Callable[[str, str], None]) -> None:
    """The launch direction: elevation_deg with azimuth_deg, instead of euler_deg or quaternion."""
    elevation, azimuth = initial.get("elevation_deg"), initial.get("azimuth_deg")
    if elevation is None and azimuth is None:
        return
    given = [name for name in ("euler_deg", "quaternion") if initial.get(name) is not None]
    if given:
        add(f"initial.{given[0]}", "give the attitude once: elevation_deg and azimuth_deg (the launch "
                                   f"direction), or {given[0]}, not both")  # fmt: skip
    if elevation is None:
        add("initial.elevation_deg", "missing required value: azimuth_deg needs elevation_deg, the nose's "
                                     "angle above the horizontal (90: straight up)")  # fmt: skip
    elif azimuth is None and elevation != 90.0:
        add("initial.azimuth_deg", f"missing required value: elevation_deg = {elevation!r} (not vertical) "
                                   "needs azimuth_deg, the compass direction of the launch in degrees "
                                   "clockwise from north (90: east)")  # fmt: skip


def check_launch_site(data: dict, add: Callable[[str, str], None]) -> None:
    """The pad's latitude and longitude: together, and only in the flat-Earth frame."""
    env = data["environment"]
    gravity = env["gravity"]
    given = [key for key in ("latitude_deg", "longitude_deg") if env[key] is not None]
    if gravity and gravity["model"] != "uniform" and given:
        add(f"environment.{given[0]}", f"applies to the flat-Earth frame (environment.gravity.model = "
                                       f"'uniform'), not to the Earth-centred frame of {gravity['model']!r}, "
                                       "whose initial.position says where the flight starts")  # fmt: skip
    elif len(given) == 1:
        missing = "longitude_deg" if given[0] == "latitude_deg" else "latitude_deg"
        add(f"environment.{missing}", "missing required value: give the pad's latitude_deg and "
                                      "longitude_deg together")  # fmt: skip


def check_environment(data: dict, add: Callable[[str, str], None], source: Source, resources: dict) -> None:
    env = data["environment"]
    wind = env["wind"]
    if (
        wind
        and wind["model"] == "profile"
        and wind["altitudes"] is not None
        and wind["velocities"] is not None
    ):
        altitudes, velocities = wind["altitudes"], wind["velocities"]
        if len(altitudes) != len(velocities):
            add("environment.wind.velocities", f"needs one wind vector per altitude: got {len(velocities)} "
                                               f"vectors for {len(altitudes)} altitudes")  # fmt: skip
        bad = [i for i in range(len(altitudes) - 1) if not altitudes[i + 1] > altitudes[i]]
        if bad:
            i = bad[0]
            add("environment.wind.altitudes", f"must be strictly increasing, got {altitudes[i]!r} then "
                                              f"{altitudes[i + 1]!r} at entries {i}, {i + 1}")  # fmt: skip
    atmosphere = env["atmosphere"]
    if atmosphere and atmosphere["model"] == "table" and atmosphere["file"] is not None:
        outside = atmosphere["outside"] or "raise"
        resources["atmosphere"] = _read(source, atmosphere["file"], "environment.atmosphere.file", add,
                                        lambda p, b: TableAtmosphere.from_csv(p, outside=outside, contents=b),
                                        f"table atmosphere, outside={outside!r}")  # fmt: skip
    gravity, position = env["gravity"], data["initial"]["position"]
    if gravity and gravity["model"] != "uniform" and position is not None and gravity["radius"] is not None:
        r = math.hypot(*position)
        if r <= gravity["radius"]:
            add(
                "initial.position",
                f"is inside the planet: |position| = {r:.6g} m <= radius "
                f"{gravity['radius']:.6g} m (gravity model {gravity['model']!r} uses an Earth-centred frame)",
            )


def check_forces(data: dict, add: Callable[[str, str], None], source: Source, resources: dict) -> None:
    kind = data["body"]["kind"]
    body_cg = data["body"]["cg"] or [0.0, 0.0, 0.0]
    for i, force in enumerate(data["forces"]):
        key, ftype = f"forces[{i}]", force["type"]
        if kind == "3dof" and (
            ftype in SIX_DOF_FORCES or (ftype == "constant_force" and force["frame"] == "body")
        ):
            what = f"type {ftype!r}" + (" with frame 'body'" if ftype == "constant_force" else "")
            add(f"{key}.type", f"{what} needs a 6dof body (body.kind = '3dof')")
        if ftype == "thrust":
            direction = force["direction"]
            if direction is not None and not any(direction):
                add(f"{key}.direction", "must be a non-zero vector (the thrust axis in body axes), "
                                        "got [0, 0, 0]")  # fmt: skip
            _check_thrust(force, key, kind, body_cg, add, source, resources)


def _motor_curve(path: Any, contents: bytes | None) -> ThrustCurve:
    """The thrust curve of a RASP ``.eng`` or RockSim ``.rse`` file's only motor."""
    from ..motors import load_motor

    return load_motor(path, contents=contents).curve


def _csv_curve(path: Any, contents: bytes | None) -> ThrustCurve:
    return ThrustCurve.from_csv(path, contents=contents)


def _check_thrust(force: dict, key: str, kind: str | None, body_cg: list[float],
                  add: Callable[[str, str], None], source: Source, resources: dict) -> None:  # fmt: skip
    inline = force["time"] is not None or force["thrust"] is not None
    if force["curve"] is not None and inline:
        add(f"{key}.curve", "give the thrust curve once: curve (a file) or time and thrust arrays, not both")
    elif force["curve"] is not None:
        motor = str(force["curve"]).lower().endswith((".eng", ".rse"))
        reader = _motor_curve if motor else _csv_curve
        curve = _read(source, force["curve"], f"{key}.curve", add, reader, "motor" if motor else "thrust csv")
        resources["curves"][key] = curve
    elif force["time"] is None or force["thrust"] is None:
        if not _rejected(resources, f"{key}.time") and not _rejected(resources, f"{key}.thrust"):
            add(f"{key}.curve", "missing required value: a thrust curve file (curve) or both time and thrust")
    elif len(force["time"]) != len(force["thrust"]):
        add(
            f"{key}.thrust", f"needs one thrust per time: got {len(force['thrust'])} for {len(force['time'])}"
        )
    else:
        try:
            resources["curves"][key] = ThrustCurve(force["time"], force["thrust"])
        except RigidMotionError as exc:
            add(f"{key}.time", str(exc))
    mass, tensor = force["propellant_mass"], force["propellant_inertia"]
    if mass is None or kind != "6dof":
        return
    if mass == 0.0 and tensor is not None:
        add(f"{key}.propellant_inertia", "is given but propellant_mass is 0")
    elif mass > 0.0 and tensor is None:
        add(
            f"{key}.propellant_inertia",
            "missing required value (needed when propellant_mass > 0 on a "
            "6dof body: the full propellant's tensor about its own CG, kg m^2)",
        )
    elif mass > 0.0:
        cg = force["propellant_cg"] or body_cg
        resources["propellants"][key] = _inertia(mass, cg, tensor, f"{key}.propellant_inertia", add)


def check_integrator(data: dict, add: Callable[[str, str], None]) -> None:
    integrator = data["integrator"]
    method = integrator["method"]
    if method is None:
        return
    try:
        tableau = get_tableau(method)
    except RigidMotionError as exc:
        add("integrator.method", str(exc))
        return
    if not tableau.adaptive and integrator["dt"] is None:
        add("integrator.dt", f"missing required value: the fixed-step method {method!r} needs a step dt (s)")
    low, high = integrator["min_step"], integrator["max_step"]
    if low is not None and high is not None and low > high:
        add("integrator.min_step", f"must be <= integrator.max_step = {high!r} s, got {low!r} s")


def check_end_and_output(data: dict, add: Callable[[str, str], None]) -> None:
    end, initial, kind = data["end"], data["initial"], data["body"]["kind"]
    gravity = data["environment"]["gravity"]
    flat = not gravity or gravity["model"] == "uniform"
    if end["ground_impact"]:
        _check_start_above_ground(data, flat, add)
    interval, t0, t_end = data["output"]["interval"], initial["time"], end["t_end"]
    if (
        interval is not None
        and t0 is not None
        and t_end is not None
        and (t_end - t0) / interval > _MAX_SAMPLES
    ):
        count = (t_end - t0) / interval
        add(
            "output.interval",
            f"would record {count:.3g} samples (more than {_MAX_SAMPLES:g}); "
            f"got {interval!r} s for a run of {t_end - t0!r} s",
        )
    formats = data["output"]["formats"] or []
    env = data["environment"]
    if "kml" in formats and (env["latitude_deg"] is None or env["longitude_deg"] is None):
        add(f"output.formats[{formats.index('kml')}]",
            "'kml' (the ground track) needs the pad's environment.latitude_deg and longitude_deg")
    probes = data["output"]["probes"] or []
    for i, name in enumerate(probes):
        if kind == "3dof" and name in SIX_DOF_PROBES:
            add(f"output.probes[{i}]", f"probe {name!r} needs a 6dof body (body.kind = '3dof')")
        if name == "thrust" and not any(f["type"] == "thrust" for f in data["forces"]):
            add(f"output.probes[{i}]", "probe 'thrust' needs a [[forces]] entry of type 'thrust'")


def _check_start_above_ground(data: dict, flat: bool, add: Callable[[str, str], None]) -> None:
    """A ground-impact run must start above the ground, or on it moving upwards."""
    position, velocity = data["initial"]["position"], data["initial"]["velocity"]
    ground, gravity = data["end"]["ground_altitude"], data["environment"]["gravity"]
    if position is None or velocity is None or ground is None:
        return
    if flat:
        altitude, climb, name = position[2], velocity[2], "z"
    elif gravity and gravity["radius"] is not None:
        r = math.hypot(*position)
        if r <= gravity["radius"]:
            return  # inside the planet: check_environment says so
        altitude = r - gravity["radius"]
        climb = sum(p * v for p, v in zip(position, velocity, strict=True)) / r
        name = "the altitude |position| - radius"
    else:
        return
    fix = "(set end.ground_impact = false to fly below it)"
    if altitude < ground:
        add("initial.position", f"starts below the ground: {name} = {altitude!r} m < end.ground_altitude = "
                                f"{ground!r} m {fix}")  # fmt: skip
    elif altitude == ground and not climb > 0.0 and data["rail"]["length"] is None:  # a rail holds it
        add("initial.position", f"starts on the ground ({name} = {altitude!r} m = end.ground_altitude) "
                                f"with a climb rate of {climb!r} m/s: the run would end by ground impact "
                                "at once; start above the ground (e.g. the CG height on the pad) or "
                                f"moving upwards {fix}")  # fmt: skip


def check_semantics(data: dict, source: Source, rejected: set[str]) -> tuple[dict[str, Any], list[Problem]]:
    """Problems beyond the schema, and the resources read (thrust curves, tables, inertias).

    ``rejected`` holds the keys the schema already reported, so that they are not
    reported twice.
    """
    problems: list[Problem] = []

    def add(key: str, message: str) -> None:
        problems.append(Problem(key, message))

    resources: dict[str, Any] = {"curves": {}, "propellants": {}, "rejected": rejected}
    check_body(data, add, resources)
    check_initial(data, add)
    check_launch_site(data, add)
    check_environment(data, add, source, resources)
    check_forces(data, add, source, resources)
    check_integrator(data, add)
    check_end_and_output(data, add)
    resources["parts"] = {}

    def part_inertia(mass: float, cg: Any, tensor: Any, key: str) -> None:
        resources["parts"][key.removesuffix(".inertia")] = _inertia(mass, cg, tensor, key, add)

    check_flight(data, add, part_inertia)
    return resources, problems
