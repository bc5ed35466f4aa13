"""Tasks for test_parallel.py and test_ray.py: a module of its own so worker processes and Ray
actors can import them (the test modules put this directory on the workers' path)."""

from __future__ import annotations

import os
import signal
import time
from dataclasses import dataclass
from pathlib import Path


@dataclass
class Echo:
    """`(item * 2, pid)` after `delay` seconds; raises ValueError for items in `bad`."""

    delay: float = 0.0
    bad: tuple = ()

    def setup(self, scenarios, worker):
        return worker

    def run(self, worker, item):
        if item in self.bad:
            raise ValueError(f"item {item} is bad")
        time.sleep(self.delay)
        return item * 2, os.getpid()


@dataclass
class DieOn:
    """Kills its worker process on item `target`: once (while `marker` does not exist) or,
    without a marker, every time."""

    target: int
    marker: str | None = None

    def setup(self, scenarios, worker):
        return None

    def run(self, state, item):
        if item == self.target:
            if self.marker is None:
                os._exit(3)
            if not Path(self.marker).exists():
                Path(self.marker).write_text("died once")
                os._exit(3)
        time.sleep(0.01)
        return item * 2


@dataclass
class HogOn:
    """Allocates and touches `nbytes` on item `target`, then holds them `hold` seconds (long
    enough for Ray's memory monitor to kill the worker): once (while `marker` does not exist)
    or, without a marker, every time."""

    target: int
    nbytes: int
    marker: str | None = None
    hold: float = 30.0

    def setup(self, scenarios, worker):
        return None

    def run(self, state, item):
        if item == self.target and (self.marker is None or not Path(self.marker).exists()):
            if self.marker is not None:
                Path(self.marker).write_text("ran out of memory once")
            block = bytearray(self.nbytes)
            for i in range(0, self.nbytes, 4096):
                block[i] = 1
            time.sleep(self.hold)
            return "not killed"
        return item * 2


def memory_in_use() -> tuple[int, int]:
    """(bytes in use, total bytes) of this machine, as Ray's memory monitor counts them."""
    info = dict(line.split(":", 1) for line in Path("/proc/meminfo").read_text().splitlines())
    kib = {k: int(v.split()[0]) * 1024 for k, v in info.items() if k in ("MemTotal", "MemAvailable")}
    return kib["MemTotal"] - kib["MemAvailable"], kib["MemTotal"]


def kill_first_worker(results) -> tuple[list, int]:
    """Consumes `results` of an Echo run, SIGKILLing the worker of the first result as soon
    as it arrives; returns every result and the killed pid."""
    seen, killed = [], None
    for r in results:
        seen.append(r)
        if killed is None:
            killed = r.value[1]
            os.kill(killed, signal.SIGKILL)
    return seen, killed


@dataclass
class Closure:
    """Returns a lambda (which plain pickle refuses to write) adding the item."""

    def setup(self, scenarios, worker):
        return None

    def run(self, state, item):
        return lambda x: x + item


@dataclass
class DieAlwaysAndOnItsSecondRun:
    """Kills its worker process on item `always`, every time, and on item `second` the second
    time it runs (counted in `counter`, a file): a neighbour that dies once while running alone."""

    always: int
    second: int
    counter: str

    def setup(self, scenarios, worker):
        return None

    def run(self, state, item):
        if item == self.always:
            os._exit(3)
        if item == self.second:
            path = Path(self.counter)
            runs = int(path.read_text()) + 1 if path.exists() else 1
            path.write_text(str(runs))
            if runs == 2:
                os._exit(3)
        return item * 2
