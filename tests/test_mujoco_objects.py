"""Objects from the config, and spring walls as MuJoCo boxes whose faces sit where the walls do."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from teleop.configs.objects_config import ObjectConfig
from teleop.configs.pair_config import validate
from teleop.environment.wall import Wall
from teleop.errors import ConfigError
from teleop.plants.objects import SceneObject, wall_box

RADIUS = 0.01
PAPER_WALL = Wall([((0.0, 0.0), (-1.0, 0.0)), ((0.0, -0.2), (0.0, 1.0))], 15.0, 5.0)


def _distance_to_sphere_at(obj: SceneObject, centre) -> float:
    """MuJoCo's signed distance [m] from the object to a sphere of RADIUS at centre."""
    spec = mujoco.MjSpec()
    obj.add_to(spec)
    ball = spec.worldbody.add_body(pos=list(centre))
    ball.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[RADIUS, 0, 0])
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return mujoco.mj_geomDistance(model, data, 0, 1, 1.0, np.zeros(6))


@pytest.mark.parametrize(
    ("centre", "distance"),
    [
        ((0.0, -0.3, 0.0), 0.0),  # on the spring wall's face x = 0: the sphere just touches
        ((-0.02, -0.3, 0.0), 0.02),
        ((0.1, -0.2, 0.0), 0.0),  # on the face y = -0.2
        ((0.1, -0.15, 0.0), 0.05),
        # off the corner the inset box's edge (0.01, -0.21) is nearest: a rounded corner
        ((-0.03, -0.16, 0.0), np.hypot(0.04, 0.05) - RADIUS),
    ],
)
def test_wall_box_touches_a_sphere_where_the_spring_wall_starts_pushing(centre, distance):
    box = wall_box(PAPER_WALL, axes=(0, 1), inset_m=RADIUS)
    assert _distance_to_sphere_at(box, centre) == pytest.approx(distance, abs=1e-9)


def test_a_single_tilted_face_becomes_a_box_behind_it():
    normal = np.array([1.0, 1.0, 0.0]) / np.sqrt(2)
    wall = Wall([((0.1, 0.1, 0.0), normal)], 100.0)
    box = wall_box(wall, axes=(0, 1, 2), inset_m=RADIUS)
    outside = np.array([0.1, 0.1, 0.0]) + 0.03 * normal
    assert _distance_to_sphere_at(box, outside) == pytest.approx(0.03, abs=1e-9)


def test_walls_whose_faces_are_not_orthogonal_are_refused_with_the_way_out():
    wall = Wall([((0.0, 0.0), (1.0, 0.0)), ((0.0, 0.0), (1.0, 1.0))], 10.0)
    with pytest.raises(ConfigError, match=r"walls\[3\].*orthogonal.*\[\[objects\]\]"):
        wall_box(wall, axes=(0, 1), index=3)


def test_object_from_config_reads_sizes_friction_and_mass():
    entry = {"type": "box", "size": [0.1, 0.2, 0.3], "pos": [1.0, 2.0, 3.0], "friction": 0.5}
    obj = SceneObject.from_config(ObjectConfig(**entry, mass_kg=2.0), index=4)
    assert obj.loose and obj.mass_kg == 2.0 and obj.name == "box4"
    assert obj.half_sizes() == [0.05, 0.1, 0.15]
    assert obj.friction == (0.5, 0.005, 0.0001)  # torsional and rolling: MuJoCo's defaults


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        ({"type": "cone"}, r"objects\[0\]\.type"),
        ({"type": "box", "size": [1.0, 2.0]}, r"objects\[0\]\.size must have 3 entries for a box"),
        ({"type": "sphere", "size": [0.1], "colour": 1}, r"unknown key 'colour'"),
        ({"type": "plane", "mass_kg": 1.0}, r"objects\[0\]\.mass_kg must be left out"),
        ({"type": "sphere", "size": [0.1], "mass_kg": -1.0}, r"objects\[0\]\.mass_kg must be > 0"),
    ],
)
def test_bad_object_entries_name_the_key_and_the_way_out(entry, message):
    raw = {"master": {"urdf": "planar_3r"}, "slave": {"urdf": "planar_3r"}, "objects": [entry]}
    with pytest.raises(ConfigError, match=message):
        validate(raw)


def test_a_loose_object_falls_and_a_fixed_one_does_not():
    spec = mujoco.MjSpec()
    SceneObject("sphere", size=(0.1,), pos=(0, 0, 1.0), mass_kg=1.0, name="loose").add_to(spec)
    SceneObject("sphere", size=(0.1,), pos=(1.0, 0, 1.0), name="fixed").add_to(spec)
    model = spec.compile()
    data = mujoco.MjData(model)
    for _ in range(100):
        mujoco.mj_step(model, data)
    assert data.body("loose").xpos[2] < 0.95
    assert model.nbody == 2  # the fixed sphere is a geom of the world
