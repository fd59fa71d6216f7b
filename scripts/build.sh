#!/usr/bin/env bash
# Configures and builds locstudio into build/ (Ninja), warnings as errors.
# Extra arguments go to CMake, e.g. scripts/build.sh -DLOCSTUDIO_SANITIZE=ON;
# LOCSTUDIO_BUILD_TARGETS="locstudio-batch" builds only those targets (and
# what they need). ccache is used when it is installed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LOCSTUDIO_BUILD_DIR:-$root/build}"
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE="${LOCSTUDIO_BUILD_TYPE:-RelWithDebInfo}" \
  -DLOCSTUDIO_WERROR=ON "${launcher[@]}" "$@" >/dev/null
# shellcheck disable=SC2086  # a list of targets
ninja -C "$build" ${LOCSTUDIO_BUILD_TARGETS:-}
