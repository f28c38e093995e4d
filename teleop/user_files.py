"""Files and paths a user names, checked before they are used, and read within a size limit.

A path from the command line or a config may name anything: a device (``/dev/zero`` reads
forever), a FIFO (its reader blocks until a writer comes), a folder, a loop of symbolic
links, a name longer than the file system takes. :func:`read_bytes` (and :func:`read_text`,
:func:`read_json`, :func:`read_toml` on top of it) opens a file only after it is seen to be a
regular file, never blocks on one that is not (the open is non-blocking and the opened file
is checked again), and reads at most ``limit`` bytes: a bigger file is refused in one line
that says the limit. Every failure is a :class:`~teleop.errors.ConfigError` naming the file.

:func:`is_file` and :func:`resolved` are the ``pathlib`` calls that would raise on such a
path (``File name too long``, ``Symlink loop``) as a plain answer or a one-line error.
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import stat
import tempfile
import tomllib
from pathlib import Path
from typing import Any

from teleop.errors import ConfigError, WriteError

MiB = 1 << 20
#: Errors of a path itself (not of what it names), each with what it means.
PATH_ERRORS = {
    errno.ELOOP: "a loop of symbolic links",
    errno.ENAMETOOLONG: "a name too long for the file system",
}


def why(err: OSError) -> str:
    """What an ``OSError`` of a path means, for a message (``No such file or directory``)."""
    return PATH_ERRORS.get(err.errno, err.strerror or str(err))


def kind(mode: int) -> str:
    """What a file's ``st_mode`` says it is (``a folder``, ``a FIFO``, ...), for a message."""
    kinds = ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
             (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
             (stat.S_ISSOCK, "a socket"))  # fmt: skip
    return next((name for test, name in kinds if test(mode)), "not a regular file")


def is_file(path: str | Path) -> bool:
    """Whether ``path`` is a regular file (links followed); False for any path it cannot be."""
    try:
        return stat.S_ISREG(os.stat(path).st_mode)
    except (OSError, ValueError):  # (ValueError: a NUL byte in the path)
        return False


def what_is(path: str | Path) -> str | None:
    """What ``path`` names, for a message (``a folder``, ``a loop of symbolic links``), or None.

    None: nothing is there. A regular file is ``a file``.
    """
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        return None
    except OSError as err:
        return None if err.errno == errno.ENOTDIR else why(err)
    except ValueError as err:  # (a NUL byte in the path)
        return f"not a path ({err})"
    return "a file" if stat.S_ISREG(mode) else kind(mode)


def resolved(path: str | Path, name: str) -> Path:
    """``path`` absolute, its links followed (as ``Path.resolve``).

    Args:
        path: The path.
        name: How a message names it (``--out 'x'``).

    Raises:
        ConfigError: a loop of symbolic links, or a name too long for the file system.
    """
    try:
        real = Path(path).expanduser().resolve()
        os.lstat(real)  # (resolve is not strict: a name too long comes out here)
    except RuntimeError:  # (Python < 3.13: a loop of links)
        raise ConfigError(f"{name} is {PATH_ERRORS[errno.ELOOP]}; give another path") from None
    except OSError as err:
        if err.errno in PATH_ERRORS:
            raise ConfigError(f"{name} is {why(err)}; give another path") from None
    return real  # (also when nothing is there yet)


def read_bytes(path: str | Path, name: str, limit: int) -> bytes:
    """The content of a regular file of at most ``limit`` bytes.

    Args:
        path: The file.
        name: How a message names it (``operator.csv '/data/p.csv'``).
        limit: The most bytes it may hold.

    Raises:
        ConfigError: it cannot be opened, it is not a regular file (a device, a FIFO, a
            folder, ...), or it holds more than ``limit`` bytes.
    """
    try:
        _check_regular(os.stat(path).st_mode, name)  # (a device is not even opened)
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except (OSError, ValueError) as err:
        detail = why(err) if isinstance(err, OSError) else str(err)
        raise ConfigError(f"cannot read {name}: {detail}") from None
    with os.fdopen(fd, "rb") as file:
        info = os.fstat(fd)
        _check_regular(info.st_mode, name)  # (what was opened, if the path changed meanwhile)
        _check_size(info.st_size, name, limit)
        data = file.read(limit + 1)
    _check_size(len(data), name, limit)  # (a file that grew while it was read)
    return data


def read_text(path: str | Path, name: str, limit: int) -> str:
    """The content of a regular UTF-8 text file of at most ``limit`` bytes (:func:`read_bytes`)."""
    try:
        return read_bytes(path, name, limit).decode("utf-8")
    except UnicodeDecodeError as err:
        raise ConfigError(f"cannot read {name}: not UTF-8 text ({err.reason})") from None


def read_json(path: str | Path, name: str, limit: int) -> Any:
    """A JSON file of at most ``limit`` bytes, parsed (:func:`read_text`).

    Raises:
        ConfigError: as :func:`read_text`, or not JSON, or nested too deeply to parse.
    """
    text = read_text(path, name, limit)
    try:
        return json.loads(text)
    except json.JSONDecodeError as err:
        raise ConfigError(f"{name} is not JSON ({err})") from None
    except RecursionError:
        raise ConfigError(
            f"{name} is nested too deeply to be read (not a file teleop wrote)"
        ) from None


def read_toml(path: str | Path, name: str, limit: int) -> dict:
    """A TOML file of at most ``limit`` bytes, parsed (:func:`read_bytes`).

    Raises:
        ConfigError: as :func:`read_bytes`, or not valid TOML (or UTF-8), or nested too deeply
            to parse.
    """
    data = read_bytes(path, name, limit)
    try:
        return tomllib.loads(data.decode("utf-8"))
    except UnicodeDecodeError as err:
        raise ConfigError(f"{name} is not valid TOML: not UTF-8 text ({err.reason})") from None
    except tomllib.TOMLDecodeError as err:
        raise ConfigError(f"{name} is not valid TOML: {err}") from None
    except RecursionError:
        raise ConfigError(f"{name} is nested too deeply to be read") from None


def write_text(path: Path, text: str, name: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` in whole or not at all.

    It is written to a hidden file beside ``path`` and renamed onto it once complete (with
    the permissions a new file gets), so that a full disk or a stop leaves no part of it and
    an earlier file at ``path`` as it was.

    Args:
        path: The file.
        text: Its content.
        name: How a message names it (``the HTML file 'run.html'``).

    Raises:
        WriteError: it could not be written; nothing of it is left.
    """
    data = text.encode("utf-8")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.partial-", dir=path.parent)
    except OSError as err:
        raise WriteError(f"cannot write {name}: {why(err)}; nothing was written") from None
    try:
        with open(fd, "wb") as file:
            file.write(data)
        os.chmod(tmp, 0o666 & ~_umask())  # (mkstemp's file is 0600)
        os.replace(tmp, path)
    except OSError as err:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise WriteError(
            f"cannot write {name}: {why(err)}; nothing was written (a file that was there is "
            "as it was)"
        ) from None


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _check_regular(mode: int, name: str) -> None:
    if not stat.S_ISREG(mode):
        raise ConfigError(f"{name} is {kind(mode)}, not a regular file; give a file")


def _check_size(size: int, name: str, limit: int) -> None:
    if size > limit:
        raise ConfigError(
            f"{name} holds {_size(size)}, more than the {_size(limit)} such a file may hold; "
            "give a smaller file"
        )


def _size(count: int) -> str:
    """A byte count for a message: ``32 MiB``, ``1.5 MiB``, ``800 bytes``."""
    if count < MiB:
        return f"{count} bytes"
    return f"{count / MiB:.3g} MiB"
