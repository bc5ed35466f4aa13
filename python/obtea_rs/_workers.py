"""The machinery under :mod:`obtea_rs.parallel`: the per-item records, what a worker keeps
(:class:`WorkerState`), the in-process and process-pool backends, and the driver that feeds
chunks to a backend, resubmits the chunks of dead workers and yields one record per item.
(The Ray backend is in ``_ray_pool.py``.)"""

from __future__ import annotations

import collections
import concurrent.futures as cf
import itertools
import multiprocessing
import os
import pickle
import sys
import time
import traceback
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from typing import Any, Protocol

import obtea_rs


class Task(Protocol):
    """Work for the workers: `setup` once per worker (`worker` is its index), `run` per item."""

    def setup(self, scenarios: dict[str, obtea_rs.Scenario], worker: int) -> Any: ...
    def run(self, state: Any, item: Any) -> Any: ...


@dataclass(frozen=True)
class ItemError:
    """Why one item failed: the exception's class name and message, the worker's traceback,
    and the exception itself when it could be pickled (obtea_rs errors can)."""

    type: str
    message: str
    traceback: str = ""
    exception: BaseException | None = None

    @classmethod
    def from_exception(cls, e: BaseException) -> ItemError:
        tb = "".join(traceback.format_exception(type(e), e, e.__traceback__))
        try:
            pickle.loads(pickle.dumps(e))
            exc: BaseException | None = e
        except Exception:  # an exception that cannot cross a process boundary
            exc = None
        return cls(type(e).__name__, str(e), tb, exc)

    def __str__(self) -> str:
        return f"{self.type}: {self.message}"


@dataclass(frozen=True)
class ItemResult:
    """One input item's outcome: `value` (what the task returned) or `error`."""

    index: int
    """Position of the item in the input."""
    item: Any
    value: Any = None
    error: ItemError | None = None
    worker: str = ""
    """Which worker ran it, e.g. ``process-1``, ``ray-0``, ``serial``."""
    pid: int = 0
    """The worker's process id."""
    attempts: int = 1
    """1, or more when workers died while the item was in flight."""
    cpu: float = 0.0
    """CPU seconds the worker's thread spent on the item (``time.thread_time``)."""

    @property
    def ok(self) -> bool:
        return self.error is None



class WorkerState:
    """What a worker keeps: the scenarios (grounded once) and, per task, its `setup` state."""

    def __init__(self, scenarios: dict[str, obtea_rs.Scenario], index: int, name: str):
        self.scenarios, self.index, self.name = scenarios, index, name
        self._states: dict[bytes, Any] = {}

    def run_chunk(self, task: Task, chunk: list[tuple[int, Any]], key: bytes | None = None):
        """`(worker name, pid, [(index, value, error, cpu seconds)])`; item failures are caught
        and kept. `key`: the pickled task, when the caller has it."""
        key = key if key is not None else pickle.dumps(task)
        if key not in self._states:
            if len(self._states) >= 8:  # a long-lived pool running many different tasks
                self._states.clear()
            self._states[key] = task.setup(self.scenarios, self.index)
        state = self._states[key]
        out = []
        for index, item in chunk:
            cpu = time.thread_time()
            try:
                value, error = task.run(state, item), None
            except Exception as e:  # reported per item, never fatal for the run
                value, error = None, ItemError.from_exception(e)
            out.append((index, value, error, time.thread_time() - cpu))
        return self.name, os.getpid(), out


# ---------------------------------------------------------------- pools


class Lost(Exception):
    """The worker running a chunk died; the chunk may be submitted again."""


class WorkerStartError(RuntimeError):
    """The process pool's workers die while starting, before they run any item: most often a
    script that creates the pool at its top level without ``if __name__ == "__main__":`` (each
    worker imports the main module again and tries to start a pool of its own)."""


