#!/usr/bin/env bash
# Downloads the held-out IPC set of docs/performance.md ("Unseen IPC domains") into DIR: IPC
# domains that are not in ../shared/datasets/ipc, the smallest instances of each, every file
# from raw.githubusercontent.com at a pinned commit and checked against its SHA-256, so the
# figures can be rerun anywhere with network access (CI does not need it). The files are the
# competitions' (via public benchmark collections); they are not part of this repository.
#
#   scripts/fetch-ipc-extra.sh DIR
#   obtea bench pddl DIR/* --timeout 30 --out table.md
#
# Layout: DIR/<domain>/domain.pddl + pN.pddl, and DIR/SOURCES.txt (repository, commit, path per
# file). assembly-adl is ADL on purpose: obtea must refuse it (exit 11), naming the construct.
# A file whose SHA-256 differs from the copy the published figures were measured on is kept,
# with a warning. OBTEA_IPC_EXTRA_BASE replaces https://raw.githubusercontent.com (a mirror
# laid out as REPO/COMMIT/PATH; curl also takes file:// URLs).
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
parking/domain.pddl aibasel/downward-benchmarks 1262699e57c62c6fb1223cfb31116c2aaed5607d parking-opt11-strips/domain.pddl 13371a74da70c94502494e82ac3ca7ffec7d4dd2da18bca5c0eb2a4ac06f719e
parking/p1.pddl potassco/pddl-instances 7ab9a464eaccded71f19c5183503a2de7d59905b ipc-2011/domains/parking-sequential-optimal/instances/instance-1.pddl 68405df2251778987c796c9160d0be532e3e0e46935812cdfc524e767decdf51
parking/p2.pddl potassco/pddl-instances 7ab9a464eaccded71f19c5183503a2de7d59905b ipc-2011/domains/parking-sequential-optimal/instances/instance-2.pddl e575dd41cb20d70b891b389f6bbb35dcac01b4e1823061d8fa9b0b2475853f15
floortile/domain.pddl potassco/pddl-instances 7ab9a464eaccded71f19c5183503a2de7d59905b ipc-2011/domains/floor-tile-sequential-optimal/domain.pddl cad1b214ba8551a893d2ef622beb2906b507284007c8b3fca4d0fa46158311e1
floortile/p1.pddl potassco/pddl-instances 7ab9a464eaccded71f19c5183503a2de7d59905b ipc-2011/domains/floor-tile-sequential-optimal/instances/instance-1.pddl 519ceca01b9c574860fb1a39e5fd8c898c8266dad6941e7a4d2a5f0e4a8e272a
floortile/p3.pddl potassco/pddl-instances 7ab9a464eaccded71f19c5183503a2de7d59905b ipc-2011/domains/floor-tile-sequential-optimal/instances/instance-3.pddl 06208f94594f32e2553e97217ed34befb0c7658deafdb691b978c26b80c38f26
driverlog/domain.pddl aibasel/downward-benchmarks 1262699e57c62c6fb1223cfb31116c2aaed5607d driverlog/domain.pddl fe916a1a25599951c222909990f439dd00eac15d16ddf25ef5d7b9d7a4e853d3
driverlog/p02.pddl aibasel/downward-benchmarks 1262699e57c62c6fb1223cfb31116c2aaed5607d driverlog/p02.pddl c7813bea21b43a66ab3f7f8ae54e740baf87a063eb3929567189de1f628d8088
driverlog/p03.pddl aibasel/downward-benchmarks 1262699e57c62c6fb1223cfb31116c2aaed5607d driverlog/p03.pddl 86fcadcf9bccc180cc27acaf0f34d3fdb174cc43852b4f2662be56ae94a17161
zenotravel/domain.pddl aibasel/downward-benchmarks 1262699e57c62c6fb1223cfb31116c2aaed5607d zenotravel/domain.pddl 856541d6fc6f9c1ff3a24f1c84400aee7763df429bbd8ddebb35cd9a5ce5ee41
zenotravel/p01.pddl aibasel/downward-benchmarks 1262699e57c62c6fb1223cfb31116c2aaed5607d zenotravel/p01.pddl 2ca14ba4d430f86b1e7b9230a97dfb5745e4e835d48e42fa41cb109a571e38d1
zenotravel/p02.pddl aibasel/downward-benchmarks 1262699e57c62c6fb1223cfb31116c2aaed5607d zenotravel/p02.pddl e8a94d9a5560f6749d41853a2f97844c4f3add3c20688964aa107848a926392f
zenotravel/p03.pddl aibasel/downward-benchmarks 1262699e57c62c6fb1223cfb31116c2aaed5607d zenotravel/p03.pddl 167ae65b9e68ccf57e11a057c19ccc117ffc4cb28c01650e62ba61362cde3d1a
assembly-adl/domain.pddl aibasel/downward-benchmarks 1262699e57c62c6fb1223cfb31116c2aaed5607d assembly/domain.pddl 12a588a6d8d2915f0c25f9fb9aa1d600972c6b750a56923aa7ecba8609c9bd15
tetris/domain.pddl aibasel/downward-benchmarks 2dc52e2b135bac892285be0a1b95edf5c6efdc15 tetris-opt14-strips/domain.pddl 8c8b8c6677e80141b2f876ec2dfcb7fa8ab06d36475fe0cb1adc648a3584aec9
assembly-adl/p02.pddl aibasel/downward-benchmarks b4c9aabf50f0de4ca99ea36dcaf84ee18ce8f013 assembly/prob02.pddl b0d7e517f585e71ee7ef9956b161f678e96356d56bcc4fc1476f541d323b2282
tetris/p1.pddl potassco/pddl-instances 844a6b6201517d8a14a824a64c2d775656763dfb ipc-2014/domains/tetris-sequential-optimal/instances/instance-1.pddl 111fb9809d87f3c0313dd92130faf952bc956a157ec884e899f616adfc6ce9d8
tetris/p2.pddl potassco/pddl-instances 844a6b6201517d8a14a824a64c2d775656763dfb ipc-2014/domains/tetris-sequential-optimal/instances/instance-2.pddl 61e4cab15b5ac9117983f743454d497c252f07b51d823291b43a4863ccc92996
tidybot/domain.pddl aibasel/downward-benchmarks d318072fb7c6ab76681c221087f10614cf6191c6 tidybot-opt11-strips/domain.pddl 681bfd8f8cdcecc5ac058b19dd169aaaad4ef1168a441db8a6f25e2118c79778
tidybot/p01.pddl aibasel/downward-benchmarks d318072fb7c6ab76681c221087f10614cf6191c6 tidybot-opt11-strips/p01.pddl eca2eb97b3d143ed4739143a848e1792da28c46341982a51efdc6bf15b57c014
tidybot/p02.pddl aibasel/downward-benchmarks d318072fb7c6ab76681c221087f10614cf6191c6 tidybot-opt11-strips/p02.pddl 091313af2bfcccbebba18aff3ba22e43cd0d953e4a5a75888c73aa03eaebd3ef
driverlog/p04.pddl aibasel/downward-benchmarks 1262699e57c62c6fb1223cfb31116c2aaed5607d driverlog/p04.pddl b97ab7bdfc072acee562aa2ba3ff02b0d80162c1dc965819dc04462cb6a5b2b5
mystery/domain.pddl potassco/pddl-instances 85c8648db12bee51ee79372b1c1ab3f36bab2b41 ipc-1998/domains/mystery-round-1-strips/domain.pddl fe07571792f7533332015c42135f244eeb15e89470d918ab7c14497b938c1d3b
mystery/p2.pddl potassco/pddl-instances 85c8648db12bee51ee79372b1c1ab3f36bab2b41 ipc-1998/domains/mystery-round-1-strips/instances/instance-2.pddl f71ff026b0bd8d03163dedcbd87000959b980109e52ad24f035c9cefdb0fe7f1
mystery/p3.pddl potassco/pddl-instances 85c8648db12bee51ee79372b1c1ab3f36bab2b41 ipc-1998/domains/mystery-round-1-strips/instances/instance-3.pddl d160d39b45f3b34b3a49489865f462320f8a27b5437cdea900d0fb94402d6a2c
storage/domain.pddl miquelramirez/downward-benchmarks 71b70f71c433d95173f750e83031fa1f55503569 storage/domain.pddl a5f780724c84958a19b40717ed2256e159c7a8690318a7b1d6df6761c200ac36
storage/p01.pddl miquelramirez/downward-benchmarks 71b70f71c433d95173f750e83031fa1f55503569 storage/p01.pddl 43ed295ba05771a55326c3d73c207c94af4acc1ee11f3f11e1a5e4d9aeff747a
storage/p02.pddl miquelramirez/downward-benchmarks 71b70f71c433d95173f750e83031fa1f55503569 storage/p02.pddl ba47f05521d1f73177ce556501d0d3ee0005464839c49d978a9812f097efbb8d
storage/p03.pddl miquelramirez/downward-benchmarks 71b70f71c433d95173f750e83031fa1f55503569 storage/p03.pddl e6b259c46063cad1224b2af5758aa91c332b45488d9d40333515b29731473ca7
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
