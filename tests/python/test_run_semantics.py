"""`obtea run --world stdio` against scripted worlds (no simulation, so no obtea_rs needed):
the `--events` lines match docs/events.schema.json, a preempted running action is named in the
next `act`'s `halt`, the replan after the retry bound leaves the failed action out, `done`
carries the executed cost and the act count, and a world that reports success without any
change is warned about and ends the run (exit 5) instead of getting the action 10 000 times."""

import json
import pathlib
import subprocess
import sys

import jsonschema

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from conftest import REPO, obtea_bin  # noqa: E402

# G(t) directly from P(t) by Slow (cost 1), or by MakeQ then Fast (cost 1 + 2).
TWO_WAYS = (REPO / "crates" / "obtea-exec" / "tests" / "two_ways.toml").read_text()

EFFECTS = {"Slow(t)": ["G(t)"], "MakeQ(t)": ["Q(t)"], "Fast(t)": ["G(t)"]}


def drive(tmp_path, answer):
    """Runs obtea with a world whose answer to the n-th act (1-based) is `answer(n, msg)`;
    returns (exit code, messages obtea sent, events, other stderr lines)."""
    sc = tmp_path / "two-ways.toml"
    sc.write_text(TWO_WAYS)
    p = subprocess.Popen([str(obtea_bin()), "run", str(sc), "--goal", "G(t)", "--events", "--world-timeout", "10"],
                         stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    sent, n = [], 0
    for line in p.stdout:
        m = json.loads(line)
        sent.append(m)
        if m["type"] == "hello":
            reply = {"type": "ready", "version": 1}
        elif m["type"] == "act":
            n += 1
            reply = answer(n, m)
        else:
            break
        p.stdin.write(json.dumps(reply) + "\n")
        p.stdin.flush()
    p.stdin.close()
    err = p.stderr.read()
    code = p.wait(timeout=30)
    lines = err.splitlines()
    events = [json.loads(x) for x in lines if x.startswith("{")]
    return code, sent, events, [x for x in lines if not x.startswith("{")]


def check_schema(events):
    schema = json.loads((REPO / "docs" / "events.schema.json").read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    for e in events:
        jsonschema.validate(e, schema)


def test_preempted_action_is_halted_and_failed_action_left_out(tmp_path):
    # Slow runs once, then fails every time: after 3 failures the replan avoids it.
    def answer(n, m):
        if m["action"] == "Slow(t)":
            return {"type": "result", "seq": m["seq"], "status": "running" if n == 1 else "failure"}
        return {"type": "result", "seq": m["seq"], "status": "success", "changes": {"add": EFFECTS[m["action"]]}}

    code, sent, events, _ = drive(tmp_path, answer)
    assert code == 0
    check_schema(events)
    acts = [m for m in sent if m["type"] == "act"]
    assert [m["action"] for m in acts] == ["Slow(t)"] * 4 + ["MakeQ(t)", "Fast(t)"]
    replans = [e for e in events if e["event"] == "replan" and e["reason"]["kind"] == "action_failed"]
    assert len(replans) == 1 and replans[0]["without_failed_action"] is True
    done = sent[-1]
    assert done == {"type": "done", "outcome": "success", "ticks": 6, "replans": 1, "actions_done": 2, "cost": 3}


def test_a_running_action_the_tree_leaves_is_named_in_halt(tmp_path):
    # While Slow runs, P(t) is lost and Q(t) appears: the tree moves to Fast and halts Slow.
    def answer(n, m):
        if m["action"] == "Slow(t)":
            return {"type": "result", "seq": m["seq"], "status": "running", "changes": {"add": ["Q(t)"], "del": ["P(t)"]}}
        return {"type": "result", "seq": m["seq"], "status": "success", "changes": {"add": EFFECTS[m["action"]]}}

    code, sent, events, _ = drive(tmp_path, answer)
    assert code == 0
    check_schema(events)
    acts = [m for m in sent if m["type"] == "act"]
    assert acts[1] == {"type": "act", "seq": 2, "action": "Fast(t)", "halt": "Slow(t)"}
    assert "halt" not in acts[0] and "halt" not in sent[-1]
    assert any(e["event"] == "action_halted" and e["action"] == "Slow(t)" for e in events)


def test_success_without_change_is_warned_once_then_ends_with_exit_5(tmp_path):
    code, sent, events, notes = drive(tmp_path, lambda n, m: {"type": "result", "seq": m["seq"], "status": "success"})
    assert code == 5
    check_schema(events)
    assert len([m for m in sent if m["type"] == "act"]) == 4
    assert sent[-1]["outcome"] == "no_effect"
    assert len([x for x in notes if x.startswith("warning:") and "nothing changed" in x]) == 1
    assert any("without any change" in x for x in notes)