def _importing_main_in_worker() -> bool:
    """True inside a worker process that multiprocessing's 'spawn' or 'forkserver' start method
    is still bootstrapping, i.e. while it re-imports the parent's main module (the flag
    multiprocessing's own "bootstrapping phase" check reads)."""
    return bool(getattr(multiprocessing.current_process(), "_inheriting", False))


def _guard_advice(method: str, module: str) -> str:
    """What to do, naming the main module's file (`module`: its name in this process)."""
    path = getattr(sys.modules.get(module), "__file__", None) or "the main module"
    return (
        f"Workers are started with multiprocessing's {method!r} method, which imports the main module "
        f"({path}) again in every worker: put the code that creates the pool under "
        '`if __name__ == "__main__":`.'
    )


class Pool(Protocol):
    """What the driver needs of a backend: `submit` a task's chunk, `wait` for at least one,
    where each finished handle maps to what `WorkerState.run_chunk` returned, or to Lost (the
    worker died) or another exception (the chunk could not be run or returned)."""

    workers: int
    name: str
    isolates_failures: bool
    """Whether a worker's death fails only the chunks that worker held."""

    def submit(self, task: Task, chunk: list[tuple[int, Any]]) -> Any: ...
    def wait(self, handles: list[Any]) -> list[tuple[Any, Any]]: ...
    def close(self) -> None: ...


_WORKER: WorkerState | None = None


def _init_process_worker(scenarios, counter):
    global _WORKER
    with counter.get_lock():
        index = counter.value
        counter.value += 1
    _WORKER = WorkerState(scenarios, index, f"process-{index}")


def _run_in_process_worker(task, chunk):
    return _WORKER.run_chunk(task, chunk)


class ProcessPool:
    """A concurrent.futures process pool, re-created when a worker dies (which breaks it and
    fails every chunk in flight: `isolates_failures` is False)."""

    name = "process"
    isolates_failures = False

    # Pools in a row whose every worker died before its initializer ran: past this many, the
    # workers cannot start (a missing main guard does it every time) and the run stops with
    # WorkerStartError. Two, so one worker killed from outside while starting is retried.
    START_FAILURES_BOUND = 2

    def __init__(self, scenarios, workers: int | None, mp_context=None):
        self._ctx = mp_context or multiprocessing.get_context("spawn")
        if _importing_main_in_worker():
            # This process is a worker re-importing a script that creates a pool at its top
            # level: say so here (this worker's stderr) instead of starting workers of its own.
            raise WorkerStartError(
                'WorkerPool(backend="process") was created while a worker process imports the main module. '
                # In the worker, the script being imported is `__mp_main__` (multiprocessing.spawn).
                + _guard_advice("spawn", "__mp_main__")
            )
        self.workers = workers or os.cpu_count() or 1
        self._scenarios = scenarios
        self._pool: cf.ProcessPoolExecutor | None = None
        self._owner: dict[cf.Future, cf.ProcessPoolExecutor] = {}
        self._started = None  # the current pool's count of workers through their initializer
        self._start_failures = 0

    def _executor(self) -> cf.ProcessPoolExecutor:
        if self._pool is None:
            self._started = self._ctx.Value("i", 0)
            self._pool = cf.ProcessPoolExecutor(
                self.workers, mp_context=self._ctx, initializer=_init_process_worker, initargs=(self._scenarios, self._started)
            )
        return self._pool

    def _broke(self, pool):
        """The current `pool` broke: raises WorkerStartError when the pools keep breaking before
        any worker of theirs started, else forgets the pool (the driver resubmits)."""
        if pool is not self._pool:
            return
        started = self._started.value
        self._drop(pool)
        self._start_failures = 0 if started else self._start_failures + 1
        if self._start_failures >= self.START_FAILURES_BOUND:
            raise WorkerStartError(
                f'WorkerPool(backend="process"): every worker process died while starting, before running any item '
                f"({self._start_failures} pools in a row; the workers' own errors are on stderr). "
                + _guard_advice(self._ctx.get_start_method(), "__main__")
            )

    def submit(self, task, chunk):
        try:
            pool = self._executor()
            f = pool.submit(_run_in_process_worker, task, chunk)
        except cf.process.BrokenProcessPool:
            self._drop(pool)
            pool = self._executor()
            f = pool.submit(_run_in_process_worker, task, chunk)
        self._owner[f] = pool
        return f

    def _drop(self, pool):
        """Forgets `pool` if it is the current one (its futures all fail once it broke)."""
        if pool is self._pool:
            pool.shutdown(wait=False, cancel_futures=True)
            self._pool = None

    def wait(self, handles):
        done, _ = cf.wait(handles, return_when=cf.FIRST_COMPLETED)
        out = []
        for f in done:
            e = f.exception()
            pool = self._owner.pop(f)
            if isinstance(e, cf.process.BrokenProcessPool):
                self._broke(pool)
                out.append((f, Lost(str(e) or "a worker process died")))
            else:
                out.append((f, e if e is not None else f.result()))
        return out

    def close(self):
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None


