"""URDF files shipped with teleop (installed as ``teleop.urdf``)."""
