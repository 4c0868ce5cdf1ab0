#!/usr/bin/env bash
# Builds and runs every test: the CI preset (warnings as errors; CUDA compiled and linked when
# nvcc is present, GPU tests skip without a GPU), then the CPU build under ASan + UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
jobs=$(nproc)
cmake --preset ci
cmake --build build/ci -j "$jobs"
# One thread per test process: parallel tests with OpenMP teams each would oversubscribe.
OMP_NUM_THREADS=1 ctest --test-dir build/ci --output-on-failure -j "$jobs"
if [ "${SEKIRYU_SKIP_ASAN:-0}" != 1 ]; then
  cmake --preset asan
  cmake --build build/asan -j "$jobs"
  # The asan build runs the short variants (test::quick(): SEKIRYU_SANITIZE defines SEKIRYU_TEST_QUICK)
  # and leaves out the long validation cases.
  OMP_NUM_THREADS=1 ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build/asan --output-on-failure -j "$jobs" -E "Hydrostatic|DamBreak2D|Poiseuille|Precision|Rheology[IE]|BedStability|Granular|TerrainHolds"
fi
