"""The planning problem: scenario files (:mod:`.scenario`), the goal region of a scenario
(:mod:`.goal`) and the planner options a scenario carries (:mod:`.options`).

Depends on the model and core layers; imports no planner.
"""
