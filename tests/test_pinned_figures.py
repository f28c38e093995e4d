"""Behaviour pinned: the summary figures of the shipped runs equal those of the reference code.

``tests/pinned/figures.json`` holds the summaries of the runs listed in ``tests/pinned/runs.py``
(`teleop run paper` in both modes, the spatial pairs, the square pair in both modes), computed
by ``tests/pinned/make_pinned.py`` from the reference commit named in the file. Every numeric
leaf must agree to 1e-9 relative (1e-12 absolute for values near zero), every other leaf
exactly; a failure names the run and the key path. Regenerate the file only for an intended
change of the figures.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from pinned.runs import RUNS

PINNED = json.loads((Path(__file__).parent / "pinned" / "figures.json").read_text())
RTOL = 1e-9
ATOL = 1e-12
NOT_COMPARED = ("wall_clock_s", "real_time_factor")
"""Summary keys that measure the machine, not the model: wall-clock time and real-time factor."""


def flatten(tree, prefix: str = "") -> dict[str, object]:
    """Leaves of a nested dict by key path, e.g. ``"energy.W_env_J"``."""
    if not isinstance(tree, dict):
        return {prefix: tree}
    flat: dict[str, object] = {}
    for key, value in tree.items():
        flat.update(flatten(value, f"{prefix}.{key}" if prefix else key))
    return flat


def _is_number(value) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def differences(pinned: dict, now: dict) -> list[str]:
    """Key paths where ``now`` leaves the pinned figures, with both values."""
    flat_now = flatten(now)
    found = []
    for path, want in flatten(pinned).items():
        if path.split(".")[-1] in NOT_COMPARED:
            continue
        if path not in flat_now:
            found.append(f"{path}: pinned {want!r}, now missing")
            continue
        got = flat_now[path]
        if _is_number(want) and _is_number(got):
            if not math.isclose(got, want, rel_tol=RTOL, abs_tol=ATOL):
                rel = abs(got - want) / max(abs(want), ATOL)
                found.append(f"{path}: pinned {want!r}, now {got!r} (relative {rel:.1e})")
        elif got != want:
            found.append(f"{path}: pinned {want!r}, now {got!r}")
    return found


@pytest.mark.parametrize("name", list(PINNED["runs"]))
def test_summary_figures_equal_the_pinned_ones(name, pinned_runs):
    pinned = PINNED["runs"][name]
    assert RUNS[name] == pinned["spec"], f"{name}: tests/pinned/runs.py changed the run's config"
    _, _, summary = pinned_runs.get(name)
    found = differences(pinned["summary"], summary)
    assert not found, f"run {name!r} differs from tests/pinned/figures.json:\n" + "\n".join(found)


def test_every_listed_run_is_pinned():
    assert set(RUNS) == set(PINNED["runs"])


def test_a_change_beyond_the_tolerance_is_reported_with_its_key_path():
    pinned = PINNED["runs"]["paper_paper"]["summary"]
    now = json.loads(json.dumps(pinned))
    now["energy"]["W_env_J"] *= 1 + 10 * RTOL
    now["wall_clock_s"] = 0.0  # not compared
    now["events"]["saturated_ticks"] += 0  # unchanged
    assert differences(pinned, now) == [
        f"energy.W_env_J: pinned {pinned['energy']['W_env_J']!r}, "
        f"now {now['energy']['W_env_J']!r} (relative 1.0e-08)"
    ]
    now["energy"]["W_env_J"] = pinned["energy"]["W_env_J"] * (1 + 0.1 * RTOL)
    del now["events"]["damped_ticks"]
    now["mode"] = "consistent"
    assert sorted(differences(pinned, now)) == [
        "events.damped_ticks: pinned 0, now missing",
        "mode: pinned 'paper', now 'consistent'",
    ]
