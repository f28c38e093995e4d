"""Scripted operators: the human hand on the master."""

from teleop.operator.impedance_operator import ImpedanceOperator
from teleop.operator.reference_path import ReferencePath

__all__ = ["ImpedanceOperator", "ReferencePath"]
