#!/usr/bin/env bash
# Plans every benchmark set (BTPG goal files, random problems, the IPC instances) with every
# planner and prints one digest per set and planner (benches/examples/plan_digests.rs), so
# that a refactoring can be shown to plan to identical trees:
#   scripts/plan-digests.sh > before.txt   # at the starting commit
#   scripts/plan-digests.sh before.txt     # later: prints the digests and diffs them
# Arguments after the optional reference file go to the example: the per-search expansion
# cap (default 5000) and the per-call time cap in seconds (default 30). Exits 1 when a
# digest differs from the reference. About 3 minutes on one free core.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
export OBTEA_DATASETS=${OBTEA_DATASETS:-$root/../shared/datasets}
reference=
if [ $# -gt 0 ] && [ -f "$1" ]; then
    reference=$1
    shift
fi
cargo build --release --quiet -p obtea-benches --example plan_digests
target=${CARGO_TARGET_DIR:-$root/target}
out=$(mktemp)
trap 'rm -f "$out"' EXIT
"$target/release/examples/plan_digests" "$@" | tee "$out"
if [ -n "$reference" ]; then
    # Compare field by field: column widths are not part of a digest.
    if diff <(awk '{$1=$1};1' "$reference") <(awk '{$1=$1};1' "$out"); then
        echo "identical to $reference"
    else
        echo "digests differ from $reference" >&2
        exit 1
    fi
fi
