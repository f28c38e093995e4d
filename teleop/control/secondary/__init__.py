"""teleop.control.secondary."""
