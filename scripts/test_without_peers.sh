#!/usr/bin/env bash
# The program built without CGAL and OpenMesh (hidden from CMake) in build-without-peers/: it must build, compute,
# render and measure, and say plainly what it was built without.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=build-without-peers
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_DISABLE_FIND_PACKAGE_CGAL=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_OpenMesh=ON -DNORMALS_BUILD_TESTS=OFF -DNORMALS_BUILD_BENCH=OFF >/dev/null
cmake --build "$dir" --target normals_cli --parallel "$(nproc)" >/dev/null
normals=$dir/bin/normals
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "without peers: $*"; exit 1; }

"$normals" compute data/meshes/cube.obj -o "$out/cube.obj" || fail "compute failed"
grep -q '^vn ' "$out/cube.obj" || fail "compute wrote no normals"
"$normals" render data/meshes/cube.obj -o "$out/cube.png" || fail "render failed"
[ -s "$out/cube.png" ] || fail "render wrote no image"
"$normals" accuracy --surfaces sphere --tessellations uv --resolutions 8 --methods angle,quadric --repetitions 1 \
  >"$out/accuracy.txt" 2>/dev/null || fail "accuracy failed"
grep -q quadric "$out/accuracy.txt" || fail "accuracy printed no quadric row"

expect_error() {  # MESSAGE COMMAND...
  local message=$1
  shift
  local status=0
  "$@" 2>"$out/err" >/dev/null || status=$?
  [ "$status" -ne 0 ] || fail "'$*' succeeded"
  grep -qF "$message" "$out/err" || fail "'$*' said: $(cat "$out/err")"
}
expect_error "built without CGAL, so without its polygonizer" "$normals" implicit sphere -o "$out/s.ply"
expect_error "peer 'cgal' was not built" "$normals" accuracy --methods cgal
expect_error "peer 'openmesh' was not built" "$normals" accuracy --methods openmesh
echo "without CGAL and OpenMesh: the program builds, computes, renders, measures, and names what it lacks"
