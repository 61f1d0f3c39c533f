#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds build/ and runs every test, then builds
# build-sanitize/ with AddressSanitizer and UndefinedBehaviorSanitizer and runs every test again, then runs
# the program built without CGAL and OpenMesh, then each libFuzzer target on a fixed, reproducible set of inputs (FUZZ_RUNS, default 150000 each, from seed 1;
# scripts/fuzz.sh SECONDS for longer, open-ended runs).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/steps.sh
jobs=$(nproc)

step "set-up and build (Release)" bash scripts/setup.sh
step "tests (Release)" ctest --test-dir build --output-on-failure -j"$jobs"
step "build (ASan+UBSan)" env BUILD_DIR=build-sanitize BUILD_TYPE=RelWithDebInfo \
  CMAKE_EXTRA_ARGS="-DNORMALS_SANITIZE=ON -DNORMALS_BUILD_BENCH=OFF" bash scripts/setup.sh
# intercept_tls_get_addr=0: GCC 12's sanitizer runtime takes a dynamic TLS block (OSMesa's, loaded by dlopen)
# whose address happens to sit at a certain offset in its page for one with a pre-2.25 glibc header, reads a
# bogus range from it, and its leak checker's tracer dies with signal 11 at exit, before any report: a flake
# that follows the heap's layout (google/sanitizers#1322). The checker then reads no dynamic TLS block: a
# pointer held only there would show as a leak, never hide one.
step "tests (ASan+UBSan)" env ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS=suppressions="$PWD/tests/lsan.supp":print_suppressions=0:intercept_tls_get_addr=0 \
  ctest --test-dir build-sanitize --output-on-failure -j"$jobs"
step "build and run without CGAL, OpenMesh" bash scripts/test_without_peers.sh
step "fuzzing (${FUZZ_RUNS:-150000} inputs per reader)" env FUZZ_RUNS="${FUZZ_RUNS:-150000}" bash scripts/fuzz.sh
print_step_times
