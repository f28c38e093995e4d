"""Value types of the config model: finite numbers, gains, plain names, strict sections.

Every section of a pair config is a :class:`Section`: unknown keys are refused with the
list of valid ones, values are checked strictly (``"false"`` is not a boolean, ``"10"`` is
not a number), NaN and infinity are refused wherever a finite number is meant.
"""

from __future__ import annotations

import re
from typing import Annotated, Any

from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    Tag,
    model_validator,
)
from pydantic_core import PydanticCustomError

from teleop.errors import listing

#: Longest simulated run [s] (the log streams to disk at about 0.5 MB per simulated second).
MAX_DURATION_S = 3600.0
#: Highest control or physics rate [Hz].
MAX_RATE_HZ = 100_000.0
#: Most control ticks of one run (rows of ``log.csv``): duration_s x control_rate_hz.
MAX_TICKS = 4_000_000

#: Names in an error location that tag a union member, not a key (dropped from key paths).
UNION_TAGS = {"scalar", "vector", "number", "word"}

Finite = Annotated[float, Field(allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]
Positive = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
Rate = Annotated[float, Field(gt=0.0, le=MAX_RATE_HZ, allow_inf_nan=False)]


def entries(n: int, what: str):
    """An after-validator: a list of exactly ``n`` entries (``what`` names them)."""

    def check(values: list) -> list:
        if len(values) != n:
            raise invalid(f"must have {n} entries ({what})", values)
        return values

    return AfterValidator(check)


Position3 = Annotated[list[Finite], entries(3, "x, y, z")]
Angles3 = Annotated[list[Finite], entries(3, "roll, pitch, yaw")]


def _shape_of(value: Any) -> str:
    return "vector" if isinstance(value, list | tuple) else "scalar"


#: A non-negative gain: one number for every axis, or one per axis (length checked when
#: the robots are known).
Gain = Annotated[
    Annotated[NonNegative, Tag("scalar")]
    | Annotated[Annotated[list[NonNegative], Field(min_length=1)], Tag("vector")],
    Discriminator(_shape_of),
]

_PLAIN_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.+-]{0,99}")


def invalid(need: str, value: Any, sub: str = "") -> PydanticCustomError:
    """An error the message translator prints as ``KEY{sub} {need}, got {value}``."""
    return PydanticCustomError("teleop", "{need}", {"need": need, "value": value, "sub": sub})


def plain_name(value: str) -> str:
    """Check that a run name is a plain file name (it names a folder under ``runs/``)."""
    if not _PLAIN_NAME.fullmatch(value) or ".." in value:
        raise invalid(
            "must be a plain file name (letters, digits, '_', '-', '.', '+'; no '/', no '..', "
            "at most 100 characters)",
            value,
        )
    return value


class Section(BaseModel):
    """A table of a pair config: strict types, no unknown keys, immutable."""

    model_config = ConfigDict(strict=True, frozen=True, extra="forbid")

    @model_validator(mode="before")
    @classmethod
    def _known_keys(cls, data: Any) -> Any:
        if isinstance(data, dict):
            unknown = [k for k in data if k not in cls.model_fields]
            if unknown:
                raise PydanticCustomError(
                    "unknown_key",
                    "unknown key {key!r}; valid keys: {valid}",
                    {"key": unknown[0], "valid": listing(cls.model_fields)},
                )
        return data
