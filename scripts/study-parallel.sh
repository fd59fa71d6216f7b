#!/usr/bin/env bash
# A study fanned out with GNU parallel: N shards (locstudio-batch study
# --shard i/N), each into OUT/shard-i, then merged into OUT/merged.
#
#   scripts/study-parallel.sh STUDY.yaml OUT N [parallel options...]
#
# On this machine by default (parallel runs N shards, --jobs of them at
# once); on other hosts with parallel's own options, e.g.
#   scripts/study-parallel.sh study.yaml /shared/out 16 --sshloginfile hosts.txt
# where every host sees the same paths (a shared file system) and has
# locstudio-batch ($LOCSTUDIO_BATCH, default build/bin/locstudio-batch of this
# checkout). A shard killed midway resumes when the command runs again: its
# finished runs are in OUT/shard-i/rows.jsonl.
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 STUDY.yaml OUT N [parallel options...]" >&2
  exit 2
fi
study=$1 out=$2 n=$3
shift 3
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
batch="${LOCSTUDIO_BATCH:-$root/build/bin/locstudio-batch}"
if ! command -v parallel > /dev/null; then
  echo "$0: GNU parallel is not installed (Debian: apt-get install parallel)" >&2
  exit 2
fi
mkdir -p "$out"
seq 1 "$n" | parallel --will-cite --halt now,fail=1 "$@" \
  "$batch" study "$study" --out "$out/shard-{}" --shard "{}/$n"
shards=()
for i in $(seq 1 "$n"); do shards+=("$out/shard-$i"); done
"$batch" study merge "${shards[@]}" --out "$out/merged"
