"""``--resume`` finishes only the sweep that started a folder: another spec, a folder without
its spec or with points of other configs is refused in one line (exit 2, nothing written); the
same spec written differently is the same sweep."""

import hashlib
from pathlib import Path

import pytest

from teleop.cli.main import main
from teleop.configs.pair_config import PairConfig

SPEC = """
base = "pair.toml"
duration_s = 0.02
integrator = "semi_implicit"
[axes]
"null_space.gain" = [1.0, 3.0]
"""
# The same sweep written differently: a comment, other spacing and order, the base's full path.
SAME = """# the same sweep
integrator="semi_implicit"
[axes]
"null_space.gain"=[ 1.0 , 3.0 ]
"""
QUIET = ["--quiet", "--no-plots"]


@pytest.fixture
def earlier(tmp_path, in_process_dask):
    """A finished two-point sweep whose base is a file beside its spec: (spec, folder)."""
    (tmp_path / "pair.toml").write_text(PairConfig.load("paper").to_toml())
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC)
    out = tmp_path / "earlier"
    assert main(["sweep", str(spec), "--out", str(out), *QUIET]) == 0
    return spec, out


def _hashes(folder: Path) -> dict[str, str]:
    files = sorted(folder.rglob("*"))
    return {
        str(p): hashlib.sha256(p.read_bytes()).hexdigest() if p.is_file() else "" for p in files
    }


def _refused(capsys, spec: Path, out: Path, *words: str) -> None:
    before = _hashes(out)
    assert main(["sweep", str(spec), "--out", str(out), "--resume", *QUIET]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert f"--out {str(out)!r}" in err and "choose another --out" in err
    for word in words:
        assert word in err, err
    assert _hashes(out) == before


def test_resume_with_another_spec_is_refused_naming_the_folder_and_the_way_out(
    tmp_path, capsys, earlier
):
    spec, out = earlier
    other = tmp_path / "other.toml"
    other.write_text("seed = 1\n" + SPEC.replace("[1.0, 3.0]", "[1.0, 5.0]"))
    way_out = f"teleop sweep {out / 'sweep.toml'} --out {out} --resume"
    _refused(capsys, other, out, "holds another sweep", "'[axes]', 'seed'", way_out)
    other.write_text(SPEC.replace("0.02", "0.04"))
    _refused(capsys, other, out, "in 'the fixed keys'")


def test_resume_with_the_same_spec_written_differently_or_the_folders_own_spec_runs_nothing(
    tmp_path, capsys, earlier
):
    spec, out = earlier
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    same = elsewhere / "same.toml"
    same.write_text(f'duration_s = 2e-2\nbase = "{tmp_path / "pair.toml"}"\n' + SAME)
    capsys.readouterr()
    for again in (same, out / "sweep.toml"):
        assert main(["sweep", str(again), "--out", str(out), "--resume", *QUIET]) == 0
        assert "0 points run, 2 skipped" in capsys.readouterr().out


def test_resume_refuses_finished_points_made_from_another_config(tmp_path, capsys, earlier):
    spec, out = earlier
    changed = PairConfig.load(tmp_path / "pair.toml").with_overrides(control_rate_hz=500.0)
    (tmp_path / "pair.toml").write_text(changed.to_toml())  # the same spec, another base
    _refused(capsys, spec, out, "2 finished point(s) that are not points of", "'0000-")


def test_resume_refuses_a_folder_without_its_spec_or_with_a_broken_one(tmp_path, capsys):
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC.replace("pair.toml", "paper"))
    out = tmp_path / "out"
    (out / "points").mkdir(parents=True)
    _refused(capsys, spec, out, "holds no sweep.toml")
    (out / "sweep.toml").write_text("base = [\n")
    _refused(capsys, spec, out, "its sweep.toml is not a sweep spec")


def test_resume_of_a_sweep_with_relative_urdf_paths_from_another_folder_runs_the_missing_points(
    tmp_path, capsys, monkeypatch, in_process_dask
):
    import shutil

    from teleop.catalog import packaged_urdfs
    from teleop.sweep.results import read_table

    urdfs = packaged_urdfs()  # (in the installed package, not the source tree)
    folder = tmp_path / "sw"
    (folder / "arms").mkdir(parents=True)
    shutil.copy(urdfs["planar_3r"], folder / "my.urdf")
    shutil.copy(urdfs["phantom_omni_2dof"], folder / "arms" / "other.urdf")
    spec = folder / "spec.toml"
    spec.write_text(
        'base = "paper"\nduration_s = 0.02\nintegrator = "semi_implicit"\n'
        'slave = {urdf = "my.urdf"}\n[axes]\n"shape.damping_ratio" = [1.0, 2.0]\n'
        '"master.urdf" = ["phantom_omni_2dof", "arms/other.urdf"]\n'
    )
    out = tmp_path / "out"
    monkeypatch.chdir(folder)
    assert main(["sweep", "spec.toml", "--out", str(out), *QUIET]) == 0
    rows = read_table(out)
    assert len(rows) == 4
    kept = sorted((out / "points").iterdir())[:2]
    for point in sorted((out / "points").iterdir())[2:]:
        shutil.rmtree(point)  # as if the sweep had stopped after two points
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    capsys.readouterr()
    assert main(["sweep", str(spec), "--out", str(out), "--resume", *QUIET]) == 0
    assert "2 points run, 2 skipped" in capsys.readouterr().out
    assert sorted((out / "points").iterdir())[:2] == kept
    assert [(r["point"], r["status"]) for r in read_table(out)] == [
        (r["point"], "stable") for r in rows
    ]
    assert main(["sweep", str(out / "sweep.toml"), "--out", str(out), "--resume", *QUIET]) == 0
    assert "0 points run, 4 skipped" in capsys.readouterr().out
