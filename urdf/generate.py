"""Generate the paper's two robots as URDF from the printed parameters.

Run ``python -m teleop.urdf.generate`` (or ``python urdf/generate.py`` in a checkout) to
rewrite ``phantom_omni_2dof.urdf``, ``planar_3r.urdf`` and ``phantom_omni_3dof.urdf``
beside this file and print
the fit residuals. Nothing here is typed in by hand except the paper's printed numbers.

Master, PHANToM Omni joints 2 and 3 (Section 5). Eq. (42) uses absolute link angles
(``docs/paper_models.md``): link 1 turns by t1 and link 2 by t2, both about -Z. A massless
intermediate joint at the elbow mimics joint 1 with multiplier -1, so the serial chain
keeps the paper's coordinates. A 2R chain in absolute angles has

    M11 = I1 + m1 r1^2 + m2 l1^2,   M22 = I2 + m2 r2^2,
    M12 = m2 l1 (cx sin(t1 - t2) + cy cos(t1 - t2))

for link 2's centre of mass at (cx, cy) in its frame, so eq. (39) gives cx = -0.5 k1 /
(m2 l1), cy = 0; k3 and k4 fix the rest. The constant k2 of M12 (parallelogram and
transmission, ``docs/paper_models.md``) cannot come from a serial chain: the residual on M12 is k2.
The free choice r2 = -cx is the middle of the interval where every inertia is positive.

Joint limits are not in the paper: the master's keep the absolute angles inside the range
the paper's experiment needs (link 2 folds to about -3 rad to reach the wall region), the
virtual slave's are +-2 pi.

Slave, virtual planar 3R arm (links of 0.127 m, relative angles, eq. 46). Its inertia is

    M11 = A + B + Cc + 2 D c2 + 2 E (c3 + c23),   M12 = B + Cc + D c2 + 2 E c3 + E c23,
    M13 = Cc + E (c3 + c23),  M22 = B + Cc + 2 E c3,  M23 = Cc + E c3,  M33 = Cc

with A = I1 + m1 r1^2 + (m2 + m3) l^2, B = I2 + m2 r2^2 + m3 l^2, Cc = I3 + m3 r3^2,
D = (m2 r2 + m3 l) l, E = m3 r3 l. The five lumped parameters are fitted by least squares
to eqs. (43)-(45) (with the physical M13 = p5 + p7 (c3 + c23), ``docs/paper_models.md``)
over a grid of configurations; centres of mass at mid-link and a rod-like link 1 then give
masses and inertias.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent

# Printed parameters, eqs. (41), (42), (45), (46).
K1, K2, K3, K4 = 2.766e-3, 0.308e-3, 2.526e-3, 1.652e-3  # [kg m^2]
L11, L12, L1X, L1Y = 0.133, 0.133, 0.023, 0.168  # [m]
P = dict(p1=0.0213, p2=0.0029, p3=0.0433, p4=0.0177, p5=0.0017, p6=0.0106, p7=0.0015)
L2 = 0.127  # [m]


@dataclass(frozen=True)
class Link:
    """Inertial parameters of one link, with its centre of mass in the link frame."""

    mass: float  # [kg]
    com: tuple[float, float, float]  # [m]
    izz: float  # [kg m^2] about the centre of mass


def master_links() -> tuple[Link, Link]:
    """Links 1 and 2 of the master from k1, k3, k4 (eq. 41)."""
    half_k1 = 0.5 * K1
    r2_min = half_k1 * L11 / K3  # below it m2 l1^2 > k3
    r2_max = K4 * L11 / half_k1  # above it m2 r2^2 > k4
    r2 = 0.5 * (r2_min + r2_max)
    m2 = half_k1 / (L11 * r2)
    i2 = K4 - m2 * r2**2
    rest1 = K3 - m2 * L11**2  # I1 + m1 r1^2, rod of length l1 with com at mid-link
    m1 = 3.0 * rest1 / L11**2
    i1 = m1 * L11**2 / 12.0
    return Link(m1, (0.0, 0.5 * L11, 0.0), i1), Link(m2, (-r2, 0.0, 0.0), i2)


def printed_slave_inertia(q: np.ndarray) -> np.ndarray:
    """Eq. (43) with (45) and the physical M13 = p5 + p7 (c3 + c23) (docs/paper_models.md)."""
    p = P
    c2, c3, c23 = np.cos(q[1]), np.cos(q[2]), np.cos(q[1] + q[2])
    m11 = p["p1"] * c2 + p["p2"] * (c3 + c23) + p["p3"]
    m12 = p["p6"] * c2 + p["p2"] * c3 + p["p7"] * c23 + p["p4"]
    m13 = p["p5"] + p["p7"] * (c3 + c23)
    m22 = p["p2"] * c3 + p["p4"]
    m23 = p["p7"] * c3 + p["p5"]
    return np.array([[m11, m12, m13], [m12, m22, m23], [m13, m23, p["p5"]]])


def lumped_slave_inertia(theta: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Inertia of a planar 3R arm from lumped parameters theta = (A, B, Cc, D, E)."""
    a, b, cc, d, e = theta
    c2, c3, c23 = np.cos(q[1]), np.cos(q[2]), np.cos(q[1] + q[2])
    m11 = a + b + cc + 2 * d * c2 + 2 * e * (c3 + c23)
    m12 = b + cc + d * c2 + 2 * e * c3 + e * c23
    m13 = cc + e * (c3 + c23)
    m22 = b + cc + 2 * e * c3
    m23 = cc + e * c3
    return np.array([[m11, m12, m13], [m12, m22, m23], [m13, m23, cc]])


