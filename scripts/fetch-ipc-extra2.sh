#!/usr/bin/env bash
# Downloads the third held-out IPC set of docs/performance.md ("A third unseen set
# (ipc-extra2)") into DIR: IPC domains in neither ../shared/datasets/ipc nor the set of
# scripts/fetch-ipc-extra.sh, the smallest instances of each, every file from
# raw.githubusercontent.com at a pinned commit and checked against its SHA-256, so the figures
# can be rerun anywhere with network access (CI does not need it). The files are the
# competitions' (via public collections of them); they are not part of this repository.
#
#   scripts/fetch-ipc-extra2.sh DIR
#   obtea bench pddl DIR/*/ --timeout 30 --out table.md
#
# Layout: DIR/<domain>/domain.pddl (openstacks: pNN-domain.pddl, one per problem) + pNN.pddl,
# and DIR/SOURCES.txt (repository, commit, path per file). cave-diving-adl is ADL on purpose:
# obtea must refuse it (exit 11), naming the construct. A file whose SHA-256 differs from the
# copy the published figures were measured on is kept, with a warning. OBTEA_IPC_EXTRA_BASE
# replaces https://raw.githubusercontent.com (a mirror laid out as REPO/COMMIT/PATH; curl also
# takes file:// URLs).
set -euo pipefail
if [ $# -ne 1 ]; then
    echo "usage: $0 DIR" >&2
    exit 2
fi
here=$(dirname "$0")
exec "$here/fetch-ipc-extra.sh" "$1" "$here/ipc-extra2.manifest"
