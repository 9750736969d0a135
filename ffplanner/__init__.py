"""ffplanner: motion planning for free-floating planar space manipulators.

Model / data separation as in Pinocchio, swappable planning parts as in OMPL:

* :mod:`ffplanner.model.loading` — the arm (model YAML loader), :mod:`ffplanner.model.dem` — eq.
(1);
* :mod:`ffplanner.core.kinematics` — DEM forward kinematics, Build SM, inverse kinematics;
* :mod:`ffplanner.core.dynamics`, :mod:`ffplanner.core.integrators` — DEM dynamics and propagation;
* :mod:`ffplanner.model.urdf_write`, :mod:`ffplanner.core.pinocchio_models` — URDFs and Pinocchio
models;
* :mod:`ffplanner.collision` — the paper's SAT and Coal, cross-checked;
* :mod:`ffplanner.planners.rrt` — the kinodynamic RRT, assembled from named parts
  (:mod:`ffplanner.planners.parts`); :mod:`ffplanner.planners.registry` — the planner registry
  (ours, the paper's algorithm, OMPL's), callable as ``ffplanner.solve(scenario,
  planner="birrt", seed=0)``;
* :mod:`ffplanner.tracking` — plans executed by controllers on perturbed robots
  (:func:`execute`, imported lazily);
* :mod:`ffplanner.trajopt` — trajectory optimisation of plans with Crocoddyl (callable:
  ``ffplanner.refine(plan, ...)``, imported lazily).
"""

from typing import Any

from ffplanner._version import __version__
from ffplanner.errors import InputError
from ffplanner.model.dem import DEMParameters, compute_dem
from ffplanner.model.loading import ArmModel, Body, load_model

__all__ = ["ArmModel", "Body", "DEMParameters", "InputError", "__version__", "compute_dem",
           "execute", "load_model", "refine", "solve"]


def __getattr__(name: str) -> Any:
    """``ffplanner.solve`` / ``execute`` without importing their packages up front (PEP 562)."""
    if name == "solve":  # any registered planner by name (ffplanner.planners.registry)
        from ffplanner.planners.registry import solve

        return solve
    if name == "execute":
        from ffplanner.tracking.simulate import execute

        return execute
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def refine(plan: Any, *args: Any, **kwargs: Any) -> Any:
    """Refine a solved plan with Crocoddyl (:func:`ffplanner.trajopt.api.refine`)."""
    from ffplanner.trajopt.api import refine as _refine

    return _refine(plan, *args, **kwargs)
