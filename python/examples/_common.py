"""Helpers shared by the evaluation scripts (not part of the obtea_rs package)."""

from __future__ import annotations

import os
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def datasets_dir() -> Path:
    """`$OBTEA_DATASETS`, or `<repo>/../shared/datasets` as CI lays it out."""
    env = os.environ.get("OBTEA_DATASETS")
    return Path(env) if env else REPO.parent / "shared" / "datasets"


def progress(it=None, **kw):
    """tqdm when installed (progress on stderr), else the iterable itself / a no-op bar."""
    try:
        from tqdm import tqdm
    except ImportError:
        class _Bar:
            def __init__(self, it=None, **_):
                self.it = it

            def __iter__(self):
                return iter(self.it)

            def update(self, n=1):
                pass

            def close(self):
                pass

            def __enter__(self):
                return self

            def __exit__(self, *exc):
                return False

        return _Bar(it)
    return tqdm(it, **kw)


def pyplot():
    """matplotlib's pyplot with the non-interactive Agg backend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def report(text: str, out: Path | None) -> None:
    """Prints `text` and, with `out`, also writes it there (creating its directory)."""
    print(text)
    if out:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text + "\n")
