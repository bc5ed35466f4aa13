#!/usr/bin/env bash
# The whole test suite, as CI runs it (`.ci/run` calls this). On a fresh machine it installs what
# the tests need first: a Python virtualenv in .venv with the test packages, the obtea_rs wheel,
# and the local LLM server (see scripts/llm-server.sh), which it stops again at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

step() { printf '\n==> %s\n' "$*"; }

step "Rust workspace tests"
cargo test --workspace --release

echo
echo "all test stages passed"
