"""``teleop run --out``: checked before simulating, one run or none in a folder, no mix."""

from __future__ import annotations

import json
import os
import shutil
import stat

import pytest
from cli_helpers import assert_refused, run_cli

from teleop.cli.main import main
from teleop.simulation.run_folder import load_run

SHORT = ["--duration", "0.05", "--no-plots"]


@pytest.fixture
def teleop(tmp_path, monkeypatch, capsys):
    """Run the CLI in-process from tmp_path; return (exit code, stderr)."""
    monkeypatch.chdir(tmp_path)
    return lambda *args: run_cli(args, capsys)


@pytest.fixture(scope="module")
def earlier_run(tmp_path_factory):
    """A finished run with plots (copied by the tests that need one)."""
    out = tmp_path_factory.mktemp("earlier") / "run"
    assert main(["run", "paper", "--duration", "0.1", "--out", str(out)]) == 0
    return out


def refused(capsys, tmp_path, args, message):
    assert_refused(args, capsys, tmp_path, message)


def test_an_empty_out_is_refused(teleop, capsys, tmp_path):
    refused(capsys, tmp_path, ["run", "paper", *SHORT, "--out", ""], "--out is empty")


@pytest.mark.parametrize("out", [".", "..", "/"])
def test_the_current_folder_or_one_above_it_is_refused(teleop, capsys, tmp_path, out):
    args = ["run", "paper", *SHORT, "--out", out, "--force"]
    refused(capsys, tmp_path, args, "is the current folder or holds it")


def test_a_file_as_out_is_refused(teleop, capsys, tmp_path):
    (tmp_path / "notes.txt").write_text("mine")
    refused(capsys, tmp_path, ["run", "paper", *SHORT, "--out", "notes.txt"], "is a file")


def test_an_out_under_a_file_is_refused(teleop, capsys, tmp_path):
    (tmp_path / "notes.txt").write_text("mine")
    refused(
        capsys,
        tmp_path,
        ["run", "paper", *SHORT, "--out", "notes.txt/run"],
        "is a file, not a folder",
    )


def test_an_out_under_sys_where_nothing_can_be_made_is_refused(teleop, capsys, tmp_path):
    args = ["run", "paper", *SHORT, "--out", "/sys/teleop-run"]
    refused(capsys, tmp_path, args, "cannot be made: '/sys' is read-only")


def _mode(path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


@pytest.mark.parametrize("mode", [0o555, 0o500])
@pytest.mark.parametrize("earlier", [False, True])
def test_a_read_only_out_is_refused_up_front_and_left_as_it_was(
    teleop, capsys, tmp_path, earlier_run, mode, earlier
):
    # the check reads the mode bits: as root (these tests) os.access says yes to any folder
    ro = tmp_path / "ro"
    if earlier:
        shutil.copytree(earlier_run, ro)
    else:
        ro.mkdir()
    ro.chmod(mode)
    try:
        args = ["run", "paper", *SHORT, "--out", "ro", "--force"]
        refused(capsys, tmp_path, args, "--out 'ro' is read-only; choose another --out, or make")
        assert _mode(ro) == mode  # not replaced by a writable folder
        args = ["run", "paper", *SHORT, "--out", "ro/sub"]
        refused(capsys, tmp_path, args, f"cannot be made: {str(ro)!r} is read-only")
        site = ["site", "slave", "paper", "--listen", "0", "--out", "ro", "--force"]
        refused(capsys, tmp_path, site, "--out 'ro' is read-only")  # before any peer
    finally:
        ro.chmod(0o755)


@pytest.mark.parametrize("mode", [0o700, 0o750, 0o2770])
@pytest.mark.parametrize("earlier", [False, True])
def test_a_folder_the_run_replaces_keeps_its_permission_bits_and_owner(
    teleop, tmp_path, earlier_run, mode, earlier
):
    out = tmp_path / "mine"
    if earlier:
        shutil.copytree(earlier_run, out)
    else:
        out.mkdir()
    root = os.geteuid() == 0  # then the folder is a lab member's (uid 4243, group 4242)
    owner, group = (4243, 4242) if root else (out.stat().st_uid, out.stat().st_gid)
    os.chown(out, owner, group)
    out.chmod(mode)  # private, group-only, group-shared (set-group-id)
    code, err = teleop("run", "paper", *SHORT, "--out", "mine", "--force")
    assert code == 0, err
    assert load_run(out).summary["duration_s"] == pytest.approx(0.05)  # this run, in place
    assert _mode(out) == mode and (out.stat().st_uid, out.stat().st_gid) == (owner, group)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine"]  # no staging left


def test_a_new_out_gets_the_umasks_permissions(teleop, tmp_path):
    mask = os.umask(0o027)
    try:
        code, err = teleop("run", "paper", *SHORT, "--out", "new")
    finally:
        os.umask(mask)
    assert code == 0, err
    assert _mode(tmp_path / "new") == 0o750  # as mkdir would make it


def test_an_earlier_run_is_kept_without_force(teleop, capsys, tmp_path, earlier_run):
    shutil.copytree(earlier_run, tmp_path / "run")
    refused(capsys, tmp_path, ["run", "paper", *SHORT, "--out", "run"], "--force")


def test_a_folder_of_other_files_is_refused_even_with_force(teleop, capsys, tmp_path):
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "thesis.tex").write_text("years of work")
    args = ["run", "paper", *SHORT, "--out", "mine", "--force"]
    refused(capsys, tmp_path, args, "holds files that are not a teleop run ('thesis.tex')")


