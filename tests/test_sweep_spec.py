"""Sweep specs: grids, random points inside ranges, fixed overrides, bad specs."""

import math

import pytest

from teleop.catalog import shipped_sweeps
from teleop.errors import ConfigError
from teleop.sweep.spec import SweepSpec


def _spec(**raw):
    return SweepSpec.from_dict({"base": "paper"} | raw)


def test_grid_is_the_full_product_with_the_last_axis_fastest():
    spec = _spec(axes={"a.x": [1, 2, 3], "b": ["u", "v"]})
    points = spec.points()
    assert len(points) == 6
    assert [tuple(p.values()) for p in points[:3]] == [(1, "u"), (1, "v"), (2, "u")]
    assert {(p["a.x"], p["b"]) for p in points} == {(a, b) for a in (1, 2, 3) for b in "uv"}


def test_dotted_keys_written_as_nested_tables_are_the_same_axes_and_overrides():
    nested = _spec(axes={"link": {"delay_ms": [0, 10]}}, link={"seed": 3}, duration_s=2.0)
    quoted = _spec(axes={"link.delay_ms": [0, 10]}, **{"link.seed": 3, "duration_s": 2.0})
    assert nested.keys == quoted.keys == ("link.delay_ms",)
    assert nested.overrides == quoted.overrides == {"link.seed": 3, "duration_s": 2.0}


def test_random_points_stay_inside_their_ranges_and_repeat_with_the_seed():
    axes = {
        "f": {"min": 0.5, "max": 20.0, "log": True},
        "z": {"min": 0.1, "max": 0.2},
        "m": ["none", "tank"],
    }
    spec = _spec(axes=axes, samples=400, seed=7)
    points = spec.points()
    assert len(points) == 400
    assert all(0.5 <= p["f"] <= 20.0 and 0.1 <= p["z"] <= 0.2 for p in points)
    assert {p["m"] for p in points} == {"none", "tank"}
    # log-uniform: half the points below the geometric mean (sampling error ~ 2.5 %)
    below = sum(p["f"] < math.sqrt(0.5 * 20.0) for p in points) / len(points)
    assert abs(below - 0.5) < 0.1
    assert points == _spec(axes=axes, samples=400, seed=7).points()
    assert points != _spec(axes=axes, samples=400, seed=8).points()


@pytest.mark.parametrize(
    ("raw", "words"),
    [
        ({"axes": {"x": {"min": 1.0, "max": 2.0}}}, "give samples = N"),
        ({"axes": {"x": []}}, "has no values"),
        ({"axes": {"x": {"min": 3.0, "max": 2.0}}, "samples": 3}, "is not a range"),
        ({"axes": {"x": {"min": 0.0, "max": 2.0, "log": True}}, "samples": 3}, "min > 0"),
        ({"axes": {"x": 3}}, "list of values or a range"),
        ({"axes": {}}, "no [axes]"),
        ({"axes": {"x": [1]}, "samples": 0}, "positive integer"),
        ({"axes": {"x": [1]}, "plot": {"colour": "red"}}, "[plot] takes"),
        ({"axes": {"x": {"min": 1.0, "max": math.inf}}, "samples": 2}, "finite numbers a <= b"),
        ({"axes": {"x": {"min": -math.inf, "max": 1.0}}, "samples": 2}, "finite numbers a <= b"),
        ({"axes": {"x": [1]}, "seed": -1}, "seed must be an integer >= 0, got -1"),
        ({"axes": {"x": [1]}, "seed": True}, "seed must be an integer >= 0, got True"),
        ({"axes": {"x": [1]}, "name": "../../evil"}, "name '../../evil' must be a plain file"),
        ({"axes": {"x": [1]}, "name": "a/b"}, 'give e.g. name = "my_sweep"'),
        ({"axes": {"x": [1.0, 2.0]}, "samples": 1_000_000}, "1000000 points is more than 100000"),
        ({"axes": {"x": list(range(400)), "y": list(range(400))}}, "160000 points is more than"),
    ],
)
def test_a_bad_spec_is_one_line_naming_the_axis_and_the_way_out(raw, words):
    with pytest.raises(ConfigError) as err:
        _spec(**raw)
    assert words in str(err.value) and "\n" not in str(err.value)


