#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds build/ and runs every test, then builds
# build-sanitize/ with AddressSanitizer and UndefinedBehaviorSanitizer and runs every test again, then runs
# each libFuzzer target briefly (FUZZ_SECONDS, default 20; scripts/fuzz.sh for longer runs).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/steps.sh
jobs=$(nproc)

step "set-up and build (Release)" bash scripts/setup.sh
step "tests (Release)" ctest --test-dir build --output-on-failure -j"$jobs"
step "build (ASan+UBSan)" env BUILD_DIR=build-sanitize BUILD_TYPE=RelWithDebInfo \
  CMAKE_EXTRA_ARGS="-DNORMALS_SANITIZE=ON -DNORMALS_BUILD_BENCH=OFF" bash scripts/setup.sh
step "tests (ASan+UBSan)" env ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-sanitize --output-on-failure -j"$jobs"
step "fuzzing (${FUZZ_SECONDS:-20}s per reader)" bash scripts/fuzz.sh "${FUZZ_SECONDS:-20}"
print_step_times
