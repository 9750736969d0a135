"""Planners: the registry of every planner by name (:mod:`.registry`), the parts a planner
is assembled from (:mod:`.parts`), our kinodynamic RRT (:mod:`.rrt`), OMPL's control
planners (:mod:`.ompl`) and the fixed-base baseline (:mod:`.fixed_base`).
"""
