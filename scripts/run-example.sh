#!/usr/bin/env bash
# The main job on the embedded default: installs what is missing, builds,
# then writes the report of projects/dynamic-corridor/project.yaml — the
# dynamic corridor simulated on the fly (LiDAR, odometry, people walking),
# its map built from the ground truth, every LiDAR pipeline (MCL, AMCL,
# EMCL2, LiDAR odometry) run and evaluated — as a self-contained HTML page
# with its plots, tables and manifest. Prints where index.html is. Builds
# only locstudio-batch and the libraries it needs (a few minutes); the
# studio, tests and benchmarks are built by scripts/run-tests.sh or
# scripts/build.sh.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LOCSTUDIO_BUILD_DIR:-$root/build}"
out="${1:-$root/out/dynamic-corridor}"
"$root/scripts/install-deps.sh"
LOCSTUDIO_BUILD_TARGETS="locstudio-batch" "$root/scripts/build.sh"
batch="$build/bin/locstudio-batch"
"$batch" report "$root/projects/dynamic-corridor/project.yaml" --out "$out"
echo "open: file://$(cd "$out" && pwd)/index.html"
