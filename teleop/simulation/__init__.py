"""teleop.simulation."""
