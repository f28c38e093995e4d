"""The integrators by config name: Pinocchio plants (see :mod:`teleop.plants.pinocchio_plant`).

Kept so that ``from teleop.simulation.integrators import INTEGRATORS`` goes on working; the
schemes live in :class:`~teleop.plants.pinocchio_plant.RK4Plant` and
:class:`~teleop.plants.pinocchio_plant.SemiImplicitPlant`, one arm each.
"""

from teleop.plants.pinocchio_plant import INTEGRATORS, RK4Plant, SemiImplicitPlant

__all__ = ["INTEGRATORS", "RK4Plant", "SemiImplicitPlant"]
