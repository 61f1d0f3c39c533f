#!/usr/bin/env bash
# Installs the build tree into a scratch prefix, then builds and runs a consumer that finds it with
# find_package(normals): proof that the exported targets work from an install.
set -euo pipefail
build_dir=$1
source_dir=$2
work=$build_dir/install-test
rm -rf "$work"
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
cmake -S "$source_dir/tests/install_consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/consumer" >/dev/null
output=$("$work/consumer/consumer")
[ "$output" = "0 0 1 ply" ] || { echo "unexpected output: $output"; exit 1; }
echo "installed package works: $output"
