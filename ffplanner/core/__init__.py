"""The numeric core: one compiled kinematics core (:mod:`.kincore`), kinematics on top of it
(:mod:`.kinematics`), DEM dynamics (:mod:`.dynamics`), time integration
(:mod:`.integrators`), angular momentum and the zero-momentum base attitude
(:mod:`.momentum`), and numba's cache keyed by every kernel source (:mod:`.jit`).

Depends on the model layer only.
"""

from ffplanner.core import jit as _jit  # noqa: F401  (numba's cache keyed by every kernel source)
