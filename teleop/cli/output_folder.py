"""The folder a run is written to: checked before simulating, filled beside it, moved in whole.

A run is written into a staging folder next to its target and renamed into place at the
end (an earlier run is renamed away first and deleted after), with SIGINT and SIGTERM held
during the renames: a folder holds one complete run or none, never a mix of two.
"""

from __future__ import annotations

import os
import shutil
import signal
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from teleop.errors import ConfigError, listing

#: What a run folder holds (``layout.json``: the log's column layout).
RUN_ENTRIES = ("log.csv", "layout.json", "summary.json", "config.toml", "plots")
_SIGNALS = {signal.SIGINT, signal.SIGTERM}


@dataclass(frozen=True)
class OutputFolder:
    """Where a run goes.

    Attributes:
        target: The run folder.
        replace: Whether an earlier run there is replaced (``--force``).
    """

    target: Path
    replace: bool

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
            _check_ancestors(path, str(path))
            return cls(path, False)
        if not out.strip():
            raise ConfigError("--out is empty; give a folder name, e.g. --out runs/mine")
        target = Path(os.path.abspath(Path(out).expanduser()))
        if Path.cwd() == target or target in Path.cwd().parents:
            raise ConfigError(
                f"--out {out!r} is the current folder or holds it; give a new folder, "
                "e.g. --out runs/mine"
            )
        if not target.exists():
            _check_ancestors(target, out)
            return cls(target, False)
        if not target.is_dir():
            raise ConfigError(f"--out {out!r} is a file, not a folder; choose another --out")
        entries = sorted(p.name for p in target.iterdir())
        foreign = [e for e in entries if e not in RUN_ENTRIES]  # hidden files too
        if foreign:
            raise ConfigError(
                f"--out {out!r} holds files that are not a teleop run ({listing(foreign, 3)}); "
                "choose a new or empty folder"
            )
        if not os.access(target, os.W_OK | os.X_OK):
            raise ConfigError(f"--out {out!r} is read-only; choose another --out")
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

    def commit(self, staging: Path) -> Path:
        """Move the staged run into place (replacing an earlier one); return the target."""
        old = None
        previous = signal.pthread_sigmask(signal.SIG_BLOCK, _SIGNALS)
        try:
            if self.target.exists():
                prefix = f".{self.target.name}.old-"
                old = Path(tempfile.mkdtemp(prefix=prefix, dir=self.target.parent))
                os.rename(self.target, old)  # onto an empty folder: replaces it
            os.rename(staging, self.target)
        except OSError as err:
            raise ConfigError(
                f"cannot move the run into {str(self.target)!r}: {err.strerror}; it is kept "
                f"in {str(staging)!r}" + ("" if old is None else f", the earlier run in {old}")
            ) from None
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, previous)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
        return self.target


def discard(staging: Path | None) -> None:
    """Remove a staging folder that will not be committed."""
    if staging is not None:
        shutil.rmtree(staging, ignore_errors=True)


def _check_ancestors(target: Path, out: str) -> None:
    """The nearest existing ancestor of a new target must be a folder."""
    for parent in target.parents:
        if parent.exists():
            if not parent.is_dir():
                raise ConfigError(
                    f"--out {out!r}: {str(parent)!r} is a file, not a folder; choose another --out"
                )
            return


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _new_run_path(name: str) -> Path:
    stamp = time.strftime("%Y%m%d-%H%M%S")
    path = Path("runs") / f"{name}-{stamp}"
    k = 1
    while path.exists():
        path = Path("runs") / f"{name}-{stamp}-{k}"
        k += 1
    return path


def _same(a: Path, b: Path) -> bool:
    try:
        return a.resolve() == b.resolve()
    except OSError:
        return False
