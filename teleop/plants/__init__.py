"""Plants: each arm's physics, advanced under a held joint torque (see :class:`Plant`)."""

from teleop.plants.plant import Energy, ExternalForce, ExternalLoad, Plant, PlantStep, StepStart

__all__ = ["Energy", "ExternalForce", "ExternalLoad", "Plant", "PlantStep", "StepStart"]
