"""Running a sweep's points on Dask distributed: a LocalCluster, or a cluster's scheduler.

Layout of a sweep folder ``DIR``::

    DIR/sweep.toml          the spec, repeated (every file path in it absolute)
    DIR/points/<id>/        one run folder per point (see :mod:`teleop.sweep.point_run`)
    DIR/results.parquet     one row per point (see :mod:`teleop.sweep.results`)
    DIR/results.csv
    DIR/plots/              the maps (see :mod:`teleop.sweep.maps`)

Each point is one Dask task (one process per worker, one thread each: the kernels hold the
GIL only between ticks, but a point is a serial loop). The workers load the compiled kernels
from numba's on-disk cache (``teleop/jit/__pycache__``, or ``NUMBA_CACHE_DIR`` when set, which
a LocalCluster's worker processes inherit): :func:`warm_up` compiles anything missing once, in
this process, before the workers start (a point that raises there is left to fail on its
worker). A point that raises, diverges or loses its worker is a row of the table, never the end
of the sweep. ``DIR`` is checked before anything runs
(:func:`~teleop.sweep.sweep_folder.check_out`); a table that cannot be written is a
:class:`~teleop.errors.WriteError` (the finished points stay in ``DIR/points``; ``--resume``
rebuilds the table). A point folder that holds no result that reads back (empty, a link, a
damaged summary) is not finished: ``--resume`` runs it again. A LocalCluster's workers ignore
SIGINT (:mod:`teleop.sweep.worker_signals`): a Ctrl-C stops this process alone.
"""

from __future__ import annotations

import logging
import shutil
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import tomli_w

from teleop.cli.stop_request import stop_if_requested
from teleop.errors import ConfigError, WriteError
from teleop.simulation.scenario import Scenario
from teleop.sweep.files import SWEEP_FILE
from teleop.sweep.plan import Point
from teleop.sweep.point_run import run_point
from teleop.sweep.progress import SweepProgress
from teleop.sweep.results import axis_cells, point_result, point_row, write_table
from teleop.sweep.spec import SweepSpec
from teleop.sweep.sweep_folder import POINTS_DIR, clear_unfinished


@dataclass(frozen=True)
class SweepReport:
    """What a sweep did.

    Attributes:
        ran: Points run now.
        skipped: Points already finished in ``DIR`` (``--resume``).
        failed: Points (of all) that raised or lost their worker.
        diverged: Points (of all) the simulator stopped.
        wall_clock_s: Time the points took, from submission to the last result [s].
        rows: The results table's rows.
    """

    ran: int
    skipped: int
    failed: int
    diverged: int
    wall_clock_s: float
    rows: list[dict]


@contextmanager
def dask_client(workers: int, scheduler: str | None, timeout_s: float = 10.0) -> Iterator:
    """A ``distributed.Client`` on ``scheduler``, or on a LocalCluster of ``workers`` processes."""
    from distributed import Client, LocalCluster

    from teleop.sweep.worker_signals import IgnoreSigint

    if scheduler is not None:
        try:
            client = Client(scheduler, timeout=timeout_s)
        except (OSError, TimeoutError) as err:
            raise ConfigError(
                f"cannot reach the Dask scheduler at {scheduler!r} within {timeout_s:g} s "
                f"({err}); start one with 'dask scheduler' or leave out --scheduler"
            ) from None
        with client:
            yield client
        return
    cluster = LocalCluster(
        n_workers=workers,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        # CRITICAL: a stopped sweep made the scheduler and the workers log the keys it cancelled
        # and the heartbeats that failed (ERROR, with tracebacks); a point's failure is
        # recorded in the table with its cause, not read from these logs
        silence_logs=logging.CRITICAL,
        plugins=(IgnoreSigint(),),  # a worker argument: also on a worker the nanny restarts
    )
    with cluster, Client(cluster) as client:
        yield client


def warm_up(point: Point) -> str | None:
    """Run two control ticks of ``point`` here, so the kernels it needs are in numba's cache.

    A point that raises does not stop the sweep: it fails again on its worker, where it is
    recorded with its cause.

    Returns:
        None when the ticks ran, else the exception as ``"Type: message"``.
    """
    config = point.config
    ticks = config.with_overrides(duration_s=2.0 / float(config["control_rate_hz"]))
    try:
        Scenario.from_config(ticks).run()
    except Exception as err:  # noqa: BLE001 - a point that raises is a result of the sweep
        return f"{type(err).__name__}: {err}"
    return None


def warm_up_any(points: list[Point], tries: int = 3) -> list[Point]:
    """Warm up on one point of each kind of run in the sweep; return those that ran.

    A kind is what picks the compiled kernels (:func:`_kind`: the plant, the integrator, the
    mode, the link's passivity layer and controller site), so that no worker compiles a
    kernel the others need too. Of each kind the first of its first ``tries`` points that runs
    is taken (none if all of them raised).
    """
    kinds: dict[tuple, list[Point]] = {}
    for p in points:
        kinds.setdefault(_kind(p), []).append(p)
    runs = (next((p for p in same[:tries] if warm_up(p) is None), None) for same in kinds.values())
    return [p for p in runs if p is not None]


