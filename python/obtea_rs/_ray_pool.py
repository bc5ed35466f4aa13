"""The Ray backend of :mod:`obtea_rs.parallel`: worker actors and the pool that feeds them
(documented in :mod:`obtea_rs.ray`, which users import). Imports Ray."""

from __future__ import annotations

import os
import pickle
from typing import Any

import ray
from ray import cloudpickle

from ._workers import Lost, WorkerState

ACTOR_OPTIONS = {"num_cpus": 1, "max_restarts": 0, "max_task_retries": 0, "enable_task_events": False}
"""Defaults of each worker actor (``actor_options`` overrides them). Task events (what the
dashboard and ``ray list tasks`` show per call) are off: a batch of thousands of chunk calls
does not need them, and each reported event costs the actor, the driver and the GCS CPU time;
``actor_options={"enable_task_events": True}`` brings them back."""

LOCAL_RUNTIME = {
    "include_dashboard": False,
    "_system_config": {"max_direct_call_object_size": 8 << 20},
}
"""What :func:`start_local` passes to ``ray.init``. No dashboard (nothing watches a batch job).
A chunk's results are one blob of a few hundred KB; above ``max_direct_call_object_size``
(100 KB by default) Ray puts an actor's return value in the shared-memory object store, which
cost the raylet about half a millisecond of CPU per chunk here, besides the actor's and the
driver's share (on the 810 BTPG goals the raylet's CPU per pass went from 16–21 ms to 4–6 ms
with this setting); below it the value comes back inline in the call's reply. 8 MiB keeps
every chunk's results inline."""


def start_local(**options) -> None:
    """``ray.init`` of a new local runtime with :data:`LOCAL_RUNTIME` (`options` override it;
    a ``_system_config`` given is merged into it). Not for connecting to a cluster: Ray takes
    ``_system_config`` only from the process that starts the runtime."""
    config = {**LOCAL_RUNTIME["_system_config"], **options.pop("_system_config", {})}
    ray.init(**{**LOCAL_RUNTIME, **options, "_system_config": config})


# Errors meaning "the worker (or the object holding its result) is gone", not "the item failed".
# OutOfMemoryError is what `ray.get` raises when Ray's memory monitor killed the actor's worker
# (the node ran low on memory): its chunk is resubmitted item by item like any lost worker's,
# and an item that runs its actor out of memory every time is given up after `max_attempts`.
_LOST = tuple(
    getattr(ray.exceptions, n)
    for n in (
        "RayActorError", "ActorDiedError", "ActorUnavailableError", "WorkerCrashedError", "ObjectLostError", "NodeDiedError",
        "OutOfMemoryError",
    )
    if hasattr(ray.exceptions, n)
)


def _dumps(value) -> bytes:
    """A worker's results: `pickle.dumps`, or Ray's cloudpickle for what plain pickle refuses
    (a class the driver's script defined, which reached the actor by value, or a lambda).
    Plain pickle first: cloudpickle's per-object hook made it up to 2.5 times slower on a chunk
    of plan results."""
    try:
        return pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL)
    except (pickle.PicklingError, AttributeError, TypeError):
        return cloudpickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL)


class _Worker:
    """One actor: the scenarios, grounded once, and the tasks' per-worker states.

    Calls carry pickled bytes both ways rather than Python objects: Ray serialises an argument
    or a return value object by object (msgpack with a pickle per non-basic object), which for a
    chunk of items or results costs several times one `pickle.dumps` of the whole, and bytes pass
    through it as they are. The task's bytes also key its per-worker state. (`_dumps` falls back
    to Ray's cloudpickle, as Ray would, so tasks and values defined in a script's ``__main__``
    travel.)"""

    def __init__(self, scenarios, index: int):
        self._state = WorkerState(scenarios, index, f"ray-{index}")
        self._tasks: dict[bytes, Any] = {}

    def run(self, task: bytes, chunk: bytes) -> bytes:
        if task not in self._tasks:
            if len(self._tasks) >= 8:
                self._tasks.clear()
            self._tasks[task] = pickle.loads(task)
        out = self._state.run_chunk(self._tasks[task], pickle.loads(chunk), key=task)
        return _dumps(out)


_RemoteWorker = ray.remote(_Worker)


class RayPool:
    """The :class:`obtea_rs.parallel.Pool` of Ray actors; at most two chunks queued per actor
    by the driver's window, sent to the actor with the fewest in flight."""

    name = "ray"
    # An actor's death also fails the calls queued behind the one that killed it.
    isolates_failures = False

    def __init__(self, scenarios, workers: int | None = None, *, address: str | None = None, actor_options: dict | None = None):
        if not ray.is_initialized():
            if address is None and not os.environ.get("RAY_ADDRESS"):
                start_local()
            else:  # a cluster's settings are its own (ray.init refuses _system_config there)
                ray.init(address=address)
        self.workers = workers or max(1, int(ray.cluster_resources().get("CPU", 1)))
        self._options = {**ACTOR_OPTIONS, **(actor_options or {})}
        # Passed by value (small documents, inlined in the actor's creation task) rather than
        # put in the object store, so a restarted actor can always re-read them.
        self._scenarios = scenarios
        self._actors = [self._spawn(i) for i in range(self.workers)]
        self._in_flight = [0] * self.workers
        self._where: dict[Any, tuple[int, Any]] = {}
        self._task: tuple[Any, bytes] | None = None

    def _spawn(self, i: int):
        return _RemoteWorker.options(**self._options).remote(self._scenarios, i)

    def _task_bytes(self, task) -> bytes:
        if self._task is None or self._task[0] is not task:
            self._task = (task, cloudpickle.dumps(task, protocol=pickle.HIGHEST_PROTOCOL))
        return self._task[1]

    def submit(self, task, chunk):
        i = min(range(self.workers), key=lambda k: self._in_flight[k])
        actor = self._actors[i]
        # Items by cloudpickle (small): plain pickle would write a class of the script's
        # ``__main__`` by reference, which the actor cannot resolve.
        ref = actor.run.remote(self._task_bytes(task), cloudpickle.dumps(chunk, protocol=pickle.HIGHEST_PROTOCOL))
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
                blob = ray.get(ref)
            except _LOST as e:
                out.append((ref, Lost(f"ray actor {i} died: {type(e).__name__}")))
                if actor is self._actors[i]:
                    self._replace(i)
                continue
            except ray.exceptions.RayTaskError as e:
                out.append((ref, e.as_instanceof_cause() if hasattr(e, "as_instanceof_cause") else e))
                continue
            try:
                out.append((ref, pickle.loads(blob)))
            except Exception as e:  # a result that cannot be unpickled here fails its chunk
                out.append((ref, e))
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
