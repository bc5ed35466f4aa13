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
dir=$1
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
manifest=$(cat <<'LIST'
pegsol/domain.pddl LogtalkDotOrg/logtalk3 3e4fe23c987df6d48bdcde79c1d5350ff5067f04 contributions/pddl_parser/ipc2008-no-cybersec/seq-sat/pegsol-strips/p20-domain.pddl 9e1f044af72a442462d3cf49da6dff411bcbbe168934f583f37f64312094c12f
pegsol/p02.pddl LogtalkDotOrg/logtalk3 3e4fe23c987df6d48bdcde79c1d5350ff5067f04 contributions/pddl_parser/ipc2008-no-cybersec/seq-opt/pegsol-strips/p02.pddl ea049140a2c7454f944428d86c97d5e5f9a77d51def75ee1ac99a7cd63326eaf
woodworking/domain.pddl LogtalkDotOrg/logtalk3 3e4fe23c987df6d48bdcde79c1d5350ff5067f04 contributions/pddl_parser/ipc2008-no-cybersec/seq-opt/woodworking-strips/p21-domain.pddl deeadeaaf1f86ea22dca34d1cb745fac03b177a30282dfbb5dfc204f1bb2757a
woodworking/p01.pddl LogtalkDotOrg/logtalk3 3e4fe23c987df6d48bdcde79c1d5350ff5067f04 contributions/pddl_parser/ipc2008-no-cybersec/seq-opt/woodworking-strips/p01.pddl 8d9abcf88d26ef5b6efdeb9a613d9b4a69ae08d6b4f65bde0aa8c86be8ad4cfa
scanalyzer/domain.pddl LogtalkDotOrg/logtalk3 3e4fe23c987df6d48bdcde79c1d5350ff5067f04 contributions/pddl_parser/ipc2008-no-cybersec/seq-opt/scanalyzer-strips/p08-domain.pddl 782c24537d1fcebd189fbd899b0c8b472dce2247fd6ea8390437f79684756a0c
scanalyzer/p01.pddl LogtalkDotOrg/logtalk3 3e4fe23c987df6d48bdcde79c1d5350ff5067f04 contributions/pddl_parser/ipc2008-no-cybersec/seq-opt/scanalyzer-strips/p01.pddl 065ca517fb46dabdb2d9406f519d5e8d0235dfcca05723dc1aecd4eb048a797d
sokoban/domain.pddl LogtalkDotOrg/logtalk3 3e4fe23c987df6d48bdcde79c1d5350ff5067f04 contributions/pddl_parser/ipc2008-no-cybersec/seq-opt/sokoban-strips/p28-domain.pddl 0d9c1ad6f80e46e26a2aab3e8de7bf523ea4f871f6e946b77aa057077c1f22a9
sokoban/p01.pddl LogtalkDotOrg/logtalk3 3e4fe23c987df6d48bdcde79c1d5350ff5067f04 contributions/pddl_parser/ipc2008-no-cybersec/seq-opt/sokoban-strips/p01.pddl 1f2bee800762ef399599f9f1aa5ddc0b9733eab7fbd715893e989a31a50896d1
openstacks/p02-domain.pddl LogtalkDotOrg/logtalk3 3e4fe23c987df6d48bdcde79c1d5350ff5067f04 contributions/pddl_parser/ipc2008-no-cybersec/seq-opt/openstacks-strips/p02-domain.pddl b5737f2b6d16a33a21fd497bfc71976a776ee779fd32d0e794e6ace0043b39d2
openstacks/p02.pddl LogtalkDotOrg/logtalk3 3e4fe23c987df6d48bdcde79c1d5350ff5067f04 contributions/pddl_parser/ipc2008-no-cybersec/seq-opt/openstacks-strips/p02.pddl 0ecbd484ecc31779650f8e83937c25f54c69920357540cdc1652e9047e1c2457
barman/domain.pddl AI-Planning/pddl 68a6ce7b787b823abaf82419d1f59d1da5f5e27e tests/fixtures/pddl_files/barman-sequential-optimal/domain.pddl aeaab8a1dcff727e1bec821b3187bafc334dd893ebca203a036721b6008a5254
barman/p01.pddl AI-Planning/pddl 137cb6740ba5571c2780e27488629f478c6c1e8b tests/fixtures/pddl_files/barman-sequential-optimal/p01.pddl 2efa63ac02fd365142bc8129d91da37346534dfc7086e5e15917bbdc9e5e916d
cave-diving-adl/domain.pddl AI-Planning/pddl 047313f8bf627d7168e4fca099012748896eb3f5 tests/fixtures/pddl_files/cave-diving-sequential-optimal/domain.pddl f0778f6f197aaf9e8ce1efe5c6b3ec1a3911697864bc167e4c4997401795d89d
cave-diving-adl/p01.pddl AI-Planning/pddl 047313f8bf627d7168e4fca099012748896eb3f5 tests/fixtures/pddl_files/cave-diving-sequential-optimal/p01.pddl 1e7625299173243d7f6ceebc60920c389db3e5c0baa30e563446a6eb13292e41
miconic/domain.pddl ipc2023-learning/benchmarks 3e5ed47032ba80c78b611c336e64baa355a8881e miconic/domain.pddl 018536f5cb1019f80d3d429b222de19e5453f7a32a0b5ef3c86a3b06f5c41196
miconic/p01.pddl ipc2023-learning/benchmarks 3e5ed47032ba80c78b611c336e64baa355a8881e miconic/testing/easy/p01.pddl f96650938fb2c5fc6814f202919d99a65bc553b48857e54f5a741a4a4f6b56de
miconic/p20.pddl ipc2023-learning/benchmarks 3e5ed47032ba80c78b611c336e64baa355a8881e miconic/testing/easy/p20.pddl 11f986b3a28f1bec7866bc1c6d9eb02f4d44ec8b11bbb012fe9ee7658aec7e24
scanalyzer/p02.pddl LogtalkDotOrg/logtalk3 3e4fe23c987df6d48bdcde79c1d5350ff5067f04 contributions/pddl_parser/ipc2008-no-cybersec/seq-opt/scanalyzer-strips/p02.pddl 2b3a3858806a92add24da5b6ad07f1cb0e668d5f276f8a80e8e97f5862262f2e
woodworking/p02.pddl LogtalkDotOrg/logtalk3 3e4fe23c987df6d48bdcde79c1d5350ff5067f04 contributions/pddl_parser/ipc2008-no-cybersec/seq-opt/woodworking-strips/p02.pddl 17aa574cb3d9cb813ff6849e40a702d42e86a8ef3762c6435c1bab5f52c0c60d
openstacks/p03-domain.pddl LogtalkDotOrg/logtalk3 3e4fe23c987df6d48bdcde79c1d5350ff5067f04 contributions/pddl_parser/ipc2008-no-cybersec/seq-opt/openstacks-strips/p03-domain.pddl 70cb5ce488a4dc9770d5e71777b33e4a7e7c97e96b9a782fcab254bd53c19c89
openstacks/p03.pddl LogtalkDotOrg/logtalk3 3e4fe23c987df6d48bdcde79c1d5350ff5067f04 contributions/pddl_parser/ipc2008-no-cybersec/seq-opt/openstacks-strips/p03.pddl a66d451c6c4b5430d787a7b54da1d806b9bf4fb0a2fe16369bf2e01c3cbd65fe
rovers/domain.pddl pellierd/pddl4j 37c2faff959dc30bd0eeb6bd1ce8dc3c8ad55f17 src/test/resources/benchmarks/pddl/ipc2002/rovers/strips-hand-coded/domain.pddl f24c89663c1ac203b7f66767fa02df0a4a37e70b7e801a09fb24ba77a844fcd9
rovers/p01.pddl pellierd/pddl4j f1e748694bb9b0aa734462db859e877fdaa2499a src/test/resources/benchmarks/pddl/ipc2002/rovers/strips-automatic/p01.pddl 9caf2baa46bb1eb6077a97e2e17f6030a46fc32a2df87af2d81d363bfc187559
rovers/p02.pddl pellierd/pddl4j f1e748694bb9b0aa734462db859e877fdaa2499a src/test/resources/benchmarks/pddl/ipc2002/rovers/strips-automatic/p02.pddl d14476b8bc202fa78cba35a8b2f5c7b9c99497e88ec0ec94fec1a0dc5db95189
freecell/domain.pddl pellierd/pddl4j aa608024b04f0b5fa2cc50c0f84fa2f37a0ecc56 src/test/resources/benchmarks/pddl/ipc2000/freecell/strips-typed/domain.pddl f4c4afde9607d54a02cb48230960a31799bf4a90ad63ccfe028d44d6dadf38b5
freecell/p01.pddl pellierd/pddl4j ba689c62f3e2e9d7de387abfb5bb7c14f4436eeb src/test/resources/benchmarks/pddl/ipc2000/freecell/strips-typed/p01.pddl 8240d95cc9f9f3362ee999445bdd632968d6509a8c1bc4e2cbd15563906ce390
barman/p02.pddl AI-Planning/pddl 137cb6740ba5571c2780e27488629f478c6c1e8b tests/fixtures/pddl_files/barman-sequential-optimal/p02.pddl f7dcf7e077274ffd4622539e047a1d638e0af1e3200ced5dfda32b17dc3e5464
freecell/p02.pddl pellierd/pddl4j ba689c62f3e2e9d7de387abfb5bb7c14f4436eeb src/test/resources/benchmarks/pddl/ipc2000/freecell/strips-typed/p02.pddl 60494718b454664878bc488f7c3e2e29d12553fd0eed20d1511033c520fd3efd
pegsol/p03.pddl LogtalkDotOrg/logtalk3 3e4fe23c987df6d48bdcde79c1d5350ff5067f04 contributions/pddl_parser/ipc2008-no-cybersec/seq-opt/pegsol-strips/p03.pddl 3f909e7726374d7462145f6737d2ca91ed14bee1deaed71bc5af659c6098c38c
sokoban/p02.pddl LogtalkDotOrg/logtalk3 3e4fe23c987df6d48bdcde79c1d5350ff5067f04 contributions/pddl_parser/ipc2008-no-cybersec/seq-opt/sokoban-strips/p02.pddl acf7ab426c75a26d5507a41c8880048b150b5274e035ab22f72d42b37f001131
LIST
)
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
