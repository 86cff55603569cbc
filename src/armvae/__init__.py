"""Disentangling VAEs on robot-arm trajectories: the library shared by the workflow and notebooks."""
