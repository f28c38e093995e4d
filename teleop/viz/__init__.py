"""Seeing a run: the meshcat scene of both arms, replay, and the paper's figures as plots."""
