"""``--resume``: a sweep folder is finished only by the sweep that started it.

Two checks, both before anything is written. :func:`check_same_spec` compares the folder's
``sweep.toml`` with the new spec as parsed (not as text: comments, spacing and key order do
not count, file paths are compared as absolute paths; the name and ``[plot]`` only label the
results and may change). :func:`check_points` then refuses a folder holding finished points
that are not points of the new spec (ids carry a digest of each point's config, so this also
catches a base file or a teleop version that changed the configs).
"""

from __future__ import annotations

from pathlib import Path

from teleop.errors import ConfigError, listing
from teleop.sweep.files import SWEEP_FILE
from teleop.sweep.plan import Point
from teleop.sweep.spec import SPEC_LIMIT, SweepSpec, resolved_base
from teleop.sweep.sweep_folder import POINTS_DIR
from teleop.user_files import read_toml

#: What makes two specs the same sweep (spec field -> how a message names it).
SAME = {
    "base": "base",
    "overrides": "the fixed keys",
    "axes": "[axes]",
    "samples": "samples",
    "seed": "seed",
}


def check_same_spec(out: Path, spec: SweepSpec) -> None:
    """Refuse to resume ``out`` with a spec other than the one in its ``sweep.toml``.

    Raises:
        ConfigError: one line naming the folder, what differs and the way out.
    """
    stored = out / SWEEP_FILE
    way_out = f"choose another --out, or finish it with its own spec: teleop sweep {stored} "
    way_out += f"--out {out} --resume"
    if not stored.is_file():
        raise ConfigError(
            f"--out {str(out)!r} holds no {SWEEP_FILE}, so it cannot be checked to be this "
            "sweep; choose another --out"
        )
    try:
        raw = read_toml(stored, repr(str(stored)), SPEC_LIMIT)
        earlier = SweepSpec.from_dict(raw, str(stored))
    except ConfigError as err:
        raise ConfigError(
            f"--out {str(out)!r}: its {SWEEP_FILE} is not a sweep spec ({err}); "
            "choose another --out"
        ) from None
    differ = [name for field, name in SAME.items() if _field(earlier, field) != _field(spec, field)]
    if differ:
        raise ConfigError(
            f"--out {str(out)!r} holds another sweep: its {SWEEP_FILE} differs from "
            f"{spec.source!r} in {listing(differ)}; {way_out}"
        )


def check_points(out: Path, points: list[Point], source: str) -> None:
    """Refuse to resume ``out`` if it holds finished points that are not among ``points``.

    Raises:
        ConfigError: one line naming the folder, the foreign points and the way out.
    """
    folder = out / POINTS_DIR
    found = {p.name for p in folder.iterdir()} if folder.is_dir() else set()
    foreign = sorted(n for n in found - {p.id for p in points} if not n.startswith("."))
    if foreign:
        raise ConfigError(
            f"--out {str(out)!r} holds {len(foreign)} finished point(s) that are not points of "
            f"{source!r} ({listing(foreign, 3)}: made from other configs, e.g. a changed base "
            "file or teleop version); choose another --out"
        )


def _field(spec: SweepSpec, field: str):
    value = getattr(spec, field)
    return resolved_base(value) if field == "base" else value
