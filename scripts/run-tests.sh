#!/usr/bin/env bash
# README command (2): install what is missing, build, and run every test: the release
# build's unit and integration tests, then the same suites under ASan + UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
start=$(date +%s)
for preset in release asan; do
  echo "=== build: $preset"
  bash scripts/build.sh "$preset"
  echo "=== test: $preset"
  ctest --preset "$preset" -j "$(nproc)" --timeout 600
done
echo "=== fuzz: frame decoder and request handling, chunk decoders, 30 s each"
bash scripts/run-fuzz.sh 30
echo "=== all tests passed in $(( $(date +%s) - start )) s"