def _kind(point: Point) -> tuple:
    """The config keys that pick a run's compiled kernels."""
    c = point.config.data
    link = c.get("link") or {}
    return (c.get("plant"), c.get("integrator"), c.get("mode"), bool(link),
            link.get("passivity"), link.get("controller_site"))  # fmt: skip


def run_sweep(
    spec: SweepSpec, points: list[Point], out: Path, client, *, logs: bool, progress: bool = True
) -> SweepReport:
    """Run the points not finished in ``out`` on ``client``; write the table at the end.

    A KeyboardInterrupt cancels what is left, writes the table of the finished points and
    propagates.

    Raises:
        WriteError: the folder or the table could not be written (the finished points are
            kept in ``DIR/points``; ``--resume`` rebuilds the table).
    """
    folder = out / POINTS_DIR
    _prepare(spec, out, folder)
    for stale in folder.glob(".*"):  # staging folders of a sweep that was stopped
        shutil.rmtree(stale, ignore_errors=True)
    todo = [p for p in points if point_result(folder / p.id) is None]
    clear_unfinished(folder, todo)
    bar = SweepProgress(len(todo), f"sweep {spec.name}", enabled=progress)
    start, lost = time.perf_counter(), {}
    try:
        lost = _submit_all(client, todo, folder, logs, bar)
    finally:
        bar.close()
        cells = axis_cells(points)
        rows = [point_row(p, cells[p.id], folder / p.id, lost.get(p.id)) for p in points]
        rows = [r for r in rows if r is not None]
        if rows:
            _write_results(rows, spec, out)
    return SweepReport(
        ran=len(todo),
        skipped=len(points) - len(todo),
        failed=sum(r["status"] == "failed" for r in rows),
        diverged=sum(r["status"] == "diverged" for r in rows),
        wall_clock_s=time.perf_counter() - start,
        rows=rows,
    )


def _submit_all(client, todo: list[Point], folder: Path, logs: bool, bar) -> dict[str, str]:
    """Submit every point, count them as they finish; the causes of points whose task failed."""
    from distributed import as_completed

    futures = {
        client.submit(
            run_point, p.config.data, p.config.source, str(folder / p.id), logs, pure=False
        ): p.id
        for p in todo
    }
    lost: dict[str, str] = {}
    try:
        for future in _as_completed_polled(as_completed(futures)):
            if future.status == "finished":
                outcome = future.result()
                bar.update(outcome.failed is not None, outcome.diverged is not None)
            else:
                err = future.exception()
                lost[futures[future]] = f"{type(err).__name__}: {err}"
                bar.update(True)
    except BaseException:
        client.cancel(list(futures))
        raise
    return lost


def _as_completed_polled(completed, poll_s: float = 0.05) -> Iterator:
    """The futures of ``completed`` (a ``distributed.as_completed``) as they finish.

    Wakes every ``poll_s`` [s] to ask :func:`stop_if_requested`: a stop signal that came
    while a module was imported (the Dask client's start-up) is only noted, and stops the
    sweep here.
    """
    while not completed.is_empty():
        stop_if_requested()
        batch = completed.next_batch(block=False)
        if not batch:
            time.sleep(poll_s)
        yield from batch
    stop_if_requested()


def _prepare(spec: SweepSpec, out: Path, folder: Path) -> None:
    """Make ``DIR`` and ``DIR/points`` and write ``DIR/sweep.toml`` (before any point runs)."""
    try:
        out.mkdir(parents=True, exist_ok=True)
        _write_spec(spec, out / SWEEP_FILE)
        folder.mkdir(exist_ok=True)
    except OSError as err:
        raise WriteError(
            f"cannot write the sweep into {str(out)!r}: {err.strerror or err}; no point ran; "
            "choose another --out"
        ) from None


def _write_results(rows: list[dict], spec: SweepSpec, out: Path) -> None:
    """Write the table; on a failure say where the finished points are and how to rebuild it."""
    try:
        write_table(rows, out)
    except OSError as err:
        raise WriteError(
            f"cannot write the results table into {str(out)!r}: {err.strerror or err}; the "
            f"finished points are kept in {str(out / POINTS_DIR)!r} and 'teleop sweep "
            f"{spec.source} --out {out} --resume' rebuilds the table"
        ) from None


def _write_spec(spec: SweepSpec, path: Path) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        tmp.write_text(tomli_w.dumps(spec.table()))
        tmp.replace(path)
    finally:
        tmp.unlink(missing_ok=True)
