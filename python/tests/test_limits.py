"""Hostile arguments from Python get the CLI's answers: ValueError for durations out of range,
refusal of files that are not regular, names checked by the TOML loader's rule, and no panics."""

import os
import pickle
import warnings

import pytest

import obtea_rs


@pytest.mark.parametrize("timeout", [1e20, 1e300, float("inf"), float("nan"), -1.0])
def test_plan_timeout_out_of_range_is_a_value_error(cafe, timeout):
    with pytest.raises(ValueError, match="timeout"):
        obtea_rs.plan(cafe, "Active(AC)", timeout=timeout)


@pytest.mark.parametrize("timeout", [1e300, float("inf"), 0.0])
def test_executor_timeout_out_of_range_is_a_value_error(cafe, timeout):
    with pytest.raises(ValueError, match="timeout"):
        obtea_rs.Executor(cafe, "Active(AC)", observe=lambda: [], act=lambda a: "success", timeout=timeout)


def test_a_year_is_still_a_valid_timeout(cafe):
    assert obtea_rs.plan(cafe, "Active(AC)", timeout=365 * 24 * 3600.0).cost >= 0


def test_observe_returning_none_is_an_error_not_the_initial_state(cafe):
    ex = obtea_rs.Executor(cafe, "Active(AC)", observe=lambda: None, act=lambda a: "success")
    with pytest.raises(TypeError, match="observe\\(\\) returned None"):
        ex.run()


def test_file_readers_refuse_fifos_devices_and_huge_files(tmp_path, repo):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    with pytest.raises(obtea_rs.ScenarioError, match="not a regular file"):
        obtea_rs.Scenario.from_file(fifo)
    with pytest.raises(obtea_rs.ScenarioError):
        obtea_rs.Scenario.from_file("/dev/zero")
    sparse = tmp_path / "sparse.toml"
    with open(sparse, "wb") as f:
        f.truncate(1 << 30)
    with pytest.raises(obtea_rs.ScenarioError, match="bytes"):
        obtea_rs.Scenario.from_file(sparse)
    problem = repo / "scenarios" / "cafe.toml"
    with pytest.raises(obtea_rs.PddlError):
        obtea_rs.Scenario.from_pddl(fifo, problem)
    with pytest.raises(obtea_rs.PddlError):
        obtea_rs.Scenario.from_pddl(problem, fifo)


@pytest.mark.parametrize("bad", ["a b", "", "*", "a,b", "Ev\x1bil"])
def test_build_refuses_names_the_toml_loader_refuses(bad):
    with pytest.raises(obtea_rs.ScenarioError, match="not a valid"):
        obtea_rs.Scenario.build("t", [("x", [bad])], [("P", ["x"])], [("Do", [], [], [], 1)])
    with pytest.raises(obtea_rs.ScenarioError, match="not a valid"):
        obtea_rs.Scenario.build("t", [(bad, ["a"])], [("P", ["x"])], [("Do", [], [], [], 1)])
    with pytest.raises(obtea_rs.ScenarioError, match="not a valid"):
        obtea_rs.Scenario.build("t", [("x", ["a"])], [(bad or "_", ["x"])], [("Do", [], [], [], 1)])


def test_build_escapes_a_control_character_in_its_message():
    with pytest.raises(obtea_rs.ScenarioError) as e:
        obtea_rs.Scenario.build("t", [("x", ["a\x1b[2J"])], [("P", ["x"])], [("Do", [], [], [], 1)])
    assert "\x1b" not in str(e.value)


def test_a_plan_result_with_trailing_bytes_is_refused(cafe):
    r = obtea_rs.plan(cafe, "Active(AC)")
    rebuild, (kind, state) = r.__reduce__()
    scen, summary, goal, tree = state
    assert rebuild(kind, state).cost == r.cost
    with pytest.raises(ValueError, match="trailing"):
        rebuild(kind, (scen, summary + b"\x00", goal, tree))
    damaged = rebuild(kind, (scen, summary, goal, tree + b"\x00"))
    with pytest.raises(ValueError, match="trailing"):
        damaged.tree


def test_max_memory_is_in_mib_like_the_cli(cafe):
    # 1 MiB is too little for nothing here: the goal plans.
    assert obtea_rs.plan(cafe, "Active(AC)", max_memory=64).cost >= 0
    # A value only bytes make sense of is still read as bytes, with a warning.
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        obtea_rs.plan(cafe, "Active(AC)", max_memory=1 << 32)
    assert any(issubclass(x.category, DeprecationWarning) and "MiB" in str(x.message) for x in w)


def test_pickle_round_trip_still_works(cafe):
    r = obtea_rs.plan(cafe, "Active(AC)")
    assert pickle.loads(pickle.dumps(r)).cost == r.cost
