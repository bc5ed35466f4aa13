#!/usr/bin/env bash
# A short fuzz run of every cargo-fuzz target in fuzz/ (30 s each by default), starting from
# the seed corpora kept in fuzz/seeds/<target>/. Needs a nightly toolchain and cargo-fuzz
# (installed here when missing): without them it prints why it skips and exits 0. It fails when
# a target does not build or when any run finds a crash, a timeout (10 s per input) or an
# out-of-memory (2 GB); the input is left in fuzz/artifacts/<target>/ (see fuzz/README.md).
#
# Inputs are at most FUZZ_SMOKE_MAX_LEN bytes (default 16 KiB: every seed fits, and no target
# spends its time on megabyte inputs), and each run has libFuzzer's RSS (-rss_limit_mb), single
# allocation (-malloc_limit_mb) and per-input time (-timeout) limits on.
#
# Environment: FUZZ_SMOKE_SECONDS (per target, default 30), FUZZ_SMOKE_TARGETS (space-separated
# subset, default all), FUZZ_SMOKE_MAX_LEN (bytes, default 16384).
set -uo pipefail
cd "$(dirname "$0")/../fuzz"

seconds=${FUZZ_SMOKE_SECONDS:-30}
max_len=${FUZZ_SMOKE_MAX_LEN:-16384}
skip() { echo "fuzz-smoke: skipped: $*"; exit 0; }

command -v cargo >/dev/null 2>&1 || skip "cargo is not installed"
cargo +nightly --version >/dev/null 2>&1 \
    || skip "no nightly toolchain (install one with \`rustup toolchain install nightly\`)"
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
    # A fresh machine (CI) has the nightly toolchain but not cargo-fuzz: install the release
    # pinned here (--locked: its own lock file, so it builds with this toolchain; ~30 s).
    echo "fuzz-smoke: installing cargo-fuzz 0.12.0"
    timeout 900 cargo install cargo-fuzz --version 0.12.0 --locked --quiet \
        || skip "cargo-fuzz is not installed and could not be installed (\`cargo install cargo-fuzz\`)"
fi

targets=${FUZZ_SMOKE_TARGETS:-$(cargo +nightly fuzz list)}
echo "fuzz-smoke: building $(echo $targets | wc -w) target(s)"
for t in $targets; do
    if ! timeout 1800 cargo +nightly fuzz build -O "$t"; then
        echo "fuzz-smoke: FAILED: fuzz target $t does not build" >&2
        exit 1
    fi
done

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
failed=()
for t in $targets; do
    mkdir -p "$scratch/$t"
    seeds=()
    [ -d "seeds/$t" ] && seeds=("seeds/$t")
    echo "fuzz-smoke: $t for ${seconds} s"
    # New inputs go to the scratch corpus; the seeds are only read.
    if timeout $((seconds + 120)) cargo +nightly fuzz run -O "$t" "$scratch/$t" "${seeds[@]}" -- \
        -max_total_time="$seconds" -rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=10 \
        -max_len="$max_len" -print_final_stats=1 \
        >"$scratch/$t.log" 2>&1; then
        grep -E '^(Done|stat::number_of_executed_units)' "$scratch/$t.log" | sed "s/^/  $t: /"
    else
        echo "fuzz-smoke: $t FAILED; the end of its log:" >&2
        tail -n 40 "$scratch/$t.log" >&2
        failed+=("$t")
    fi
done
if [ ${#failed[@]} -gt 0 ]; then
    echo "fuzz-smoke: FAILED: ${failed[*]} (inputs in fuzz/artifacts/<target>/)" >&2
    exit 1
fi
echo "fuzz-smoke: ok ($(echo $targets | wc -w) target(s), ${seconds} s each, no crash)"
