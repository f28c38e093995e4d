"""teleop.decomposition."""
