"""Write the notebooks (no outputs) from the cells below: python make_notebooks.py."""

from pathlib import Path

import nbformat as nbf

HERE = Path(__file__).resolve().parent

PAPER = [
    (
        "md",
        """# Reproducing Section 5 of the paper

The paper's pair: a 2-dof PHANToM Omni master, a virtual planar 3R slave, the paper's gains,
observer, wall and null-space gain (`teleop/configs/paper.toml`). Set up, run, look.""",
    ),
    (
        "code",
        """import tempfile
from pathlib import Path

import numpy as np
from IPython.display import Image, display

from teleop.configs import PairConfig
from teleop.simulation import Scenario
from teleop.viz.animation import animation_cell
from teleop.viz.plots import write_figures""",
    ),
    ("md", "## Set up and run (30 s of simulated time, mode `paper`)"),
    (
        "code",
        """scenario = Scenario.from_config(PairConfig.load("paper"))
result = scenario.run()
summary = scenario.summary(result)
keys = ("coordination_error_m", "max_abs_tau1_Nm", "max_abs_tau2_Nm", "wall_contact_s")
{k: summary[k] for k in keys}""",
    ),
    ("md", "## The paper's claims"),
    (
        "code",
        """log = result.log
t, q2 = log.column("t"), log.block("q2")
after5 = t >= 5
max_torque = max(summary["max_abs_tau1_Nm"], summary["max_abs_tau2_Nm"])
claims = {
    "coordination error after 15 s < 1 mm": summary["coordination_error_m"]["settled"] < 1e-3,
    "every joint torque < 2.2 N m": max_torque < 2.2,
    "|theta22 - theta23| < 0.02 rad after 5 s": np.abs(q2[after5, 1] - q2[after5, 2]).max() < 0.02,
    "the slave touches the wall for > 1 s": summary["wall_contact_s"] > 1.0,
    "energy balance closes (< 0.2 %)": summary["energy"]["balance_residual_rel"] < 2e-3,
}
assert all(claims.values()), claims
claims""",
    ),
    ("md", "## The figures (Figs. 4-9 in kind, and energy)"),
    (
        "code",
        """for png in write_figures(log, Path(tempfile.mkdtemp())):
    display(Image(filename=str(png), width=640))""",
    ),
    (
        "md",
        """## The run in 3-D: both arms, their trails, the wall and the wall force

The whole run as a meshcat animation (Open Controls > Animations: play, pause, scrub the
time). The cell is self-contained (no server), so a notebook saved with its outputs still
plays it; `teleop replay DIR --html FILE` writes the same page as a file.""",
    ),
    ("code", "animation_cell(scenario, log, fps=10.0)"),
]

SWAP = [
    (
        "md",
        """# The same controller on another pair

A 3-dof PHANToM Omni master drives a 7-dof Franka Panda (from example-robot-data) in `xyz`.
Nothing is tuned: gains come from natural frequencies and the inertias at the start, the
initial configurations are chosen away from singularities, and the offset between the two
end-effectors is latched at start (relative anchoring).""",
    ),
    (
        "code",
        """import tempfile
from pathlib import Path

from IPython.display import Image, display

from teleop.configs import PairConfig
from teleop.simulation import Scenario
from teleop.viz.plots import coordination_error, end_effector_positions
from teleop.viz.replay import scene_for, show_row

config = PairConfig.from_dict(
    {
        "duration_s": 6.0,
        "task": {"axes": "xyz"},
        "master": {"urdf": "phantom_omni_3dof"},
        "slave": {"urdf": "panda"},
    }
)
scenario = Scenario.from_config(config)
scenario.master, scenario.slave""",
    ),
    (
        "md",
        """Compared with the paper's config only the two URDF names and the task changed.
The computed gains are in the resolved config:""",
    ),
    ("code", """scenario.config["shape"], scenario.config["null_space"]["gain"]"""),
    (
        "code",
        """result = scenario.run()
summary = scenario.summary(result)
assert summary["coordination_error_m"]["settled"] < 1e-3
assert summary["events"]["saturated_ticks"] == 0
summary["coordination_error_m"], summary["events"]""",
    ),
    (
        "code",
        """out = Path(tempfile.mkdtemp())
for figure in (end_effector_positions, coordination_error):
    display(Image(filename=str(figure(result.log, out)), width=640))""",
    ),
    (
        "code",
        """scene = scene_for(scenario)
show_row(scene, result.log, result.log.rows - 1)
scene.jupyter_cell()""",
    ),
    ("code", "scene.close()"),
]

