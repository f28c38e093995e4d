"""Every teleop module imports on its own, as the first teleop module of a fresh interpreter.

An import cycle only shows when the cycle is entered at the right module: once another module
has completed the cycle's imports, every later import succeeds. So each module is imported
first in a process of its own: one subprocess imports the third-party libraries teleop uses
(learned from a second subprocess that imports all of teleop), then forks one child per
module (two at a time), before any teleop module is loaded, and the child imports that
module alone. The fork keeps the numpy, Pinocchio, MuJoCo and numba imports out of each
child's cost (about 20 s for the ~180 modules on two cores).
"""

from __future__ import annotations

import json
import os
import pkgutil
import subprocess
import sys
from pathlib import Path

import pytest

import teleop

ROOT = str(Path(teleop.__path__[0]).parent)
#: ``teleop.__main__`` runs the command line when imported; it is a script, not a module.
SCRIPTS = {"teleop.__main__"}
MODULES = sorted(
    name for _, name, _ in pkgutil.walk_packages(teleop.__path__, "teleop.") if name not in SCRIPTS
)

# Imports every module and prints the non-teleop modules it loaded (the preload list).
_DEPENDENCIES = """
import importlib, json, sys
for name in json.loads(sys.argv[1]):
    importlib.import_module(name)
print(json.dumps(sorted(m for m in sys.modules if m != "teleop" and not m.startswith("teleop."))))
"""

# Preloads the dependencies, then imports each module first in a forked child; prints
# {module: error line or ""}.
_FIRST_IMPORTS = """
import importlib, json, os, sys, traceback
modules, preload = json.loads(sys.argv[1]), json.loads(sys.argv[2])
for name in preload:
    try:
        importlib.import_module(name)
    except Exception:
        pass  # a private or platform module: the child imports what it needs itself
assert not any(m == "teleop" or m.startswith("teleop.") for m in sys.modules), "teleop preloaded"
def start(name):
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(read)
        try:
            importlib.import_module(name)
            message = ""
        except BaseException as error:
            message = traceback.format_exception_only(type(error), error)[-1].strip() or "failed"
        os.write(write, message.encode())
        os._exit(0)
    os.close(write)
    return pid, name, read

def finish(pid, name, read):
    _, status = os.waitpid(pid, 0)
    with os.fdopen(read, "rb") as pipe:
        message = pipe.read().decode()
    results[name] = message or (f"child exited with status {status}" if status else "")

results, running = {}, []
for name in modules:  # two children at a time
    running.append(start(name))
    if len(running) == 2:
        finish(*running.pop(0))
for child in running:
    finish(*child)
print(json.dumps(results))
"""


def _python(script: str, *args: str, pycache: Path) -> str:
    """Run a script in a fresh interpreter from the source tree; its last line of stdout.

    Bytecode is cached under ``pycache`` (outside the tree): the dependency run compiles
    teleop's sources once and the forked children read the cache instead of compiling each.
    """
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    code = f"import sys; sys.path.insert(0, {ROOT!r})\n{script}"
    done = subprocess.run(
        [sys.executable, "-X", f"pycache_prefix={pycache}", "-c", code, *args],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=ROOT,
        env=env,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    return done.stdout.strip().splitlines()[-1]


@pytest.fixture(scope="module")
def first_imports(tmp_path_factory) -> dict[str, str]:
    """Each module's error when it is the first teleop module imported ("" if none)."""
    listing, pycache = json.dumps(MODULES), tmp_path_factory.mktemp("pycache")
    preload = _python(_DEPENDENCIES, listing, pycache=pycache)
    return json.loads(_python(_FIRST_IMPORTS, listing, preload, pycache=pycache))


def test_the_walk_finds_the_packages_and_their_modules():
    assert {"teleop.plants.mujoco_plant", "teleop.configs.objects_config"} <= set(MODULES)
    assert len(MODULES) > 100


@pytest.mark.parametrize("module", MODULES)
def test_module_imports_first_in_a_fresh_interpreter(first_imports, module):
    assert first_imports[module] == "", f"import {module} first: {first_imports[module]}"
