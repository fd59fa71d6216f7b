#!/usr/bin/env bash
# Configures and builds locstudio into build/ (Ninja). Extra arguments go to
# CMake, e.g. scripts/build.sh -DLOCSTUDIO_SANITIZE=ON.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LOCSTUDIO_BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" >/dev/null
ninja -C "$build"
