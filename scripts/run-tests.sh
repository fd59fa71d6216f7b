#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite, then the
# size rule (scripts/check-function-size.sh: no function in engine/ or maps/
# over 80 lines, no file over 500) and the layout (scripts/check-format.sh).
# Real-data tests read $LOCSTUDIO_DATA_DIR (default ../shared/data); with
# LOCSTUDIO_REQUIRE_DATA=1 a missing data folder fails them instead of
# skipping.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LOCSTUDIO_BUILD_DIR:-$root/build}"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
export LOCSTUDIO_DATA_DIR="${LOCSTUDIO_DATA_DIR:-$root/../shared/data}"
status=0
(cd "$build" && ctest --output-on-failure -j "$(nproc)" --timeout 600) || status=$?
"$root/scripts/check-function-size.sh" -p "$build" || status=$?
"$root/scripts/check-format.sh" || status=$?
exit "$status"
