"""Shared helpers for the Python interoperability tests.

The `obtea` binary is `$OBTEA_BIN`, by default `<repo>/target/release/obtea`
(`cargo build --release -p obtea-cli`). Datasets are read from `$OBTEA_DATASETS`, by default
`<repo>/../shared/datasets`. Required Python packages are imported at module level in the test
files, so a missing package is a collection error (a failure), never a skip.
"""

import functools
import json
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
CAFE = REPO / "scenarios" / "cafe.toml"


def obtea_bin():
    path = pathlib.Path(os.environ.get("OBTEA_BIN", REPO / "target" / "release" / "obtea"))
    if not path.exists():
        raise RuntimeError(f"obtea binary not found at {path}: build it with `cargo build --release -p obtea-cli` or set OBTEA_BIN")
    return path


def datasets_dir():
    return pathlib.Path(os.environ.get("OBTEA_DATASETS", REPO.parent / "shared" / "datasets"))


def run_obtea(*args, check=True):
    """Runs the CLI; returns stdout. Raises with stderr if the exit code is not 0 (and check)."""
    p = subprocess.run([str(obtea_bin()), *map(str, args)], capture_output=True, text=True, timeout=120)
    if check and p.returncode != 0:
        raise AssertionError(f"obtea {' '.join(map(str, args))} exited {p.returncode}:\n{p.stderr}")
    return p


def rw_goals():
    """Every item of the RW benchmark files as (file-stem:id, goal)."""
    out = []
    for kind in ("single", "multi", "mix"):
        f = datasets_dir() / "btpg" / f"RW_{kind}_100_processed_data.txt"
        if not f.exists():
            raise RuntimeError(f"dataset file {f} is missing (set OBTEA_DATASETS)")
        item = None
        for line in f.read_text().splitlines():
            line = line.strip()
            if line.isdigit():
                item = int(line)
            elif line.startswith("Goals:"):
                out.append((f"{kind}-{item}", line[len("Goals:"):].strip()))
    return out


@functools.lru_cache(maxsize=None)
def cafe_plan(goal):
    """(btcpp xml, py_trees module, tree-json document, reference simulation) for a café goal."""
    # The bare tree: these tests compare it tick for tick with obtea's simulator (the
    # until-goal root of the default export adds the goal check; test_btcpp_tick_contract.py).
    xml = run_obtea("plan", CAFE, "--goal", goal, "--format", "btcpp", "--bare-tree").stdout
    module = run_obtea("plan", CAFE, "--goal", goal, "--format", "py_trees").stdout
    doc = json.loads(run_obtea("plan", CAFE, "--goal", goal, "--format", "tree-json").stdout)
    ref = json.loads(run_obtea("plan", CAFE, "--goal", goal, "--format", "json", "--simulate").stdout)
    return xml, module, doc, ref


class SymbolicState:
    """A Python-side symbolic world built from a tree-json document: conditions read the set of
    true atoms, actions check their preconditions, apply delete then add effects and report that
    they are still running (as obtea's simulator does, so the root is ticked again)."""

    def __init__(self, doc, reset_after=None):
        self.initial = frozenset(doc["initial_state"])
        self.atoms = set(self.initial)
        # A disturbance for reactivity tests: after this many actions, the world is put back to
        # the initial state (once).
        self.reset_after = reset_after
        self.actions = {a["id"]: a for a in doc["actions"]}
        self.conditions = dict(doc["conditions"])
        self.executed = []
        self.cost = 0
        self.condition_ticks = 0
        self.inapplicable = None

    def holds(self, literal):
        self.condition_ticks += 1
        if literal.startswith("~"):
            return literal[1:] not in self.atoms
        return literal in self.atoms

    def execute(self, action_id):
        """True if the action ran, False if its preconditions did not hold."""
        a = self.actions[action_id]
        if not all((p[1:] not in self.atoms) if p.startswith("~") else (p in self.atoms) for p in a["pre"]):
            self.inapplicable = a["name"]
            return False
        self.atoms.difference_update(a["del"])
        self.atoms.update(a["add"])
        self.executed.append(a["name"])
        self.cost += a["cost"]
        if self.reset_after is not None and len(self.executed) == self.reset_after:
            self.atoms = set(self.initial)
            self.reset_after = None
        return True


@pytest.fixture
def symbolic_state():
    return SymbolicState
