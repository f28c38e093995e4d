"""Mapping the master's workspace onto the slave's: scale, rotation, offset, anchoring."""

from teleop.mapping.workspace_mapping import ANCHORINGS, WorkspaceMapping, rotation_from_rpy

__all__ = ["ANCHORINGS", "WorkspaceMapping", "rotation_from_rpy"]