class SerialPool:
    """Runs each chunk at submission, in this process."""

    name = "serial"
    workers = 1
    isolates_failures = True

    def __init__(self, scenarios):
        self._worker = WorkerState(scenarios, 0, "serial")
        self._ids = itertools.count()
        self._done: dict[int, Any] = {}

    def submit(self, task, chunk):
        h = next(self._ids)
        self._done[h] = self._worker.run_chunk(task, chunk)
        return h

    def wait(self, handles):
        return [(h, self._done.pop(h)) for h in handles]

    def close(self):
        pass


# ---------------------------------------------------------------- the driver


@dataclass
class _Chunk:
    items: list[tuple[int, Any]]
    attempts: int = 1
    solo: bool = False
    """Submitted while nothing else ran, so a loss is its own doing."""
    deaths: int = 0
    """Losses blamed on this (single) item: those while it ran alone, or on a pool that
    isolates failures. A loss shared with other items is nobody's yet: it sends them to run
    alone, where the one that kills its worker is found, without charging its neighbours."""


def drive(
    pool: Pool,
    task: Task,
    items: Iterable[Any],
    *,
    chunk_size: int,
    ordered: bool = True,
    max_attempts: int = 3,
    in_flight: int | None = None,
    progress=None,
    close: bool = True,
    total: int | None = None,
) -> Iterator[ItemResult]:
    """Feeds `items` to `task` on `pool` in chunks, at most `in_flight` chunks at a time (default: two per
    worker), resubmitting the chunks of dead workers, and yields one ItemResult per item.

    Chunks have `chunk_size` items; given `total` (how many items there are), they shrink
    towards the end instead (`tail_chunk_size`), so the workers finish together."""
    if max_attempts < 1:
        raise ValueError("max_attempts must be at least 1")
    source = enumerate(items)
    by_index: dict[int, Any] = {}
    pending: dict[Any, _Chunk] = {}
    retry: collections.deque[_Chunk] = collections.deque()
    # Items that were in flight when a worker died. When one death fails every chunk in flight
    # (a process pool breaks as a whole), they run one at a time with nothing else, so a death
    # is blamed on the item that caused it and innocent neighbours are not given up.
    suspects: collections.deque[_Chunk] = collections.deque()
    precise = getattr(pool, "isolates_failures", False)
    finished: dict[int, ItemResult] = {}
    reported: set[int] = set()
    next_index = 0
    window = in_flight or 2 * pool.workers
    exhausted = False
    submitted = 0

    def fill():
        nonlocal exhausted, submitted
        while len(pending) < window:
            if any(c.solo for c in pending.values()):
                return
            if suspects:
                if pending:
                    return  # drain, then run the suspect alone
                chunk = suspects.popleft()
                chunk.solo = True
                pending[pool.submit(task, chunk.items)] = chunk
                return
            if retry:
                chunk = retry.popleft()
            elif not exhausted:
                size = chunk_size if total is None else tail_chunk_size(total - submitted, pool.workers, chunk_size)
                batch = list(itertools.islice(source, size))
                submitted += len(batch)
                if not batch:
                    exhausted = True
                    continue
                by_index.update(batch)
                chunk = _Chunk(batch)
            else:
                return
            pending[pool.submit(task, chunk.items)] = chunk

    def is_new(index: int) -> bool:
        return index >= next_index and index not in reported and index not in finished

    def finish(r: ItemResult):
        if is_new(r.index):
            finished[r.index] = r

    try:
        fill()
        while pending or finished:
            for handle, outcome in pool.wait(list(pending)) if pending else []:
                chunk = pending.pop(handle)
                if isinstance(outcome, Lost):
                    blamed = len(chunk.items) == 1 and (precise or chunk.solo)
                    deaths = chunk.deaths + blamed
                    if blamed and deaths >= max_attempts:
                        (index, item), = chunk.items
                        err = ItemError("WorkerLost", f"the worker died {deaths} times while running this item alone ({outcome})")
                        finish(ItemResult(index, item, error=err, attempts=chunk.attempts))
                    else:  # again, item by item, to isolate the one that kills its worker
                        again = [_Chunk([it], chunk.attempts + 1, deaths=deaths) for it in chunk.items]
                        (retry if precise else suspects).extendleft(reversed(again))
                elif isinstance(outcome, BaseException):
                    err = ItemError.from_exception(outcome)
                    for index, item in chunk.items:
                        finish(ItemResult(index, item, error=err, attempts=chunk.attempts))
                else:
                    worker, pid, values = outcome
                    for index, value, error, cpu in values:
                        if is_new(index):
                            finished[index] = ItemResult(index, by_index[index], value, error, worker, pid, chunk.attempts, cpu)
            fill()
            while finished:
                if ordered:  # every index below next_index is reported
                    r = finished.pop(next_index, None)
                    if r is None:
                        break
                    next_index += 1
                else:
                    r = finished.pop(next(iter(finished)))
                    reported.add(r.index)
                    while next_index in reported:
                        reported.discard(next_index)
                        next_index += 1
                by_index.pop(r.index, None)
                if progress is not None:
                    progress.update(1)
                yield r
    finally:
        if close:
            pool.close()
        if progress is not None:
            progress.close()


