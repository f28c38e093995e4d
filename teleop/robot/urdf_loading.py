"""Find, validate and load URDF files into Pinocchio models.

The structural and physical checks (:mod:`teleop.robot.urdf_structure`,
:mod:`teleop.robot.urdf_checks`) vet a URDF before
Pinocchio sees it (and report mimic joints); Pinocchio builds the models that all the
dynamics run on. urdfdom, Pinocchio's C++ parser, writes its messages to file descriptor 2:
they are caught (:func:`urdfdom_messages`) and turned into one-line errors.
"""

from __future__ import annotations

import os
import sys
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from teleop.catalog import packaged_urdfs
from teleop.errors import ConfigError, RobotModelError, listing
from teleop.robot.urdf_checks import check_physics
from teleop.robot.urdf_structure import check_structure
from teleop.user_files import MiB, is_file, read_bytes, what_is

#: The most a URDF file may hold [bytes] (the meshes it names are files of their own).
URDF_LIMIT = 32 * MiB


@dataclass(frozen=True)
class Mimic:
    """A URDF ``<mimic>``: ``q[joint] = multiplier * q[mimicked] + offset``."""

    joint: str
    mimicked: str
    multiplier: float
    offset: float


@dataclass(frozen=True)
class UrdfSource:
    """A checked URDF file and where its meshes live.

    Attributes:
        path: The URDF file.
        package_dirs: Folders that ``package://`` mesh URIs resolve against.
        mimics: The mimic joints the file declares.
        reference_q: A reference posture (from an SRDF) as joint name -> q values.
    """

    path: Path
    package_dirs: tuple[str, ...] = ()
    mimics: tuple[Mimic, ...] = ()
    reference_q: dict[str, np.ndarray] | None = field(default=None, compare=False)


def resolve_urdf_path(path_or_name: str | Path) -> Path:
    """Turn a file path, or the name of a shipped URDF, into an existing file path.

    Raises:
        RobotModelError: neither a file nor a shipped URDF name.
    """
    path = Path(path_or_name).expanduser()
    if is_file(path):
        return path.resolve()
    shipped = packaged_urdfs()
    if str(path_or_name) in shipped:
        return shipped[str(path_or_name)]
    found = what_is(path)
    if found is not None:
        raise RobotModelError(f"URDF path {str(path)!r} is {found}, not a file; give a .urdf file")
    raise RobotModelError(
        f"URDF file {str(path)!r} not found; give a path to a .urdf file or one of the "
        f"shipped URDFs: {listing(shipped)}"
    )


def mesh_dirs(path: Path) -> tuple[str, ...]:
    """Folders a URDF file's mesh references resolve against, wherever it is read from.

    Its own folder (a relative ``filename="meshes/a.stl"`` is next to the URDF, as the URDF
    format says) and the two above it (``package://NAME/...`` for a package folder NAME
    holding ``robot.urdf`` or ``urdf/robot.urdf``).
    """
    folder = path.resolve().parent
    return tuple(str(p) for p in (folder, *folder.parents[:2]))


def check_urdf(path: Path, package_dirs: tuple[str, ...] = ()) -> UrdfSource:
    """Check that a URDF parses, is valid and physical, and read its mimic joints.

    Raises:
        RobotModelError: malformed XML, not a ``<robot>``, not a URDF tree, or
            physically invalid (:func:`check_physics`).
    """
    try:
        root = ET.fromstring(read_bytes(path, f"URDF {str(path)!r}", URDF_LIMIT))
    except ConfigError as err:
        raise RobotModelError(str(err)) from None
    except ET.ParseError as err:
        raise RobotModelError(f"URDF {str(path)!r} is not well-formed XML: {err}") from None
    if root.tag != "robot":
        raise RobotModelError(f"URDF {str(path)!r} has root element <{root.tag}>, expected <robot>")
    check_structure(root, str(path))
    check_physics(root, str(path))
    mimics = []
    for joint in root.iter("joint"):
        mimic = joint.find("mimic")
        if mimic is not None:
            mimics.append(
                Mimic(
                    joint=joint.get("name", ""),
                    mimicked=mimic.get("joint", ""),
                    multiplier=float(mimic.get("multiplier", 1.0)),
                    offset=float(mimic.get("offset", 0.0)),
                )
            )
    return UrdfSource(path=path, package_dirs=package_dirs, mimics=tuple(mimics))


