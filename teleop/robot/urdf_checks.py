"""Physical checks of a URDF's XML, before any URDF parser sees it.

urdfdom (Pinocchio's parser) prints C++ errors for a NaN or infinite number and then
silently replaces the inertial with zero; a zero-mass last link makes the inertia matrix M
singular; a mimic joint that follows a missing joint becomes an actuated joint; a floating
root joint adds six actuated coordinates. :func:`check_physics` refuses all of these with
one line that names the link or joint and says what to change.

A link may be massless when it carries no degree of freedom of its own: a root or world
link, a frame welded by a fixed joint (``ee``), or the intermediate link of a mimic joint
(the PHANToM's ``elbow``). What must hold is that every degree of freedom moves some mass.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin

from teleop.errors import RobotModelError, listing

# Attributes that urdfdom reads as numbers, by element tag.
_NUMERIC = {
    "origin": ("xyz", "rpy"),
    "axis": ("xyz",),
    "mass": ("value",),
    "inertia": ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"),
    "limit": ("lower", "upper", "effort", "velocity"),
    "dynamics": ("damping", "friction"),
    "mimic": ("multiplier", "offset"),
    "safety_controller": ("soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity"),
    "calibration": ("rising", "falling"),
    "box": ("size",),
    "cylinder": ("radius", "length"),
    "sphere": ("radius",),
    "mesh": ("scale",),
    "color": ("rgba",),
}
_DOF_TYPES = ("revolute", "continuous", "prismatic")
_BASE_TYPES = ("floating", "planar")
_MOVING_TYPES = (*_DOF_TYPES, "floating", "planar")
_REL_TOL, _ABS_TOL = 1e-9, 1e-15  # on principal moments [kg m^2]: printed rounding


def check_physics(root: ET.Element, name: str) -> None:
    """Refuse a URDF that no physical arm can have.

    Checks, in this order: every number finite; on every link that a joint moves, a mass
    >= 0 and an inertia whose principal moments are >= 0 and satisfy the triangle
    inequality I1 + I2 >= I3 (a point mass or a thin rod, the limits, pass); no floating
    or planar joint (teleop drives fixed-base arms); every mimic joint follows an existing
    joint with a degree of freedom of its own. Links welded to the root (a base, a sensor
    on it) move with nothing, so their inertials do not enter the dynamics and are not
    checked. That every degree of freedom moves mass is checked on the built model, after
    locking (:func:`check_moving_mass`).

    Args:
        root: The parsed ``<robot>`` element.
        name: The file, for messages.

    Raises:
        RobotModelError: one line naming the element and what to do instead.
    """
    links = {link.get("name", ""): link for link in root.findall("link")}
    joints = root.findall("joint")
    for link_name, link in links.items():
        _check_numbers(link, f"link {link_name!r}", name)
    for joint in joints:
        _check_numbers(joint, f"joint {joint.get('name', '')!r}", name)
    for joint in joints:
        _check_joint_type(joint, name)
    _check_mimics(joints, name)
    for link_name in _moving_links(joints):
        if link_name in links:
            _check_inertial(links[link_name], link_name, name)


def check_moving_mass(model: pin.Model, G: np.ndarray | None, names: list[str], name: str) -> None:
    """Refuse a model with a degree of freedom that moves no mass: M would be singular.

    Degree of freedom k moves the subtrees of the model's joints i with G[i, k] != 0 (the
    joint itself and the mimic joints following it); their total mass must be > 0.

    Args:
        model: The model the dynamics run on (a mimic model's independent twin).
        G: Velocity map (model.nv, dofs) of a mimic twin; None for the identity.
        names: The degrees of freedom's joint names, for the message.
        name: The file, for the message.

    Raises:
        RobotModelError: naming the joint and its first link.
    """
    data = model.createData()
    pin.computeSubtreeMasses(model, data)
    subtree = np.zeros(model.nv)
    for jid in range(1, model.njoints):
        joint = model.joints[jid]
        if joint.nv > 0 and joint.idx_v >= 0:
            subtree[joint.idx_v : joint.idx_v + joint.nv] = data.mass[jid]
    G = np.eye(model.nv) if G is None else G
    carried = (G != 0.0).T.astype(float) @ subtree
    for k in np.flatnonzero(~(carried > 0.0)):
        jid = model.getJointId(names[k]) if model.existJointName(names[k]) else 0
        bodies = (f for f in model.frames if f.type == pin.FrameType.BODY)
        link = next((f.name for f in bodies if f.parentJoint == jid), "?")
        raise RobotModelError(
            f"URDF {name!r}: joint {names[k]!r} moves no mass (link {link!r} and "
            "the links it carries are massless), so the inertia matrix is singular; give "
            f"link {link!r} a positive mass and inertia"
        )


def _moving_links(joints: list[ET.Element]) -> list[str]:
    """Links below a joint that moves (welded to the root: not listed)."""
    children: dict[str, list[tuple[str, bool]]] = {}
    for joint in joints:
        moves = joint.get("type", "") in _MOVING_TYPES
        children.setdefault(_end(joint, "parent"), []).append((_end(joint, "child"), moves))
    roots = set(children) - {child for below in children.values() for child, _ in below}
    out, stack = [], [(r, False) for r in roots]
    seen = set()
    while stack:
        link, moving = stack.pop()
        if link in seen:
            continue
        seen.add(link)
        if moving:
            out.append(link)
        stack += [(child, moving or moves) for child, moves in children.get(link, ())]
    return out


def _numbers(text: str) -> list[float]:
    return [float(token) for token in text.split()]


def _check_numbers(element: ET.Element, owner: str, name: str) -> None:
    for node in element.iter():
        for attribute in _NUMERIC.get(node.tag, ()):
            text = node.get(attribute)
            if text is None:
                continue
            try:
                finite = all(math.isfinite(x) for x in _numbers(text))
            except ValueError:
                finite = False
            if not finite:
                raise RobotModelError(
                    f"URDF {name!r}: {owner} has <{node.tag} {attribute}={text!r}>, not a "
                    "finite number; write a finite value"
                )


def _check_inertial(link: ET.Element, link_name: str, name: str) -> None:
    """A mass >= 0 [kg] and a physical inertia, where the link has an <inertial>."""
    inertial = link.find("inertial")
    if inertial is None:
        return
    where = f"URDF {name!r}: link {link_name!r}"
    mass_node, inertia_node = inertial.find("mass"), inertial.find("inertia")
    if mass_node is None or mass_node.get("value") is None:
        raise RobotModelError(f"{where} has an <inertial> without <mass value=...>; add one")
    mass = float(mass_node.get("value"))
    if mass < 0.0:
        raise RobotModelError(f"{where} has mass {mass:g} kg < 0; give a mass >= 0")
    if inertia_node is None:
        raise RobotModelError(f"{where} has an <inertial> without <inertia>; add one")
    _check_inertia(inertia_node, where)


def _check_inertia(node: ET.Element, where: str) -> None:
    """Principal moments I1 <= I2 <= I3 [kg m^2]: I1 >= 0 and I1 + I2 >= I3."""
    e = {k: float(node.get(k, "0")) for k in _NUMERIC["inertia"]}
    inertia = np.array(
        [
            [e["ixx"], e["ixy"], e["ixz"]],
            [e["ixy"], e["iyy"], e["iyz"]],
            [e["ixz"], e["iyz"], e["izz"]],
        ]
    )
    i1, i2, i3 = np.linalg.eigvalsh(inertia)
    tol = _REL_TOL * (abs(i1) + abs(i2) + abs(i3)) + _ABS_TOL
    if i1 < -tol:
        raise RobotModelError(
            f"{where} has a negative principal inertia {i1:.6g} kg m^2 (principal moments "
            f"{i1:.6g}, {i2:.6g}, {i3:.6g}); an inertia must be positive (semi-)definite"
        )
    if i1 + i2 < i3 - tol:
        raise RobotModelError(
            f"{where} has principal inertias {i1:.6g}, {i2:.6g}, {i3:.6g} kg m^2 that violate "
            f"the triangle inequality I1 + I2 >= I3; no mass distribution has them"
        )


def _check_joint_type(joint: ET.Element, name: str) -> None:
    kind = joint.get("type", "")
    if kind in _BASE_TYPES:
        raise RobotModelError(
            f"URDF {name!r}: joint {joint.get('name', '')!r} is {kind}: teleop drives "
            "fixed-base arms; attach the base to the world with a fixed joint "
            '(type="fixed") or remove the joint'
        )


def _check_mimics(joints: list[ET.Element], name: str) -> None:
    names = {j.get("name", ""): j for j in joints}
    for joint in joints:
        mimic = joint.find("mimic")
        if mimic is None:
            continue
        own, target = joint.get("name", ""), mimic.get("joint")
        where = f"URDF {name!r}: mimic joint {own!r}"
        if target not in names or target == own:
            valid = sorted(n for n, j in names.items() if n != own and _is_dof(j))
            raise RobotModelError(
                f"{where} follows {target!r}, which is not a joint of the model; "
                f"name one of: {listing(valid, 12)}"
            )
        if names[target].find("mimic") is not None or not _is_dof(names[target]):
            raise RobotModelError(
                f"{where} follows {target!r}, which has no degree of freedom of its own "
                "(fixed or itself a mimic); make it follow an actuated joint"
            )


def _is_dof(joint: ET.Element) -> bool:
    """Whether a joint has a degree of freedom of its own (moving and not a mimic)."""
    return joint.get("type", "") in _DOF_TYPES and joint.find("mimic") is None


def _end(joint: ET.Element, tag: str) -> str:
    node = joint.find(tag)
    return "" if node is None else node.get("link", "")