def default_chunk_size(n_items: int | None, workers: int) -> int:
    """The largest chunk: half of each worker's share, between 1 and 128 items (16 for
    unsized inputs). Later chunks shrink (`tail_chunk_size`). The cap bounds what a worker's
    death sends back item by item (its two chunks in flight)."""
    if n_items is None:
        return 16
    return max(1, min(128, -(-n_items // (2 * workers))))


def tail_chunk_size(remaining: int, workers: int, largest: int) -> int:
    """Guided self-scheduling: the next chunk takes a `2 * workers`-th of the items not yet
    submitted (two chunks are in flight per worker), at most `largest` and at least an eighth
    of it. Early chunks are large (few calls: on Ray each costs the actor and the driver about
    a millisecond of CPU each); the last ones are small, so when one worker runs out of work
    the others have little left: with fixed chunks a pass ends with one worker idle for up to
    a whole chunk. (On the 810 BTPG goals and 2 workers: 14 calls, against 16 for fixed chunks
    of 51, and a shorter tail; the bounds came from simulating the drive loop with the goals'
    measured planning times and Ray's measured per-call costs.)"""
    smallest = max(1, largest // 8)
    return max(smallest, min(largest, -(-remaining // (2 * workers))))


def progress_bar(progress, total: int | None, desc: str):
    if progress is False or progress is None:
        return None
    if progress is not True:
        return progress  # a tqdm-like object with update() and close()
    try:
        from tqdm import tqdm
    except ImportError:
        # progress=True asked for a bar: say why there is none rather than print nothing.
        import warnings

        warnings.warn("progress=True needs tqdm (pip install tqdm); running without a progress bar", RuntimeWarning, stacklevel=3)
        return None
    return tqdm(total=total, desc=desc, unit="item")
