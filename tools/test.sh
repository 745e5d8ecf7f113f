#!/usr/bin/env bash
# The whole test suite: installs the packages, builds (warnings are errors), runs every test,
# then the emulated-kernel tier (real kernel devices under qemu), then builds again with
# AddressSanitizer + UndefinedBehaviorSanitizer and runs the suite there.
# Real-data tests read IMUD_DATA_DIR (default: ../shared/data beside the checkout).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
export IMUD_DATA_DIR=${IMUD_DATA_DIR:-$(cd "$root/.." && pwd)/shared/data}
jobs=$(nproc)

"$root/tools/install-deps.sh"

echo "== build (RelWithDebInfo)"
"$root/tools/build.sh" "$root/build"
echo "== tests"
ctest --test-dir "$root/build" --output-on-failure -j "$jobs" --timeout 600

echo "== the emulated-kernel tier (Debian 12's kernel under qemu: tests/kernel/run)"
# A failing case does not hide the sanitizer run: the result is counted at the end.
kernel_rc=0
IMUD_BUILD_DIR="$root/build" "$root/tests/kernel/run" || kernel_rc=$?

echo "== build (ASan + UBSan)"
# -O1: the sanitizers' own advice (usable speed, exact stacks); asserts stay on (Debug).
"$root/tools/build.sh" "$root/build-asan" -DIMUD_SANITIZE=ON -DIMUD_BUILD_BENCH=OFF \
  -DIMUD_BUILD_KERNEL_TIER=OFF -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1"
echo "== tests under ASan + UBSan"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$root/build-asan" --output-on-failure -j "$jobs" --timeout 900 -LE no_sanitizer

if [ "$kernel_rc" -ne 0 ]; then
  echo "== FAILED: the emulated-kernel tier (exit $kernel_rc; see its FAIL lines above)" >&2
  exit 1
fi
echo "== all tests passed"
