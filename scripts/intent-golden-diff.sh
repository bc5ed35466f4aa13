#!/usr/bin/env bash
# "Parses the same as before": rewrites the parser's golden files from the current code
# (crates/obtea-intent/tests/golden/*.expect) and shows what changed against the last commit.
# Exit 0 when every instruction of every wording set gets the same goal or question as the
# committed golden files, 1 otherwise (the diff is printed; commit it if it is wanted).
set -euo pipefail
cd "$(dirname "$0")/.."
UPDATE_EXPECT=1 cargo test --release -q -p obtea-intent --test golden every_wording >/dev/null
if git diff --quiet -- crates/obtea-intent/tests/golden; then
    echo "parses the same as before: $(cat crates/obtea-intent/tests/golden/*.expect | wc -l) instructions"
    exit 0
fi
git --no-pager diff --stat -- crates/obtea-intent/tests/golden
git --no-pager diff -U0 --word-diff=plain -- crates/obtea-intent/tests/golden | grep -v '^@@' || true
exit 1
