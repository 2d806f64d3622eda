#!/usr/bin/env bash
# Builds the `fuzz` preset (clang, libFuzzer + ASan + UBSan, only the fuzz targets) and
# runs each target (tests/fuzz/request_fuzz.cpp, tests/fuzz/chunk_decode_fuzz.cpp) for
# SECONDS (default 30). Exits non-zero if the
# fuzzer finds a crash, a sanitizer report, a failed check or a leak; the input that
# triggered it is written to build/fuzz/artifacts/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
jobs="${JOBS:-2}"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$jobs"

# New inputs go to build/fuzz/corpus; tests/fuzz/corpus holds the committed seeds
# (request_fuzz: a Hello, and Hello + box + sphere requests, Ping, Cancel in the fuzz
# input layout; chunk_decode_fuzz: meshopt and raw chunks of a small world).
artifacts=build/fuzz/artifacts/
mkdir -p "$artifacts"
for target in request_fuzz chunk_decode_fuzz; do
  corpus=build/fuzz/corpus/$target
  mkdir -p "$corpus"
  ./build/fuzz/bin/$target -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$artifacts" -print_final_stats=1 "$corpus" tests/fuzz/corpus/$target
done
