#!/usr/bin/env bash
# CI's second build: clang with AddressSanitizer + UndefinedBehaviorSanitizer (and libFuzzer
# coverage instrumentation) in build-sanitize/, the whole unit + regression suite run in it, then
# every fuzz target for a fixed budget (tools/run-fuzz.sh). Fails on any sanitizer report, test
# failure, or fuzz finding. Usage: tools/run-sanitizers.sh [SECONDS per fuzz target (45)]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-45}
tools/install-deps.sh
build=build-sanitize
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCARBODY_SANITIZE=ON -DCARBODY_FUZZ=ON >/dev/null
start=$(date +%s)
cmake --build "$build" -j"$(nproc)"
echo "run-sanitizers: build $(($(date +%s) - start)) s"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:detect_odr_violation=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/tools/sanitizer/lsan.supp:print_suppressions=0
start=$(date +%s)
ctest --test-dir "$build" -L "unit|regression" --output-on-failure -j"$(nproc)"
echo "run-sanitizers: tests $(($(date +%s) - start)) s"
start=$(date +%s)
tools/run-fuzz.sh "$build" "$seconds"
echo "run-sanitizers: fuzzing $(($(date +%s) - start)) s"
