"""The compiled kernels: results against numpy, and the rule that keeps numba's cache sound."""

from __future__ import annotations

import importlib
import pkgutil
import subprocess
import sys
import textwrap

import numpy as np
from numba.core.registry import CPUDispatcher

import teleop.jit
from teleop.jit.dynamics_kernel import inertia_solve, joint_acceleration, kinetic_energy
from teleop.jit.saturation_kernel import clip_in_place


def _spd(rng, n: int) -> np.ndarray:
    a = rng.standard_normal((n, n))
    return a @ a.T + 0.1 * np.eye(n)


def test_dynamics_kernels_match_numpy():
    rng = np.random.default_rng(0)
    for n in (1, 2, 3, 6, 7):
        M, C = _spd(rng, n), rng.standard_normal((n, n))
        g, v, tau = rng.standard_normal(n), rng.standard_normal(n), rng.standard_normal(n)
        np.testing.assert_allclose(inertia_solve(M, tau), np.linalg.solve(M, tau), rtol=1e-9)
        expected = np.linalg.solve(M, tau - C @ v - g)
        np.testing.assert_allclose(joint_acceleration(M, C, g, v, tau), expected, rtol=1e-9)
        assert np.isclose(kinetic_energy(M, v), 0.5 * v @ M @ v, rtol=1e-12)


def test_a_singular_inertia_gives_non_finite_numbers_not_garbage():
    assert not np.isfinite(inertia_solve(np.zeros((2, 2)), np.ones(2))).any()


def test_clipping_reports_whether_it_clipped():
    tau = np.array([3.0, -0.5, -4.0])
    assert clip_in_place(tau, np.array([2.0, 1.0, np.inf]))
    np.testing.assert_array_equal(tau, [2.0, -0.5, -4.0])
    assert not clip_in_place(tau, np.array([2.0, 1.0, 5.0]))


def _dispatchers():
    """(module, name, dispatcher) of every compiled function in teleop.jit."""
    for info in pkgutil.iter_modules(teleop.jit.__path__):
        module = importlib.import_module(f"teleop.jit.{info.name}")
        for name, obj in vars(module).items():
            if isinstance(obj, CPUDispatcher) and obj.py_func.__module__ == module.__name__:
                yield module.__name__, name, obj


def test_no_entry_point_is_also_called_from_compiled_code():
    entries = {
        obj
        for module, name, obj in _dispatchers()
        if module.endswith("_kernel") and not name.startswith("_")
    }
    for module, name, obj in _dispatchers():
        for called in obj.py_func.__code__.co_names:
            callee = obj.py_func.__globals__.get(called)
            assert callee not in entries, f"{module}.{name} calls the entry point {called}"


def test_cached_kernels_load_in_a_fresh_process():
    script = textwrap.dedent(
        """
        from teleop.configs import PairConfig
        from teleop.simulation import Scenario
        for integrator in ("semi_implicit", "rk4"):
            config = PairConfig.load("paper").with_overrides(duration_s=0.05, integrator=integrator)
            result = Scenario.from_config(config).run()
            assert result.diverged is None
        print("ok")
        """
    )
    for _ in range(2):  # the first run may fill the cache, the second loads from it
        proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
        assert proc.returncode == 0 and "ok" in proc.stdout, proc.stderr