INSIDE = [
    (
        "md",
        """# Inside the decomposition

S, Phi, the locked and shape inertias at one state of the paper's pair, and the two variants
side by side ([docs/decomposition.md](../docs/decomposition.md)).""",
    ),
    (
        "code",
        """import numpy as np

from teleop import Robot
from teleop.decomposition import PassiveDecomposition

np.set_printoptions(precision=5, suppress=True)
master = Robot.from_urdf("phantom_omni_2dof", "ee", "xy", gravity=False)
slave = Robot.from_urdf("planar_3r", "ee", "xy", gravity=False)
rng = np.random.default_rng(0)
s1 = master.update(np.array([0.26, -0.37]), rng.normal(size=2))
s2 = slave.update(np.full(3, 1.57), rng.normal(size=3))""",
    ),
    ("md", "## S = T diag(J1, J2) and its inverse, without any large inverse"),
    (
        "code",
        """d = PassiveDecomposition("paper").decompose(s1, s2)
print("Phi =\\n", d.Phi)
print("S =\\n", d.S)
print("S S_inv =\\n", d.S @ d.S_inv)
print("S_inv == pinv(S):", np.allclose(d.S_inv, np.linalg.pinv(d.S)))""",
    ),
    ("md", "## The inertia of eq. (26) is block-diagonal"),
    (
        "code",
        """M = np.zeros((5, 5))
M[:2, :2], M[2:, 2:] = s1.M, s2.M
print(d.S_inv.T @ M @ d.S_inv)
A, B = d.master.Mb, d.slave.Mb
shape = np.linalg.inv(np.linalg.inv(A) + np.linalg.inv(B))
print("M_L = M1b + M2b:", np.allclose(d.M_L, A + B))
print("M_E = (M1b^-1 + M2b^-1)^-1:", np.allclose(d.M_E, shape))""",
    ),
    ("md", "## The two variants side by side: skew-symmetry and Cbar_LE = -Cbar_EL^T"),
    (
        "code",
        """rows = []
for mode in ("paper", "consistent"):
    dm = PassiveDecomposition(mode).decompose(s1, s2)
    K = dm.Mbar_dot - 2 * dm.Cbar
    rows.append((mode, np.abs(K + K.T).max(), np.abs(dm.C_LE + dm.C_EL.T).max()))
for mode, skew, coupling in rows:
    print(f"{mode:>10s}: max|K + K^T| = {skew:.2e}   max|C_LE + C_EL^T| = {coupling:.2e}")
assert rows[1][1] < 1e-8 and rows[0][1] > 1e-3""",
    ),
    (
        "md",
        """With the Euclidean inverses of the paper the passivity properties fail for n2 > n1;
the inertia-weighted inverses keep them to round-off
([docs/decomposition.md](../docs/decomposition.md) says why).""",
    ),
]