def fit_slave_lumped(grid: int = 24) -> np.ndarray:
    """Least-squares lumped parameters (A, B, Cc, D, E) [kg m^2] against eq. (43)."""
    angles = np.linspace(-np.pi, np.pi, grid, endpoint=False)
    rows, rhs = [], []
    for q2 in angles:
        for q3 in angles:
            q = np.array([0.0, q2, q3])
            basis = [lumped_slave_inertia(e, q)[np.triu_indices(3)] for e in np.eye(5)]
            rows.append(np.column_stack(basis))
            rhs.append(printed_slave_inertia(q)[np.triu_indices(3)])
    theta, *_ = np.linalg.lstsq(np.vstack(rows), np.concatenate(rhs), rcond=None)
    return theta


def slave_links(theta: np.ndarray) -> tuple[Link, Link, Link]:
    """Masses and inertias from lumped parameters, centres of mass at mid-link."""
    a, b, cc, d, e = theta
    r = 0.5 * L2
    m3 = e / (r * L2)
    i3 = cc - m3 * r**2
    m2 = (d / L2 - m3 * L2) / r
    i2 = b - m2 * r**2 - m3 * L2**2
    m1 = 3.0 * (a - (m2 + m3) * L2**2) / L2**2
    i1 = m1 * L2**2 / 12.0
    links = (Link(m1, (r, 0, 0), i1), Link(m2, (r, 0, 0), i2), Link(m3, (r, 0, 0), i3))
    if min(v for link in links for v in (link.mass, link.izz)) <= 0:
        raise ValueError(f"fit gives a non-physical link: {links}")
    return links


def _inertial(link: Link) -> str:
    x, y, z = link.com
    i = f"{link.izz:.10g}"
    return (
        f'    <inertial>\n      <origin xyz="{x:.10g} {y:.10g} {z:.10g}" rpy="0 0 0"/>\n'
        f'      <mass value="{link.mass:.10g}"/>\n'
        f'      <inertia ixx="{i}" iyy="{i}" izz="{i}" ixy="0" ixz="0" iyz="0"/>\n'
        "    </inertial>\n"
    )


def _visual(xyz: str, rpy: str, length: float, color: str) -> str:
    return (
        f'    <visual>\n      <origin xyz="{xyz}" rpy="{rpy}"/>\n'
        f'      <geometry><cylinder radius="0.008" length="{length}"/></geometry>\n'
        f'      <material name="{color}"/>\n    </visual>\n'
    )


def _joint(name, parent, child, xyz, axis, lower, upper, effort, extra="") -> str:
    return (
        f'  <joint name="{name}" type="revolute">\n'
        f'    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
        f'    <origin xyz="{xyz}" rpy="0 0 0"/>\n    <axis xyz="{axis}"/>\n'
        f'    <limit lower="{lower}" upper="{upper}" effort="{effort}" velocity="10"/>\n'
        f"{extra}  </joint>\n"
    )


def _parallelogram(xyz: str, axis: str) -> str:
    """The massless elbow joint that undoes joint 2, so joint 3 is an absolute angle."""
    mimic = '    <mimic joint="joint2" multiplier="-1" offset="0"/>\n'
    return _joint("parallelogram", "link1", "elbow", xyz, axis, -6.3, 6.3, 2.2, mimic)


def _fixed(name, parent, child, xyz) -> str:
    return (
        f'  <joint name="{name}" type="fixed">\n    <parent link="{parent}"/>\n'
        f'    <child link="{child}"/>\n    <origin xyz="{xyz}" rpy="0 0 0"/>\n  </joint>\n'
    )


_MATERIALS = (
    '  <material name="blue"><color rgba="0.2 0.4 0.8 1"/></material>\n'
    '  <material name="orange"><color rgba="0.9 0.5 0.1 1"/></material>\n'
    '  <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>\n'
)


def master_urdf() -> str:
    """URDF text of the 2-dof PHANToM Omni master."""
    link1, link2 = master_links()
    base = _visual("0 0 0", "0 0 0", 0.02, "grey")
    return (
        '<?xml version="1.0"?>\n<!-- Generated by urdf/generate.py: do not edit. -->\n'
        '<robot name="phantom_omni_2dof">\n'
        + _MATERIALS
        + f'  <link name="base">\n{base}  </link>\n'
        + '  <link name="link1">\n'
        + _inertial(link1)
        + _visual(f"0 {L11 / 2} 0", "1.5707963 0 0", L11, "blue")
        + "  </link>\n"
        + '  <link name="elbow"/>\n'
        + '  <link name="link2">\n'
        + _inertial(link2)
        + _visual(f"{-L12 / 2} 0 0", "0 1.5707963 0", L12, "blue")
        + "  </link>\n"
        + '  <link name="ee"/>\n'
        + _joint("joint2", "base", "link1", f"{L1X} {-L1Y} 0", "0 0 -1", -2.0, 2.0, 2.2)
        + _parallelogram(f"0 {L11} 0", "0 0 -1")
        + _joint("joint3", "elbow", "link2", "0 0 0", "0 0 -1", -3.2, 2.0, 2.2)
        + _fixed("ee_joint", "link2", "ee", f"{-L12} 0 0")
        + "</robot>\n"
    )


