"""ffplanner: motion planning for free-floating planar space manipulators.

Model / data separation as in Pinocchio, swappable planning parts as in OMPL:

* :mod:`ffplanner.model` — the arm (model YAML loader), :mod:`ffplanner.dem` — eq. (1);
* :mod:`ffplanner.kinematics` — DEM forward kinematics, Build SM, inverse kinematics;
* :mod:`ffplanner.dynamics`, :mod:`ffplanner.integrators` — DEM dynamics and propagation;
* :mod:`ffplanner.urdf`, :mod:`ffplanner.pinocchio_models` — URDFs and Pinocchio models;
* :mod:`ffplanner.collision` — the paper's SAT and Coal, cross-checked;
* :mod:`ffplanner.planner` — the kinodynamic RRT, assembled from named parts
  (:mod:`ffplanner.planner.parts`); :mod:`ffplanner.planners` — the planner registry
  (ours, the paper's algorithm, OMPL's), callable as ``ffplanner.solve(scenario,
  planner="birrt", seed=0)``;
* :mod:`ffplanner.tracking` — plans executed by controllers on perturbed robots
  (:func:`execute`, imported lazily);
* :mod:`ffplanner.refine` — trajectory optimisation of plans with Crocoddyl (callable:
  ``ffplanner.refine(plan, ...)``, imported lazily).
"""

from typing import Any

from .dem import DEMParameters, compute_dem
from .errors import InputError
from .model import ArmModel, Body, load_model

__version__ = "0.1.0"

__all__ = ["ArmModel", "Body", "DEMParameters", "InputError", "compute_dem", "execute",
           "load_model"]


def __getattr__(name: str) -> Any:
    """``ffplanner.execute`` without importing the tracking package up front (PEP 562)."""
    if name == "solve":  # any registered planner by name (ffplanner.planners)
        from .planners import solve

        return solve
    if name == "execute":
        from .tracking.simulate import execute

        return execute
    if name == "refine":  # the package, callable as ffplanner.refine(plan, ...)
        import importlib

        return importlib.import_module(".refine", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