def test_a_run_folder_with_a_hidden_file_of_the_user_is_not_replaced(
    teleop, capsys, tmp_path, earlier_run
):
    shutil.copytree(earlier_run, tmp_path / "run")
    (tmp_path / "run" / ".notes").write_text("mine")
    args = ["run", "paper", *SHORT, "--out", "run", "--force"]
    refused(capsys, tmp_path, args, "holds files that are not a teleop run ('.notes')")


def test_the_config_files_own_folder_is_refused_without_force(teleop, capsys, tmp_path):
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "config.toml").write_text(
        "# my notes\nname = 'mine'\n[master]\nurdf = 'phantom_omni_2dof'\n"
        "[slave]\nurdf = 'planar_3r'\n[task]\naxes = 'xy'\n"
    )
    args = ["run", "mine/config.toml", *SHORT, "--out", "mine"]
    refused(capsys, tmp_path, args, "holds the config file you run from")


def test_force_replaces_the_whole_run_and_leaves_no_stale_plots(teleop, tmp_path, earlier_run):
    shutil.copytree(earlier_run, tmp_path / "run")
    assert (tmp_path / "run" / "plots").is_dir()
    code, err = teleop("run", "paper", *SHORT, "--out", "run", "--force")
    assert code == 0, err
    assert sorted(p.name for p in (tmp_path / "run").iterdir()) == [
        "config.toml",
        "layout.json",
        "log.csv",
        "summary.json",
    ]
    assert load_run(tmp_path / "run").summary["duration_s"] == pytest.approx(0.05)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]  # no staging left


def test_a_run_folder_reruns_in_place_with_force(teleop, tmp_path, earlier_run):
    shutil.copytree(earlier_run, tmp_path / "run")
    before = (tmp_path / "run" / "log.csv").read_text()
    code, err = teleop("run", "run/config.toml", "--out", "run", "--force", "--no-plots")
    assert code == 0, err
    assert (tmp_path / "run" / "log.csv").read_text() == before  # the config repeats the run


def test_a_new_nested_out_is_created_and_the_name_never_leaves_runs(teleop, tmp_path):
    code, err = teleop("run", "paper", *SHORT, "--out", "a/b/c")
    assert code == 0, err
    assert load_run(tmp_path / "a" / "b" / "c").config["name"] == "paper"
    code, err = teleop("run", "paper", *SHORT, "--set", "name=mine")
    assert code == 0, err
    (made,) = (tmp_path / "runs").iterdir()
    assert made.name.startswith("mine-") and made.parent == tmp_path / "runs"


