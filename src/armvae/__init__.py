"""Disentangling VAEs on robot-arm trajectories: the library of the workflow and notebooks."""
