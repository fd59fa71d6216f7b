#!/usr/bin/env bash
# Peak memory and wall time of the batch tool as logs grow: the static
# corridor simulated for 10 minutes and for an hour (camera off), then
# simulate, build-map, localize (lidar_odom, amcl) and evaluate on each,
# measured with /usr/bin/time. Streaming commands should need about the
# same memory for both; the baseline row is `--help` (the binary and its
# libraries). Usage: bench/long_log.sh [BUILD_DIR] [WORK_DIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${1:-$root/build}/bin/locstudio-batch"
work="${2:-$(mktemp -d /tmp/locstudio-long-log.XXXXXX)}"
mkdir -p "$work"
scenario="$root/projects/static-corridor/scenario.yaml"
map="$root/projects/static-corridor/map.yaml"
[[ -x /usr/bin/time ]] || { echo "needs /usr/bin/time (Debian package 'time')" >&2; exit 1; }

# measure LABEL CMD...: prints "| LABEL | peak MB | wall s |"
measure() {
  local label="$1"
  shift
  /usr/bin/time -f "%M %e" -o "$work/time.txt" "$@" >"$work/out.txt" 2>&1 || {
    cat "$work/out.txt" >&2
    exit 1
  }
  read -r kb wall <"$work/time.txt"
  printf '| %s | %d | %s |\n' "$label" $((kb / 1024)) "$wall"
}

echo "| command | peak RSS (MB) | wall (s) |"
echo "|---|---|---|"
measure "--help (baseline)" "$bin" --help
for minutes in 10 60; do
  ds="$work/ds-$minutes"
  measure "simulate ${minutes} min" "$bin" simulate "$scenario" --set camera.enabled=false \
    --set "scenario.duration=$((minutes * 60))" --out "$ds"
  measure "build-map ${minutes} min" "$bin" build-map "$ds" --poses gt --out "$work/map-$minutes/map.yaml"
  for pipeline in lidar_odom amcl; do
    measure "localize $pipeline ${minutes} min" "$bin" localize "$ds" --pipeline "$pipeline" --map "$map" \
      --out "$work/loc-$pipeline-$minutes"
    grep -h "ATE" "$work/out.txt" | sed 's/^/  /' >&2
  done
  measure "evaluate ${minutes} min" "$bin" evaluate --gt "$ds" --est "$work/loc-amcl-$minutes/trajectory.tum" \
    --out "$work/eval-$minutes"
done
echo "(work folder: $work)" >&2
