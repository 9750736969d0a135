"""Trajectory optimisation of plans with Crocoddyl (in progress)."""