def test_shipped_sweeps_are_the_spec_files_that_load_by_their_name():
    shipped = shipped_sweeps()
    assert list(shipped) == sorted(shipped) and {"delay_stability", "shape_gains"} <= set(shipped)
    for name, path in shipped.items():
        assert path.suffix == ".toml" and path.stem == name
        assert SweepSpec.load(name).source == str(path)
    with pytest.raises(ConfigError) as err:
        SweepSpec.load("no_such_sweep")
    assert str(err.value).endswith("shipped sweeps: " + ", ".join(repr(n) for n in shipped))


def test_shipped_specs_load_by_name():
    spec = SweepSpec.load("shape_gains")
    assert spec.keys == ("shape.natural_frequency_hz", "shape.damping_ratio")
    assert isinstance(spec.base, dict) and spec.overrides["integrator"] == "semi_implicit"
    with pytest.raises(ConfigError, match="shipped sweeps: .*shape_gains"):
        SweepSpec.load("no_such_sweep")


@pytest.mark.parametrize("name", ["delay_stability", "shape_gains"])
def test_every_point_of_a_shipped_spec_resolves(name):
    from teleop.sweep.plan import plan

    spec = SweepSpec.load(name)
    points = plan(spec)
    assert len(points) == len(spec.points()) == {"delay_stability": 36, "shape_gains": 48}[name]
    assert len({p.id for p in points}) == len(points)


def test_relative_file_paths_in_a_spec_file_are_read_from_its_folder(tmp_path, monkeypatch):
    folder = tmp_path / "specs"
    folder.mkdir()
    (folder / "ops.csv").write_text("t,x,y\n0,0,0\n")
    (folder / "s.toml").write_text(
        '"operator.csv" = "ops.csv"\n'
        'base = "paper"\n'
        '[axes]\n"slave.urdf" = ["arms/a.urdf", "panda"]\n"link.delay_ms" = [0, 10]\n'
    )
    monkeypatch.chdir(tmp_path)  # elsewhere: the paths are the spec's, not the current folder's
    spec = SweepSpec.load(folder / "s.toml")
    assert spec.folder == folder
    assert spec.overrides["operator.csv"] == str(folder / "ops.csv")
    assert spec.axes[0].values == (str(folder / "arms" / "a.urdf"), "panda")  # a name is kept
    assert spec.axes[1].values == (0, 10)


def test_an_inline_base_table_reads_its_relative_paths_from_the_spec_folder(tmp_path):
    from teleop.configs.pair_config import PairConfig
    from teleop.sweep.plan import _base

    table = PairConfig.load("paper").data
    table["slave"]["urdf"] = "arms/my.urdf"
    config = _base(table, tmp_path)
    assert config["slave"]["urdf"] == str(tmp_path / "arms" / "my.urdf")
    assert config["master"]["urdf"] == table["master"]["urdf"]  # a shipped name is kept


def test_the_table_written_into_the_sweep_folder_holds_every_file_path_absolute(tmp_path):
    from teleop.configs.pair_config import PairConfig

    base = PairConfig.load("paper").data
    base["slave"]["urdf"] = "arms/my.urdf"
    raw = {
        "base": base,
        "slave": {"urdf": "b.urdf"},
        "operator.csv": "ops.csv",
        "axes": {"master": {"urdf": ["m.urdf", "panda"]}, "link.delay_ms": {"min": 0, "max": 1}},
        "samples": 2,
    }
    spec = SweepSpec.from_dict(raw, str(tmp_path / "spec.toml"))
    table = spec.table()
    assert table["base"]["slave"]["urdf"] == str(tmp_path / "arms" / "my.urdf")
    assert table["slave"] == {"urdf": str(tmp_path / "b.urdf")}
    assert table["operator.csv"] == str(tmp_path / "ops.csv")
    assert table["axes"]["master"] == {"urdf": [str(tmp_path / "m.urdf"), "panda"]}
    assert table["axes"]["link.delay_ms"] == {"min": 0, "max": 1}
    assert raw["slave"] == {"urdf": "b.urdf"}  # the spec as read is not changed
    again = SweepSpec.from_dict(table, str(tmp_path / "out" / "sweep.toml"))
    for field in ("base", "overrides", "axes", "samples", "seed"):
        assert getattr(again, field) == getattr(spec, field), field
