"""Observers of the forces a controller cannot measure."""

from teleop.observer.human_torque_observer import HumanTorqueObserver

__all__ = ["HumanTorqueObserver"]
