#!/usr/bin/env bash
# Runs every libFuzzer target of fuzz/ for a fixed budget and fails on any crash, hang, leak or
# unexpected exception. Usage: tools/run-fuzz.sh [BUILD_DIR (build-sanitize)] [SECONDS per target (45)]
# The targets come from the sanitizer build (tools/run-sanitizers.sh, CARBODY_FUZZ=ON). Each
# target's seed corpus: the committed seeds (fuzz/seeds/<target>/), the small files of its format
# in meshes/ and validation/, and every input that once crashed (fuzz/regressions/<target>/).
# Prints one line per target: executions, coverage (edges), corpus size; a crash leaves its input
# in fuzz-findings/<target>/.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-sanitize}
seconds=${2:-45}
findings=fuzz-findings
mkdir -p "$findings"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tools/sanitizer/lsan.supp:print_suppressions=0}

seeds() {  # target -> the small files of its format under meshes/ and validation/
  case "$1" in
    model_yaml) grep -l -s '^mesh:' $(find meshes validation -name '*.yaml' -size -64k) || true ;;
    msh) find meshes validation -name '*.msh' -size -64k ;;
    inp) find meshes validation -name '*.inp' -size -64k ;;
    bdf) find meshes validation \( -name '*.bdf' -o -name '*.dat' -o -name '*.nas' \) -size -64k ;;
    ride) grep -l -s '^bogies:\|^track:\|^primary:' $(find meshes -name '*.yaml' -size -64k) || true ;;
    dva) grep -l -s '^carbody:' $(find meshes -name '*.yaml' -size -64k) || true ;;
  esac
}

status=0
for target in model_yaml msh inp bdf ride dva; do
  binary="$build/fuzz/fuzz_$target"
  [ -x "$binary" ] || { echo "run-fuzz: $binary missing (build with CARBODY_FUZZ=ON)"; exit 2; }
  corpus=$(mktemp -d)
  for f in $(seeds "$target") fuzz/seeds/"$target"/* fuzz/regressions/"$target"/*; do
    [ -f "$f" ] && cp "$f" "$corpus/$(echo "$f" | tr '/' '_')"
  done
  mkdir -p "$findings/$target"
  log="$findings/$target.log"
  rc=0
  nice -n 19 "$binary" "$corpus" -dict="fuzz/dict/$target.dict" -max_total_time="$seconds" \
    -max_len=16384 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$findings/$target/" >"$log" 2>&1 || rc=$?
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  edges=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo "?")
  units=$(ls "$corpus" | wc -l)
  if [ "$rc" -ne 0 ]; then
    echo "run-fuzz: $target: FAILED (exit $rc) after $runs executions; input in $findings/$target/"
    grep -E 'ERROR|SUMMARY|terminate|what\(\)' "$log" | head -5
    status=1
  else
    echo "run-fuzz: $target: $runs executions in ${seconds} s, $edges edges, corpus $units inputs, no crash"
  fi
  rm -rf "$corpus"
done
exit $status
