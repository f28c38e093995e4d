"""Running reductions of per-row series over the chunks of a log (the summary's figures)."""

from __future__ import annotations

import numpy as np


class Reduction:
    """Running max / sum / last of named per-row series over the chunks of a log.

    NaN values (a diverged run's last row, a merged run's rows where a site's log held one)
    count in none of the max and the sums: the max is that of the other values (NaN when
    there are none), not their chunk's loss; ``last`` is the last row's, NaN or not.
    """

    def __init__(self):
        self.max: dict[str, float] = {}
        self.sum: dict[str, float] = {}
        self.last: dict[str, float] = {}

    def add(self, name: str, values: np.ndarray, mask: np.ndarray | None = None) -> None:
        """Fold in a chunk's values (``mask``: the rows counted in the max)."""
        chosen = values if mask is None else values[mask]
        kept = chosen[~np.isnan(chosen)]
        if len(kept):
            before = self.max.get(name, -np.inf)
            self.max[name] = max(-np.inf if np.isnan(before) else before, float(kept.max()))
        elif len(chosen):
            self.max.setdefault(name, np.nan)
        self.sum[name] = self.sum.get(name, 0.0) + float(np.nansum(values))
        if len(values):
            self.last[name] = float(values[-1])
