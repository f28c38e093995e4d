"""Integrators of the pair's joint dynamics: ``rk4`` (accurate) and ``semi_implicit``."""

from teleop.simulation.integrators.integrator import (
    Integrator,
    PairState,
    TickDynamics,
)
from teleop.simulation.integrators.rk4 import RK4
from teleop.simulation.integrators.semi_implicit_euler import SemiImplicitEuler

#: Integrators by config name.
INTEGRATORS: dict[str, type[Integrator]] = {
    RK4.name: RK4,
    SemiImplicitEuler.name: SemiImplicitEuler,
}

__all__ = ["INTEGRATORS", "RK4", "Integrator", "PairState", "SemiImplicitEuler", "TickDynamics"]
