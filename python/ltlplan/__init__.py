"""ltlplan: hierarchical sampling-based motion planning from LTLf tasks.

>>> import ltlplan
>>> m = ltlplan.Map.from_json("examples/paper.json")          # doctest: +SKIP
>>> res = ltlplan.plan(m, "F(g1 & F g2)", planner="rrt", seed=1)  # doctest: +SKIP
>>> res.status, res.path.shape                                 # doctest: +SKIP
"""

from __future__ import annotations

from . import _core
from ._core import Dfa, decompose, search_product
from .labels import label_trace, visit_run
from .map import Map, MapWarning, ObstacleOutline, ObstacleSpec, OneWaySpec, RegionSpec
from .plan import HIGH_LEVEL, PLANNERS, PlanResult, PlanStatus, default_options, plan

__version__ = "0.1.0"

__all__ = [
    "HIGH_LEVEL",
    "PLANNERS",
    "Dfa",
    "Map",
    "MapWarning",
    "ObstacleOutline",
    "ObstacleSpec",
    "OneWaySpec",
    "PlanResult",
    "PlanStatus",
    "RegionSpec",
    "_core",
    "decompose",
    "default_options",
    "label_trace",
    "plan",
    "search_product",
    "visit_run",
]
