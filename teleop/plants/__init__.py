"""Plants: each arm's physics, advanced under a held joint torque (see :class:`Plant`).

``PinocchioPlant`` integrates the arm's own Pinocchio model (``rk4``, ``semi_implicit``);
:mod:`teleop.plants.loads` holds the external forces (the hand's, the environment's).
"""

from teleop.plants.plant import Energy, ExternalForce, ExternalLoad, Plant, PlantStep, StepStart

__all__ = ["Energy", "ExternalForce", "ExternalLoad", "Plant", "PlantStep", "StepStart"]
