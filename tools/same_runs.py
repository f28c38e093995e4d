"""Do two commits give the same runs? Run every shipped config and the tests' pairs at both.

Usage (from the repository root, with teleop's dependencies installed):

    python tools/same_runs.py BEFORE [AFTER] [--quick] [--only NAME ...] [--keep DIR]

BEFORE and AFTER are git commits (AFTER defaults to the working tree). Each is checked out
into a temporary worktree (the working tree is used as it is) and every run below is made
with ``python -m teleop run ... --no-plots`` on that code (``PYTHONPATH``), two at a time.
Then each pair of ``log.csv`` files is compared column by column, by name: ``identical``
(every shared column equal bit for bit, the same rows), or the largest absolute and
relative difference of each column that differs, and the columns only one side has. The
two-process loopback run (``teleop site`` master and slave over UDP on 127.0.0.1, then
``teleop merge``) is compared with the simulated run of the same config: the largest
coordination-error difference [m], as ``tests/test_net_sites.py`` bounds it. Exit status 0
when every run is identical (or within --tolerance), 1 otherwise.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DELAYED = ["paper_delayed", "--duration", "10"]
PAIR = ["--duration", "6", "--set", 'name="pair"']

#: Run name -> the arguments of ``teleop run`` (after ``run``).
RUNS: dict[str, list[str]] = {
    "paper": ["paper"],
    "paper_consistent": ["paper", "--mode", "consistent", "--duration", "10"],
    "paper_semi_implicit": ["paper", "--integrator", "semi_implicit", "--duration", "10"],
    "paper_true_torque": ["paper", "--true-human-torque", "--duration", "5"],
    "paper_null_tank": ["paper", "--duration", "10", "--set", 'null_space.passivity="tank"'],
    "paper_circle": ["paper_circle", "--duration", "10"],
    "delayed_none": [*DELAYED, "--passivity", "none"],
    "delayed_tdpa": [*DELAYED, "--passivity", "tdpa"],
    "delayed_tank": [*DELAYED, "--passivity", "tank"],
    "delayed_master_none": [*DELAYED, "--passivity", "none", "--set",
                            'link.controller_site="master"'],
    "delayed_master_tdpa": [*DELAYED, "--passivity", "tdpa", "--set",
                            'link.controller_site="master"'],
    "delayed_master_tank": [*DELAYED, "--passivity", "tank", "--set",
                            'link.controller_site="master"'],
    "delayed_site_rates": [*DELAYED, "--passivity", "tdpa", "--set",
                           "link.master_control_rate_hz=500", "--set",
                           "link.slave_control_rate_hz=250"],
    "delayed_packet_rate": [*DELAYED, "--passivity", "tank", "--set", "link.rate_hz=250"],
    "delayed_bursts": [*DELAYED, "--passivity", "tdpa", "--loss", "0.02", "--set",
                       "link.burst_loss={enter=0.01, leave=0.2}"],
    "delayed_jitter_tank": [*DELAYED, "--passivity", "tank", "--jitter-ms", "5", "--loss",
                            "0.05"],
    "delayed_jitter_normal": [*DELAYED, "--passivity", "tdpa", "--jitter-ms", "4", "--set",
                              'link.jitter="normal"'],
    "ideal_link": ["paper", "--duration", "5", "--delay-ms", "0"],
    "mujoco_paper": ["paper", "--plant", "mujoco", "--duration", "3"],
    "panda_box": ["panda_box", "--duration", "3"],
    "omni3_panda_xyz": ["--master", "phantom_omni_3dof", "--slave", "panda", *PAIR],
    "omni3_ur5_xyz": ["--master", "phantom_omni_3dof", "--slave", "ur5", *PAIR],
    "omni3_kinova_xyz": ["--master", "phantom_omni_3dof", "--slave", "kinova", "--slave-frame",
                         "j2s6s200_end_effector", *PAIR],
    "ur5_panda_pose": ["--master", "ur5", "--slave", "panda", "--task", "pose", *PAIR],
    "omni3_omni3_paper": ["--master", "phantom_omni_3dof", "--slave", "phantom_omni_3dof",
                          "--mode", "paper", "--duration", "3"],
    "omni3_omni3_consistent": ["--master", "phantom_omni_3dof", "--slave",
                               "phantom_omni_3dof", "--mode", "consistent", "--duration", "3"],
    "omni3_panda_delayed": ["--master", "phantom_omni_3dof", "--slave", "panda", "--duration",
                            "4", "--delay-ms", "50", "--jitter-ms", "10", "--loss", "0.05",
                            "--passivity", "tank"],
}  # fmt: skip
QUICK = {"paper": ["paper", "--duration", "10"]}


def main(argv: list[str] | None = None) -> int:
    """Compare the runs of two commits; print one line per run."""
    args = _parser().parse_args(argv)
    runs = {name: QUICK.get(name, cmd) if args.quick else cmd for name, cmd in RUNS.items()}
    if args.only:
        unknown = sorted(set(args.only) - set(runs) - {"sites"})
        if unknown:
            sys.exit(f"same_runs: no run {unknown}; runs: {', '.join(runs)}, sites")
        runs = {n: c for n, c in runs.items() if n in args.only}
    keep = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="same-runs-"))
    trees = [_tree(ref, keep / f"tree{i}") for i, ref in enumerate((args.before, args.after))]
    sides = list(zip("ab", trees, strict=True))
    jobs = [
        (name, cmd, tree, keep / side / name) for name, cmd in runs.items() for side, tree in sides
    ]
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        errors = dict(zip([(j[0], j[3].parent.name) for j in jobs], pool.map(_run, jobs),
                          strict=True))  # fmt: skip
    same = True
    for name in runs:
        failed = [f"{side}: {errors[(name, side)]}" for side in "ab" if errors[(name, side)]]
        ok, line = (
            (False, "; ".join(failed))
            if failed
            else _compare(keep / "a" / name, keep / "b" / name, args.tolerance)
        )
        same &= ok
        print(f"{name:26s} {line}", flush=True)
    if not args.only or "sites" in args.only:
        for side, tree in zip("ab", trees, strict=True):
            line = _sites(tree, keep / f"{side}-sites")
            print(f"{'sites (' + side + ')':26s} {line}", flush=True)
    print(f"logs kept in {keep}" if args.keep else "")
    return 0 if same else 1


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("before", help="the commit before the change")
    p.add_argument("after", nargs="?", default=None, help="the commit after (default: worktree)")
    p.add_argument("--quick", action="store_true", help="the paper run for 10 s, not 30 s")
    p.add_argument("--only", nargs="+", help="only these runs (names as printed; 'sites')")
    p.add_argument("--keep", help="keep the trees and the run folders here")
    p.add_argument("--jobs", type=int, default=2, help="runs at a time (default 2)")
    p.add_argument(
        "--tolerance",
        type=float,
        default=0.0,
        help="accept a relative difference up to this (0: bit for bit)",
    )
    return p


def _tree(ref: str | None, where: Path) -> Path:
    """The source tree of ``ref``: a detached worktree, or this working tree for None."""
    if ref is None:
        return ROOT
    if not where.exists():
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "-q", "--detach", str(where),
                        ref], check=True)  # fmt: skip
    return where


def _env(tree: Path) -> dict[str, str]:
    return os.environ | {"PYTHONPATH": str(tree), "PYTHONHASHSEED": "0"}


def _run(job) -> str | None:
    """Make one run; None when it wrote its log, else its last error line."""
    name, cmd, tree, out = job
    out.parent.mkdir(parents=True, exist_ok=True)
    argv = [sys.executable, "-m", "teleop", "run", *cmd, "--no-plots", "--force", "--out",
            str(out)]  # fmt: skip
    done = subprocess.run(argv, cwd=tree, env=_env(tree), capture_output=True, text=True)
    if (out / "log.csv").is_file():
        return None
    return (done.stderr.strip().splitlines() or [f"exit {done.returncode}"])[-1]


def _read(path: Path) -> tuple[list[str], np.ndarray]:
    with open(path, newline="") as f:
        header = next(csv.reader(f))
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return header, data


def _compare(a: Path, b: Path, tolerance: float) -> tuple[bool, str]:
    """(within ``tolerance``, ``identical`` or the columns that differ and by how much)."""
    (ha, da), (hb, db) = _read(a / "log.csv"), _read(b / "log.csv")
    notes = []
    if len(da) != len(db):
        notes.append(f"rows {len(da)} vs {len(db)}")
    n = min(len(da), len(db))
    only_a, only_b = sorted(set(ha) - set(hb)), sorted(set(hb) - set(ha))
    if only_a or only_b:
        notes.append(f"columns only before {only_a}, only after {only_b}")
    worst = []
    for column in (c for c in ha if c in hb):
        x, y = da[:n, ha.index(column)], db[:n, hb.index(column)]
        same = (x == y) | (np.isnan(x) & np.isnan(y))
        if not same.all():
            diff = np.abs(x - y)[~same]
            scale = np.maximum(np.abs(x), np.abs(y))[~same]
            rel = float(np.max(diff / np.where(scale > 0, scale, 1.0)))
            worst.append((rel, column, float(np.max(diff))))
    if worst:
        worst.sort(reverse=True)
        shown = ", ".join(f"{c} {d:.3g} (rel {r:.2g})" for r, c, d in worst[:4])
        notes.append(f"{len(worst)} columns differ, largest: {shown}")
    if not notes:
        return True, "identical"
    ok = len(da) == len(db) and not (only_a or only_b) and all(r <= tolerance for r, *_ in worst)
    return ok, ("within tolerance: " if ok else "") + "; ".join(notes)


def _sites(tree: Path, out: Path, seconds: float = 5.0) -> str:
    """The two-site loopback run of paper against ``teleop run``: coordination errors [m].

    A slave site (``--listen 0``: it prints its port) and a master site on 127.0.0.1, each
    bounded by a timeout and killed by its PID on the way out; then ``teleop merge``.
    """
    out.mkdir(parents=True, exist_ok=True)
    common = [
        "paper",
        "--duration",
        str(seconds),
        "--host",
        "127.0.0.1",
        "--force",
        "--connect-timeout",
        "90",
        "--watchdog-ms",
        "500",
        "--set",
        "settling_time_s=4",
    ]
    site = [sys.executable, "-m", "teleop", "site"]
    slave = subprocess.Popen([*site, "slave", *common, "--listen", "0", "--out",
                              str(out / "slave")], cwd=tree, env=_env(tree), text=True,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE)  # fmt: skip
    master = None
    try:
        port = _port(slave)
        master = subprocess.Popen([*site, "master", *common, "--peer", f"127.0.0.1:{port}",
                                   "--out", str(out / "master")], cwd=tree, env=_env(tree),
                                  stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)  # fmt: skip
        if master.wait(timeout=seconds + 150) or slave.wait(timeout=60):
            return f"a site failed: {master.stderr.read().strip()[-200:]}"
    finally:
        for p in (master, slave):
            if p is not None and p.poll() is None:
                p.kill()
    merge = [sys.executable, "-m", "teleop", "merge", str(out / "master"), str(out / "slave"),
             "--out", str(out / "merged"), "--force"]  # fmt: skip
    subprocess.run(merge, cwd=tree, env=_env(tree), capture_output=True, check=True)
    reference = out / "run"
    error = _run(("run", [*common[:3], "--set", "settling_time_s=4"], tree, reference))
    if error:
        return f"the simulated run failed: {error}"
    got, want = (json.loads((f / "summary.json").read_text())["coordination_error_m"]
                 for f in (out / "merged", reference))  # fmt: skip
    return ", ".join(f"{k} {got[k]:.6g} vs {want[k]:.6g} m (|d| {abs(got[k] - want[k]):.2g})"
                     for k in ("settled", "final"))  # fmt: skip


def _port(slave: subprocess.Popen, timeout_s: float = 120.0) -> int:
    """The port the slave site prints ("UDP port N, waiting for the peer")."""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        line = slave.stdout.readline()
        match = re.search(r"UDP port (\d+)", line)
        if match:
            return int(match.group(1))
        if not line and slave.poll() is not None:
            break
    raise RuntimeError("the slave site printed no port")


if __name__ == "__main__":
    sys.exit(main())
