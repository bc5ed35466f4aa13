#!/usr/bin/env bash
# Downloads the held-out IPC set of docs/performance.md ("Unseen IPC domains") into DIR: IPC
# domains that are not in ../shared/datasets/ipc, the smallest instances of each, every file
# from raw.githubusercontent.com at a pinned commit and checked against its SHA-256, so the
# figures can be rerun anywhere with network access (CI does not need it). The files are the
# competitions' (via public benchmark collections); they are not part of this repository.
#
#   scripts/fetch-ipc-extra.sh DIR [MANIFEST]     (MANIFEST: scripts/ipc-extra.manifest)
#   obtea bench pddl DIR/* --timeout 30 --out table.md
#
# Layout: DIR/<domain>/domain.pddl + pN.pddl, and DIR/SOURCES.txt (repository, commit, path per
# file). assembly-adl is ADL on purpose: obtea must refuse it (exit 11), naming the construct.
# A file whose SHA-256 differs from the copy the published figures were measured on is kept,
# with a warning. OBTEA_IPC_EXTRA_BASE replaces https://raw.githubusercontent.com (a mirror
# laid out as REPO/COMMIT/PATH; curl also takes file:// URLs).
set -euo pipefail
if [ $# -lt 1 ] || [ $# -gt 2 ]; then
    echo "usage: $0 DIR [MANIFEST]" >&2
    exit 2
fi
dir=$1
list=${2:-$(dirname "$0")/ipc-extra.manifest}
base=${OBTEA_IPC_EXTRA_BASE:-https://raw.githubusercontent.com}
mkdir -p "$dir"
fetch() { # URL OUT
    if command -v curl >/dev/null; then
        curl -fsSL --retry 3 -o "$2" "$1"
    else
        wget -q -O "$2" "$1"
    fi
}
# local file, repository, commit, path in the repository, SHA-256 of the file.
manifest=$(grep -v '^#' "$list")
differ=0
{
    echo "# local-file repository commit path-in-repository"
    echo "$manifest" | cut -d' ' -f1-4
} > "$dir/SOURCES.txt"
while read -r local repo commit path sum; do
    out=$dir/$local
    mkdir -p "$(dirname "$out")"
    if [ -f "$out" ] && echo "$sum  $out" | sha256sum -c --quiet - >/dev/null 2>&1; then
        continue
    fi
    fetch "$base/$repo/$commit/$path" "$out.part"
    mv "$out.part" "$out"
    if ! echo "$sum  $out" | sha256sum -c --quiet - >/dev/null 2>&1; then
        echo "warning: $out ($repo@$commit:$path) differs from the copy the figures were measured on" >&2
        differ=$((differ + 1))
    fi
done <<< "$manifest"
echo "$(echo "$manifest" | wc -l) files in $dir ($differ differing)"
