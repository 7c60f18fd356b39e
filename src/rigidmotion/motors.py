"""Rocket-motor files: RASP ``.eng`` and RockSim ``.rse`` thrust curves.

Both formats are what motor manufacturers and the ThrustCurve.org database publish
and what RocketPy, OpenRocket and RockSim read:

RASP ``.eng`` (text)
    ``;`` starts a comment. Each motor is a header line
    ``name diameter_mm length_mm delays propellant_kg total_kg manufacturer``
    followed by ``time_s thrust_N`` pairs; the curve ends at the last pair (by
    convention a thrust of 0). A file may hold several motors.
RockSim ``.rse`` (XML)
    ``<engine code=... mfg=... dia=... len=... initWt=... propWt=... delays=...>``
    elements with ``<eng-data t=... f=... m=...>`` samples; ``dia`` and ``len`` in
    mm, ``initWt`` and ``propWt`` in grams, ``m`` the remaining propellant in grams.

A thrust curve that does not start at ``t = 0`` gets a ``(0, 0)`` sample first (the
motor ignites at ``t = 0``); every other sample is kept as written. Errors name the
file, the line (``.eng``) or element (``.rse``) and the problem.

>>> motor = parse_eng('''; a test motor
... T1 29 124 6-10 0.0625 0.1 Test
... 0.1 50.0
... 1.0 40.0
... 1.2 0.0
... ''', "T1.eng")[0]
>>> motor.name, motor.propellant_mass, motor.curve.times[0], round(motor.total_impulse, 6)
('T1', 0.0625, 0.0, 47.0)
"""

from __future__ import annotations

import io
import math
import os
import re
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass
from pathlib import Path

from .errors import InvalidValueError, TableError
from .forcemodels.thrust import ThrustCurve

__all__ = ["MotorData", "MotorFileError", "load_motor", "load_motors", "parse_eng", "parse_rse"]

_EXCERPT = 60
# Larger than any motor file ever published (ThrustCurve.org's largest are ~100 kB);
# refusing bigger files keeps a mistaken path (a log, a binary) from being parsed.
_MAX_BYTES = 5_000_000


class MotorFileError(TableError):
    """A motor file that cannot be read (names the file and the place)."""


@dataclass(frozen=True)
class MotorData:
    """One motor from a motor file.

    Attributes
    ----------
    name, manufacturer : str
        Motor designation and maker.
    diameter, length : float
        Casing diameter and length, m.
    delays : str
        Ejection delays as written (e.g. ``"6-10"``, ``"P"`` for plugged).
    propellant_mass, total_mass : float
        Propellant mass and loaded motor mass, kg.
    curve : ThrustCurve
        Thrust against time since ignition.
    """

    name: str
    manufacturer: str
    diameter: float
    length: float
    delays: str
    propellant_mass: float
    total_mass: float
    curve: ThrustCurve

    @property
    def burn_time(self) -> float:
        """Time of the last thrust sample, s."""
        return self.curve.burn_time

    @property
    def total_impulse(self) -> float:
        """Total impulse, N s."""
        return self.curve.total_impulse

    @property
    def dry_mass(self) -> float:
        """Motor mass after burnout (casing), kg."""
        return self.total_mass - self.propellant_mass


def _excerpt(text: str) -> str:
    text = text.strip()
    return repr(text if len(text) <= _EXCERPT else text[:_EXCERPT] + "...")


