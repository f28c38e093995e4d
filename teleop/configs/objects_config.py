"""The ``[[objects]]`` tables of a pair config: rigid objects in the slave's world (MuJoCo plant).

Checked like every other section (strict types, no unknown keys, one-line errors); built into
MuJoCo geoms by :class:`~teleop.plants.objects.SceneObject` (``docs/mujoco.md``). This module
does not import MuJoCo, so loading a config stays cheap.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from teleop.configs.config_types import Angles3, Position3, Positive, Section, invalid

#: Size entries per kind [m]: box edge lengths, sphere radius, cylinder radius and length.
SIZES = {"box": 3, "sphere": 1, "cylinder": 2, "plane": 0}
WHAT = {
    "box": "edge lengths x, y, z",
    "sphere": "radius",
    "cylinder": "radius, length",
    "plane": "none: a plane is infinite",
}
Unit = Annotated[float, Field(ge=0.0, le=1.0, allow_inf_nan=False)]


class ObjectConfig(Section):
    """One object: shape, pose in the slave's base frame, friction, optional mass (loose)."""

    type: Literal["box", "sphere", "cylinder", "plane"]
    name: str | None = Field(None, min_length=1, description="geom name (default: type + index)")
    size: list[Positive] = Field([], description="box edges / sphere radius / cylinder r, l [m]")
    pos: Position3 = Field([0.0, 0.0, 0.0], description="centre in the slave's base frame [m]")
    rpy: Angles3 = Field([0.0, 0.0, 0.0], description="roll, pitch, yaw [rad]")
    friction: Positive | Annotated[list[Positive], Field(min_length=1, max_length=3)] = Field(
        1.0, description="sliding (or sliding, torsional, rolling) friction coefficients"
    )
    mass_kg: Positive | None = Field(None, description="[kg]: the object is loose (None: fixed)")
    rgba: Annotated[list[Unit], Field(min_length=4, max_length=4)] = [0.6, 0.6, 0.6, 1.0]

    @model_validator(mode="after")
    def _fits_its_type(self) -> ObjectConfig:
        if len(self.size) != SIZES[self.type]:
            need = f"must have {SIZES[self.type]} entries for a {self.type} ({WHAT[self.type]})"
            raise invalid(need, self.size, "size")
        if self.type == "plane" and self.mass_kg is not None:
            raise invalid("must be left out: a plane cannot be loose", self.mass_kg, "mass_kg")
        return self
