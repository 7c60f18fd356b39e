"""A run's output folder, replaced as one unit.

:func:`check_output_folder` runs before the simulation: it refuses a folder that
holds anything but a previous run's results (files its ``manifest.json`` lists)
unless ``overwrite`` is given. :func:`replace_output_folder` writes the new result
set into a temporary folder beside the destination, adds ``manifest.json`` (every
file of the run with its SHA-256), then swaps it in: the old folder is renamed
aside, the new one renamed into place, the old one removed. No file of the previous
run survives, and a reader never sees a mixture: a file that is not in the manifest,
or differs from it, is refused by :meth:`Trajectory.load`. A crash during the swap
leaves the previous folder complete under ``.<name>.old-*`` beside it.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..errors import InvalidValueError
from ..simulation._files import TrajectoryFileError
from ..simulation._formats import MANIFEST, read_manifest, write_manifest

__all__ = ["OutputFolderError", "check_output_folder", "replace_output_folder"]


class OutputFolderError(InvalidValueError):
    """An output folder cannot take a run's results (it holds other files, or is a file)."""


def _foreign(folder: Path) -> list[str]:
    """Names in ``folder`` that are not part of the run its manifest records."""
    try:
        files = read_manifest(folder) or {}
    except TrajectoryFileError:
        files = {}
    allowed = {*files, MANIFEST} if files else set()
    return sorted(entry.name for entry in folder.iterdir() if entry.name not in allowed)


def check_output_folder(folder: str | os.PathLike[str], overwrite: bool = False) -> Path:
    """Check that ``folder`` may receive a run's results; returns it as a Path.

    Accepted: a folder that does not exist yet, an empty one, or one that holds only a
    previous run's results. Anything else raises :class:`OutputFolderError` unless
    ``overwrite`` is true (then the whole folder is replaced).
    """
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise OutputFolderError(f"output folder {str(folder)!r} is a file, not a folder")
    if folder.is_dir() and not overwrite:
        foreign = _foreign(folder)
        if foreign:
            shown = ", ".join(foreign[:3]) + (f" and {len(foreign) - 3} more" if len(foreign) > 3 else "")
            raise OutputFolderError(
                f"output folder {str(folder)!r} holds files that are not a rigidmotion run's results "
                f"({shown}); choose another folder, or pass --overwrite to replace the whole folder"
            )
    return folder


def replace_output_folder(
    folder: str | os.PathLike[str], write: Callable[[Path], list[Path]], run: dict[str, Any]
) -> list[Path]:
    """Write a result set with ``write(temporary_folder)`` and swap it in for ``folder``.

    Parameters
    ----------
    folder : path
        The destination (its parent is created if needed).
    write : callable
        Writes the files into the folder it is given and returns their paths.
    run : dict
        JSON-serialisable description of the run, stored in the manifest.

    Returns
    -------
    list of Path
        The files of the run in ``folder``, ``manifest.json`` last.
    """
    folder = Path(folder)
    folder.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(dir=folder.parent, prefix=f".{folder.name}.new-"))
    try:
        written = write(staging)
        manifest = write_manifest(staging, written, run)
        os.chmod(staging, 0o777 & ~_umask())
        old = None
        if folder.exists():
            old = Path(tempfile.mkdtemp(dir=folder.parent, prefix=f".{folder.name}.old-"))
            os.rename(folder, old / folder.name)
        os.rename(staging, folder)
    except BaseException:
        with contextlib.suppress(OSError):
            shutil.rmtree(staging)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)
    return [folder / path.name for path in written] + [folder / manifest.name]


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask
