"""teleop.operator."""
