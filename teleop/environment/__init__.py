"""teleop.environment."""
