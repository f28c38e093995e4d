"""Helpers of the link tests: the 3 -> 7 pair, a run's summary figures, two runs' compared."""

from __future__ import annotations

from collections.abc import Iterator

OMNI_PANDA = {
    "name": "omni3_panda",
    "task": {"axes": "xyz"},
    "master": {"urdf": "phantom_omni_3dof"},
    "slave": {"urdf": "panda"},
    "duration_s": 2.0,
}
"""The 3 -> 7 pair of the link tests: phantom_omni_3dof -> panda (xyz), 2 s."""


def summary_figures(summary: dict, prefix: str = "") -> Iterator[tuple[str, float]]:
    """(dotted key, value) of every float leaf of a summary, wall-clock figures left out."""
    for key, value in summary.items():
        if isinstance(value, dict):
            yield from summary_figures(value, prefix + key + ".")
        elif isinstance(value, float) and "wall_clock" not in key and "real_time" not in key:
            yield prefix + key, value


def assert_same_figures(got: dict, expected: dict, rel: float = 1e-12) -> None:
    """Every figure of ``expected`` in ``got`` to ``rel``, relative to its size.

    Energy figures (residuals, gaps: differences of works) are measured against the run's
    total work.
    """
    work = expected["energy.total_abs_work_J"]
    for key, value in expected.items():
        scale = max(abs(value), work if key.startswith("energy.") else 0.0, 1e-300)
        assert abs(got[key] - value) <= rel * scale, (key, got[key], value)
