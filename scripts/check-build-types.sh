#!/usr/bin/env bash
# Builds locstudio as a packager would (Release, -O3) and as a developer
# debugging would (Debug, -O0), both with warnings as errors, into
# build-release/ and build-debug/ beside build/. GCC warns differently at
# each optimization level (-Wrestrict, -Wmaybe-uninitialized, -Wnull-dereference
# follow inlining), so a clean RelWithDebInfo build does not prove the others.
# Usage: scripts/check-build-types.sh [Release|Debug ...] (default: both).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
types=("$@")
[[ ${#types[@]} -eq 0 ]] && types=(Release Debug)
for type in "${types[@]}"; do
  dir="$root/build-$(tr '[:upper:]' '[:lower:]' <<<"$type")"
  echo "check-build-types: $type into $dir"
  LOCSTUDIO_BUILD_DIR="$dir" LOCSTUDIO_BUILD_TYPE="$type" "$root/scripts/build.sh"
done
echo "check-build-types: ${types[*]} compile clean"
