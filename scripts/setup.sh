#!/usr/bin/env bash
# Installs what the build and the tests need from Debian 12's packages, then configures and builds build/.
# Idempotent: when every package is present it skips apt entirely and only rebuilds what changed.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config git
  libopenmesh-dev libcgal-dev libgmp-dev libmpfr-dev libeigen3-dev
  libglm-dev libosmesa6-dev libpng-dev gnuplot-nox fonts-liberation
  libcli11-dev nlohmann-json3-dev libtbb-dev libtinygltf-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcgal-demo
  clang libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

build_dir=${BUILD_DIR:-build}
build_type=${BUILD_TYPE:-Release}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type" ${CMAKE_EXTRA_ARGS:-} >/dev/null
cmake --build "$build_dir" --parallel "$(nproc)"
