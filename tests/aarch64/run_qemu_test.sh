#!/usr/bin/env bash
# aarch64-linux check: runs the FMU's ARM Linux .so under qemu-user
# (qemu-aarch64 with Debian's arm64 cross glibc as its root, -L) and the
# x86-64 linux64 .so natively, each through the same C driver
# (tests/cross/driver.c: 2000 steps of 1 ms, all outputs after every step),
# and compares the two CSVs (tests/cross/compare_runs.py). Passes when, for
# every output, max |arm - x86| / peak |x86| <= 1e-12; prints whether the
# results are bit-identical and which outputs differ.
#
# Usage: run_qemu_test.sh [--fmu F.fmu] [--so linux64.so] [--arm-so aarch64.so]
#   default binaries: binaries/linux64 and binaries/aarch64-linux of the FMU
#   (target/fmu/MRBDHalfCar.fmu).
# Exit: 0 pass, 1 fail, 2 setup error, 77 skipped (cross compiler, qemu or the .so missing).
# Work dir: target/aarch64-test/ (drivers, CSVs).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cross="$root/tests/cross"
work="$root/target/aarch64-test"
fmu="$root/target/fmu/MRBDHalfCar.fmu"
sysroot=/usr/aarch64-linux-gnu
so="" arm_so=""
while [ $# -gt 0 ]; do
    case "$1" in
        --fmu) fmu="$2"; shift 2 ;;
        --so) so="$2"; shift 2 ;;
        --arm-so) arm_so="$2"; shift 2 ;;
        *) echo "usage: $0 [--fmu F] [--so S] [--arm-so A]" >&2; exit 2 ;;
    esac
done
source "$root/tests/cross/common.sh"
t_start=$(now)

# --- tools ----------------------------------------------------------------
command -v aarch64-linux-gnu-gcc >/dev/null || skip "aarch64-linux-gnu-gcc not found (apt-get install gcc-aarch64-linux-gnu)"
command -v qemu-aarch64 >/dev/null || skip "qemu-aarch64 not found (apt-get install qemu-user)"
[ -f "$sysroot/lib/libc.so.6" ] || skip "$sysroot/lib/libc.so.6 not found (apt-get install libc6-dev-arm64-cross)"
command -v gcc >/dev/null || skip "gcc not found"
python="${PYTHON:-python3}"
command -v "$python" >/dev/null || { echo "error: $python not found" >&2; exit 2; }

# --- inputs ---------------------------------------------------------------
[ -f "$fmu" ] || { echo "error: $fmu missing; run cargo run --release -p packaging" >&2; exit 2; }
mkdir -p "$work"
rm -rf "$work/fmu" && mkdir -p "$work/fmu"
"$python" -m zipfile -e "$fmu" "$work/fmu"
[ -n "$so" ] || so="$work/fmu/binaries/linux64/MRBDHalfCar.so"
[ -n "$arm_so" ] || arm_so="$work/fmu/binaries/aarch64-linux/MRBDHalfCar.so"
[ -f "$so" ] || { echo "error: $so missing" >&2; exit 2; }
[ -f "$arm_so" ] || skip "no aarch64 binary: $arm_so missing (packaging builds it when cargo-zigbuild and the Rust target are installed)"
so="$(absolute "$so")"
arm_so="$(absolute "$arm_so")"
echo "linux64:       $so"
echo "aarch64-linux: $arm_so"
guid="$("$python" "$cross/compare_runs.py" outputs "$work/fmu/modelDescription.xml" "$work/outputs.txt")"
echo "guid:    $guid, $(wc -l < "$work/outputs.txt") outputs"

# --- build ----------------------------------------------------------------
t0=$(now)
cflags=(-O2 -std=c11 -Wall -Wextra -Werror -D_POSIX_C_SOURCE=200809L)
gcc "${cflags[@]}" -o "$work/driver" "$cross/driver.c" -ldl
aarch64-linux-gnu-gcc "${cflags[@]}" -o "$work/driver-aarch64" "$cross/driver.c" -ldl
echo "built drivers in $(elapsed "$t0") s"

# --- runs -----------------------------------------------------------------
t0=$(now)
(cd "$work" && ./driver "$so" "$guid" outputs.txt linux.csv)
echo "native run: $(elapsed "$t0") s"
t0=$(now)
rm -f "$work/arm.csv"
status=0
(cd "$work" && qemu-aarch64 -L "$sysroot" ./driver-aarch64 "$arm_so" "$guid" outputs.txt arm.csv) || status=$?
echo "qemu run: $(elapsed "$t0") s"
if [ "$status" != 0 ]; then
    echo "FAIL: the aarch64 driver exited with status $status under qemu-aarch64"
    exit 1
fi

# --- compare --------------------------------------------------------------
"$python" "$cross/compare_runs.py" compare "$work/linux.csv" "$work/arm.csv" aarch64-linux
echo "total: $(elapsed "$t_start") s"
