#!/usr/bin/env bash
# Installs the Debian 12 packages imud needs to build, test and run. Idempotent; asks apt only
# for what is missing. Needs root (or sudo).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev nlohmann-json3-dev libcli11-dev libtomlplusplus-dev
  libsystemd-dev libgpiod-dev libhidapi-dev libusb-1.0-0-dev zlib1g-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-numpy python3-matplotlib socat groff man-db scdoc systemd hyperfine
  # tests/deps/: shfmt parses the scripts to find every program they call
  shfmt
  # tests/daemon/test_unit_hardening.py: the unit's syscall filter applied with libseccomp
  python3-seccomp
  # the emulated-kernel tier (tests/kernel/): qemu, a static busybox, module tools, CUSE
  qemu-system-x86 busybox-static kmod cpio xz-utils file libfuse3-dev fuse3
  # fuzzing (tests/fuzz/): clang's libFuzzer, ASan and UBSan runtimes, llvm-symbolizer for stacks
  clang-14 libclang-rt-14-dev llvm-14
  # the Debian package (debian/, tests/package/run): dpkg-buildpackage, dh, dh_python3, lintian
  dpkg-dev debhelper dh-python lintian
  # tools/check-format.sh (CI): clang-format over every C++ file
  clang-format
  # tools/lint.sh: clang-tidy-14 and its run-clang-tidy-14
  clang-tidy-14
  # outputs (docs/outputs.md): libmosquitto for MQTT; the real peers the tests talk to: a
  # mosquitto broker, gpsd with gpspipe and its Python module, pynmea2
  libmosquitto-dev mosquitto mosquitto-clients gpsd gpsd-clients python3-gps python3-nmea2
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}" >&2
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
# The kernel tier fetches Debian's kernel packages with apt-get download: the lists must know them.
if ! apt-cache show linux-image-amd64 >/dev/null 2>&1; then
  echo "install-deps: apt lists do not know linux-image-amd64, updating them" >&2
  $sudo apt-get update -qq
fi
