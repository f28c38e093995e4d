"""``--out`` through a symbolic link that leads nowhere, a loop of links, a name too long.

A link to a folder that does not exist would be followed: the run would make the link's
target and its parents wherever it points. Each is refused before anything runs: one
line, exit 2, nothing written, neither here nor where the link points.
"""

from __future__ import annotations

import pytest
from cli_helpers import assert_refused

RUN = ["run", "paper", "--duration", "0.05", "--no-plots"]


@pytest.fixture
def cli(tmp_path, monkeypatch, capsys):
    """``teleop ARGS`` from tmp_path/here: refused, and nothing written under tmp_path."""
    (tmp_path / "here").mkdir()
    monkeypatch.chdir(tmp_path / "here")
    return lambda args, message: assert_refused(args, capsys, tmp_path, message)


@pytest.mark.parametrize("out", ["dangling", "dangling/run"])
def test_a_link_to_a_folder_that_does_not_exist_is_refused(cli, tmp_path, out):
    (tmp_path / "here" / "dangling").symlink_to(tmp_path / "elsewhere" / "deep" / "run")
    err = cli([*RUN, "--out", out], "is a symbolic link to")
    assert "which does not exist" in err and "elsewhere/deep/run" in err
    assert not (tmp_path / "elsewhere").exists()


def test_a_dangling_link_is_refused_as_the_out_of_a_sweep_and_of_a_site(cli, tmp_path):
    (tmp_path / "here" / "dangling").symlink_to(tmp_path / "elsewhere" / "sweep")
    spec = tmp_path / "here" / "s.toml"
    spec.write_text('base = "paper"\nduration_s = 0.01\n[axes]\n"shape.kp" = [[1.0, 1.0]]\n')
    cli(["sweep", str(spec), "--out", "dangling"], "which does not exist")
    site = ["site", "slave", "paper", "--listen", "0", "--out", "dangling"]
    cli(site, "which does not exist")
    assert not (tmp_path / "elsewhere").exists()


def test_a_loop_of_links_and_a_name_too_long_are_refused_as_out(cli, tmp_path):
    (tmp_path / "here" / "a").symlink_to("b")
    (tmp_path / "here" / "b").symlink_to("a")
    cli([*RUN, "--out", "a"], "is a loop of symbolic links")
    cli([*RUN, "--out", "a/run"], "is a loop of symbolic links")
    cli([*RUN, "--out", "r" * 300], "a name too long for the file system")
    cli([*RUN, "--out", "r" * 240], "its name is longer than the 237 bytes")  # (no room to stage)
