"""A sweep folder ``DIR``: what it holds, checked before a sweep runs into it.

See :mod:`teleop.sweep.runner` for its layout. :func:`check_out` refuses a folder that is not
a new one, an empty one or (with ``--resume``) an earlier sweep whose entries are what a sweep
writes; :func:`clear_unfinished` removes what a point left that reads back as no result, so
that ``--resume`` runs it again.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

from teleop.cli.output_folder import check_writable
from teleop.errors import ConfigError, WriteError, listing
from teleop.sweep.files import SWEEP_FILE
from teleop.sweep.plan import Point
from teleop.sweep.results import CSV_FILE, PARQUET_FILE
from teleop.user_files import what_is

POINTS_DIR = "points"
#: What a sweep folder holds.
ENTRIES = (SWEEP_FILE, POINTS_DIR, PARQUET_FILE, CSV_FILE, "plots")
FOLDERS = (POINTS_DIR, "plots")  # (the others are files)
_ADDRESS = re.compile(r"^(tcp|tls)://[^\s:/]+:\d{1,5}$")


def check_out(out: Path, resume: bool, given: str | None = None) -> None:
    """``DIR`` is new, empty, or (with ``resume``) an earlier sweep, and writable.

    Nothing is written here.

    Args:
        out: The absolute sweep folder.
        resume: ``--resume`` was given.
        given: ``--out`` as given (None: the default folder; messages show ``out``).
    """
    check_writable(out, given or str(out))
    entries = sorted(p.name for p in out.iterdir()) if out.is_dir() else []
    foreign = [e for e in entries if e not in ENTRIES]
    if foreign:
        raise ConfigError(
            f"--out {str(out)!r} holds files that are not a sweep ({listing(foreign, 3)}); "
            "choose a new or empty folder"
        )
    if entries and not resume:
        raise ConfigError(
            f"--out {str(out)!r} holds an earlier sweep; pass --resume to finish it "
            "(finished points are kept) or choose another --out"
        )
    for name in entries:
        found, need = what_is(out / name), "a folder" if name in FOLDERS else "a file"
        if found != need:
            raise ConfigError(
                f"--out {str(out)!r}: its {name!r} is {found or 'a broken link'}, not {need} "
                "as in a sweep folder; choose another --out"
            )
    if (out / POINTS_DIR).is_dir():
        check_writable(out / POINTS_DIR, given or str(out))


def check_address(address: str) -> None:
    """A scheduler address is ``tcp://HOST:PORT`` (or ``tls://``)."""
    if not _ADDRESS.match(address):
        raise ConfigError(
            f"--scheduler {address!r} is not a scheduler address; give tcp://HOST:PORT, "
            "e.g. tcp://127.0.0.1:8786 (from 'dask scheduler')"
        )


def clear_unfinished(folder: Path, todo: list[Point]) -> None:
    """Remove what an unfinished point left in its place (an empty folder, a link, ...).

    A link is removed itself, never what it points to.

    Raises:
        WriteError: it cannot be removed (no point ran).
    """
    for point in todo:
        entry = folder / point.id
        try:
            if entry.is_symlink() or entry.is_file():
                entry.unlink()
            elif entry.is_dir():
                shutil.rmtree(entry)
        except OSError as err:
            raise WriteError(
                f"cannot remove {str(entry)!r}, an unfinished point, to run it again: "
                f"{err.strerror or err}; no point ran"
            ) from None
