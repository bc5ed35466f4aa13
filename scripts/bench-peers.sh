#!/usr/bin/env bash
# Every speed ratio against the authors' code quoted in README.md and docs/ comes from this
# script: it runs the authors' Python planners (../shared/peers, MIT) side by side with our
# binary, interleaved goal by goal / problem by problem in one run, and writes the markdown
# summary to OUT/SUMMARY.md (OUT/runK/SUMMARY.md with --runs N), plus one JSONL file per table,
# machine.txt (CPU, cores, load before and after) and OUT/RATIOS.md (scripts/peer-ratios.py).
#
#   bash scripts/bench-peers.sh            # RW (210 goals), RHS (30 sampled), random L=10 and L=50 (200 each): ~5 min idle, ~20 min loaded
#   bash scripts/bench-peers.sh --with-vh  # also 15 sampled VirtualHome goals (~12 min: the peers hit their 60 s cap)
#   bash scripts/bench-peers.sh --runs 2   # the whole set twice, one after the other, each in
#                                          # OUT/runK/; OUT/RATIOS.md has every run's ratios and
#                                          # their spread (scripts/peer-ratios.py)
#
# Environment: OBTEA_BIN (default target/release/obtea, built here if missing), PEERS_VENV
# (default .venv-peers, created by ../shared/peers/setup.sh), OUT (default out/peers).
# The machines are noisy (2 cores, possibly shared): read the load averages in machine.txt and
# each table's header, and prefer the medians. Small-problem ratios vary run to run: the random
# tables cover 200 problems each, and RATIOS.md gives the ratio of medians with a bootstrap
# interval, the per-goal ratio's quartiles (BTPG tables) and, with --runs, the spread over runs.
set -euo pipefail
cd "$(dirname "$0")/.."
kit=../shared/peers
[ -d "$kit/drivers" ] || { echo "error: the peer kit is not at $kit" >&2; exit 1; }
with_vh=0
runs_n=1
while [ $# -gt 0 ]; do
    case "$1" in
        --with-vh) with_vh=1 ;;
        --runs)
            runs_n=${2:-}
            [[ "$runs_n" =~ ^[1-9][0-9]?$ ]] || { echo "error: --runs takes a count from 1 to 99" >&2; exit 2; }
            shift ;;
        -h|--help) awk 'NR > 1 && /^set -euo/ { exit } NR > 1' "$0"; exit 0 ;;
        *) echo "error: unknown option $1 (see --help)" >&2; exit 2 ;;
    esac
    shift
done
export OBTEA_BIN=${OBTEA_BIN:-target/release/obtea}
[ -x "$OBTEA_BIN" ] || cargo build --release -p obtea-cli
venv=${PEERS_VENV:-$PWD/.venv-peers}
[ -x "$venv/bin/python" ] || PEERS_VENV=$venv bash "$kit/setup.sh"
py=$venv/bin/python
out=${OUT:-out/peers}
d=$kit/drivers

# One run of every table into directory $1.
one_run() {
    local o=$1 runs=(RW RHS RAND10 RAND50) files=() r
    mkdir -p "$o"
    {
        echo "date: $(date -u +%FT%TZ)"
        echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')"
        echo "cores: $(nproc)"
        echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
        echo "binary: $OBTEA_BIN ($("$OBTEA_BIN" --version))"
    } > "$o/machine.txt"

    "$py" "$d/btpg_interleaved.py" --scene RW --out "$o/RW.jsonl"
    "$py" "$d/btpg_interleaved.py" --scene RHS --per-set 10 --out "$o/RHS.jsonl"
    if [ "$with_vh" = 1 ]; then
        "$py" "$d/btpg_interleaved.py" --scene VH --per-set 5 --out "$o/VH.jsonl"
        runs+=(VH)
    fi
    "$py" "$d/random_interleaved.py" --literals 10 --iters 10 --ours-action-preds 20 -n 200 --out "$o/RAND10.jsonl"
    "$py" "$d/random_interleaved.py" --literals 50 --iters 95 --ours-action-preds 210 -n 200 --out "$o/RAND50.jsonl"

    echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$o/machine.txt"
    for r in "${runs[@]}"; do files+=("$o/$r.jsonl"); done
    {
        echo "# obtea vs the authors' planners, side by side (scripts/bench-peers.sh)"
        echo
        sed 's/^/    /' "$o/machine.txt"
        echo
        "$py" "$d/summarize.py" "${files[@]}"
    } > "$o/SUMMARY.md"
    echo "wrote $o/SUMMARY.md"
}

if [ "$runs_n" = 1 ]; then
    one_run "$out"
    "$py" scripts/peer-ratios.py "$out" > "$out/RATIOS.md"
else
    dirs=()
    for k in $(seq 1 "$runs_n"); do
        one_run "$out/run$k"
        dirs+=("$out/run$k")
    done
    "$py" scripts/peer-ratios.py "${dirs[@]}" > "$out/RATIOS.md"
fi
echo "wrote $out/RATIOS.md"
