"""A sweep's figures: a stability map per method and curves of a metric against one axis.

The axes come from the spec's ``[plot]`` table or by default: ``by`` (the method) is the first
axis whose values are strings (``link.passivity``), ``x`` and ``y`` the first two other axes,
``metric`` the RMS coordination error. On a grid, a cell shows the worst status over any further
axes (failed > diverged > unstable > stable) and the contours the largest metric over them, of
the points that ran to the end; random points are drawn where they fell. Plain ``Figure``
objects, no pyplot (as :mod:`teleop.viz.plots`).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from teleop.errors import ConfigError, listing
from teleop.sweep.files import SWEEP_FILE
from teleop.sweep.results import NUMBERS, PARQUET_FILE, STATUSES, read_table
from teleop.sweep.spec import SPEC_LIMIT, SweepSpec
from teleop.user_files import read_toml

COLOURS = ("#2ca02c", "#ff7f0e", "#d62728", "#7f7f7f")  # stable, unstable, diverged, failed
DEFAULT_METRIC = "coordination_error_rms_m"


def write_maps(out: Path) -> list[Path]:
    """Draw ``plots/stability_map.png`` (with two axes besides the method) and ``curves.png``."""
    spec, rows = _read(out)
    by, x, y, metric = _choice(spec, rows)
    groups = _groups(rows, by)
    folder = out / "plots"
    folder.mkdir(exist_ok=True)
    paths = []
    if y is not None:
        fig = _panels(len(groups))
        for ax, (name, group) in zip(fig.axes, groups.items(), strict=True):
            _map(ax, group, x, y, metric, spec)
            ax.set_title(f"{by} = {name}" if by else spec.name, fontsize=9)
        handles = [Patch(color=c, label=s) for s, c in zip(STATUSES, COLOURS, strict=True)]
        fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=8)
        fig.suptitle(f"{spec.name}: status; contours: {metric} of the stable points", fontsize=9)
        paths.append(_save(fig, folder / "stability_map.png"))
    fig = _panels(len(groups))
    for ax, group in zip(fig.axes, groups.values(), strict=True):
        _curves(ax, group, x, y, metric)
    for ax, name in zip(fig.axes, groups, strict=True):
        ax.set_title(f"{by} = {name}" if by else spec.name, fontsize=9)
    fig.suptitle(f"{spec.name}: {metric} against {x}", fontsize=9)
    paths.append(_save(fig, folder / "curves.png"))
    return paths


def check_plot(spec: SweepSpec) -> None:
    """The spec's ``[plot]`` names its axes (``x``, ``y``, ``by``) and a figure (``metric``).

    Checked before anything runs; nothing is written.

    Raises:
        ConfigError: one line naming the spec, the key, the value and the valid names.
    """
    for key, value in spec.plot.items():
        valid = NUMBERS if key == "metric" else spec.keys
        if value not in valid:
            what = "a figure of the results" if key == "metric" else "an axis of the sweep"
            raise ConfigError(
                f"sweep spec {spec.source!r}: [plot] {key} = {value!r} is not {what}; "
                f"give one of {listing(valid)}"
            )


def _read(out: Path) -> tuple[SweepSpec, list[dict]]:
    missing = [n for n in (SWEEP_FILE, PARQUET_FILE) if not (out / n).is_file()]
    if missing:
        raise ConfigError(
            f"{str(out)!r} is not a finished sweep: it holds no {' and no '.join(missing)}; "
            "give a folder written by 'teleop sweep' (or run it with --resume)"
        )
    path = out / SWEEP_FILE
    spec = SweepSpec.from_dict(read_toml(path, repr(str(path)), SPEC_LIMIT), str(path))
    return spec, read_table(out, spec.keys)


def _choice(spec: SweepSpec, rows: list[dict]) -> tuple[str | None, str, str | None, str]:
    keys = list(spec.keys)
    textual = [k for k in keys if all(isinstance(r[k], str) for r in rows)]
    by = spec.plot.get("by", textual[0] if textual else None)
    rest = [k for k in keys if k != by]
    x = spec.plot.get("x", rest[0] if rest else by)
    y = spec.plot.get("y", next((k for k in rest if k != x), None))
    metric = spec.plot.get("metric", DEFAULT_METRIC)
    for name in (by, x, y, metric):
        if name is not None and name not in rows[0]:
            raise ConfigError(
                f"[plot] of {spec.source!r} names {name!r}, which is no column of the results; "
                f"columns: {', '.join(rows[0])}"
            )
    return by, x, y, metric


def _groups(rows: list[dict], by: str | None) -> dict[str, list[dict]]:
    groups: dict[str, list[dict]] = {}
    for row in rows:
        groups.setdefault("all" if by is None else str(row[by]), []).append(row)
    return groups


def _levels(rows: list[dict], key: str) -> list:
    values = list(dict.fromkeys(r[key] for r in rows))
    numeric = all(isinstance(v, int | float) for v in values)
    return sorted(values) if numeric else values


def _finite_metric(row: dict, metric: str, shown=("stable", "unstable")) -> float:
    value = row[metric]
    keep = row["status"] in shown and isinstance(value, int | float)
    return float(value) if keep else math.nan


def _map(ax, rows: list[dict], x: str, y: str, metric: str, spec: SweepSpec) -> None:
    if spec.samples is not None:
        _scatter_map(ax, rows, x, y, metric)
        return
    xs, ys = _levels(rows, x), _levels(rows, y)
    code = np.full((len(ys), len(xs)), np.nan)
    value = np.full((len(ys), len(xs)), np.nan)
    for r in rows:
        i, j = ys.index(r[y]), xs.index(r[x])
        code[i, j] = np.fmax(code[i, j], STATUSES.index(r["status"]))
        value[i, j] = np.fmax(value[i, j], _finite_metric(r, metric, ("stable",)))
    ax.imshow(
        code, origin="lower", cmap=ListedColormap(COLOURS), vmin=-0.5, vmax=3.5, aspect="auto"
    )
    if len(xs) > 1 and len(ys) > 1 and np.isfinite(value).sum() >= 4:
        _contours(ax, np.arange(len(xs)), np.arange(len(ys)), value)
    ax.set_xticks(range(len(xs)), [f"{v:g}" if isinstance(v, float) else v for v in xs])
    ax.set_yticks(range(len(ys)), [f"{v:g}" if isinstance(v, float) else v for v in ys])
    ax.set_xlabel(x, fontsize=8)
    ax.set_ylabel(y, fontsize=8)


def _scatter_map(ax, rows: list[dict], x: str, y: str, metric: str) -> None:
    px, py = np.array([r[x] for r in rows], float), np.array([r[y] for r in rows], float)
    colours = [COLOURS[STATUSES.index(r["status"])] for r in rows]
    ax.scatter(px, py, c=colours, s=30, edgecolors="k", linewidths=0.3)
    value = np.array([_finite_metric(r, metric, ("stable",)) for r in rows])
    ok = np.isfinite(value)
    if ok.sum() >= 4:
        try:
            _contours(ax, px[ok], py[ok], value[ok], triangles=True)
        except (ValueError, RuntimeError):  # collinear points: no triangulation
            pass
    ax.set_xlabel(x, fontsize=8)
    ax.set_ylabel(y, fontsize=8)


def _contours(ax, x, y, value: np.ndarray, triangles: bool = False) -> None:
    """Contours of a metric; of its log10 when it is positive and spans two decades or more."""
    log = _decades(list(value.ravel()))
    z = np.log10(value) if log else value
    draw = ax.tricontour if triangles else ax.contour
    cs = draw(x, y, z, colors="k", linewidths=0.8)
    ax.clabel(cs, fontsize=7, fmt=(lambda v: f"{10**v:.2g}") if log else "%.3g")


def _curves(ax, rows: list[dict], x: str, y: str | None, metric: str) -> None:
    lines = _groups(rows, y) if y is not None else {"": rows}
    drawn: list[float] = []
    for name, group in lines.items():
        if all(isinstance(r[x], int | float) for r in group):
            group = sorted(group, key=lambda r: r[x])
        py = [_finite_metric(r, metric) for r in group]
        ax.plot([r[x] for r in group], py, "o-", ms=3, label=f"{y} = {name}" if y else None)
        drawn += py
    ax.set_xlabel(x, fontsize=8)
    ax.set_ylabel(metric, fontsize=8)
    ax.grid(True, alpha=0.3)
    if _decades([r[x] for r in rows if isinstance(r[x], int | float)]):
        ax.set_xscale("log")
    if _decades(drawn):
        ax.set_yscale("log")
    if y is not None:
        ax.legend(fontsize=7)


def _decades(values: list) -> bool:
    """Positive finite values spanning two decades or more (drawn on a log axis)."""
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    return len(v) > 1 and v.min() > 0 and v.max() >= 100 * v.min()


def _panels(n: int) -> Figure:
    fig = Figure(figsize=(max(3.6 * n + 0.6, 5.0), 4.0))
    fig.subplots(1, n, squeeze=False)
    return fig


def _save(fig: Figure, path: Path) -> Path:
    fig.tight_layout(rect=(0, 0.07, 1, 0.95))
    fig.savefig(path, dpi=90)
    return path
