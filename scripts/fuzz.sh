#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, with AddressSanitizer and UndefinedBehaviorSanitizer) into build-fuzz/
# and runs each for SECONDS (default 60) from the seed corpus in data/io/. New inputs the fuzzer
# finds accumulate in build-fuzz/corpus/, crashes in build-fuzz/artifacts/ (and the script fails).
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]   e.g. scripts/fuzz.sh 3600 fuzz_ply_reader
# With FUZZ_RUNS=N set, each target instead runs exactly N inputs from a fixed seed and a fresh corpus of the
# seeds alone: the same inputs on every machine, so a run that passes here passes in CI (scripts/test.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
((${#targets[@]})) || targets=(fuzz_gltf_reader fuzz_mtl_reader fuzz_obj_reader fuzz_off_reader fuzz_ply_reader fuzz_stl_reader fuzz_mesh_normals
  fuzz_shape_reader fuzz_scene_reader)

CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DNORMALS_BUILD_FUZZERS=ON -DNORMALS_SANITIZE=ON \
  -DNORMALS_BUILD_TESTS=OFF -DNORMALS_BUILD_BENCH=OFF -DNORMALS_BUILD_ADAPTERS=OFF >/dev/null
cmake --build build-fuzz --parallel "$(nproc)" --target "${targets[@]}"

mkdir -p build-fuzz/artifacts
for target in "${targets[@]}"; do
  format=${target#fuzz_}
  format=${format%_reader}
  if [ -n "${FUZZ_RUNS:-}" ]; then
    corpus=build-fuzz/reproducible-corpus/$format
    rm -rf "$corpus"
    runs=$FUZZ_RUNS
    # The mesh target runs every method on every input: a third of the inputs costs about what a reader's take.
    [ "$target" = fuzz_mesh_normals ] && runs=$((FUZZ_RUNS / 3))
    limits=(-seed=1 -runs="$runs")
    echo "--- $target: $runs inputs from seed 1"
  else
    corpus=build-fuzz/corpus/$format
    limits=(-max_total_time="$seconds")
    echo "--- $target for ${seconds}s"
  fi
  mkdir -p "$corpus"
  # Readers are seeded by the round-trip corpus of data/io/ (the glTF reader also by the bad glTF files, whose
  # accessor and view arithmetic is the hostile part), shapes and scenes by data/shapes and data/scenes, the
  # mesh target by raw byte seeds of its own.
  seeds=(data/io/$format)
  case $format in
    gltf) seeds+=(build-fuzz/bad-gltf-seeds) && mkdir -p build-fuzz/bad-gltf-seeds && cp data/bad/*.gltf build-fuzz/bad-gltf-seeds/ ;;
    shape) seeds=(data/shapes) ;;
    scene) seeds=(data/scenes) ;;
  esac
  [ -d "${seeds[0]}" ] || seeds=(tests/fuzz/seeds/$format)
  log=build-fuzz/$target.log
  status=0
  build-fuzz/bin/"$target" "${limits[@]}" -max_len=65536 -timeout=10 -rss_limit_mb=4096 \
    -artifact_prefix=build-fuzz/artifacts/"$target"- -print_final_stats=1 "$corpus" "${seeds[@]}" \
    >"$log" 2>&1 || status=$?
  grep -E "^(stat::number_of_executed_units|stat::new_units_added|SUMMARY|fuzz invariant)" "$log" || true
  if [ "$status" -ne 0 ]; then
    tail -40 "$log"
    echo "$target failed (exit $status); failing inputs: $(ls build-fuzz/artifacts/"$target"-* 2>/dev/null)"
    exit 1
  fi
done
echo "fuzzing: no failures"
