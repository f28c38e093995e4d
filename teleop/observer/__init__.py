"""teleop.observer."""
