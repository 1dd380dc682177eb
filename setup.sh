#!/usr/bin/env bash
# interlock set-up: installs the Debian 12 packages that are missing, then configures and builds
# (Release) into ./build. Idempotent; run as root on a fresh machine.
#   INTERLOCK_BUILD_DIR  build folder (default: build)
#   INTERLOCK_CMAKE_ARGS extra CMake arguments (e.g. -DINTERLOCK_SANITIZE=ON)
#   INTERLOCK_EXTRA_PKGS more Debian packages to install (the CI tiers add clang for fuzzing)
set -euo pipefail
cd "$(dirname "$0")"

PKGS=(build-essential cmake ninja-build pkg-config python3 python3-matplotlib
      libeigen3-dev libccd-dev libfcl-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev
      libgtest-dev libgmock-dev libbenchmark-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
      libopenmpi-dev openmpi-bin ${INTERLOCK_EXTRA_PKGS:-})
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

BUILD="${INTERLOCK_BUILD_DIR:-build}"
# shellcheck disable=SC2086
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release ${INTERLOCK_CMAKE_ARGS:-} >/dev/null
cmake --build "$BUILD" -j "$(nproc)"
