#!/usr/bin/env bash
# The main job on bundled data: installs what is missing, builds build/, renders the demo (flat, gouraud and
# phong against the exact sphere, measured; out/demo/), computes normals for bundled meshes and real meshes from
# Debian's CGAL data (out/), previews fandisk and the hard cases (out/fandisk_preview.png,
# out/hard_cases_status.png), and runs the accuracy harness (out/accuracy.txt, out/accuracy.png).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/steps.sh

step "set-up and build" bash scripts/setup.sh
normals=build/bin/normals
mkdir -p out
compute() {
  local in=$1 out=$2
  shift 2
  echo "--- normals compute $in -o $out $*"
  "$normals" compute "$in" -o "$out" --stats "$@"
}
run_examples() {
  compute data/meshes/cube.obj out/cube.obj
  compute data/meshes/tetra.ply out/tetra.ply --weighting max
  compute build/cgal-data/data/meshes/fandisk.off out/fandisk.ply
  compute build/cgal-data/data/meshes/refined_elephant.off out/refined_elephant.ply --weighting area
}
step "demo: flat vs smooth vs exact, measured" \
  "$normals" demo -o out/demo --mesh build/cgal-data/data/meshes/elephant.off
step "compute normals" run_examples
previews() {
  "$normals" preview build/cgal-data/data/meshes/fandisk.off -o out/fandisk_preview.png --size 512
  "$normals" render --scene data/scenes/hard_cases.json --color status --edges all -o out/hard_cases_status.png
}
step "previews: fandisk's sheet, the hard cases' statuses and edges" previews
step "accuracy harness (default grid)" \
  "$normals" accuracy -o out/accuracy.txt --plot out/accuracy.png
echo "outputs in out/: $(ls out | tr '\n' ' ')"
print_step_times