def build_model(source: UrdfSource, mimic: bool) -> pin.Model:
    """Build a Pinocchio model; with ``mimic=False`` mimic joints stay independent."""
    with urdfdom_messages(str(source.path)):
        try:
            return pin.buildModelFromUrdf(str(source.path), mimic=mimic)
        except (RuntimeError, ValueError) as err:
            raise RobotModelError(f"Pinocchio cannot load {str(source.path)!r}: {err}") from None


@contextmanager
def urdfdom_messages(path: str) -> Iterator[None]:
    """Keep urdfdom's C++ messages off the terminal; an ``Error:`` among them is raised.

    File descriptor 2 points to a temporary file during the block. When the block raises,
    that error goes on; else an error urdfdom printed (it then carries on with a value
    replaced by zero) becomes a :class:`RobotModelError` with its first line.
    """
    sys.stderr.flush()
    with tempfile.TemporaryFile(mode="w+b") as sink:
        saved = os.dup(2)
        os.dup2(sink.fileno(), 2)
        try:
            yield
        finally:
            os.dup2(saved, 2)
            os.close(saved)
        sink.seek(0)
        text = sink.read().decode(errors="replace")
    errors = [line.strip() for line in text.splitlines() if line.strip().startswith("Error:")]
    if errors:
        detail = errors[0].removeprefix("Error:").strip()
        raise RobotModelError(f"URDF {path!r} cannot be read: {detail}")


def example_robot_data_source(name: str) -> UrdfSource:
    """Locate an ``example-robot-data`` robot's URDF, meshes and reference posture.

    Raises:
        RobotModelError: the name is not one of example-robot-data's robots.
    """
    from example_robot_data.robots_loader import ROBOTS, getModelPath, readParamsFromSrdf

    if name not in ROBOTS:
        raise RobotModelError(
            f"example-robot-data has no robot {name!r}; robots: {listing(sorted(ROBOTS), 80)}"
        )
    loader = ROBOTS[name]
    if not loader.urdf_filename:
        raise RobotModelError(f"example-robot-data robot {name!r} ships no URDF (SDF only)")
    sub = Path(loader.path) / loader.urdf_subpath / loader.urdf_filename
    model_path = Path(getModelPath(str(sub)))
    source = check_urdf(model_path / sub, package_dirs=(str(model_path.parent.parent),))
    reference_q = None
    if loader.srdf_filename:
        srdf = model_path / loader.path / loader.srdf_subpath / loader.srdf_filename
        model = build_model(source, mimic=False)
        try:
            q = readParamsFromSrdf(model, str(srdf), False, False, loader.ref_posture)
        except Exception:  # a posture is a convenience, not a requirement
            q = None
        if q is not None:
            reference_q = {
                model.names[j]: np.array(
                    q[model.joints[j].idx_q : model.joints[j].idx_q + model.joints[j].nq]
                )
                for j in range(1, model.njoints)
            }
    return UrdfSource(source.path, source.package_dirs, source.mimics, reference_q)


_FRAME_HINTS = ("tcp", "end_effector", "tool0", "tool", "ee_link", "eef")


def default_frame(model: pin.Model) -> str:
    """A likely end-effector frame: ``ee``, else one named like a tool or TCP, else the last."""
    names = [f.name for f in model.frames]
    if "ee" in names:
        return "ee"
    for hint in _FRAME_HINTS:
        for name in reversed(names):
            if hint in name.lower():
                return name
    return names[-1]
