"""The ``[link]`` table: a delayed, lossy link between the master and the slave site.

Without the table a run has no link (one controller sees both arms, as in the paper). With
it the loop is split into two sites (docs/delay.md); a zero-delay lossless link at the
control rate gives the same run.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Discriminator, Field, Tag, model_validator

from teleop.configs.config_types import NonNegative, Positive, Rate, Section, entries, invalid

_DIRECTIONS = entries(2, "master_to_slave, slave_to_master")
Probability = Annotated[float, Field(ge=0.0, lt=1.0, allow_inf_nan=False)]


def _shape(value) -> str:
    return "vector" if isinstance(value, list | tuple) else "scalar"


def _per_direction(number):
    """One number for both directions, or [master_to_slave, slave_to_master]."""
    return Annotated[
        Annotated[number, Tag("scalar")] | Annotated[list[number], _DIRECTIONS, Tag("vector")],
        Discriminator(_shape),
    ]


PerDirection = _per_direction(NonNegative)
LossPerDirection = _per_direction(Probability)


class BurstLossConfig(Section):
    """Gilbert-Elliott burst loss: per packet, good -> bad with ``enter``, bad -> good ``leave``."""

    enter: Probability = Field(description="probability good -> bad per packet")
    leave: Annotated[float, Field(gt=0.0, le=1.0, allow_inf_nan=False)] = Field(
        description="probability bad -> good per packet (mean burst 1 / leave packets)"
    )


class TankConfig(Section):
    """Energy tank levels [J] and transfer rate (docs/delay.md, section 5)."""

    initial_J: NonNegative = Field(0.005, description="level at the start [J]")
    low_J: NonNegative = Field(0.0005, description="H_low: the budget is 0 here [J]")
    band_J: NonNegative = Field(0.001, description="width of the budget's rise above H_low [J]")
    max_J: Positive = Field(0.05, description="H_max: energy above it is dissipated [J]")
    desired_J: NonNegative = Field(0.005, description="a tank sends energy above this level [J]")
    transfer_fraction: Annotated[float, Field(ge=0.0, le=1.0, allow_inf_nan=False)] = Field(
        0.05, description="share of (H - desired) sent with each packet"
    )
    drain_time_s: Positive = Field(
        0.2, description="a tank gives at most (H - H_low) / drain_time_s [W]"
    )

    @model_validator(mode="after")
    def _levels(self) -> TankConfig:
        for key in ("initial_J", "desired_J"):
            if getattr(self, key) > self.max_J:
                raise invalid(f"must not exceed max_J = {self.max_J!r}", getattr(self, key), key)
        return self


class TdpaConfig(Section):
    """TDPA clamps and thresholds (docs/delay.md, section 4)."""

    damping_max: NonNegative | None = Field(None, description="largest damping [N s/m] or None")
    damping_force_max: NonNegative = Field(10.0, description="largest damping force [N]")
    velocity_min: NonNegative = Field(1e-9, description="no damping below this speed [m/s]")
    force_min: NonNegative = Field(1e-3, description="no correction below this force [N]")
    correction_max: NonNegative = Field(0.5, description="largest velocity correction [m/s]")
    drift_time_s: Positive | None = Field(1.0, description="drift recovery time [s] or None")


class LinkConfig(Section):
    """The link between the sites."""

    delay_ms: PerDirection = Field(0.0, description="mean one-way delay [ms]")
    jitter_ms: PerDirection = Field(0.0, description="standard deviation of the delay [ms]")
    jitter: Literal["uniform", "normal", "exponential"] = "uniform"
    loss: LossPerDirection = Field(0.0, description="independent loss probability")
    burst_loss: BurstLossConfig | None = None
    rate_hz: Rate | None = Field(None, description="packet rate [Hz] (None: control rate)")
    master_control_rate_hz: Rate | None = Field(
        None, description="the master site's control rate [Hz], a whole divisor of the run's"
    )
    slave_control_rate_hz: Rate | None = Field(
        None, description="the slave site's control rate [Hz], a whole divisor of the run's"
    )
    seed: Annotated[int, Field(ge=0)] = 0
    controller_site: Literal["slave", "master"] = Field(
        "slave", description="where the decomposition runs (master: simulated runs only)"
    )
    passivity: Literal["none", "tdpa", "tank"] = "none"
    tank: TankConfig = TankConfig()
    tdpa: TdpaConfig = TdpaConfig()
    key_file: str | None = Field(
        None,
        description="file of the link's secret, relative to the config's folder (teleop site; "
        "--key-file overrides it; docs/network.md, section 9)",
    )

    def direction(self, key: str, index: int) -> float:
        """A per-direction value (index 0: master -> slave, 1: slave -> master)."""
        value = getattr(self, key)
        return float(value[index] if isinstance(value, list) else value)
