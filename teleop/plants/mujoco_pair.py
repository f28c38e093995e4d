"""Both arms of a pair as MuJoCo plants: the hand on the master, objects and walls at the slave.

Each arm is its own MuJoCo model (the two sites share no world). The scripted hand stays
an external force on the master (:class:`~teleop.plants.loads.HandLoad`, evaluated at every
RK4 stage); the slave's environment is MuJoCo's: the config's ``[[objects]]`` and its
``[[walls]]`` as boxes (``docs/mujoco.md``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from teleop.environment.wall import Wall
from teleop.operator.impedance_operator import ImpedanceOperator
from teleop.plants.loads import HandLoad
from teleop.plants.mujoco_model import ArmOptions
from teleop.plants.mujoco_plant import MujocoPlant
from teleop.plants.objects import SceneObject
from teleop.robot.robot import Robot


def mujoco_plants(
    master: Robot,
    slave: Robot,
    operator: ImpedanceOperator | None,
    *,
    timestep_s: float,
    integrator: str = "rk4",
    walls: Sequence[Wall] = (),
    objects: Sequence[SceneObject] = (),
    payload_kg: tuple[float, float] = (0.0, 0.0),
) -> tuple[MujocoPlant, MujocoPlant]:
    """The master's and the slave's MuJoCo plants.

    Args:
        master: The controller's model of the master.
        slave: The controller's model of the slave.
        operator: The scripted hand on the master (None: hands off).
        timestep_s: Physics step [s].
        integrator: ``"rk4"`` or ``"semi_implicit"``.
        walls: The slave's spring-damper walls, built as boxes.
        objects: Objects in the slave's world (its base frame).
        payload_kg: Point masses at the master's and the slave's frame [kg], in the plants
            only (model mismatch).
    """
    hand = None if operator is None else HandLoad(operator)
    master_options = ArmOptions(timestep_s, integrator, payload_kg=payload_kg[0])
    master_plant = MujocoPlant(master, master_options, external=hand)
    slave_options = ArmOptions(
        timestep_s,
        integrator,
        payload_kg=payload_kg[1],
        objects=tuple(objects),
        walls=tuple(walls),
    )
    return master_plant, MujocoPlant(slave, slave_options)


def plants_from_config(
    config: Any, master: Robot, slave: Robot, operator: ImpedanceOperator | None, walls
) -> tuple[MujocoPlant, MujocoPlant]:
    """The pair's MuJoCo plants as a config (``PairConfigModel``) with ``plant = "mujoco"`` says.

    Args:
        config: The typed config: its physics rate, integrator, ``[[objects]]`` and the
            arms' ``payload_kg``.
        master: The controller's model of the master.
        slave: The controller's model of the slave.
        operator: The scripted hand on the master.
        walls: The config's walls (:class:`Wall` objects), built as boxes.
    """
    objects = [SceneObject.from_config(entry, i) for i, entry in enumerate(config.objects)]
    return mujoco_plants(
        master,
        slave,
        operator,
        timestep_s=1.0 / config.physics_rate_hz,
        integrator=config.integrator,
        walls=walls,
        objects=objects,
        payload_kg=(config.master.payload_kg, config.slave.payload_kg),
    )