REAL_TIME = [
    (
        "md",
        """# A 1 kHz loop: what a control step costs, and the real-time integrator

The control step against the Pinocchio calls it cannot avoid, the compiled law against the
full decomposition it replaces, and the two integrators side by side on the paper's pair.""",
    ),
    (
        "code",
        """import time

import numpy as np

from teleop.benchmark.control_step_bench import time_step_and_baseline, visited_states
from teleop.configs import PairConfig
from teleop.control import TeleopController
from teleop.simulation import Scenario
from teleop.simulation.summary import energy_figures""",
    ),
    ("md", "## The control step against its Pinocchio baseline (same states, same load)"),
    (
        "code",
        """scenario = Scenario.from_config(PairConfig.load("paper"))
states = visited_states(scenario, 2.0)
step, baseline = time_step_and_baseline(scenario, states, 3000)
print(
    f"step {step.median:.1f} us (p99 {step.p99:.1f}), baseline {baseline.median:.1f} us,"
    f" ratio {step.median / baseline.median:.1f}"
)""",
    ),
    ("md", "## The compiled law gives the torques of the full decomposition"),
    (
        "code",
        """from teleop.control.control_law import ControlLaw


class PythonStandardLaw(ControlLaw):
    \"\"\"Eqs. (32), (35), (37) in numpy against the full decomposition.\"\"\"

    def __init__(self, shape, null_space):
        self.shape, self.null_space = shape, null_space

    def torques(self, d, inputs):
        \"\"\"The torques of the three laws at the decomposition d.\"\"\"
        _, tau_fE = d.split_forces(inputs.tau_h, inputs.tau_e)  # (28)-(29)
        tau_E = d.C_EL @ d.xL_dot - self.shape.kv * d.xE_dot - self.shape.kp * d.xE - tau_fE
        tau_L = d.C_LE @ d.xE_dot
        gains = self.null_space.gains
        tau_n = self.null_space.gradient_torque(inputs.slave)
        tau_null = d.slave.null_torque(inputs.slave.v, tau_n, gains.damping)
        return self.realize(d, tau_L, tau_E, tau_null)


c = scenario.controller
parts = (c.master, c.slave, c.decomposition, c.shape, c.null_space, None, c.mapping)
reference = TeleopController(*parts, saturate=False, law=PythonStandardLaw(c.shape, c.null_space))
compiled = TeleopController(*parts, saturate=False)
q1, v1, q2, v2, tau_e = states[1500]
a = compiled.step(q1, v1, q2, v2, tau_e, 1e-3, np.zeros(2))
b = reference.step(q1, v1, q2, v2, tau_e, 1e-3, np.zeros(2))
print("tau1", a.tau1, b.tau1)
print("tau2", a.tau2, b.tau2)
assert np.allclose(a.tau2, b.tau2, rtol=1e-9, atol=1e-15)""",
    ),
    ("md", "## RK4 and semi-implicit Euler on 10 s of the paper's run"),
    (
        "code",
        """runs = {}
for integrator in ("rk4", "semi_implicit"):
    config = PairConfig.load("paper").with_overrides(duration_s=10.0, integrator=integrator)
    start = time.perf_counter()
    runs[integrator] = Scenario.from_config(config).run()
    wall = time.perf_counter() - start
    residual = energy_figures(runs[integrator].log)["balance_residual_rel"]
    print(f"{integrator:>13s}: {10.0 / wall:5.1f} x real time, energy balance {residual:.1e}")
gap = np.abs(runs["rk4"].log.block("x2") - runs["semi_implicit"].log.block("x2")).max()
print(f"largest gap between the slave paths: {1e3 * gap:.3f} mm")""",
    ),
    (
        "md",
        """RK4 (the default) closes the energy balance to round-off level and costs four dynamics
passes per arm and step; semi-implicit Euler reuses the control tick's dynamics, is first
order, and is the one to use when the simulation has to keep up with a device or a viewer
(`integrator = "semi_implicit"` in a config, `--integrator semi_implicit` on the command line).""",
    ),
]

SWEEPS = [
    (
        "md",
        """# Sweeps: a stability map over the shape gains, on Dask

A sweep spec names a base config, fixed keys and axes over dotted keys (the keys of
`teleop run --set`); every point is checked before anything runs, then each point is a run
folder, computed on a Dask cluster (`teleop sweep SPEC`, here through the Python API). Six
points of the phantom_omni_3dof -> panda pair, 1 s each: natural frequency x damping ratio of
the coordination law (`teleop/configs/sweeps/shape_gains.toml` is the full map).""",
    ),
    (
        "code",
        """import tempfile
from pathlib import Path

from IPython.display import Image, display

from teleop.sweep.maps import write_maps
from teleop.sweep.plan import plan
from teleop.sweep.runner import dask_client, run_sweep
from teleop.sweep.spec import SweepSpec

spec = SweepSpec.from_dict(
    {
        "name": "shape_small",
        "base": {
            "name": "omni3_panda",
            "task": {"axes": "xyz"},
            "master": {"urdf": "phantom_omni_3dof"},
            "slave": {"urdf": "panda"},
        },
        "duration_s": 1.0,
        "integrator": "semi_implicit",
        "axes": {
            "shape.natural_frequency_hz": [20.0, 160.0, 320.0],
            "shape.damping_ratio": [0.05, 4.0],
        },
    }
)
points = plan(spec)  # every point built and resolved: a bad key or value stops here
len(points)""",
    ),
    ("md", "## Run on a LocalCluster of two worker processes"),
    (
        "code",
        """out = Path(tempfile.mkdtemp()) / "sweep"
with dask_client(2, None) as client:  # dask_client(0, "tcp://HOST:8786"): an existing cluster
    report = run_sweep(spec, points, out, client, logs=False, progress=False)
cols = (
    "shape.natural_frequency_hz",
    "shape.damping_ratio",
    "status",
    "coordination_error_rms_m",
    "saturated_ticks",
)
[{k: r[k] for k in cols} for r in report.rows]""",
    ),
    (
        "code",
        """statuses = {
    (r["shape.natural_frequency_hz"], r["shape.damping_ratio"]): r["status"] for r in report.rows
}
assert report.ran == 6 and report.failed == 0
assert statuses[(20.0, 0.05)] == "stable" and statuses[(320.0, 4.0)] == "unstable"
statuses""",
    ),
    ("md", "## The map and the curves (`teleop sweep-plot DIR` draws the same)"),
    (
        "code",
        """for png in write_maps(out):
    display(Image(filename=str(png), width=720))""",
    ),
]

