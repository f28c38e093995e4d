"""The typed model of a config's null-space law: the secondary tasks and the null-space tank.

The redundant slave's self-motion (docs/decomposition.md) follows the gradient of the tasks'
weighted cost; ``passivity = "tank"`` lets the gradient torque spend only a tank's energy
(docs/energy.md, section 4). What depends on the robots (joint indices, ``q_ref``, weights,
computed gains) is checked when a run is built (:func:`teleop.simulation.resolution.resolve`).
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, field_validator, model_validator

from teleop.configs.config_types import (
    Finite,
    Gain,
    NonNegative,
    Positive,
    Section,
    entries,
    invalid,
)


class JointDifference(Section):
    """Secondary task: keep two slave joints equal."""

    type: Literal["joint_difference"]
    joints: Annotated[list[Annotated[int, Field(ge=0)]], entries(2, "joint indices i, j")] = [1, 2]
    weight: NonNegative = 1.0

    @field_validator("joints")
    @classmethod
    def _distinct(cls, joints: list[int]) -> list[int]:
        if joints[0] == joints[1]:
            raise invalid("must name two different joints", joints)
        return joints


class JointReference(Section):
    """Secondary task: pull the slave's joints to a reference."""

    type: Literal["joint_reference"]
    q_ref: list[Finite] | None = Field(None, description="reference angles [rad] (None: start)")
    weights: Gain | None = None
    weight: NonNegative = 1.0


class JointCentering(Section):
    """Secondary task: pull the slave's joints to their start angles."""

    type: Literal["joint_centering"]
    weights: Gain | None = None
    weight: NonNegative = 1.0


class JointLimits(Section):
    """Secondary task: keep away from the slave's joint limits."""

    type: Literal["joint_limits"]
    weight: NonNegative = 1.0


class Manipulability(Section):
    """Secondary task: climb the slave's manipulability."""

    type: Literal["manipulability"]
    weight: NonNegative = 1.0


SecondaryTaskConfig = Annotated[
    JointDifference | JointReference | JointCentering | JointLimits | Manipulability,
    Field(discriminator="type"),
]


class NullSpaceConfig(Section):
    """Null-space (self-motion) law of the redundant slave."""

    gain: Gain | None = Field(None, description="K_null [N m/rad] (None: w^2 diag(M2))")
    damping: Gain | None = Field(None, description="[N m s/rad] (None: 2 zeta w diag(M2))")
    natural_frequency_hz: Positive = Field(1.0, description="[Hz], for computed gains")
    damping_ratio: NonNegative = Field(1.0, description="[-], for computed gains")
    tasks: list[SecondaryTaskConfig] = [JointCentering(type="joint_centering")]
    passivity: Literal["none", "tank"] = Field(
        "none", description="'tank': the gradient torque spends only a tank's energy"
    )
    tank_initial_J: NonNegative = Field(1e-3, description="the tank's initial budget H(0) [J]")
    tank_low_J: NonNegative = Field(1e-4, description="H_low: the gradient torque is 0 here [J]")
    tank_band_J: NonNegative = Field(1e-3, description="[J] above H_low to full torque")
    tank_max_J: Positive = Field(0.1, description="H_max: dissipated above it [J]")

    @model_validator(mode="after")
    def _tank_levels(self) -> NullSpaceConfig:
        if self.tank_low_J + self.tank_band_J > self.tank_max_J:
            raise invalid(
                f"must be at least tank_low_J + tank_band_J = "
                f"{self.tank_low_J + self.tank_band_J!r}",
                self.tank_max_J,
                "tank_max_J",
            )
        if self.tank_initial_J > self.tank_max_J:
            raise invalid(
                f"must not exceed tank_max_J = {self.tank_max_J!r}",
                self.tank_initial_J,
                "tank_initial_J",
            )
        return self
