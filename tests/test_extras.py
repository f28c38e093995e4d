"""Without an optional extra, a command that needs it says so in one line (exit 2, nothing
written); ``teleop --help`` and ``teleop list`` work with no extra and import nothing heavy.

The extras are hidden from a fresh interpreter by an import hook (the modules of the extra
cannot be found), as in a venv where they were never installed; CI checks the same
commands in a real core-only venv (``.ci/core_checks``).
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from teleop.cli.dependency_failure import dependency_line, failing_dependency
from teleop.extras import EXTRAS, MissingExtraError, extra_of, require

_HIDE = """
import importlib.abc, json, sys
HIDDEN = set(json.loads(sys.argv[1]))
class Hide(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name.partition(".")[0] in HIDDEN:
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)
sys.meta_path.insert(0, Hide())
from teleop.cli.main import main
try:
    code = main(json.loads(sys.argv[2]))
except SystemExit as stop:  # argparse's --help
    code = stop.code
heavy = [m for m in ("numpy", "pinocchio", "numba", "mujoco", "pydantic") if m in sys.modules]
print(json.dumps(heavy))
sys.exit(code)
"""

ALL = [m for modules in EXTRAS.values() for m in modules]


def _teleop(hidden, args, cwd):
    return subprocess.run(
        [sys.executable, "-c", _HIDE, json.dumps(hidden), json.dumps([str(a) for a in args])],
        capture_output=True, text=True, timeout=300, cwd=cwd,
    )  # fmt: skip


@pytest.mark.parametrize(
    ("extra", "args", "says"),
    [
        ("mujoco", ["run", "panda_box", "--out", "out"], "plant = \"mujoco\" needs the 'mujoco'"),
        ("mujoco", ["run", "paper", "--plant", "mujoco", "--out", "out"], "'mujoco' extra"),
        ("mujoco", ["bench", "--mujoco"], "teleop bench --mujoco needs the 'mujoco' extra"),
        ("sweep", ["sweep", "delay_stability", "--out", "out"], "teleop sweep needs the 'sweep'"),
        ("sweep", ["sweep-plot", "."], "teleop sweep-plot needs the 'sweep' extra"),
        ("viz", ["replay", "."], "teleop replay needs the 'viz' extra"),
        ("viz", ["run", "paper", "--view", "--out", "out"], "teleop run --view needs the 'viz'"),
        ("ros2", ["site", "slave", "paper", "--listen", "0", "--ros2"], "needs the 'ros2'"),
        ("robots", ["run", "--master", "phantom_omni_3dof", "--slave", "panda", "--out", "out"],
         "need the 'robots' extra: pip install 'teleop[robots]'"),
    ],
)  # fmt: skip
def test_a_command_that_needs_a_missing_extra_says_so_in_one_line(tmp_path, extra, args, says):
    done = _teleop(list(EXTRAS[extra]), args, tmp_path)
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in done.stderr, done.stderr
    assert says in lines[0] and f"pip install 'teleop[{extra}]'" in lines[0], lines[0]
    assert list(tmp_path.iterdir()) == []  # nothing written


@pytest.mark.parametrize("args", [["--help"], ["list"]])
def test_help_and_list_work_without_any_extra_and_import_nothing_heavy(tmp_path, args):
    done = _teleop(ALL, args, tmp_path)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout.strip().splitlines()[-1]) == []
    if args == ["list"]:
        assert "(not installed: pip install 'teleop[robots]')" in done.stdout
        assert "paper" in done.stdout and "delay_stability" in done.stdout


def test_require_names_the_feature_and_the_install_command():
    require("mujoco", "x")  # installed here: nothing happens
    with pytest.raises(MissingExtraError, match=r"^y needs the 'nope' extra: pip install"):
        EXTRAS["nope"] = ("no_such_module_anywhere",)
        try:
            require("nope", "y")
        finally:
            del EXTRAS["nope"]
    assert extra_of("distributed.client") == "sweep" and extra_of("numpy") is None


def _raise_inside(module: str):
    """An exception raised by a function whose module is ``module`` (as a library's)."""
    scope = {"__name__": module}
    exec("def broken():\n    raise RuntimeError('enum layout changed')", scope)
    try:
        scope["broken"]()
    except RuntimeError as err:
        return err


def test_an_exception_raised_inside_a_dependency_names_it_and_its_version():
    from importlib.metadata import version

    err = _raise_inside("mujoco._structs")
    assert failing_dependency(err) == ("mujoco-core", version("mujoco-core"))
    line = dependency_line(err, "mujoco-core", "9.9")
    assert line.startswith("mujoco-core 9.9 failed: RuntimeError: enum layout changed")
    assert failing_dependency(_raise_inside("teleop.plants.x")) is None  # teleop's own bug
    assert failing_dependency(_raise_inside("json.decoder")) is None  # the standard library


_PATCHED = """
import sys
import pinocchio
scope = {"__name__": "pinocchio.patched"}
exec("def crba(*a, **k):\\n    raise RuntimeError('changed under us')", scope)
pinocchio.crba = scope["crba"]
from teleop.cli.main import main
sys.exit(main(sys.argv[1:]))
"""


def test_teleop_run_on_a_misbehaving_dependency_is_one_line_exit_1(tmp_path):
    args = ["run", "paper", "--duration", "0.01", "--no-plots", "--out", "out"]
    done = subprocess.run([sys.executable, "-c", _PATCHED, *args], capture_output=True,
                          text=True, timeout=300, cwd=tmp_path)  # fmt: skip
    assert done.returncode == 1, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in done.stderr, done.stderr
    assert lines[0].startswith("teleop run: error: pin ") and "changed under us" in lines[0]
    assert not (tmp_path / "out").exists()
