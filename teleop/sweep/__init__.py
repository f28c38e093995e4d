"""Sweeps: many runs of one config over a grid or random points of dotted keys, on Dask.

A spec (:mod:`teleop.sweep.spec`) names a base config, fixed overrides and axes; every point
is validated before anything runs (:mod:`teleop.sweep.plan`), run as a normal run folder on a
Dask cluster (:mod:`teleop.sweep.runner`), gathered into a results table
(:mod:`teleop.sweep.results`) and drawn as stability maps (:mod:`teleop.sweep.maps`);
``--resume`` finishes only the sweep that started a folder (:mod:`teleop.sweep.resume`).
"""
