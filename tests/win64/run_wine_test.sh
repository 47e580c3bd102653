#!/usr/bin/env bash
# win64 check: runs the FMU's Windows DLL under Wine and the Linux .so
# natively through the same C driver (tests/cross/driver.c: 2000 steps of
# 1 ms, all outputs after every step) and compares the two CSVs
# (tests/cross/compare_runs.py). Passes when,
# for every output, max |win - linux| / peak |linux| <= 1e-12; prints whether
# the results are bit-identical and which outputs differ.
#
# With --fmi3 the same through FMI 3.0 Co-Simulation (tests/cross/
# driver_fmi3.c) against the FMI 3.0 FMU's binaries/x86_64-linux and
# binaries/x86_64-windows (default FMU target/fmu/fmi3/MRBDHalfCar.fmu).
#
# Usage: run_wine_test.sh [--fmu F.fmu] [--so lib.so] [--dll lib.dll] [--fmi3]
#                         [--fresh] [--no-shim] [--keep-server]
#   default binaries: those in the FMU (target/fmu/MRBDHalfCar.fmu); when the
#   FMU has no binaries/win64, target/x86_64-pc-windows-gnu/release/MRBDHalfCar.dll.
#   --fresh     delete the Wine prefix first (measures the first-run cost)
#   --no-shim   run without the ProcessPrng shim (shows whether Wine needs it)
# Exit: 0 pass, 1 fail, 2 setup error, 77 skipped (mingw, wine or DLL missing).
# Work dir: target/win64-test/ (drivers, shim, WINEPREFIX, CSVs).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
here="$root/tests/win64"
cross="$root/tests/cross"
work="$root/target/win64-test"
fmu="$root/target/fmu/MRBDHalfCar.fmu"
so="" dll="" fresh=0 shim=1 keep_server=0 fmi3=0
while [ $# -gt 0 ]; do
    case "$1" in
        --fmu) fmu="$2"; shift 2 ;;
        --fmi3) fmi3=1; shift ;;
        --so) so="$2"; shift 2 ;;
        --dll) dll="$2"; shift 2 ;;
        --fresh) fresh=1; shift ;;
        --no-shim) shim=0; shift ;;
        --keep-server) keep_server=1; shift ;;
        *) echo "usage: $0 [--fmu F] [--so S] [--dll D] [--fmi3] [--fresh] [--no-shim] [--keep-server]" >&2; exit 2 ;;
    esac
done
# The FMI 2.0 or FMI 3.0 driver and platform folders.
driver_c="$cross/driver.c" linux_dir=linux64 win_dir=win64 tag=""
if [ "$fmi3" = 1 ]; then
    driver_c="$cross/driver_fmi3.c" linux_dir=x86_64-linux win_dir=x86_64-windows tag="_fmi3"
    [ "$fmu" != "$root/target/fmu/MRBDHalfCar.fmu" ] || fmu="$root/target/fmu/fmi3/MRBDHalfCar.fmu"
fi
source "$root/tests/cross/common.sh"
t_start=$(now)

# --- tools ----------------------------------------------------------------
command -v x86_64-w64-mingw32-gcc >/dev/null || skip "x86_64-w64-mingw32-gcc not found (apt-get install gcc-mingw-w64-x86-64)"
command -v gcc >/dev/null || skip "gcc not found"
wine=""
if command -v wine64 >/dev/null; then wine="$(command -v wine64)"
elif [ -x /usr/lib/wine/wine64 ]; then wine=/usr/lib/wine/wine64
fi
[ -n "$wine" ] || skip "wine64 not found (apt-get install wine64)"
wineserver=""
for c in "$(dirname "$wine")/wineserver" /usr/lib/wine/wineserver64 /usr/lib/wine/wineserver "$(command -v wineserver || true)"; do
    if [ -n "$c" ] && [ -x "$c" ]; then wineserver="$c"; break; fi
done
python="${PYTHON:-python3}"
command -v "$python" >/dev/null || { echo "error: $python not found" >&2; exit 2; }

