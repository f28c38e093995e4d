"""The slave's environment: walls and their forces, eqs. (51)-(52)."""

from teleop.environment.environment import CompositeEnvironment, Environment
from teleop.environment.wall import Wall

__all__ = ["CompositeEnvironment", "Environment", "Wall"]
