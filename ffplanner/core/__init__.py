"""The numeric core: one compiled kinematics core (:mod:`.kincore`), kinematics on top of it
(:mod:`.kinematics`), DEM dynamics (:mod:`.dynamics`), time integration
(:mod:`.integrators`), angular momentum and the zero-momentum base attitude
(:mod:`.momentum`), and the numba cache bookkeeping (:mod:`.jit_cache`).

Depends on the model layer only.
"""
