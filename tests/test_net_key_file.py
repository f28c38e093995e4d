"""``teleop site ... --key-file FILE`` and ``[link] key_file``: a bad key file is one line.

Each refusal names the flag or key and the file, says how to make a key, exits 2 and
writes nothing (docs/network.md, section 9). No socket is opened: the key is read first.
"""

import os

import pytest

from teleop.cli.main import main
from teleop.cli.site_command import unauthenticated
from teleop.cli.site_link_flags import link_key
from teleop.configs import PairConfig

MAKE = "head -c 32 /dev/urandom > "


def _key(path, content: bytes = None, mode: int = 0o600):
    path.write_bytes(os.urandom(32) if content is None else content)
    path.chmod(mode)
    return path


def _refused(argv, tmp_path, capsys) -> str:
    """The one stderr line of a site refused with exit 2, nothing written."""
    out = tmp_path / "out"
    assert main(["site", "slave", *argv, "--listen", "0", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and not out.exists(), err
    return err[0]


@pytest.mark.parametrize(
    "content, mode, words",
    [
        (None, 0o644, "readable or writable by group or others (mode 644)"),
        (None, 0o660, "(mode 660)"),
        (b"", 0o600, "is empty"),
        (b"0123456789", 0o600, "holds 5 bytes, fewer than 16"),  # hex digits: 5 bytes
        (b"tooshort", 0o600, "holds 8 bytes, fewer than 16"),
    ],
)
def test_a_bad_key_file_flag_is_one_line_and_exit_2(tmp_path, capsys, content, mode, words):
    key = _key(tmp_path / "key", content, mode)
    line = _refused(["paper", "--key-file", str(key)], tmp_path, capsys)
    assert f"--key-file {key}: " in line and words in line and MAKE + str(key) in line
    assert "Traceback" not in line


def test_a_missing_key_file_is_one_line_and_exit_2(tmp_path, capsys):
    line = _refused(["paper", "--key-file", str(tmp_path / "nope")], tmp_path, capsys)
    assert "No such file or directory" in line and "chmod 600" in line


def test_the_configs_key_file_is_read_from_the_configs_folder(tmp_path, capsys):
    folder = tmp_path / "cfg"
    folder.mkdir()
    config = folder / "pair.toml"
    link = '[link]\nkey_file = "k"  # beside this file\n\n[master]'
    config.write_text(PairConfig.load("paper").to_toml().replace("[master]", link, 1))
    _key(folder / "k", mode=0o604)
    line = _refused([str(config)], tmp_path, capsys)
    assert f"link.key_file {folder / 'k'}: " in line and "(mode 604)" in line


def test_the_flag_overrides_the_tables_key_file(tmp_path):
    good = _key(tmp_path / "good")
    table = PairConfig.load("paper_delayed").with_overrides({"link.key_file": str(tmp_path / "x")})
    assert link_key(str(good), table.model.link) == good.read_bytes()
    assert (
        link_key(None, None) is None
        and link_key(None, table.model.link.model_copy(update={"key_file": None})) is None
    )


def test_a_site_without_a_key_says_so_in_one_line():
    line = unauthenticated(47001)
    assert "\n" not in line and "unauthenticated" in line and "--key-file" in line
    assert "47001" in line
