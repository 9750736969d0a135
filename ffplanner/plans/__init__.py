"""Plans: the plan type and its file format ``ffplanner.plan/1`` (:mod:`.result`), the
re-simulation of plan files (:mod:`.rollout`), the checks of a plan (:mod:`.checks`) and the
one verification of every solved plan (:mod:`.verify`).

Shared by every planner, the refinement, tracking, the figures, the viewer and bench.
"""
