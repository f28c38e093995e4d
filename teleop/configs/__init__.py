"""teleop.configs."""
