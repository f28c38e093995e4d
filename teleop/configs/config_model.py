"""The typed model of a pair config: every key with its type, unit and range.

A ``None`` gain or initial configuration is resolved from the robots when a run is built
(:func:`teleop.simulation.resolution.resolve`); lengths that depend on the robots (gains,
``q0``, waypoints, walls) are checked there too. Everything that can be checked without
the robots is checked here. The null-space law's section (secondary tasks, tank) is typed in
:mod:`teleop.configs.null_space_config`.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Field, field_validator, model_validator

from teleop.configs.config_types import (
    MAX_DURATION_S,
    MAX_TICKS,
    Angles3,
    Finite,
    Gain,
    NonNegative,
    Position3,
    Positive,
    Rate,
    Section,
    entries,
    invalid,
    plain_name,
)
from teleop.configs.link_config import LinkConfig
from teleop.configs.null_space_config import NullSpaceConfig
from teleop.configs.objects_config import ObjectConfig

Mode = Literal["paper", "consistent"]
IntegratorName = Literal["rk4", "semi_implicit"]
PlantName = Literal["pinocchio", "mujoco"]
Axes = Literal["x", "y", "z", "xy", "xz", "yz", "xyz", "pose"]


class ArmConfig(Section):
    """One arm: its model, end-effector frame, start and placement."""

    urdf: str = Field(min_length=1, description="URDF path, shipped URDF or example-robot-data")
    frame: str | None = Field(None, min_length=1, description="end-effector frame")
    q0: list[Finite] | None = Field(None, description="initial q [rad or m] (None: chosen)")
    gravity: bool = Field(True, description="false zeroes the model's gravity")
    locked_joints: list[str] | None = Field(None, description="joint names held fixed")
    base_xyz: Position3 = Field([0.0, 0.0, 0.0], description="base position in the scene [m]")
    base_rpy: Angles3 = Field([0.0, 0.0, 0.0], description="base roll, pitch, yaw [rad]")
    payload_kg: NonNegative = Field(
        0.0, description="point mass at the frame in the MuJoCo plant only [kg] (mismatch)"
    )


class TaskConfig(Section):
    """The task space both arms coordinate."""

    axes: Axes = Field("xyz", description="position axes, or 'pose' (position and rotation)")


class MappingConfig(Section):
    """Master-to-slave workspace map x2 = scale R x1 + offset."""

    scale: Positive = Field(1.0, description="position scale [m/m]")
    rotation_rpy: Angles3 = Field([0.0, 0.0, 0.0], description="rotation R [rad]")
    offset: list[Finite] | None = Field(None, description="offset [m] (None: from the start)")
    anchoring: Literal["relative", "absolute"] = "relative"


class ShapeConfig(Section):
    """Coordination (shape) law: Kp, Kv, or a natural frequency to compute them from."""

    kp: Gain | None = Field(None, description="Kp diagonal [N/m] (None: w^2 diag(M_E))")
    kv: Gain | None = Field(None, description="Kv diagonal [N s/m] (None: 2 zeta w diag(M_E))")
    natural_frequency_hz: Positive = Field(5.0, description="w / 2 pi for computed gains [Hz]")
    damping_ratio: NonNegative = Field(1.0, description="zeta for computed gains [-]")


class ObserverConfig(Section):
    """The human-torque observer on the master."""

    enabled: bool = Field(True, description="false: the controller is given the true torque")
    kf: Gain = Field(200.0, description="observer gain K_f [1/s]")
    kl: Gain = Field(10.0, description="observer gain K_l [1/s]")


class FaceConfig(Section):
    """One bounding plane of a wall: a point on it and its outward normal."""

    point: Annotated[list[Finite], Field(min_length=1, max_length=3)]
    normal: Annotated[list[Finite], Field(min_length=1, max_length=3)]

    @model_validator(mode="after")
    def _normal_fits(self) -> FaceConfig:
        if len(self.normal) != len(self.point):
            raise invalid(
                f"must have {len(self.point)} entries like the point", self.normal, "normal"
            )
        if not any(self.normal):
            raise invalid("must not be zero", self.normal, "normal")
        return self


class WallConfig(Section):
    """A convex solid region (eqs. 51-52)."""

    faces: Annotated[list[FaceConfig], Field(min_length=1)]
    stiffness: Gain = Field(description="Ks diagonal [N/m]")
    damping: Gain = Field(0.0, description="Kd diagonal [N s/m]")


class CircleConfig(Section):
    """The hand on a steady circle through its start point (instead of waypoints or a CSV)."""

    radius_m: Positive = Field(description="[m]")
    frequency_hz: Positive = Field(description="turns per second [Hz]")
    axes: Annotated[list[Annotated[int, Field(ge=0)]], entries(2, "a, b")] = Field(
        [0, 1], description="indices of the plane's two task coordinates"
    )
    ramp_s: NonNegative = Field(1.0, description="time to reach the steady rate [s]")


class OperatorConfig(Section):
    """The scripted hand: an impedance pulling the master along a timed path."""

    stiffness: Gain | None = Field(None, description="K_h [N/m] (None: w^2 diag(M_L))")
    damping: Gain | None = Field(None, description="D_h [N s/m] (None: 2 zeta w diag(M_L))")
    natural_frequency_hz: Positive = Field(0.5, description="[Hz], for computed gains")
    damping_ratio: NonNegative = Field(1.0, description="[-], for computed gains")
    rotational_stiffness: NonNegative | None = Field(None, description="[N m/rad] (pose)")
    rotational_damping: NonNegative | None = Field(None, description="[N m s/rad] (pose)")
    origin: Literal["start", "absolute"] = "start"
    interpolation: Literal["minjerk", "linear"] = "minjerk"
    waypoints: list[list[Any]] | None = Field(None, description="[[t_s, x...], [t_s, 'start']]")
    csv: str | None = Field(None, min_length=1, description="a CSV of t [s], x [m] columns")
    circle: CircleConfig | None = Field(None, description="a steady circle through the start")
    clutch: list[Annotated[list[NonNegative], entries(2, "press_s, release_s")]] = Field(
        [], description="[[press_s, release_s], ...]"
    )

    @field_validator("waypoints")
    @classmethod
    def _rows(cls, rows: list[list[Any]] | None) -> list[list[Any]] | None:
        return None if rows is None else [_waypoint(row, k) for k, row in enumerate(rows)]

    @field_validator("clutch")
    @classmethod
    def _intervals(cls, pairs: list[list[float]]) -> list[list[float]]:
        for k, (press, release) in enumerate(pairs):
            if release <= press:
                raise invalid("must release after it presses", [press, release], f"[{k}]")
        return pairs


def _waypoint(row: list[Any], k: int) -> list[Any]:
    def number(value: Any, where: str) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float) or value != value:
            raise invalid("must be a finite number", value, where)
        if abs(value) == float("inf"):
            raise invalid("must be a finite number", value, where)
        return float(value)

    if len(row) < 2:
        raise invalid("must be [t_s, x...] or [t_s, 'start']", row, f"[{k}]")
    t = number(row[0], f"[{k}][0]")
    if t < 0:
        raise invalid("must be >= 0 (a time [s])", t, f"[{k}][0]")
    if row[1:] == ["start"]:
        return [t, "start"]
    return [t] + [number(v, f"[{k}][{j + 1}]") for j, v in enumerate(row[1:])]


class PairConfigModel(Section):
    """A whole pair config (the TOML file's top level)."""

    name: str = Field("custom", description="the run's name: a plain file name")
    mode: Mode = Field("consistent", description="decomposition variant")
    duration_s: Annotated[float, Field(gt=0.0, le=MAX_DURATION_S, allow_inf_nan=False)] = 10.0
    settling_time_s: NonNegative | None = Field(
        None, description="start of the settled window [s] (None: duration / 4)"
    )
    control_rate_hz: Rate = Field(1000.0, description="[Hz]")
    physics_rate_hz: Rate = Field(1000.0, description="[Hz], a multiple of the control rate")
    integrator: IntegratorName = "rk4"
    plant: PlantName = Field("pinocchio", description="the arms' physics (docs/mujoco.md)")
    energy_limit_J: Positive = Field(1e3, description="kinetic energy that means runaway [J]")
    saturate_torques: bool = Field(True, description="clip torques to the URDF's efforts")
    singular_threshold: NonNegative = Field(1e-2, description="[m/rad] before damping")
    task: TaskConfig = TaskConfig()
    master: ArmConfig
    slave: ArmConfig
    mapping: MappingConfig = MappingConfig()
    shape: ShapeConfig = ShapeConfig()
    null_space: NullSpaceConfig = NullSpaceConfig()
    observer: ObserverConfig = ObserverConfig()
    walls: list[WallConfig] = []
    objects: list[ObjectConfig] = Field([], description="MuJoCo plant: slave's world")
    operator: OperatorConfig = OperatorConfig()
    link: LinkConfig | None = Field(None, description="two sites and a link (docs/delay.md)")

    @field_validator("name")
    @classmethod
    def _plain(cls, name: str) -> str:
        return plain_name(name)

    @model_validator(mode="after")
    def _consistent(self) -> PairConfigModel:
        ratio = self.physics_rate_hz / self.control_rate_hz
        if ratio < 1 or abs(ratio - round(ratio)) > 1e-9:
            raise invalid(
                f"must be a whole multiple of the control rate (control_rate_hz = "
                f"{self.control_rate_hz:g})",
                self.physics_rate_hz,
                "physics_rate_hz",
            )
        rate = None if self.link is None else self.link.rate_hz
        if rate is not None and rate > self.control_rate_hz * (1 + 1e-9):
            raise invalid(
                f"must be at most control_rate_hz = {self.control_rate_hz:g} (a site sends one "
                "packet per control tick at most); lower it, or leave it out to send every tick",
                rate,
                "link.rate_hz",
            )
        if self.duration_s * self.control_rate_hz > MAX_TICKS:
            raise invalid(
                f"times control_rate_hz must be at most {MAX_TICKS} ticks; shorten the run "
                "or lower the rate",
                self.duration_s,
                "duration_s",
            )
        if self.plant != "mujoco":
            need = 'needs plant = "mujoco" (the Pinocchio plant has no objects or payloads)'
            if self.objects:
                raise invalid(need, "[[objects]]", "objects")
            for arm in ("master", "slave"):
                if getattr(self, arm).payload_kg:
                    raise invalid(need, getattr(self, arm).payload_kg, f"{arm}.payload_kg")
        return self
