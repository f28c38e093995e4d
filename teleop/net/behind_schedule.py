"""The rule that says a site's loop fell behind real time, and the warning that says so.

``teleop site`` applies it to its own loop, ``teleop merge`` to each site's loop in the
merged summary (``summary["net"][site]["loop"]``): the figures are those of
:meth:`teleop.net.pacing.RateLimiter.stats` (docs/network.md, section 3: the loop and its
late ticks).
"""

from __future__ import annotations

#: Share of the ticks that may be late (catching up) or miss their deadline before a warning.
LATE_SHARE = 0.05


def fell_behind(loop: dict) -> bool:
    """Whether more than :data:`LATE_SHARE` of the ticks were late or missed their deadline.

    Args:
        loop: The loop's figures: ``ticks``, ``deadline_misses`` and ``late_ticks`` (site
            folders written before late ticks were counted hold none: 0).
    """
    late = loop.get("late_ticks", 0)
    return max(late, loop["deadline_misses"]) > LATE_SHARE * loop["ticks"]


def behind_warning(loop: dict) -> str | None:
    """The warning's text for a loop that fell behind (None: it kept up), naming --realtime."""
    if not fell_behind(loop):
        return None
    late, ticks, misses = loop.get("late_ticks", 0), loop["ticks"], loop["deadline_misses"]
    return (
        f"the loop fell behind real time: {late} of {ticks} ticks late (catching up), "
        f"{misses} deadline misses; run with --realtime PRIORITY (SCHED_RR: root or "
        "CAP_SYS_NICE; docs/network.md)"
    )
