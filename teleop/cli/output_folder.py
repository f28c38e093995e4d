"""The folder a run is written to: checked before simulating, filled beside it, moved in whole.

A run is written into a staging folder next to its target and renamed into place at the
end (an earlier run is renamed away first and deleted after), with the stop signals held
during the renames: a folder holds one complete run or none, never a mix of two. When the
outputs cannot be written or moved (a full disk, a folder made read-only, another run that
took the target meanwhile), the staging folder is kept and the :class:`WriteError` names it.

A run that replaces a folder (empty, or an earlier run with ``--force``) keeps that folder's
permission bits (and its group, where the user may set it): ``chmod 700 runs/mine`` stays
private. A read-only ``--out`` is refused before anything runs: one that this user may not
write into (``os.access``), or one with no write bit at all (``chmod a-w``), which counts as
read-only for root too, whose writes the bits do not stop.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import stat
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from teleop.cli.stop_request import STOP_SIGNALS
from teleop.errors import ConfigError, WriteError, listing
from teleop.user_files import PATH_ERRORS, resolved, what_is

#: What a run folder holds (``layout.json``: the log's column layout).
RUN_ENTRIES = ("log.csv", "layout.json", "summary.json", "config.toml", "plots")
_SIGNALS = set(STOP_SIGNALS)
_WRITE_BITS = stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH
NAME_MAX = 255  # the longest name of a file on Linux's file systems [bytes]
_STAGING_SUFFIX = len(".partial-") + 1 + 8  # "." NAME ".partial-" and mkdtemp's 8 characters


@dataclass(frozen=True)
class OutputFolder:
    """Where a run goes.

    Attributes:
        target: The run folder.
        replace: Whether an earlier run there is replaced (``--force``).
        fresh: The target is a new name chosen here (no ``--out``): if another run takes
            it meanwhile, the run goes to the next free name.
    """

    target: Path
    replace: bool
    fresh: bool = False

    @classmethod
    def check(
        cls, out: str | None, name: str, config_file: Path | None, force: bool
    ) -> OutputFolder:
        """Check ``--out`` before anything runs; nothing is written here.

        Args:
            out: The ``--out`` argument (None: a new folder ``runs/NAME-STAMP``).
            name: The config's name (a plain file name, checked by the config model).
            config_file: The TOML file the config was read from (None: shipped or flags).
            force: Replace an earlier run.

        Raises:
            ConfigError: an empty path, a file, a folder of other files, a read-only
                folder, an earlier run or the config's own folder without ``force``.
        """
        if out is None:
            path = _new_run_path(name)
            check_writable(path.absolute(), str(path))
            return cls(path, False, fresh=True)
        if not out.strip():
            raise ConfigError("--out is empty; give a folder name, e.g. --out runs/mine")
        check_links(Path(out).expanduser().absolute(), out)
        target = resolved(out, f"--out {out!r}")  # a link: the folder it names
        if Path.cwd() == target or target in Path.cwd().parents:
            raise ConfigError(
                f"--out {out!r} is the current folder or holds it; give a new folder, "
                "e.g. --out runs/mine"
            )
        check_writable(target, out)
        if not target.exists():
            return cls(target, False)
        entries = sorted(p.name for p in target.iterdir())
        foreign = [e for e in entries if e not in RUN_ENTRIES]  # hidden files too
        if foreign:
            raise ConfigError(
                f"--out {out!r} holds files that are not a teleop run ({listing(foreign, 3)}); "
                "choose a new or empty folder"
            )
        if entries and not force:
            own = config_file is not None and _same(config_file.parent, target)
            why = "holds the config file you run from" if own else "holds an earlier run"
            raise ConfigError(
                f"--out {out!r} {why}; choose another --out or pass --force to replace it"
            )
        return cls(target, bool(entries))

    def stage(self) -> Path:
        """Create the staging folder beside the target (and the target's parent folders)."""
        parent = self.target.parent
        try:
            parent.mkdir(parents=True, exist_ok=True)
            staging = Path(tempfile.mkdtemp(prefix=f".{self.target.name}.partial-", dir=parent))
            staging.chmod(0o777 & ~_umask())  # as a plain mkdir would (mkdtemp: 0o700)
            return staging
        except OSError as err:
            raise ConfigError(
                f"cannot write the run beside {str(self.target)!r}: {err.strerror}; "
                "choose another --out"
            ) from None

    def write(self, fill: Callable[[Path], object]) -> tuple[Path, object]:
        """Stage, ``fill(staging)``, move the staged run into place: (target, what fill gave).

        A :class:`WriteError` (from ``fill`` or the move) keeps the staging folder, which it
        names; anything else (an interrupt, a bad input found late) removes it.
        """
        staging = self.stage()
        try:
            value = fill(staging)
            return self.commit(staging), value
        except WriteError:
            raise
        except BaseException:
            discard(staging)
            raise

    def commit(self, staging: Path) -> Path:
        """Move the staged run into place (replacing an earlier one); return where it is.

        Raises:
            WriteError: the move failed, or another run took the target meanwhile without
                ``replace``; the staged run stays in ``staging``.
        """
        target = self.target
        if not self.replace and target.is_dir() and any(target.iterdir()):
            if not self.fresh:
                raise WriteError(
                    f"{str(target)!r} was filled by another run while this one ran; this run "
                    f"is kept in {str(staging)!r} (move it where you want it)"
                )
            target = _free(target)
        previous = signal.pthread_sigmask(signal.SIG_BLOCK, _SIGNALS)
        try:
            old = _swap_in(staging, target)
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, previous)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
        return target


