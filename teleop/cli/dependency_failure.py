"""An unexpected exception raised inside a dependency: one line naming it and its version.

A library that changed under teleop (a new release, a broken install) should not greet the
user with a traceback through its internals: the command line names the distribution, its
installed version and the range teleop asks for. An exception raised in teleop's own code
is a bug of teleop and keeps its traceback; so does any failure with ``TELEOP_TRACEBACK=1``.
"""

from __future__ import annotations

import re
import sys
import traceback
from importlib import metadata

#: Modules installed inside ``cmeel.prefix``: their files map to no distribution; the
#: distributions that ship them, newest name first.
_CMEEL = {
    "pinocchio": ("pin",),
    "coal": ("coal", "coal-library"),
    "eigenpy": ("eigenpy",),
    "example_robot_data": ("example-robot-data-loaders", "example-robot-data"),
}


def failing_dependency(err: BaseException) -> tuple[str, str] | None:
    """(distribution, version) of the third-party code ``err`` was raised in, or None.

    The innermost frame of its traceback decides; an exception raised in teleop's own code
    counts only if its type is a dependency's (e.g. ``mujoco.FatalError``).
    """
    frames = traceback.extract_tb(err.__traceback__)
    innermost = _module_of(err.__traceback__) if frames else None
    for module in (innermost, type(err).__module__):
        found = _distribution(module)
        if found is not None:
            return found
    return None


def dependency_line(err: BaseException, distribution: str, version: str) -> str:
    """``DIST VERSION failed: Type: message (teleop needs DIST>=...; ...)``."""
    message = str(err).strip().splitlines()[0] if str(err).strip() else ""
    wanted = _requirement(distribution)
    needs = f"teleop needs {wanted}; " if wanted else ""
    return (
        f"{distribution} {version} failed: {type(err).__name__}"
        f"{': ' + message if message else ''} ({needs}reinstall it or install another "
        "version; TELEOP_TRACEBACK=1 shows the traceback)"
    )


def _module_of(tb) -> str | None:
    while tb.tb_next is not None:
        tb = tb.tb_next
    return tb.tb_frame.f_globals.get("__name__")


def _distribution(module: str | None) -> tuple[str, str] | None:
    top = (module or "").partition(".")[0]
    if not top or top in ("teleop", "builtins", "__main__") or top in sys.stdlib_module_names:
        return None
    names = _CMEEL.get(top) or tuple(metadata.packages_distributions().get(top, ()))
    for name in names:
        try:
            return name, metadata.version(name)
        except metadata.PackageNotFoundError:
            continue
    return None


def _requirement(distribution: str) -> str | None:
    """Teleop's own requirement on ``distribution`` (``mujoco-core>=4.0.1``), if any."""
    try:
        requirements = metadata.requires("teleop") or []
    except metadata.PackageNotFoundError:
        return None
    wanted = re.sub(r"[-_.]+", "-", distribution).lower()
    for line in requirements:
        spec = line.split(";")[0].strip()
        name = re.split(r"[<>=!~\[ ]", spec, maxsplit=1)[0]
        if re.sub(r"[-_.]+", "-", name).lower() == wanted:
            return spec.replace(" ", "")
    return None
