#!/usr/bin/env bash
# The whole test suite: installs the packages, checks the C++ formatting, builds (warnings are
# errors), runs every test, then the emulated-kernel tier (real kernel devices under qemu), then
# builds again with AddressSanitizer + UndefinedBehaviorSanitizer and runs the suite there, then
# the threaded tests under ThreadSanitizer, then a Release build of everything and the Debian
# package, then each fuzz target for a few seconds (IMUD_FUZZ_SECONDS).
# Real-data tests read IMUD_DATA_DIR (default: ../shared/data beside the checkout).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
export IMUD_DATA_DIR=${IMUD_DATA_DIR:-$(cd "$root/.." && pwd)/shared/data}
jobs=$(nproc)
# The tests that run several threads of the daemon at once (ThreadSanitizer's part).
tsan_tests='^(Server[A-Za-z]*|DirectAndQueued/ServerWriteMode|ClientTest|PrivilegeTest|SampleQueue|SimDevice|Replay|DeviceManager|UsbAutoAdd|SelfTestRequest|BusSelfTest|Capture[A-Za-z]*)[.]|^daemon_(protocol|lifecycle|imuctl|hotplug|hostile|gpsd|nmea|mqtt|time|mount|heading|selftest|calibration|capture)$|^MqttOutput[.]'

"$root/tools/install-deps.sh"

echo "== format (clang-format --dry-run --Werror over every C++ file)"
"$root/tools/check-format.sh"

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

echo "== build (ThreadSanitizer: the threaded parts)"
"$root/tools/build.sh" "$root/build-tsan" -DIMUD_TSAN=ON -DIMUD_BUILD_BENCH=OFF \
  -DIMUD_BUILD_KERNEL_TIER=OFF -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1" \
  -- imud imuctl man ipc_tests ipc_test_server devices_tests daemon_unit_tests bus_tests
echo "== threaded tests under TSan (server, sample queue, device manager, USB auto-add, outputs, self-test, daemon)"
TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 \
  ctest --test-dir "$root/build-tsan" --output-on-failure -j "$jobs" --timeout 900 \
  -R "$tsan_tests"

echo "== build (Release, as a packager configures it: every target, warnings are errors)"
"$root/tools/build.sh" "$root/build-release" -DCMAKE_BUILD_TYPE=Release
echo "== the Debian package (dpkg-buildpackage, lintian, the unpacked imud runs: tests/package/run)"
"$root/tests/package/run"

echo "== fuzzing (libFuzzer + ASan + UBSan, ${IMUD_FUZZ_SECONDS:=5} s per target: tests/fuzz/run)"
"$root/tests/fuzz/run" --seconds "$IMUD_FUZZ_SECONDS"

if [ "$kernel_rc" -ne 0 ]; then
  echo "== FAILED: the emulated-kernel tier (exit $kernel_rc; see its FAIL lines above)" >&2
  exit 1
fi
echo "== all tests passed"