DELAY = [
    (
        "md",
        """# A delayed link: none vs TDPA vs energy tanks

The paper's pair split into a master site and a slave site joined by a delayed link
(`teleop/configs/paper_delayed.toml`, `docs/delay.md`): one-way delays of 0, 8 and 25 ms,
each without a passivity layer (`none`), with the time-domain passivity approach (`tdpa`)
and with energy tanks (`tank`). 16 s of the paper's operator path: the press into the wall
is at 11-16 s.""",
    ),
    (
        "code",
        """import tempfile
from pathlib import Path

from IPython.display import Image, Markdown, display

from teleop.configs import PairConfig
from teleop.simulation import Scenario
from teleop.viz.plots import hand_and_wall_forces, link_energy

DELAYS_MS, METHODS = (0.0, 8.0, 25.0), ("none", "tdpa", "tank")


def run(delay_ms, passivity):
    \"\"\"The log and summary of paper_delayed at one delay [ms] and passivity layer.\"\"\"
    config = PairConfig.load("paper_delayed").with_overrides(
        {
            "link.delay_ms": delay_ms,
            "link.passivity": passivity,
            "integrator": "semi_implicit",
            "duration_s": 16.0,
            "settling_time_s": 10.0,
        }
    )
    scenario = Scenario.from_config(config)
    result = scenario.run()
    return result.log, scenario.summary(result)


runs = {(d, p): run(d, p) for d in DELAYS_MS for p in METHODS}""",
    ),
    ("md", "## The results"),
    (
        "code",
        """def row(delay_ms, passivity, summary):
    \"\"\"One row of the results table.\"\"\"
    link, settled = summary["link"], summary["coordination_error_m"]["settled"]
    return {  # settled is None when a run diverged before the settling time
        "delay [ms]": delay_ms,
        "passivity": passivity,
        "W_link min [J]": round(link["W_link_J"]["min"], 6),
        "E_pc [J]": round(link["E_pc_J"], 6),
        "saturated ticks": summary["events"]["saturated_ticks"],
        "error after 10 s [mm]": settled if settled is None else round(1e3 * settled, 2),
        "wall contact [s]": round(summary["wall_contact_s"], 2),
        "diverged at [s]": (summary["diverged"] or {}).get("time_s"),
    }


table = [row(d, p, s) for (d, p), (_, s) in runs.items()]
lines = ["| " + " | ".join(table[0]) + " |", "|" + "---|" * len(table[0])]
lines += ["| " + " | ".join(str(v) for v in r.values()) + " |" for r in table]
display(Markdown("\\n".join(lines)))""",
    ),
    (
        "code",
        """for method in ("tdpa", "tank"):  # the passivity layers keep the delayed link passive
    summary = runs[(8.0, method)][1]
    assert summary["diverged"] is None and summary["events"]["saturated_ticks"] == 0, method
    assert summary["wall_contact_s"] > 1.0, method
assert runs[(8.0, "tdpa")][1]["link"]["W_link_J"]["min"] >= -1e-9
assert runs[(8.0, "tank")][1]["link"]["H_J"]["min"] >= 0.0
none = runs[(8.0, "none")][1]
assert none["diverged"] is not None or none["link"]["W_link_J"]["min"] < 0.0""",
    ),
    ("md", "## Link energy and the force at the hand, 8 ms one-way, per method"),
    (
        "code",
        """for method in METHODS:
    out = Path(tempfile.mkdtemp())
    log = runs[(8.0, method)][0]
    print(method)
    for png in (link_energy(log, out), hand_and_wall_forces(log, out)):
        display(Image(filename=str(png), width=640))""",
    ),
]

NOTEBOOKS = {
    "01_paper_reproduction.ipynb": PAPER,
    "02_swap_robots.ipynb": SWAP,
    "03_inside_the_decomposition.ipynb": INSIDE,
    "04_real_time.ipynb": REAL_TIME,
    "05_delay.ipynb": DELAY,
    "06_sweeps.ipynb": SWEEPS,
}


def main() -> None:
    """Write every notebook."""
    for name, cells in NOTEBOOKS.items():
        nb = nbf.v4.new_notebook()
        nb.metadata["kernelspec"] = {
            "name": "python3",
            "display_name": "Python 3",
            "language": "python",
        }
        nb.cells = [
            nbf.v4.new_markdown_cell(src) if kind == "md" else nbf.v4.new_code_cell(src)
            for kind, src in cells
        ]
        for k, cell in enumerate(nb.cells):  # stable ids: regenerating changes nothing
            cell.id = f"cell-{k:02d}"
        nbf.write(nb, HERE / name)


if __name__ == "__main__":
    main()
