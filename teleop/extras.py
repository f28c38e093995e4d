"""The optional extras of the install: what each one brings, and one line when it is missing.

``pip install teleop`` is the core (Pinocchio, numba, matplotlib: ``teleop run paper`` and
the Pinocchio plant). The rest comes as extras, checked here before anything is built or
written, without importing them (``importlib.util.find_spec``).
"""

from __future__ import annotations

import importlib.util

from teleop.errors import TeleopError

#: Extra -> the modules it installs.
EXTRAS: dict[str, tuple[str, ...]] = {
    "mujoco": ("mujoco",),
    "sweep": ("dask", "distributed", "pyarrow"),
    "ros2": ("cyclonedds",),
    "viz": ("meshcat", "tornado", "umsgpack"),
    "robots": ("example_robot_data",),
}


class MissingExtraError(TeleopError):
    """A feature needs an optional extra that is not installed."""


def installed(extra: str) -> bool:
    """Whether every module of ``extra`` can be imported (none is imported here)."""
    return all(_found(module) for module in EXTRAS[extra])


def require(extra: str, what: str) -> None:
    """Refuse ``what`` in one line with the install command unless ``extra`` is installed.

    Args:
        extra: A key of :data:`EXTRAS`.
        what: What needs it, as the user asked for it (``plant = "mujoco"``).

    Raises:
        MissingExtraError: ``{what} needs the '{extra}' extra: pip install 'teleop[{extra}]'``.
    """
    if not installed(extra):
        raise MissingExtraError(f"{what} needs the {extra!r} extra: pip install 'teleop[{extra}]'")


def extra_of(module: str) -> str | None:
    """The extra that installs ``module`` (a dotted name: its top level counts), or None."""
    top = module.partition(".")[0]
    return next((extra for extra, modules in EXTRAS.items() if top in modules), None)


def _found(module: str) -> bool:
    try:
        return importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):  # a broken or half-removed package
        return False
