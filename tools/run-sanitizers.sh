#!/usr/bin/env bash
# CI's second build: clang 14 with AddressSanitizer + UndefinedBehaviorSanitizer (every UBSan
# finding fatal) and libFuzzer coverage instrumentation, in build-asan/; the whole unit +
# regression suite runs there, then (SECONDS > 0) every fuzz target for SECONDS each
# (tools/run-fuzz.sh). One build serves both: the test binaries ignore the coverage hooks.
# Fails on any sanitizer report, test failure or fuzz finding. Not in it: the Python module (an
# instrumented extension needs the ASan runtime preloaded into an uninstrumented python3).
#   tools/run-sanitizers.sh [SECONDS per fuzz target (20; 0 = no fuzzing)]
# Third-party findings are suppressed, each argued, in tools/sanitizer/ (lsan.supp, ubsan.supp).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-20}
tools/install-deps.sh
build=build-asan
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCARBODY_SANITIZE=ON -DCARBODY_FUZZ=ON -DCARBODY_BUILD_PYTHON=OFF >/dev/null
start=$(date +%s)
cmake --build "$build" -j"$(nproc)"
echo "run-sanitizers: build $(($(date +%s) - start)) s"
source tools/sanitizer/environment.sh
start=$(date +%s)
ctest --test-dir "$build" -L "unit|regression" --output-on-failure -j"$(nproc)"
echo "run-sanitizers: tests $(($(date +%s) - start)) s"
if [ "$seconds" -gt 0 ]; then
  start=$(date +%s)
  tools/run-fuzz.sh -t "$seconds" -b "$build"
  echo "run-sanitizers: fuzzing $(($(date +%s) - start)) s"
fi
