"""The printed headline: event lines exactly when the events happened, one format per error line.

Short runs that trigger each figure: the paper's run (nothing saturated or damped), the paper at
100 Hz (torques saturate from about 0.09 s on, docs/sampling.md), the paper's slave started
nearly stretched (every tick damped), ur5 -> kinova on a pose task (an orientation error).
The counts are checked against the log's own columns.
"""

from __future__ import annotations

import copy
import json
import re
from pathlib import Path

import numpy as np
import pytest

from teleop.cli.headline import figure_format, headline
from teleop.cli.main import main
from teleop.simulation.run_folder import load_run

RUNS = {
    "plain": ["paper", "--duration", "0.2"],
    "saturated": ["paper", "--mode", "consistent", "--control-rate", "100", "--duration", "0.3"],
    "damped": ["paper", "--duration", "0.2", "--set", "slave.q0=[-0.2,0.02,0.02]"],
    "pose": ["--master", "ur5", "--slave", "kinova", "--task", "pose", "--duration", "0.3"],
}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Each run of RUNS: (its folder read back, what ``teleop run`` printed)."""
    done = {}
    for name, args in RUNS.items():
        out = tmp_path_factory.mktemp(name) / "run"
        assert main(["run", *args, "--no-plots", "--out", str(out)]) == 0
        done[name] = load_run(out)
    return done


def _printed(run) -> list[str]:
    return headline(run.summary, run.path).splitlines()


def _line(lines: list[str], start: str) -> str | None:
    found = [line for line in lines if line.startswith(start)]
    assert len(found) <= 1
    return found[0] if found else None


def test_the_summary_counts_the_logged_ticks_and_the_events_among_them(runs):
    for run in runs.values():
        events = run.summary["events"]
        assert events["ticks"] == run.log.rows
        assert events["saturated_ticks"] == int(run.log.column("saturated").sum())
        assert events["damped_ticks"] == int(run.log.column("damped").sum())


def test_a_run_without_events_prints_no_event_line_and_no_orientation(runs):
    lines = _printed(runs["plain"])
    assert runs["plain"].summary["events"]["saturated_ticks"] == 0
    assert runs["plain"].summary["events"]["damped_ticks"] == 0
    for start in ("saturated", "damped", "orientation error"):
        assert _line(lines, start) is None
    assert len(lines) <= 10 and max(map(len, lines[:-1])) <= 90


def test_saturated_ticks_are_printed_as_n_of_m_ticks(runs):
    run = runs["saturated"]
    count = int(run.log.column("saturated").sum())
    assert 0 < count < run.log.rows == 31
    line = _line(_printed(run), "saturated")
    assert line == f"saturated: {count} of 31 ticks (a torque at its limit)"
    assert _line(_printed(run), "damped") is None


def test_damped_ticks_near_a_singularity_are_printed_as_n_of_m_ticks(runs):
    run = runs["damped"]
    assert run.log.column("damped").sum() == run.log.rows == 201
    line = _line(_printed(run), "damped (singular)")
    assert line == "damped (singular): 201 of 201 ticks (damped least squares)"
    assert _line(_printed(run), "saturated") is None


def _numbers(line: str) -> list[str]:
    """The max, after-settling and final figures of an error line, as printed."""
    found = re.fullmatch(r"[a-z ]+: max (\S+) (\w+), after settling (\S+) \2, final (\S+) \2", line)
    assert found, line
    return [found[1], found[3], found[4]]


def _decimals(text: str) -> tuple[bool, int]:
    """(scientific?, digits after the point) of a printed figure."""
    mantissa = text.split("e")[0]
    return "e" in text, len(mantissa.split(".")[1])


def test_a_pose_task_prints_its_orientation_error_from_the_log(runs):
    run = runs["pose"]
    rotation = np.linalg.norm(run.log.block("xE")[:, 3:], axis=1)  # the log's own rows [rad]
    line = _line(_printed(run), "orientation error")
    shown = [float(x) for x in _numbers(line) if x != "-"]
    assert shown[0] == pytest.approx(rotation.max(), rel=2e-3)
    assert shown[-1] == pytest.approx(rotation[-1], rel=2e-3)
    assert line.endswith(" rad")


def test_the_three_figures_of_an_error_line_share_one_format(runs):
    for run in runs.values():
        for start in ("coordination error", "orientation error"):
            line = _line(_printed(run), start)
            if line is None:
                continue
            shown = [x for x in _numbers(line) if x != "-"]
            assert len({_decimals(x) for x in shown}) == 1, line


def _summary_with(run, error_m: dict, **events) -> dict:
    summary = copy.deepcopy(run.summary)
    summary["coordination_error_m"] = error_m
    summary["events"] |= events
    return summary


def test_a_max_is_never_printed_smaller_than_the_error_after_settling(runs, rng):
    for _ in range(200):
        top = 10.0 ** rng.uniform(-8, -1)  # [m]
        settled, final = top * rng.uniform(0, 1, 2)
        error = {"max": top, "settled": settled, "final": final, "rms": top}
        line = _line(headline(_summary_with(runs["plain"], error), None).splitlines(), "coord")
        shown = [float(x) for x in _numbers(line)]
        assert shown[0] >= shown[1] and shown[0] >= shown[2], line
        assert all(x > 0 for x in shown), line  # no figure rounded to zero
    # the reader's case: 0.0214 mm and 0.0210 mm were printed as 0.02 and 0.021
    error = {"max": 2.14e-5, "settled": 2.10e-5, "final": 1.5e-5, "rms": 2e-5}
    line = _line(headline(_summary_with(runs["plain"], error), None).splitlines(), "coord")
    assert line == "coordination error: max 0.0214 mm, after settling 0.0210 mm, final 0.0150 mm"


def test_figure_format_gives_the_smallest_figure_three_digits_and_no_zero():
    assert format(106.539, figure_format([106.539, 0.227])) == "106.539"
    assert format(0.0214, figure_format([0.0214, 0.0210])) == "0.0214"
    assert figure_format([0.05, 2.5e-5]) == ".2e"
    assert figure_format([0.0, 0.0]) == ".3f"


def test_event_lines_follow_the_counts_and_an_old_summary_without_ticks_prints_n(runs):
    run = runs["plain"]
    error = run.summary["coordination_error_m"]
    lines = headline(_summary_with(run, error, saturated_ticks=7), None).splitlines()
    assert _line(lines, "saturated") == "saturated: 7 of 201 ticks (a torque at its limit)"
    old = _summary_with(run, error, damped_ticks=3)
    del old["events"]["ticks"]
    assert _line(headline(old, None).splitlines(), "damped") == (
        "damped (singular): 3 ticks (damped least squares)"
    )


def test_the_wall_line_gives_the_total_contact_time(runs):
    summary = copy.deepcopy(runs["plain"].summary)
    assert _line(headline(summary, None).splitlines(), "wall") == "wall: no contact"
    summary["wall_contact_s"], summary["max_wall_force_N"] = 7.941, 0.2043
    assert _line(headline(summary, None).splitlines(), "wall") == (
        "wall: in contact for 7.94 s in total, max force 0.204 N"
    )


def test_the_readme_quotes_the_headline_of_the_pinned_paper_run():
    """README's block equals the headline of ``teleop run paper``'s pinned summary.

    The first line (wall-clock time) and the last (the folder) are the machine's and the run's.
    """
    root = Path(__file__).resolve().parents[1]
    readme = (root / "README.md").read_text()
    block = readme.split("```text\nmode paper, 30 s simulated", 1)[1].split("```", 1)[0]
    quoted = block.strip().splitlines()[1:-1]
    pinned = json.loads((root / "tests" / "pinned" / "figures.json").read_text())
    printed = headline(pinned["runs"]["paper_paper"]["summary"], None).splitlines()[1:-1]
    assert quoted == printed


def test_a_joint_beyond_its_limits_and_a_divergence_are_printed_only_when_they_happened(runs):
    summary = copy.deepcopy(runs["plain"].summary)
    lines = headline(summary, None).splitlines()
    assert _line(lines, "joint limits") is None and "diverged" not in lines[0]
    summary["events"]["joint_limit_excess_rad"] = 0.0123
    summary["diverged"] = {"time_s": 0.15, "cause": "kinetic energy 1.01 J > 1 J"}
    lines = headline(summary, None).splitlines()
    assert _line(lines, "joint limits") == "joint limits exceeded by up to 0.0123 rad"
    assert lines[0].startswith("mode paper, 0.2 s simulated (diverged at 0.150 s) in ")
