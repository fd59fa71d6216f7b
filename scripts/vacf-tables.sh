#!/usr/bin/env bash
# The VACF paper's Tables 4 and 5 (Kang & Lee, Sec. 4.3) on our simulated
# corridors: the static-corridor and dynamic-corridor projects reported over
# seeds (`report --seeds`), RMSE at the ground-truth points in x, y and
# theta, mean and spread. Each report's seeds.md is printed at the end.
#   scripts/vacf-tables.sh [OUT_DIR] [SEEDS]     (defaults: out/vacf-tables, 11-15)
# About 2-4 minutes per seed and project on two cores (125 s of simulated
# camera, every pipeline of the project).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LOCSTUDIO_BUILD_DIR:-$root/build}"
out="${1:-$root/out/vacf-tables}"
seeds="${2:-11-15}"
batch="$build/bin/locstudio-batch"
[ -x "$batch" ] || { echo "vacf-tables: build locstudio-batch first (scripts/build.sh)" >&2; exit 1; }
for project in static-corridor dynamic-corridor; do
  "$batch" report "$root/projects/$project/project.yaml" --out "$out/$project" --seeds "$seeds"
done
for project in static-corridor dynamic-corridor; do
  echo
  echo "## $project"
  cat "$out/$project/seeds.md"
done
