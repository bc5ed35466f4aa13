#!/usr/bin/env bash
# Every speed ratio against the authors' code quoted in README.md and docs/ comes from this
# script: it runs the authors' Python planners (../shared/peers, MIT) side by side with our
# binary, interleaved goal by goal / problem by problem in one run, and writes the markdown
# summary to out/peers/SUMMARY.md (plus one JSONL file per run and machine.txt: CPU, cores,
# load before and after).
#
#   bash scripts/bench-peers.sh            # RW (210 goals), RHS (30 sampled), random L=10 and L=50 (200 each): ~5 min
#   bash scripts/bench-peers.sh --with-vh  # also 15 sampled VirtualHome goals (~12 min: the peers hit their 60 s cap)
#
# Environment: OBTEA_BIN (default target/release/obtea, built here if missing), PEERS_VENV
# (default .venv-peers, created by ../shared/peers/setup.sh), OUT (default out/peers).
# The machines are noisy (2 cores, possibly shared): read the load averages in machine.txt and
# each table's header, and prefer the medians. Small-problem ratios vary run to run: the random
# tables cover 200 problems each and report median and spread.
set -euo pipefail
cd "$(dirname "$0")/.."
kit=../shared/peers
[ -d "$kit/drivers" ] || { echo "error: the peer kit is not at $kit" >&2; exit 1; }
with_vh=0
for a in "$@"; do
    case "$a" in
        --with-vh) with_vh=1 ;;
        -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
        *) echo "error: unknown option $a (see --help)" >&2; exit 2 ;;
    esac
done
export OBTEA_BIN=${OBTEA_BIN:-target/release/obtea}
[ -x "$OBTEA_BIN" ] || cargo build --release -p obtea-cli
venv=${PEERS_VENV:-$PWD/.venv-peers}
[ -x "$venv/bin/python" ] || PEERS_VENV=$venv bash "$kit/setup.sh"
py=$venv/bin/python
out=${OUT:-out/peers}
mkdir -p "$out"
d=$kit/drivers

{
    echo "date: $(date -u +%FT%TZ)"
    echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')"
    echo "cores: $(nproc)"
    echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
    echo "binary: $OBTEA_BIN ($("$OBTEA_BIN" --version))"
} > "$out/machine.txt"

runs=(RW RHS RAND10 RAND50)
"$py" "$d/btpg_interleaved.py" --scene RW --out "$out/RW.jsonl"
"$py" "$d/btpg_interleaved.py" --scene RHS --per-set 10 --out "$out/RHS.jsonl"
if [ "$with_vh" = 1 ]; then
    "$py" "$d/btpg_interleaved.py" --scene VH --per-set 5 --out "$out/VH.jsonl"
    runs+=(VH)
fi
"$py" "$d/random_interleaved.py" --literals 10 --iters 10 --ours-action-preds 20 -n 200 --out "$out/RAND10.jsonl"
"$py" "$d/random_interleaved.py" --literals 50 --iters 95 --ours-action-preds 210 -n 200 --out "$out/RAND50.jsonl"

echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$out/machine.txt"
files=()
for r in "${runs[@]}"; do files+=("$out/$r.jsonl"); done
{
    echo "# obtea vs the authors' planners, side by side (scripts/bench-peers.sh)"
    echo
    sed 's/^/    /' "$out/machine.txt"
    echo
    "$py" "$d/summarize.py" "${files[@]}"
} > "$out/SUMMARY.md"
echo "wrote $out/SUMMARY.md"