def omni3_urdf() -> str:
    """URDF text of the 3-dof PHANToM Omni, for xyz tasks (z up, x forward).

    The published kinematics (joints 1-3, l1 = l2 = 0.133 m, absolute angle for joint 3
    through the parallelogram): with reach r = l1 cos t2 + l2 sin t3,

        x = r cos t1,   y = r sin t1,   z = l1 sin t2 - l2 cos t3.

    Links 1 and 2 carry the inertial parameters fitted for the 2-dof master (same links);
    the turret adds a small yaw inertia.
    """
    link1, link2 = master_links()
    l1 = Link(link1.mass, (0.5 * L11, 0.0, 0.0), link1.izz)
    l2 = Link(link2.mass, (0.0, 0.0, link2.com[0]), link2.izz)
    turret = Link(0.05, (0.0, 0.0, 0.0), 1.0e-4)
    return (
        '<?xml version="1.0"?>\n<!-- Generated by urdf/generate.py: do not edit. -->\n'
        '<robot name="phantom_omni_3dof">\n'
        + _MATERIALS
        + f'  <link name="base">\n{_visual("0 0 -0.03", "0 0 0", 0.04, "grey")}  </link>\n'
        + '  <link name="turret">\n'
        + _inertial(turret)
        + "  </link>\n"
        + '  <link name="link1">\n'
        + _inertial(l1)
        + _visual(f"{L11 / 2} 0 0", "0 1.5707963 0", L11, "blue")
        + "  </link>\n"
        + '  <link name="elbow"/>\n'
        + '  <link name="link2">\n'
        + _inertial(l2)
        + _visual(f"0 0 {-L12 / 2}", "0 0 0", L12, "blue")
        + "  </link>\n"
        + '  <link name="ee"/>\n'
        + _joint("joint1", "base", "turret", "0 0 0", "0 0 1", -0.98, 0.98, 2.2)
        + _joint("joint2", "turret", "link1", "0 0 0", "0 -1 0", -0.2, 1.75, 2.2)
        + _parallelogram(f"{L11} 0 0", "0 -1 0")
        + _joint("joint3", "elbow", "link2", "0 0 0", "0 -1 0", -0.8, 1.5, 2.2)
        + _fixed("ee_joint", "link2", "ee", f"0 0 {-L12}")
        + "</robot>\n"
    )


def slave_urdf() -> str:
    """URDF text of the virtual planar 3R slave."""
    links = slave_links(fit_slave_lumped())
    parts = [
        '<?xml version="1.0"?>\n<!-- Generated by urdf/generate.py: do not edit. -->\n'
        '<robot name="planar_3r">\n' + _MATERIALS
    ]
    parts.append(f'  <link name="base">\n{_visual("0 0 0", "0 0 0", 0.02, "grey")}  </link>\n')
    parent, xyz = "base", "0 0 0"
    for k, link in enumerate(links, start=1):
        parts.append(
            f'  <link name="link{k}">\n'
            + _inertial(link)
            + _visual(f"{L2 / 2} 0 0", "0 1.5707963 0", L2, "orange")
            + "  </link>\n"
        )
        parts.append(_joint(f"joint{k}", parent, f"link{k}", xyz, "0 0 1", -6.2832, 6.2832, 5.0))
        parent, xyz = f"link{k}", f"{L2} 0 0"
    parts.append('  <link name="ee"/>\n' + _fixed("ee_joint", parent, "ee", xyz) + "</robot>\n")
    return "".join(parts)


def main() -> None:
    """Write both URDF files beside this module and print the fit residuals."""
    (HERE / "phantom_omni_2dof.urdf").write_text(master_urdf())
    (HERE / "planar_3r.urdf").write_text(slave_urdf())
    (HERE / "phantom_omni_3dof.urdf").write_text(omni3_urdf())
    theta = fit_slave_lumped()
    grid = np.linspace(-np.pi, np.pi, 61)
    worst = max(
        np.abs(
            lumped_slave_inertia(theta, np.array([0, a, b]))
            - printed_slave_inertia(np.array([0, a, b]))
        ).max()
        for a in grid
        for b in grid
    )
    print(f"slave: lumped (A, B, Cc, D, E) = {np.round(theta, 6)} kg m^2")
    print(f"slave: max |M2 - eq. (43)| over a 61x61 grid = {worst:.2e} kg m^2")
    print(
        f"master: residual |M1,12 - eq. (39)| = k2 = {K2:.3e} kg m^2 everywhere; "
        "M1,11 and M1,22 exact"
    )


if __name__ == "__main__":
    main()
