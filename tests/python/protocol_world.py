"""A world for `obtea run --world stdio` (docs/protocol.md), written as a robot stack would:
start obtea with pipes, answer `hello` with `ready`, answer each `act` with a `result`.

The world is a symbolic simulation of the scenario (obtea_rs.Scenario gives the actions'
preconditions and effects). Hooks let tests disturb it, fail actions, preempt the goal, or break
the protocol. Run as a script for a demonstration:

    python tests/python/protocol_world.py target/release/obtea scenarios/cafe.toml "On(Coffee,Table1)"
"""

import json
import subprocess
import sys

import obtea_rs


class ProtocolWorld:
    def __init__(self, obtea, scenario_path, goal, *extra_args, state_as="full"):
        self.sc = obtea_rs.Scenario.from_file(str(scenario_path))
        self.state = set(self.sc.initial_state)
        self.state_as = state_as  # "full" or "changes"
        self.sent = []  # messages obtea sent, parsed
        self.executed = []
        self.proc = subprocess.Popen(
            [str(obtea), "run", str(scenario_path), "--goal", goal, "--world", "stdio", *map(str, extra_args)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            bufsize=1,
        )

    # -- talking
    def receive(self):
        line = self.proc.stdout.readline()
        if not line:
            return None
        msg = json.loads(line)
        self.sent.append(msg)
        return msg

    def send_line(self, text):
        try:
            self.proc.stdin.write(text + "\n")
            self.proc.stdin.flush()
        except BrokenPipeError:
            pass

    def send(self, msg):
        self.send_line(json.dumps(msg))

    # -- the simulation
    def apply(self, action):
        """Runs `action`; returns its status and the atoms it changed."""
        a = self.sc.action(action)
        ok = all((p[1:] not in self.state) if p.startswith("~") else (p in self.state) for p in a.pre)
        if not ok:
            return "failure"
        self.state -= set(a.delete)
        self.state |= set(a.add)
        self.executed.append(action)
        return "success"

    def result(self, seq, status, before, **extra):
        msg = {"type": "result", "seq": seq, "status": status}
        if self.state_as == "full":
            msg["state"] = sorted(self.state)
        else:
            msg["changes"] = {"add": sorted(self.state - before), "del": sorted(before - self.state)}
        msg.update(extra)
        return msg

    def serve(self, on_act=None, ready=None):
        """Answers until obtea sends done/error or stops. `on_act(world, msg)` may return a
        message dict or a raw string to send instead of the normal result, or None."""
        hello = self.receive()
        assert hello and hello["type"] == "hello", hello
        self.send(ready if ready is not None else {"type": "ready", "version": 1, "state": sorted(self.state)})
        while True:
            msg = self.receive()
            if msg is None or msg["type"] in ("done", "error"):
                break
            assert msg["type"] == "act", msg
            custom = on_act(self, msg) if on_act else None
            if custom == "silent":
                # Stop answering; obtea must time out on its own.
                msg = self.receive()
                break
            if custom is not None:
                self.send_line(custom if isinstance(custom, str) else json.dumps(custom))
                continue
            before = set(self.state)
            self.send(self.result(msg["seq"], self.apply(msg["action"]), before))
        return self.finish()

    def finish(self, timeout=60):
        try:
            self.proc.stdin.close()
        except BrokenPipeError:
            pass
        err = self.proc.stderr.read()
        code = self.proc.wait(timeout=timeout)
        return code, err


if __name__ == "__main__":
    obtea, scenario, goal = sys.argv[1:4]
    w = ProtocolWorld(obtea, scenario, goal, "--events")
    code, err = w.serve()
    print("\n".join(json.dumps(m) for m in w.sent))
    print(err, file=sys.stderr)
    sys.exit(code)
