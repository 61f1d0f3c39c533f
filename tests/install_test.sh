#!/usr/bin/env bash
# Installs the build tree into a scratch prefix, then builds and runs consumers that find it with
# find_package(normals): the core and io with CGAL and OpenMesh hidden from CMake (they must not be needed),
# the shading component rendering a PNG, and the adapter components.
set -euo pipefail
build_dir=$1
source_dir=$2
work=$(cd "$build_dir" && pwd)/install-test
rm -rf "$work"
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
consumer() {  # NAME EXTRA-CMAKE-ARGS...
  local name=$1
  shift
  cmake -S "$source_dir/tests/install_consumer" -B "$work/$name" -DCONSUMER="$name" -DCMAKE_PREFIX_PATH="$work/prefix" \
    -DCMAKE_BUILD_TYPE=Release --no-warn-unused-cli "$@" >/dev/null
  cmake --build "$work/$name" >/dev/null
}
consumer core -DCMAKE_DISABLE_FIND_PACKAGE_CGAL=ON -DCMAKE_DISABLE_FIND_PACKAGE_OpenMesh=ON
output=$("$work/core/consumer")
[ "$output" = "0 0 1 0 0 1 ply" ] || { echo "core consumer: unexpected output: $output"; exit 1; }
echo "core and io without CGAL and OpenMesh: $output"

consumer shading -DCMAKE_DISABLE_FIND_PACKAGE_CGAL=ON -DCMAKE_DISABLE_FIND_PACKAGE_OpenMesh=ON
output=$("$work/shading/consumer" "$work/sphere.png")
[ -s "$work/sphere.png" ] || { echo "shading consumer wrote no PNG"; exit 1; }
echo "shading component rendered $work/sphere.png, centre pixel $output"

consumer adapters
output=$("$work/adapters/consumer")
[ "$output" = "0 0 1" ] || { echo "adapters consumer: unexpected output: $output"; exit 1; }
echo "openmesh and cgal components: $output"
