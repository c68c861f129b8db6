#!/usr/bin/env bash
# Build, check the C++ formatting (tools/check-format.sh), then run the whole CI test suite (unit +
# regression, with the layering check of docs/ARCHITECTURE.md; `ctest -L validation` runs the
# long validation cases on demand).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
tools/check-format.sh
ctest --test-dir build -L "unit|regression" --output-on-failure -j"$(nproc)"
