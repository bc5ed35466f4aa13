#!/usr/bin/env bash
# The Python side of the test suite: builds and installs obtea_rs into a virtualenv, runs pytest
# (python/tests) and the evaluation scripts on a small setting, writing their PNGs to
# $OBTEA_PLOTS (default target/plots). scripts/test.sh calls this.
#
# Environment: OBTEA_VENV (default .venv), OBTEA_PLOTS, OBTEA_DATASETS (default ../shared/datasets),
# CARGO_TARGET_DIR (cargo's default otherwise).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
venv=${OBTEA_VENV:-$root/.venv}
plots=${OBTEA_PLOTS:-$root/target/plots}

[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
py=$venv/bin/python
"$py" -m pip install -q -r scripts/python-test-requirements.txt
# Builds the extension (release) and installs the package in place (python/obtea_rs).
VIRTUAL_ENV="$venv" PATH="$venv/bin:$PATH" "$venv/bin/maturin" develop --release

"$py" -m pytest python/tests -q
"$py" python/examples/reproduce_table.py --problems 20 --out-dir "$plots"
"$py" python/examples/compaction_ablation.py --out-dir "$plots"
"$py" python/examples/bench_plan.py --rounds 5 --out "$plots/bench_plan.md"
# A few instructions only: the full evaluation takes an hour on a small CPU model (docs/results.md).
"$py" python/examples/llm_eval.py --limit 2 --shots 5 --grammar --out-dir "$plots"
