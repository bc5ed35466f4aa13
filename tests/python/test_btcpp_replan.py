"""python/examples/btcpp_replan.py, bounded: obtea trees run in BehaviorTree.CPP against a
disturbed world, replanned through obtea_rs and reloaded when they fail. Every run whose goal
stays reachable succeeds at the optimal cost after its last disturbance, and the disturbances
were frequent enough to force replans."""

import re
import subprocess
import sys

import behaviortreepy  # noqa: F401  (required: a missing package fails the run)

from conftest import REPO, datasets_dir


def test_btcpp_runtime_replans_and_reloads():
    goals = datasets_dir() / "btpg" / "RW_multi_100_processed_data.txt"
    p = subprocess.run(
        [sys.executable, str(REPO / "python" / "examples" / "btcpp_replan.py"), "--goals", str(goals),
         "--limit", "40", "--runs", "3", "--seed", "5", "--event-rate", "0.3", "--failure-rate", "0.2"],
        capture_output=True, text=True, timeout=300,
    )
    assert p.returncode == 0, p.stdout + p.stderr
    m = re.search(r"(\d+) runs in BehaviorTree.CPP: (\d+)/(\d+) reachable runs reached the goal, (\d+) optimal"
                  r".*?(\d+) disturbances, (\d+) replans", p.stdout)
    assert m, p.stdout
    runs, success, reachable, optimal, disturbances, replans = map(int, m.groups())
    assert runs == 120 and success == reachable == optimal and reachable > 100
    assert disturbances > 50 and replans > 0
