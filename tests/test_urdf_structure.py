"""A URDF that is not one well-formed tree is refused in one line naming the element."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest

from teleop.catalog import packaged_urdfs
from teleop.errors import RobotModelError
from teleop.robot.urdf_loading import check_urdf
from teleop.robot.urdf_structure import check_structure

GOOD = packaged_urdfs()["planar_3r"].read_text()

# (what is changed, the text replaced, its replacement, what the message must say)
CASES = [
    ("unnamed link", '<link name="link2">', "<link>", "a <link> has no name"),
    ("two links named alike", '<link name="link2">', '<link name="link1">', "named 'link1'"),
    ("unnamed joint", '<joint name="joint2"', "<joint", "a <joint> has no name"),
    ("unknown type", 'name="joint2" type="revolute"', 'name="joint2" type="hinge"', "'hinge'"),
    ("no parent", '<parent link="link1"/>', "", "no <parent"),
    ("missing child", '<child link="link2"/>', '<child link="nope"/>', "'nope' is not a link"),
    ("no limit", '<limit lower="-6.2832" upper="6.2832" effort="5.0" velocity="10"/>', "",
     "has no <limit>"),
    ("no upper", 'upper="6.2832" effort="5.0"', 'effort="5.0"', "no 'upper'"),
    ("two shapes", '<cylinder radius="0.008" length="0.02"/>',
     '<cylinder radius="0.008" length="0.02"/><sphere radius="0.01"/>', "holds 2 of"),
    ("no shape", '<cylinder radius="0.008" length="0.02"/>', "", "holds 0 of"),
    ("two parents", '<parent link="link1"/>\n    <child link="link2"/>',
     '<parent link="base"/>\n    <child link="link1"/>', "child of two joints"),
]  # fmt: skip


@pytest.mark.parametrize(("what", "old", "new", "says"), CASES, ids=[c[0] for c in CASES])
def test_a_broken_structure_is_refused_in_one_line(tmp_path, what, old, new, says):
    assert old in GOOD
    path = tmp_path / "arm.urdf"
    path.write_text(GOOD.replace(old, new, 1))
    with pytest.raises(RobotModelError) as caught:
        check_urdf(path)
    message = str(caught.value)
    assert says in message and "\n" not in message and str(path) in message


def test_two_root_links_are_refused_with_their_names():
    root = ET.fromstring(GOOD.replace("</robot>", '<link name="loose"/></robot>'))
    with pytest.raises(RobotModelError, match=r"2 root links \('base', 'loose'\)"):
        check_structure(root, "arm.urdf")


def test_a_robot_without_joints_is_refused():
    with pytest.raises(RobotModelError, match="has no joints"):
        check_structure(ET.fromstring('<robot name="r"><link name="a"/></robot>'), "r.urdf")


@pytest.mark.parametrize("name", sorted(packaged_urdfs()))
def test_every_shipped_urdf_is_a_well_formed_tree(name):
    check_structure(ET.parse(packaged_urdfs()[name]).getroot(), name)