def test_set_overrides_reach_the_written_config(teleop, tmp_path):
    code, err = teleop("run", "paper", *SHORT, "--out", "o", "--set", "shape.kp=[8.0,5.0]")
    assert code == 0, err
    run = load_run(tmp_path / "o")
    assert run.config["shape"]["kp"] == [8.0, 5.0]
    assert json.loads((tmp_path / "o" / "summary.json").read_text())["interrupted"] is False


def _staged(target, fresh=False):
    from teleop.cli.output_folder import OutputFolder

    folder = OutputFolder(target, False, fresh)
    staging = folder.stage()
    (staging / "summary.json").write_text("{}\n")
    return folder, staging


def test_a_run_that_took_the_out_folder_meanwhile_is_kept_and_so_is_this_one(tmp_path):
    from teleop.errors import WriteError

    target = tmp_path / "run"
    folder, staging = _staged(target)
    target.mkdir()
    (target / "log.csv").write_text("the other run\n")
    with pytest.raises(WriteError, match="filled by another run while this one ran; this run is"):
        folder.commit(staging)
    assert (target / "log.csv").read_text() == "the other run\n"
    assert (staging / "summary.json").exists()


def test_a_run_without_out_goes_to_the_next_free_name_if_its_own_was_taken(tmp_path):
    target = tmp_path / "paper-20261215-070000"
    folder, staging = _staged(target, fresh=True)
    target.mkdir()
    (target / "log.csv").write_text("the other run\n")
    assert folder.commit(staging) == tmp_path / "paper-20261215-070000-1"
    assert (target / "log.csv").exists() and (target.parent / f"{target.name}-1").is_dir()


def test_a_failed_move_keeps_the_staged_run_and_puts_the_earlier_one_back(tmp_path, monkeypatch):
    import os

    from teleop.cli.output_folder import OutputFolder
    from teleop.errors import WriteError

    target = tmp_path / "run"
    target.mkdir()
    (target / "log.csv").write_text("earlier\n")
    folder = OutputFolder(target, True)
    staging = folder.stage()
    rename = os.rename

    def failing(src, dst):
        if str(src) == str(staging):
            raise OSError(28, "No space left on device")
        rename(src, dst)

    monkeypatch.setattr(os, "rename", failing)
    with pytest.raises(WriteError, match=f"No space left on device; it is kept in '{staging}'"):
        folder.commit(staging)
    assert staging.is_dir() and (target / "log.csv").read_text() == "earlier\n"
    assert [p.name for p in tmp_path.iterdir() if ".old-" in p.name] == []


def test_a_write_failure_keeps_what_was_written_and_exits_5(teleop, tmp_path, monkeypatch):
    from pathlib import Path

    write_text = Path.write_text

    def full_disk(path, text, *args, **kwargs):
        if path.name == "summary.json":
            raise OSError(28, "No space left on device")
        return write_text(path, text, *args, **kwargs)

    monkeypatch.setattr(Path, "write_text", full_disk)
    code, err = teleop("run", "paper", *SHORT, "--out", "run")
    assert code == 5 and "No space left on device" in err and "Traceback" not in err
    kept = [p for p in tmp_path.iterdir() if p.name.startswith(".run.partial-")]
    assert len(kept) == 1 and (kept[0] / "log.csv").exists() and not (tmp_path / "run").exists()
    assert str(kept[0]) in err  # the line says where it is kept


def test_an_out_that_is_a_link_to_a_folder_gets_the_run_in_that_folder(teleop, tmp_path):
    (tmp_path / "real").mkdir()
    (tmp_path / "link").symlink_to(tmp_path / "real")
    code, err = teleop("run", "paper", *SHORT, "--out", "link")
    assert code == 0, err
    assert (tmp_path / "real" / "summary.json").exists() and (tmp_path / "link").is_symlink()