def _swap_in(staging: Path, target: Path) -> Path | None:
    """Rename staging to target, an earlier target renamed away first; return where it went.

    On a failure the earlier run is put back where it was, and the error names the staged
    run's folder (it is kept).
    """
    old = None
    try:
        if target.exists():
            _keep_permissions(staging, target)
            old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-", dir=target.parent))
            os.rename(target, old)  # onto an empty folder: replaces it
        os.rename(staging, target)
        return old
    except OSError as err:
        if old is not None and not target.exists():
            with contextlib.suppress(OSError):
                os.rename(old, target)  # the earlier run back in place
        if old is not None and old.exists() and not any(old.iterdir()):
            old.rmdir()
        raise WriteError(
            f"cannot move the run into {str(target)!r}: {err.strerror}; it is kept in "
            f"{str(staging)!r}"
        ) from None


def _keep_permissions(staging: Path, target: Path) -> None:
    """Give the staged run the folder's permission bits, and its owner and group if allowed.

    Root keeps both: a 700 folder of another user stays theirs, not root's alone.
    """
    info, mine = target.stat(), staging.stat()
    if (info.st_uid, info.st_gid) != (mine.st_uid, mine.st_gid):
        try:
            os.chown(staging, info.st_uid, info.st_gid)  # (only root may give a folder away)
        except PermissionError:
            with contextlib.suppress(PermissionError):  # not a member of the folder's group
                os.chown(staging, -1, info.st_gid)
    staging.chmod(stat.S_IMODE(info.st_mode))  # after chown, which may clear set-id bits


def discard(staging: Path | None) -> None:
    """Remove a staging folder that will not be committed."""
    if staging is not None:
        shutil.rmtree(staging, ignore_errors=True)


def check_writable(target: Path, out: str, flag: str = "--out") -> None:
    """``target`` is a folder, or can be made as one, that this user may write into.

    The folder itself when it exists, else its nearest existing ancestor (which must be a
    folder). A folder without any write bit (``chmod a-w``) is read-only also for root, to
    whom ``os.access`` says yes. Its name must leave room for the staging folder's beside
    it. Nothing is written here.

    Args:
        target: The absolute folder.
        out: The flag's argument as given (for the message).
        flag: The flag that names it (``--out``).

    Raises:
        ConfigError: a file on the way, a link that leads nowhere, a name too long, or a
            read-only folder.
    """
    found = what_is(target)
    if found not in (None, "a folder"):
        raise ConfigError(f"{flag} {out!r} is {found}, not a folder; choose another {flag}")
    check_links(target, out, flag)
    if len(os.fsencode(target.name)) > NAME_MAX - _STAGING_SUFFIX:
        raise ConfigError(
            f"{flag} {out!r}: its name is longer than the {NAME_MAX - _STAGING_SUFFIX} bytes "
            f"a run folder's name may have; choose a shorter {flag}"
        )
    folder = next(p for p in (target, *target.parents) if os.path.exists(p))
    if found is None and not folder.is_dir():
        raise ConfigError(
            f"{flag} {out!r}: {str(folder)!r} is a file, not a folder; choose another {flag}"
        )
    if writable(folder):
        return
    where = "" if folder == target else f" cannot be made: {str(folder)!r}"
    raise ConfigError(
        f"{flag} {out!r}{where} is read-only; choose another {flag}, or make it writable"
    )


def writable(folder: Path) -> bool:
    """Whether this user may write into the existing ``folder`` (for root: a write bit set)."""
    return os.access(folder, os.W_OK | os.X_OK) and bool(folder.stat().st_mode & _WRITE_BITS)


def check_links(path: Path, out: str, flag: str = "--out") -> None:
    """No symbolic link on the way to the absolute ``path`` leads nowhere or in a loop.

    A link to a folder that does not exist would be followed: the run would create the
    link's target and its parents wherever the link points.

    Raises:
        ConfigError: the link, and where it points.
    """
    for p in (path, *path.parents):
        if not os.path.islink(p):
            continue
        found = what_is(p)
        if found is None:
            raise ConfigError(
                f"{flag} {out!r}: {str(p)!r} is a symbolic link to {os.readlink(p)!r}, which "
                f"does not exist; give a folder that exists, or make the link's target first"
            )
        if found in PATH_ERRORS.values():
            raise ConfigError(f"{flag} {out!r}: {str(p)!r} is {found}; choose another {flag}")
        return  # (a link to a folder: what lies above it is checked where it points)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _new_run_path(name: str) -> Path:
    return _free(Path("runs") / f"{name}-{time.strftime('%Y%m%d-%H%M%S')}")


def _free(path: Path) -> Path:
    """``path``, or the first of ``path-1``, ``path-2``, ... that does not exist."""
    k, free = 1, path
    while free.exists():
        free = path.with_name(f"{path.name}-{k}")
        k += 1
    return free


def _same(a: Path, b: Path) -> bool:
    try:
        return a.resolve() == b.resolve()
    except OSError:
        return False