def _number(text: str, where: str, what: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise MotorFileError(f"{where}: {what} must be a number, got {_excerpt(text)}") from None
    if not math.isfinite(value):
        raise MotorFileError(f"{where}: {what} must be finite, got {_excerpt(text)}")
    return value


def _curve(times: list[float], thrusts: list[float], where: str) -> ThrustCurve:
    if times and times[0] > 0.0:
        times, thrusts = [0.0, *times], [0.0, *thrusts]
    try:
        return ThrustCurve(times, thrusts)
    except InvalidValueError as exc:
        raise MotorFileError(f"{where}: {exc}") from None


def _masses(propellant: float, total: float, where: str) -> None:
    if not 0.0 < propellant <= total:
        raise MotorFileError(
            f"{where}: need 0 < propellant mass <= total mass, got propellant {propellant!r} kg, "
            f"total {total!r} kg"
        )


def parse_eng(text: str, name: str = "<string>") -> list[MotorData]:
    """Every motor of the RASP ``.eng`` text ``text`` (``name`` labels errors)."""
    motors: list[MotorData] = []
    header: tuple[list[str], int] | None = None
    times: list[float] = []
    thrusts: list[float] = []

    def finish() -> None:
        fields, line = header
        where = f"{name}:{line}"
        if not times:
            raise MotorFileError(f"{where}: motor {fields[0]!r} has no thrust samples")
        prop = _number(fields[4], where, "propellant mass")
        total = _number(fields[5], where, "total mass")
        _masses(prop, total, where)
        diameter = _number(fields[1], where, "diameter") / 1000.0
        length = _number(fields[2], where, "length") / 1000.0
        curve = _curve(times, thrusts, where)
        maker = " ".join(fields[6:])
        motors.append(MotorData(fields[0], maker, diameter, length, fields[3], prop, total, curve))

    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split(";", 1)[0].strip()
        if not line:
            continue
        fields = line.split()
        where = f"{name}:{number}"
        if re.match(r"^[A-Za-z]", fields[0]):  # a header line starts a new motor
            if header is not None:
                finish()
            if len(fields) < 7:
                raise MotorFileError(
                    f"{where}: a motor header needs 7 fields (name, diameter mm, length mm, delays, "
                    f"propellant kg, total kg, manufacturer), got {_excerpt(raw)}"
                )
            header, times, thrusts = (fields, number), [], []
            continue
        if header is None:
            raise MotorFileError(f"{where}: thrust data before any motor header: {_excerpt(raw)}")
        if len(fields) != 2:
            raise MotorFileError(f"{where}: expected two numbers (time s, thrust N), got {_excerpt(raw)}")
        times.append(_number(fields[0], where, "time"))
        thrusts.append(_number(fields[1], where, "thrust"))
    if header is None:
        raise MotorFileError(f"{name}: no motor found (expected a RASP .eng header line)")
    finish()
    return motors


def _attribute(element: ElementTree.Element, key: str, where: str) -> float:
    value = element.get(key)
    if value is None:
        raise MotorFileError(f"{where}: <{element.tag}> has no {key!r} attribute")
    return _number(value, where, f"attribute {key!r}")


def parse_rse(text: str, name: str = "<string>") -> list[MotorData]:
    """Every motor of the RockSim ``.rse`` XML text ``text``.

    Documents with a DOCTYPE or entity declarations are refused (no entity expansion
    from untrusted files).
    """
    if re.search(r"<!(DOCTYPE|ENTITY)", text, flags=re.IGNORECASE):
        raise MotorFileError(f"{name}: DOCTYPE and ENTITY declarations are not allowed in a motor file")
    try:
        root = ElementTree.fromstring(text)
    except ElementTree.ParseError as exc:
        raise MotorFileError(f"{name}: not well-formed XML ({exc})") from None
    motors = []
    for k, engine in enumerate(root.iter("engine")):
        where = f"{name}: <engine> {k + 1} ({engine.get('code', '?')!r})"
        samples = [(_attribute(d, "t", where), _attribute(d, "f", where)) for d in engine.iter("eng-data")]
        if not samples:
            raise MotorFileError(f"{where}: no <eng-data> samples")
        prop = _attribute(engine, "propWt", where) / 1000.0
        total = _attribute(engine, "initWt", where) / 1000.0
        _masses(prop, total, where)
        curve = _curve([s[0] for s in samples], [s[1] for s in samples], where)
        diameter = _attribute(engine, "dia", where) / 1000.0
        length = _attribute(engine, "len", where) / 1000.0
        motors.append(MotorData(engine.get("code", ""), engine.get("mfg", ""), diameter, length,
                                engine.get("delays", ""), prop, total, curve))  # fmt: skip
    if not motors:
        raise MotorFileError(f"{name}: no <engine> element found (expected a RockSim .rse file)")
    return motors


def load_motors(path: str | os.PathLike[str], *, contents: bytes | None = None) -> list[MotorData]:
    """Every motor of a ``.eng`` or ``.rse`` file (chosen by the extension).

    ``contents``: the file's bytes, already read (``path`` then names it)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".eng", ".rse"):
        raise MotorFileError(
            f"{path}: a motor file must end in .eng (RASP) or .rse (RockSim), got {suffix!r}"
        )
    try:
        size = path.stat().st_size if contents is None else len(contents)
        if size > _MAX_BYTES:
            raise MotorFileError(f"{path}: {size} bytes is too large for a motor file (limit {_MAX_BYTES})")
        if contents is None:
            text = path.read_text(encoding="utf-8-sig")
        else:  # decoded as read_text decodes (universal newlines)
            text = io.TextIOWrapper(io.BytesIO(contents), encoding="utf-8-sig").read()
    except UnicodeDecodeError:
        raise MotorFileError(f"{path}: not a UTF-8 text file") from None
    except OSError as exc:
        raise MotorFileError(f"{path}: cannot read the motor file: {exc.strerror or exc}") from None
    return parse_eng(text, str(path)) if suffix == ".eng" else parse_rse(text, str(path))


def load_motor(path: str | os.PathLike[str], name: str | None = None, *,
               contents: bytes | None = None) -> MotorData:  # fmt: skip
    """The motor ``name`` of a motor file (default: its only motor); ``contents`` as :func:`load_motors`."""
    motors = load_motors(path, contents=contents)
    if name is None:
        if len(motors) > 1:
            names = ", ".join(m.name for m in motors)
            raise MotorFileError(f"{path} holds {len(motors)} motors ({names}); pass name= to choose one")
        return motors[0]
    for motor in motors:
        if motor.name == name:
            return motor
    raise MotorFileError(f"{path} has no motor {name!r}; it holds {', '.join(m.name for m in motors)}")