# --- inputs ---------------------------------------------------------------
[ -f "$fmu" ] || { echo "error: $fmu missing; run cargo run --release -p packaging" >&2; exit 2; }
mkdir -p "$work/bin"
rm -rf "$work/fmu" && mkdir -p "$work/fmu"
"$python" -m zipfile -e "$fmu" "$work/fmu"  # not unzip: a minimal Debian may lack it
[ -n "$so" ] || so="$work/fmu/binaries/$linux_dir/MRBDHalfCar.so"
if [ -z "$dll" ]; then
    if [ -f "$work/fmu/binaries/$win_dir/MRBDHalfCar.dll" ]; then
        dll="$work/fmu/binaries/$win_dir/MRBDHalfCar.dll"
    elif [ -f "$root/target/x86_64-pc-windows-gnu/release/MRBDHalfCar.dll" ]; then
        dll="$root/target/x86_64-pc-windows-gnu/release/MRBDHalfCar.dll"
        echo "note: $fmu has no binaries/win64; using $dll (built separately: it must come from the same sources as the .so)"
    else
        skip "no win64 DLL: neither binaries/$win_dir/MRBDHalfCar.dll in $fmu nor target/x86_64-pc-windows-gnu/release/MRBDHalfCar.dll"
    fi
fi
[ -f "$so" ] || { echo "error: $so missing" >&2; exit 2; }
[ -f "$dll" ] || skip "$dll missing"
so="$(absolute "$so")"
dll="$(absolute "$dll")"
echo "linux64: $so"
echo "win64:   $dll"

# GUID (or FMI 3.0 instantiation token) and outputs (causality="output", in model-description order) from the XML.
md="$work/fmu/modelDescription.xml"
guid="$("$python" "$cross/compare_runs.py" outputs "$md" "$work/outputs.txt")"
echo "guid:    $guid, $(wc -l < "$work/outputs.txt") outputs"

# --- build ----------------------------------------------------------------
t0=$(now)
cflags=(-O2 -std=c11 -Wall -Wextra -Werror)
gcc "${cflags[@]}" -D_POSIX_C_SOURCE=200809L -o "$work/driver$tag" "$driver_c" -ldl
x86_64-w64-mingw32-gcc "${cflags[@]}" -static -o "$work/bin/driver$tag.exe" "$driver_c"
rm -f "$work/bin/bcryptprimitives.dll"
if [ "$shim" = 1 ]; then
    x86_64-w64-mingw32-gcc "${cflags[@]}" -static -shared -o "$work/bin/bcryptprimitives.dll" "$here/prng_shim.c" -lbcrypt
fi
echo "built drivers$([ "$shim" = 1 ] && echo " and ProcessPrng shim") in $(elapsed "$t0") s"

# --- native run -----------------------------------------------------------
t0=$(now)
(cd "$work" && "./driver$tag" "$so" "$guid" outputs.txt "linux$tag.csv")
echo "native run: $(elapsed "$t0") s"

# --- wine run -------------------------------------------------------------
export WINEPREFIX="$work/prefix" WINEDEBUG=-all WINEARCH=win64
unset DISPLAY WAYLAND_DISPLAY
if [ "$fresh" = 1 ]; then
    [ -n "$wineserver" ] && "$wineserver" -k 2>/dev/null || true
    rm -rf "$WINEPREFIX"
fi
if [ ! -f "$WINEPREFIX/system.reg" ]; then
    t0=$(now)
    # No Mono/Gecko install prompts: nothing here needs .NET or a browser.
    WINEDLLOVERRIDES="mscoree,mshtml=" "$wine" wineboot -i >/dev/null 2>&1 || true
    [ -n "$wineserver" ] && "$wineserver" -w
    [ -f "$WINEPREFIX/system.reg" ] || { echo "error: wineboot did not create $WINEPREFIX" >&2; exit 2; }
    echo "wine prefix created in $(elapsed "$t0") s"
fi
winpath() { printf 'Z:%s' "${1//\//\\}"; }
t0=$(now)
rm -f "$work/win$tag.csv"
status=0
(cd "$work/bin" && WINEDLLOVERRIDES="bcryptprimitives=n,b;mscoree,mshtml=" \
    "$wine" "driver$tag.exe" "$(winpath "$dll")" "$guid" "$(winpath "$work/outputs.txt")" "$(winpath "$work/win$tag.csv")") || status=$?
echo "wine run: $(elapsed "$t0") s"
if [ "$keep_server" = 0 ] && [ -n "$wineserver" ]; then "$wineserver" -w; fi
if [ "$status" != 0 ]; then
    echo "FAIL: the win64 driver exited with status $status$([ "$shim" = 0 ] && echo " (run without the ProcessPrng shim)")"
    exit 1
fi

# --- compare --------------------------------------------------------------
"$python" "$cross/compare_runs.py" compare "$work/linux$tag.csv" "$work/win$tag.csv" win64
echo "total: $(elapsed "$t_start") s"
