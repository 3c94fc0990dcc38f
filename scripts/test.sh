#!/usr/bin/env bash
# Installs what is missing, then builds and runs every test:
#   1. the Release build (-O3), the whole suite;
#   2. an AddressSanitizer + UndefinedBehaviorSanitizer build, the whole suite
#      with the seeded trial counts scaled down (SETLOC_TEST_SCALE=0.1);
#   3. a smoke run of each libFuzzer target on its seed corpus (clang).
# First, every C++ file must be formatted as .clang-format says (scripts/format.sh
# fixes them).
# SETLOC_SKIP_SANITIZE=1 or SETLOC_SKIP_FUZZ=1 skip the later stages locally.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh
jobs=$(nproc)

echo "== Formatting (clang-format, .clang-format)" >&2
scripts/format.sh --check

echo "== Release build and tests" >&2
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$jobs"
ctest --test-dir build --output-on-failure -j "$jobs"

if [ "${SETLOC_SKIP_SANITIZE:-0}" != 1 ]; then
  echo "== ASan + UBSan build and tests" >&2
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSETLOC_SANITIZE=ON \
        -DSETLOC_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build build-asan -j "$jobs"
  # fontconfig keeps its caches until exit (tests/lsan_suppressions.txt says which).
  SETLOC_TEST_SCALE=0.1 ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
    LSAN_OPTIONS=suppressions="$PWD/tests/lsan_suppressions.txt":print_suppressions=0 \
    UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    ctest --test-dir build-asan --output-on-failure -j "$jobs"
fi

if [ "${SETLOC_SKIP_FUZZ:-0}" != 1 ]; then
  echo "== libFuzzer smoke (about 15 s a target)" >&2
  CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSETLOC_FUZZ=ON \
        -DSETLOC_BUILD_TESTS=OFF -DSETLOC_BUILD_BENCHMARKS=OFF -DSETLOC_INSTALL=OFF \
        -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined" >/dev/null
  cmake --build build-fuzz -j "$jobs" --target fuzz_csv fuzz_scene fuzz_solvers fuzz_gsi \
    fuzz_recording_csv
  total=0
  for target in csv scene solvers gsi recording_csv; do
    corpus=$(mktemp -d)
    cp tests/fuzz/corpus/"$target"/* "$corpus"/
    build-fuzz/tests/fuzz/fuzz_"$target" -max_total_time=15 -timeout=10 -rss_limit_mb=2048 \
      -max_len=4096 "$corpus" 2>"$corpus.log" || { tail -40 "$corpus.log"; exit 1; }
    runs=$(grep -oE 'Done [0-9]+ runs' "$corpus.log" | grep -oE '[0-9]+' || echo 0)
    echo "fuzz_$target: $runs runs, no crash" >&2
    total=$((total + 1))
    rm -rf "$corpus" "$corpus.log"
  done
  echo "fuzz: $total passed, 0 failed"
fi
