"""Structural checks of a URDF's XML: names, joint ends, limits, geometry, one tree.

What the URDF format requires (http://wiki.ros.org/urdf/XML) and urdfdom either refuses
with C++ messages on file descriptor 2 or, worse, accepts: every link and joint has a
unique name; a joint has a known type, a parent and a child that are links of the file; a
revolute or prismatic joint has a ``<limit>`` with ``lower`` and ``upper``, and every
``<limit>`` has ``effort`` and ``velocity``; a ``<geometry>`` holds exactly one shape; the
links form one tree (one root, each link the child of at most one joint); and a robot to
control has at least one joint. :func:`check_structure` refuses the first violation with
one line naming the element.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from teleop.errors import RobotModelError, listing

JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
_SHAPES = ("box", "cylinder", "sphere", "mesh")


def check_structure(root: ET.Element, name: str) -> None:
    """Refuse a ``<robot>`` that is not a well-formed URDF tree (see the module).

    Args:
        root: The parsed ``<robot>`` element.
        name: The file, for the message.

    Raises:
        RobotModelError: One line naming the file, the element and what is wrong.
    """
    links = _names(root.findall("link"), "link", name)
    joints = root.findall("joint")
    _names(joints, "joint", name)
    if not joints:
        raise RobotModelError(f"URDF {name!r} has no joints: nothing to control")
    parent_of: dict[str, str] = {}
    for joint in joints:
        child = _check_joint(joint, set(links), name)
        if child in parent_of:
            raise RobotModelError(
                f"URDF {name!r}: link {child!r} is the child of two joints "
                f"({parent_of[child]!r} and {joint.get('name')!r}); a URDF is a tree"
            )
        parent_of[child] = joint.get("name", "")
    roots = [link for link in links if link not in parent_of]
    if len(roots) != 1:
        raise RobotModelError(
            f"URDF {name!r} has {len(roots)} root links ({listing(roots, 8)}); a URDF is one "
            "tree: join them with joints"
        )
    for geometry in root.iter("geometry"):
        shapes = [child.tag for child in geometry if child.tag in _SHAPES]
        if len(shapes) != 1:
            raise RobotModelError(
                f"URDF {name!r}: a <geometry> holds {len(shapes)} of <box>, <cylinder>, "
                "<sphere>, <mesh>; give exactly one"
            )


def _names(elements: list[ET.Element], tag: str, name: str) -> list[str]:
    """The elements' names, each present and unique."""
    names = [element.get("name") or "" for element in elements]
    if "" in names:
        raise RobotModelError(f"URDF {name!r}: a <{tag}> has no name; give every {tag} one")
    seen: set[str] = set()
    for n in names:
        if n in seen:
            raise RobotModelError(f"URDF {name!r}: two <{tag}> elements are named {n!r}")
        seen.add(n)
    return names


def _check_joint(joint: ET.Element, links: set[str], name: str) -> str:
    """Check one joint's type, ends and limit; return its child link."""
    where = f"URDF {name!r}: joint {joint.get('name')!r}"
    kind = joint.get("type")
    if kind not in JOINT_TYPES:
        raise RobotModelError(f"{where} has type {kind!r}; types: {listing(JOINT_TYPES)}")
    ends = []
    for tag in ("parent", "child"):
        element = joint.find(tag)
        link = None if element is None else element.get("link")
        if not link:
            raise RobotModelError(f'{where} has no <{tag} link="..."/>')
        if link not in links:
            raise RobotModelError(f"{where}: its {tag} {link!r} is not a link of the file")
        ends.append(link)
    _check_limit(joint.find("limit"), kind, where)
    return ends[1]


def _check_limit(limit: ET.Element | None, kind: str, where: str) -> None:
    needed = ("lower", "upper", "effort", "velocity") if kind in ("revolute", "prismatic") else ()
    if limit is None:
        if needed:
            raise RobotModelError(f"{where} ({kind}) has no <limit>; give lower, upper, "
                                  "effort and velocity")  # fmt: skip
        return
    for attribute in needed or ("effort", "velocity"):
        if limit.get(attribute) is None:
            raise RobotModelError(f"{where}: its <limit> has no {attribute!r} attribute")
