"""`BehaviorTree.to_py_trees`: a live py_trees tree, built by the exported module itself.

The module text of `BehaviorTree.to_py_trees_module()` is executed and its `create_root(check,
act)` called, so the live tree is exactly what the export gives (composites with
`memory=False`, one Condition leaf per literal). py_trees is imported only here, on demand.
"""

from __future__ import annotations

import types
from typing import Any, Callable


def _import_py_trees():
    try:
        import py_trees
    except ImportError as e:
        raise ImportError(
            "BehaviorTree.to_py_trees needs py_trees 2.x (`pip install py_trees`); "
            "BehaviorTree.to_py_trees_module() gives the module text without it"
        ) from e
    return py_trees


def _action_status(py_trees, name: str, v: Any):
    """What `tick_with` accepts, as a py_trees Status."""
    St = py_trees.common.Status
    if isinstance(v, St):
        return v
    if v is None:
        return St.RUNNING
    from ._obtea_rs import Status

    if isinstance(v, Status):
        return {Status.SUCCESS: St.SUCCESS, Status.FAILURE: St.FAILURE, Status.RUNNING: St.RUNNING}[v]
    if isinstance(v, bool):
        return St.SUCCESS if v else St.FAILURE
    if isinstance(v, str):
        s = {"success": St.SUCCESS, "failure": St.FAILURE, "running": St.RUNNING}.get(v.lower())
        if s is None:
            raise ValueError(
                f"action callback returned {v!r} for {name}; expected 'success', 'failure' or 'running'"
            )
        return s
    raise TypeError(
        f"action callback returned {type(v).__name__} for {name}; expected a Status, a str, a bool or None"
    )


def build(tree, condition_fn: Callable[[str], Any], action_fn: Callable[[str], Any]):
    if not callable(condition_fn) or not callable(action_fn):
        raise TypeError("to_py_trees needs two callables: condition_fn(atom) and action_fn(action)")
    py_trees = _import_py_trees()
    mod = types.ModuleType("obtea_rs_py_trees_export")
    exec(compile(tree.to_py_trees_module(), "<obtea py_trees export>", "exec"), mod.__dict__)

    def act(action: str):
        return _action_status(py_trees, action, action_fn(action))

    return mod.create_root(condition_fn, act)
