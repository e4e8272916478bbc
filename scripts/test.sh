#!/usr/bin/env bash
# Configures (if needed), builds and runs the unit test suite through CTest.
# Usage: scripts/test.sh [extra cmake -D options]; BUILD_DIR (default build) picks the folder.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
mkdir -p "$BUILD_DIR"
cmake -S . -B "$BUILD_DIR" -G Ninja "$@" > "$BUILD_DIR/configure.log" 2>&1 || { cat "$BUILD_DIR/configure.log"; exit 1; }
cmake --build "$BUILD_DIR" -j "$(nproc)"
ctest --test-dir "$BUILD_DIR" -L unit -j "$(nproc)" --output-on-failure --timeout 600
