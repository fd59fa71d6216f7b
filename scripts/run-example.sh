#!/usr/bin/env bash
# The main job on the embedded default: installs what is missing, builds,
# generates the example run (a synthetic corridor loop with ground truth, a
# drifting estimate and ground-truth points), evaluates it and writes the
# report folder. Prints where the report is.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LOCSTUDIO_BUILD_DIR:-$root/build}"
out="${1:-$root/out/example}"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
batch="$build/bin/locstudio-batch"
"$batch" example --out "$out/input"
"$batch" evaluate --gt "$out/input/ground_truth.tum" --est "$out/input/estimate.tum" \
  --gt-points "$out/input/gt_points.csv" --align se2 --out "$out/report"
echo "report: $out/report (metrics.json, metrics.md, metrics.csv, metrics.tex)"
