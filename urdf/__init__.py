"""URDF files shipped with teleop, installed as the package ``teleop.urdf``.

``generate.py`` writes the paper's robots from the printed parameters
(``docs/paper_models.md``). From a source tree without an install the files are found beside
the ``teleop/`` folder (``teleop.robot.urdf_loading.packaged_urdf_dir``).
"""
