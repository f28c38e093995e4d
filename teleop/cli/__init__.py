"""teleop.cli."""
