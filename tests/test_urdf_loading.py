"""Finding URDF files and their meshes: relative to the URDF file, not the current folder."""

from __future__ import annotations

import pytest

from teleop import Robot
from teleop.catalog import packaged_urdfs
from teleop.viz.robot_display import display_models

TRIANGLE = """solid t
facet normal 0 0 1
outer loop
vertex 0 0 0
vertex 0.1 0 0
vertex 0 0.1 0
endloop
endfacet
endsolid t
"""
CYLINDER = '<geometry><cylinder radius="0.008" length="0.127"/></geometry>'


@pytest.mark.parametrize(
    "layout, uri",
    [
        ("arm/arm.urdf", "meshes/link.stl"),  # relative: next to the URDF
        ("arm/arm.urdf", "package://arm/meshes/link.stl"),  # package folder holds the URDF
        ("arm/urdf/arm.urdf", "package://arm/meshes/link.stl"),  # ... in its urdf/ folder
    ],
)
def test_a_custom_urdf_finds_its_meshes_from_any_current_folder(tmp_path, monkeypatch, layout, uri):
    urdf = tmp_path / layout
    urdf.parent.mkdir(parents=True)
    meshes = tmp_path / "arm" / "meshes" if uri.startswith("package") else urdf.parent / "meshes"
    meshes.mkdir(parents=True, exist_ok=True)
    (meshes / "link.stl").write_text(TRIANGLE)
    text = packaged_urdfs()["planar_3r"].read_text()
    assert CYLINDER in text
    urdf.write_text(text.replace(CYLINDER, f'<geometry><mesh filename="{uri}"/></geometry>', 1))
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    _, visual = display_models(Robot.from_urdf(urdf, task="xy"))
    paths = [g.meshPath for g in visual.geometryObjects]
    assert str(meshes / "link.stl") in paths
