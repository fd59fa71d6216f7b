#!/usr/bin/env bash
# Installs the Debian 12 packages locstudio builds and tests with.
# Idempotent: packages already present are skipped; nothing else is touched.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config git ccache clang-format
  # libraries
  qt6-base-dev libqt6opengl6-dev qt6-charts-dev qt6-svg-dev
  libopencv-dev libopencv-contrib-dev
  # the pedestrian video (vtest.avi) the people-detector test counts on
  opencv-doc
  libeigen3-dev liboctomap-dev libpcl-dev libceres-dev
  libosmesa6-dev libfreetype-dev zlib1g-dev libdeflate-dev nettle-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libsqlite3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  # system fonts for the studio's widgets and the headless browser (the
  # engine's renders and the report's plots use the bundled resources/fonts)
  fonts-dejavu-core
  # GUI tests under a virtual X server, report checks in a headless browser
  qt6-qpa-plugins xvfb xauth chromium
  # the sharded study example (scripts/study-parallel.sh, run by the tests)
  parallel
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
