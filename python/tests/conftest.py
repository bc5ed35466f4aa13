import os
from pathlib import Path

import pytest

import obtea_rs

REPO = Path(__file__).resolve().parents[2]


def datasets_dir() -> Path:
    """`$OBTEA_DATASETS`, or `<repo>/../shared/datasets` as CI lays it out."""
    env = os.environ.get("OBTEA_DATASETS")
    return Path(env) if env else REPO.parent / "shared" / "datasets"


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


@pytest.fixture(scope="session")
def cafe() -> obtea_rs.Scenario:
    return obtea_rs.Scenario.from_file(REPO / "scenarios" / "cafe.toml")


def rw_goals() -> list[tuple[str, obtea_rs.BenchmarkGoal]]:
    out = []
    for s in ("single", "multi", "mix"):
        path = datasets_dir() / "btpg" / f"RW_{s}_100_processed_data.txt"
        for g in obtea_rs.parse_btpg_goals(path.read_text()):
            out.append((f"RW_{s}#{g.id}", g))
    return out


@pytest.fixture(scope="session")
def rw() -> list[tuple[str, obtea_rs.BenchmarkGoal]]:
    goals = rw_goals()
    assert len(goals) == 210, "the three RW goal sets hold 210 goals"
    return goals
