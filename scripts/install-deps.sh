#!/usr/bin/env bash
# Installs every Debian package Regrasp needs to build, run, test and benchmark.
# Idempotent: re-running it installs nothing new. Runs as root (or through sudo).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libfcl-dev libccd-dev libassimp-dev libyaml-cpp-dev
  liburdfdom-dev liburdfdom-headers-dev libtinyxml2-dev nlohmann-json3-dev
  libqhull-dev
  qtbase5-dev libqt5charts5-dev libqt5svg5-dev libqt5opengl5-dev
  libopenscenegraph-dev openscenegraph
  libgtest-dev libgmock-dev libbenchmark-dev
  libompl-dev
  xvfb xauth libgl1-mesa-dri mesa-utils
  dart-doc
  # scripts/fuzz.sh: clang, and libFuzzer with clang's sanitizer runtimes (Debian 12 ships
  # libclang_rt.fuzzer-x86_64.a in libclang-rt-14-dev; libfuzzer-14-dev is not needed)
  clang libclang-rt-14-dev
)

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

# An empty package list (fresh container) makes apt-get install fail: refresh it first.
if ! ls /var/lib/apt/lists/*_Packages* >/dev/null 2>&1 || [ -n "${REGRASP_APT_UPDATE:-}" ]; then
  "${sudo_cmd[@]}" apt-get update
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
if ! "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"; then
  # Stale lists name package versions the mirror no longer has: refresh once and retry.
  "${sudo_cmd[@]}" apt-get update
  "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
fi
