"""Goal sets and instruction datasets over a Ray cluster: the Ray backend of
:mod:`obtea_rs.parallel` (same functions, same records; ``backend="ray"`` is the default here).

Needs Ray (``pip install 'obtea-rs[ray]'``); importing this module without it raises
ImportError. Connect first with ``ray.init(address=...)`` (or ``ray_address="auto"``); when
Ray is not initialised, a local runtime is started (``ray.init(include_dashboard=False)``) and
left running for later calls.

    >>> import ray, obtea_rs
    >>> from obtea_rs import ray as obtea_ray
    >>> ray.init(num_cpus=2, include_dashboard=False)
    >>> cafe = obtea_rs.Scenario.from_file("scenarios/cafe.toml")
    >>> costs = [r.value.cost for r in obtea_ray.plan_goals(cafe, goals, progress=True)]

Each worker is an actor (one CPU by default, ``actor_options`` to change it) built once with
the scenarios (sent as their source documents and re-grounded once per actor), so the scenario
analysis and the planner's precomputation stay in the actor for all its chunks and runs.
An actor that dies is replaced by a new one (built from the same scenarios), and the chunks it
held are submitted again by the driver, keyed by item index (Ray's own restarts and retries
are off: ``max_restarts=0``, ``max_task_retries=0``), so every item is reported exactly once.
"""

from __future__ import annotations

from typing import Any

try:
    import ray
except ImportError as e:  # pragma: no cover - depends on the environment
    raise ImportError("obtea_rs.ray needs Ray: pip install 'obtea-rs[ray]' (or pip install ray)") from e

from . import parallel
from .parallel import (  # noqa: F401 - the records and tasks, re-exported
    InterpretRecord,
    InterpretTask,
    ItemError,
    ItemResult,
    PlanRecord,
    PlanTask,
    Lost,
    WorkerPool,
    WorkerState,
)

ACTOR_OPTIONS = {"num_cpus": 1, "max_restarts": 0, "max_task_retries": 0}
"""Defaults of each worker actor (``actor_options`` overrides them)."""

# Errors meaning "the worker (or the object holding its result) is gone", not "the item failed".
_LOST = tuple(
    getattr(ray.exceptions, n)
    for n in ("RayActorError", "ActorDiedError", "ActorUnavailableError", "WorkerCrashedError", "ObjectLostError", "NodeDiedError")
    if hasattr(ray.exceptions, n)
)


class _Worker:
    """One actor: the scenarios, grounded once, and the tasks' per-worker states."""

    def __init__(self, scenarios, index: int):
        self._state = WorkerState(scenarios, index, f"ray-{index}")

    def run(self, task, chunk):
        return self._state.run_chunk(task, chunk)


_RemoteWorker = ray.remote(_Worker)


class RayPool:
    """The :class:`obtea_rs.parallel.Pool` of Ray actors; at most two chunks queued per actor
    by the driver's window, sent to the actor with the fewest in flight."""

    name = "ray"
    # An actor's death also fails the calls queued behind the one that killed it.
    isolates_failures = False

    def __init__(self, scenarios, workers: int | None = None, *, address: str | None = None, actor_options: dict | None = None):
        if not ray.is_initialized():
            ray.init(address=address, include_dashboard=False)
        self.workers = workers or max(1, int(ray.cluster_resources().get("CPU", 1)))
        self._options = {**ACTOR_OPTIONS, **(actor_options or {})}
        # Passed by value (small documents, inlined in the actor's creation task) rather than
        # put in the object store, so a restarted actor can always re-read them.
        self._scenarios = scenarios
        self._actors = [self._spawn(i) for i in range(self.workers)]
        self._in_flight = [0] * self.workers
        self._where: dict[Any, tuple[int, Any]] = {}

    def _spawn(self, i: int):
        return _RemoteWorker.options(**self._options).remote(self._scenarios, i)

    def submit(self, task, chunk):
        i = min(range(self.workers), key=lambda k: self._in_flight[k])
        actor = self._actors[i]
        ref = actor.run.remote(task, chunk)
        self._in_flight[i] += 1
        self._where[ref] = (i, actor)
        return ref

    def wait(self, handles):
        ready, _ = ray.wait(handles, num_returns=1)
        out = []
        for ref in ready:
            i, actor = self._where.pop(ref)
            self._in_flight[i] -= 1
            try:
                out.append((ref, ray.get(ref)))
            except _LOST as e:
                out.append((ref, Lost(f"ray actor {i} died: {type(e).__name__}")))
                if actor is self._actors[i]:
                    self._replace(i)
            except ray.exceptions.RayTaskError as e:
                out.append((ref, e.as_instanceof_cause() if hasattr(e, "as_instanceof_cause") else e))
        return out

    def _replace(self, i: int):
        try:
            ray.kill(self._actors[i], no_restart=True)
        except Exception:  # already gone
            pass
        self._actors[i] = self._spawn(i)

    def close(self):
        for a in self._actors:
            try:
                ray.kill(a, no_restart=True)
            except Exception:  # already gone
                pass
        self._actors = []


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
