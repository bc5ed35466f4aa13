"""Goal sets and instruction datasets over a Ray cluster: the Ray backend of
:mod:`obtea_rs.parallel` (same functions, same records; ``backend="ray"`` is the default here).

Needs Ray (``pip install 'obtea-rs[ray]'``); importing this module without it raises
ImportError. Connect first with ``ray.init(address=...)`` (or ``ray_address="auto"``); when
Ray is not initialised, a local runtime is started (:func:`start_local`: no dashboard, and
chunk results small enough to come back inline, see :data:`LOCAL_RUNTIME`) and left running
for later calls. On a cluster of your own, ``_system_config={"max_direct_call_object_size":
...}`` at ``ray start``/``ray.init`` does the same for chunks whose results exceed 100 KB.

    >>> import obtea_rs
    >>> from obtea_rs import ray as obtea_ray
    >>> obtea_ray.start_local(num_cpus=2)
    >>> cafe = obtea_rs.Scenario.from_file("scenarios/cafe.toml")
    >>> costs = [r.value.cost for r in obtea_ray.plan_goals(cafe, goals, progress=True)]

Each worker is an actor (one CPU by default, ``actor_options`` to change it) built once with
the scenarios (sent as their source documents and re-grounded once per actor), so the scenario
analysis and the planner's precomputation stay in the actor for all its chunks and runs.
An actor that dies is replaced by a new one (built from the same scenarios), and the chunks it
held are submitted again by the driver, keyed by item index (Ray's own restarts and retries
are off: ``max_restarts=0``, ``max_task_retries=0``), so every item is reported exactly once.
Results come back as one pickled blob per chunk (plain pickle, cloudpickle only for what it
refuses), and the actors report no task events (``enable_task_events=False``).
"""

from __future__ import annotations

try:
    import ray  # noqa: F401 - only to fail early, with the install hint
except ImportError as e:  # pragma: no cover - depends on the environment
    raise ImportError("obtea_rs.ray needs Ray: pip install 'obtea-rs[ray]' (or pip install ray)") from e

from . import parallel
from ._ray_pool import ACTOR_OPTIONS, LOCAL_RUNTIME, RayPool, start_local  # noqa: F401 - part of this module's API
from .parallel import (  # noqa: F401 - the records and tasks, re-exported
    InterpretRecord,
    InterpretTask,
    ItemError,
    ItemResult,
    PlanRecord,
    PlanTask,
    WorkerPool,
)

__all__ = [
    "ACTOR_OPTIONS", "LOCAL_RUNTIME", "InterpretRecord", "InterpretTask", "ItemError", "ItemResult", "PlanRecord", "PlanTask",
    "RayPool", "WorkerPool", "interpret_instructions", "map_items", "plan_goals", "start_local", "worker_pool",
]


def worker_pool(scenarios, **options) -> WorkerPool:
    """:class:`obtea_rs.parallel.WorkerPool` of Ray actors."""
    return WorkerPool(scenarios, backend="ray", **options)


def map_items(task, scenarios, items, *, backend: str = "ray", **options):
    """:func:`obtea_rs.parallel.map_items` on Ray."""
    return parallel.map_items(task, scenarios, items, backend=backend, **options)


def plan_goals(scenario, goals, *, backend: str = "ray", **options):
    """:func:`obtea_rs.parallel.plan_goals` on Ray."""
    return parallel.plan_goals(scenario, goals, backend=backend, **options)


def interpret_instructions(scenario, instructions, *, backend: str = "ray", **options):
    """:func:`obtea_rs.parallel.interpret_instructions` on Ray."""
    return parallel.interpret_instructions(scenario, instructions, backend=backend, **options)
