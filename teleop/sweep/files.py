"""The file names of a sweep folder that readers outside the sweep need (no heavy imports).

``teleop plot``/``replay``/``summary`` refuse a sweep folder or a failed sweep point by these
names (:mod:`teleop.simulation.run_folder`) without loading Dask (:mod:`teleop.sweep.runner`).
"""

#: A sweep folder's spec, as the sweep ran it.
SWEEP_FILE = "sweep.toml"
#: What a sweep point that raised holds instead of a summary: its cause and traceback.
FAILURE_FILE = "failure.json"
