"""Sweep maps from a results table: a panel per method, grids and random points."""

import itertools

import matplotlib.image as mpimg
import numpy as np
import pytest
import tomli_w

from teleop.errors import ConfigError
from teleop.sweep.maps import COLOURS, write_maps
from teleop.sweep.results import write_table


def _sweep(folder, raw, rows):
    folder.mkdir()
    (folder / "sweep.toml").write_text(tomli_w.dumps(raw))
    write_table(rows, folder)
    return folder


def _row(status, **values):
    return {"point": "p", "status": status, "coordination_error_rms_m": 1e-3} | values


def _grid(tmp_path):
    axes = {"link.delay_ms": [0.0, 10.0, 50.0], "link.passivity": ["none", "tank"], "k": [1.0, 2.0]}
    rows = []
    for d, m, k in itertools.product(*axes.values()):
        status = "diverged" if (m == "none" and d >= 10.0) else "stable"
        rows.append(_row(status, **{"link.delay_ms": d, "link.passivity": m, "k": k}))
    return _sweep(tmp_path / "grid", {"base": "paper", "axes": axes}, rows)


def _pixels(png, hex_colour: str) -> int:
    image = mpimg.imread(png)[..., :3]
    rgb = np.array([int(hex_colour[i : i + 2], 16) / 255 for i in (1, 3, 5)])
    return int((np.abs(image - rgb).max(axis=-1) < 0.02).sum())


def test_a_grid_map_has_a_panel_per_method_coloured_by_status(tmp_path):
    folder = _grid(tmp_path)
    paths = write_maps(folder)
    assert [p.name for p in paths] == ["stability_map.png", "curves.png"]
    stable, unstable, diverged, failed = (_pixels(paths[0], c) for c in COLOURS)
    # 8 stable cells, 4 diverged ('none' at 10 and 50 ms); the others only in the legend
    assert 1.5 < stable / diverged < 2.5
    assert unstable < 0.05 * diverged and failed < 0.05 * diverged


def test_random_points_and_a_single_axis_give_a_scatter_map_or_only_curves(tmp_path):
    rng = np.random.default_rng(0)
    rows = [_row("stable", f=float(f), z=float(z)) for f, z in rng.uniform(1, 2, (12, 2))]
    axes = {"f": {"min": 1.0, "max": 2.0}, "z": {"min": 1.0, "max": 2.0}}
    folder = _sweep(tmp_path / "random", {"base": "paper", "samples": 12, "axes": axes}, rows)
    assert [p.name for p in write_maps(folder)] == ["stability_map.png", "curves.png"]
    one = _sweep(tmp_path / "one", {"base": "paper", "axes": {"f": [1.0, 2.0]}},
                 [_row("stable", f=1.0), _row("unstable", f=2.0)])  # fmt: skip
    assert [p.name for p in write_maps(one)] == ["curves.png"]


def test_a_plot_table_naming_no_column_is_one_line(tmp_path):
    raw = {"base": "paper", "axes": {"f": [1.0]}, "plot": {"metric": "no_such_figure"}}
    folder = _sweep(tmp_path / "bad", raw, [_row("stable", f=1.0)])
    with pytest.raises(ConfigError, match="names 'no_such_figure', which is no column"):
        write_maps(folder)


def test_maps_that_cannot_be_written_are_one_line_exit_5_naming_the_folder(
    tmp_path, capsys, monkeypatch
):
    from matplotlib.figure import Figure

    from teleop.cli.main import main

    def read_only(self, path, *args, **kwargs):  # as root a chmod restricts nothing
        raise PermissionError(13, "Permission denied", str(path))

    folder = _grid(tmp_path)
    monkeypatch.setattr(Figure, "savefig", read_only)
    assert main(["sweep-plot", str(folder)]) == 5
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert f"cannot draw the maps into {str(folder / 'plots')!r}: Permission denied" in err
    assert f"'teleop sweep-plot {folder}' draws them" in err
