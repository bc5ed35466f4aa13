"""`obtea run --world stdio` driven end to end by a Python world (protocol_world.py): normal
runs (full state and changes), disturbances, action failures, goal preemption, and every way a
world can break the protocol — each must end with exit code 10 and an `error` message, never a
hang."""

import json
import pathlib
import sys
import time

import obtea_rs  # noqa: F401  (the world's simulation needs it; missing = collection error)

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from conftest import CAFE, obtea_bin  # noqa: E402
from protocol_world import ProtocolWorld  # noqa: E402

GOAL = "On(Coffee,Table1)"


def world(*args, goal=GOAL, **kw):
    return ProtocolWorld(obtea_bin(), CAFE, goal, "--world-timeout", "5", *args, **kw)


def events(stderr):
    return [json.loads(line) for line in stderr.splitlines() if line.startswith("{")]


def test_full_state_run_reaches_the_goal():
    w = world()
    code, err = w.serve()
    assert code == 0, err
    hello, done = w.sent[0], w.sent[-1]
    assert hello["protocol"] == "obtea-world" and hello["version"] == 1 and hello["scenario"] == "cafe"
    # `ticks` counts act messages; no action failed, so each was done once.
    assert {k: done[k] for k in ("type", "outcome", "ticks", "replans", "actions_done")} == {
        "type": "done", "outcome": "success", "ticks": len(w.executed), "replans": 0, "actions_done": len(w.executed)}
    assert done["cost"] >= len(w.executed) and "halt" not in done
    assert w.sc.parse_goal(GOAL).holds(w.state)
    assert [m["seq"] for m in w.sent if m["type"] == "act"] == list(range(1, len(w.executed) + 1))


def test_changes_and_a_covered_disturbance_need_no_replan():
    # After the first action someone carries the robot back to the bar: the tree still has a
    # condition for that, so obtea goes on without replanning.
    def disturb(w, msg):
        before = set(w.state)
        status = w.apply(msg["action"])
        if msg["seq"] == 2:
            w.state = {a for a in w.state if not a.startswith("RobotNear(")} | {"RobotNear(Bar)"}
        return w.result(msg["seq"], status, before)

    w = world("--events", state_as="changes")
    code, err = w.serve(on_act=disturb)
    assert code == 0, err
    assert w.sent[-1]["replans"] == 0
    assert w.sc.parse_goal(GOAL).holds(w.state)
    assert not [e for e in events(err) if e["event"] == "tree_failed"]


def test_repeated_failures_replan_and_running_actions_continue():
    calls = {"n": 0}

    def flaky(w, msg):
        calls["n"] += 1
        before = set(w.state)
        if calls["n"] <= 3:
            return w.result(msg["seq"], "failure", before)
        if calls["n"] == 4:
            return w.result(msg["seq"], "running", before)
        return None

    w = world("--events", "--retry-bound", "2")
    code, err = w.serve(on_act=flaky)
    assert code == 0, err
    ev = events(err)
    failed = [e for e in ev if e["event"] == "tree_failed"]
    assert len(failed) == 1 and failed[0]["reason"]["kind"] == "action_failed"
    assert failed[0]["reason"]["attempts"] == 3
    assert [e["reason"]["kind"] for e in ev if e["event"] == "replan"] == ["initial", "action_failed"]
    # The running action was sent again (continued), then completed.
    acts = [m["action"] for m in w.sent if m["type"] == "act"]
    assert acts[3] == acts[4]
    assert w.sent[-1]["outcome"] == "success" and w.sent[-1]["replans"] == 1


def test_a_new_goal_preempts_the_running_one():
    def preempt(w, msg):
        before = set(w.state)
        status = w.apply(msg["action"])
        extra = {"goal": "Active(AC)"} if msg["seq"] == 1 else {}
        return w.result(msg["seq"], status, before, **extra)

    w = world("--events")
    code, err = w.serve(on_act=preempt)
    assert code == 0, err
    assert "Active(AC)" in w.state
    assert [e["goal"] for e in events(err) if e["event"] == "goal_changed"] == ["Active(AC)"]


def expect_protocol_error(w, code, err, *needles):
    assert code == 10, err
    assert w.sent[-1]["type"] == "error", w.sent
    for n in needles:
        assert n in w.sent[-1]["message"], w.sent[-1]["message"]
        assert n in err


def test_malformed_json_is_a_protocol_error_with_its_column():
    w = world()
    code, err = w.serve(on_act=lambda w, m: '{"type": "result", "seq": 1, status: "success"}')
    expect_protocol_error(w, code, err, "world message 2", "not valid JSON at column")


def test_out_of_order_and_wrong_seq():
    w = world()
    code, err = w.serve(on_act=lambda w, m: {"type": "ready", "version": 1})
    expect_protocol_error(w, code, err, "expected `result`, got `ready`")
    w = world()
    code, err = w.serve(on_act=lambda w, m: {"type": "result", "seq": m["seq"] + 1, "status": "success"})
    expect_protocol_error(w, code, err, "seq 2", "seq 1")
    w = world()
    code, err = w.serve(ready={"type": "result", "seq": 0, "status": "success"})
    expect_protocol_error(w, code, err, "expected `ready`, got `result`")


def test_bad_fields_unknown_atoms_and_versions():
    cases = [
        (lambda w, m: {"type": "result", "seq": m["seq"], "status": "done"}, "unknown variant"),
        (lambda w, m: {"type": "result", "seq": m["seq"], "status": "success", "colour": 1}, "unknown field"),
        (lambda w, m: {"type": "result", "seq": m["seq"], "status": "success", "state": [], "changes": {}}, "not both"),
        (lambda w, m: {"type": "result", "seq": m["seq"], "status": "success", "state": ["RobotNear(Bra)"]}, "did you mean `RobotNear(Bar)`"),
        (lambda w, m: {"type": "telemetry"}, "unknown message type `telemetry`"),
        (lambda w, m: "[1, 2]", "a message is a JSON object"),
        (lambda w, m: {"type": "result", "seq": m["seq"], "status": "success", "goal": "On(Cofee,Table1)"}, "bad `goal`"),
    ]
    for on_act, needle in cases:
        w = world()
        code, err = w.serve(on_act=on_act)
        expect_protocol_error(w, code, err, needle)
    w = world()
    code, err = w.serve(ready={"type": "ready", "version": 2})
    expect_protocol_error(w, code, err, "protocol version 2")


def test_a_silent_world_times_out_and_a_closed_one_is_detected():
    w = ProtocolWorld(obtea_bin(), CAFE, GOAL, "--world-timeout", "0.5")
    t0 = time.monotonic()
    code, err = w.serve(on_act=lambda w, m: "silent")
    assert time.monotonic() - t0 < 30
    expect_protocol_error(w, code, err, "did not answer within 0.5 s")
    w = world()
    assert w.receive()["type"] == "hello"
    code, err = w.finish()  # closes obtea's stdin without answering
    assert code == 10 and "closed the connection" in err
