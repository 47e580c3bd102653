#!/usr/bin/env bash
# win64 check: runs the FMU's Windows DLL under Wine and the Linux .so
# natively through the same C driver (tests/win64/driver.c: 2000 steps of
# 1 ms, all outputs after every step) and compares the two CSVs. Passes when,
# for every output, max |win - linux| / peak |linux| <= 1e-12; prints whether
# the results are bit-identical and which outputs differ.
#
# Usage: run_wine_test.sh [--fmu F.fmu] [--so lib.so] [--dll lib.dll]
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
work="$root/target/win64-test"
fmu="$root/target/fmu/MRBDHalfCar.fmu"
so="" dll="" fresh=0 shim=1 keep_server=0
while [ $# -gt 0 ]; do
    case "$1" in
        --fmu) fmu="$2"; shift 2 ;;
        --so) so="$2"; shift 2 ;;
        --dll) dll="$2"; shift 2 ;;
        --fresh) fresh=1; shift ;;
        --no-shim) shim=0; shift ;;
        --keep-server) keep_server=1; shift ;;
        *) echo "usage: $0 [--fmu F] [--so S] [--dll D] [--fresh] [--no-shim] [--keep-server]" >&2; exit 2 ;;
    esac
done
skip() { echo "SKIP: $*"; exit 77; }
now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.2f", b - a }'; }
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
[ -n "$so" ] || so="$work/fmu/binaries/linux64/MRBDHalfCar.so"
if [ -z "$dll" ]; then
    if [ -f "$work/fmu/binaries/win64/MRBDHalfCar.dll" ]; then
        dll="$work/fmu/binaries/win64/MRBDHalfCar.dll"
    elif [ -f "$root/target/x86_64-pc-windows-gnu/release/MRBDHalfCar.dll" ]; then
        dll="$root/target/x86_64-pc-windows-gnu/release/MRBDHalfCar.dll"
        echo "note: $fmu has no binaries/win64; using $dll (built separately: it must come from the same sources as the .so)"
    else
        skip "no win64 DLL: neither binaries/win64/MRBDHalfCar.dll in $fmu nor target/x86_64-pc-windows-gnu/release/MRBDHalfCar.dll"
    fi
fi
[ -f "$so" ] || { echo "error: $so missing" >&2; exit 2; }
[ -f "$dll" ] || skip "$dll missing"
so="$(cd "$(dirname "$so")" && pwd)/$(basename "$so")"
dll="$(cd "$(dirname "$dll")" && pwd)/$(basename "$dll")"
echo "linux64: $so"
echo "win64:   $dll"

# GUID and outputs (causality="output", in model-description order) from the XML.
md="$work/fmu/modelDescription.xml"
guid="$("$python" - "$md" "$work/outputs.txt" <<'EOF'
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
with open(sys.argv[2], "w") as f:
    for v in root.iter("ScalarVariable"):
        if v.get("causality") == "output":
            f.write(f"{v.get('valueReference')} {v.get('name')}\n")
print(root.get("guid"))
EOF
)"
echo "guid:    $guid, $(wc -l < "$work/outputs.txt") outputs"

# --- build ----------------------------------------------------------------
t0=$(now)
cflags=(-O2 -std=c11 -Wall -Wextra -Werror)
gcc "${cflags[@]}" -D_POSIX_C_SOURCE=200809L -o "$work/driver" "$here/driver.c" -ldl
x86_64-w64-mingw32-gcc "${cflags[@]}" -static -o "$work/bin/driver.exe" "$here/driver.c"
rm -f "$work/bin/bcryptprimitives.dll"
if [ "$shim" = 1 ]; then
    x86_64-w64-mingw32-gcc "${cflags[@]}" -static -shared -o "$work/bin/bcryptprimitives.dll" "$here/prng_shim.c" -lbcrypt
fi
echo "built drivers$([ "$shim" = 1 ] && echo " and ProcessPrng shim") in $(elapsed "$t0") s"

# --- native run -----------------------------------------------------------
t0=$(now)
(cd "$work" && ./driver "$so" "$guid" outputs.txt linux.csv)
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
rm -f "$work/win.csv"
status=0
(cd "$work/bin" && WINEDLLOVERRIDES="bcryptprimitives=n,b;mscoree,mshtml=" \
    "$wine" driver.exe "$(winpath "$dll")" "$guid" "$(winpath "$work/outputs.txt")" "$(winpath "$work/win.csv")") || status=$?
echo "wine run: $(elapsed "$t0") s"
if [ "$keep_server" = 0 ] && [ -n "$wineserver" ]; then "$wineserver" -w; fi
if [ "$status" != 0 ]; then
    echo "FAIL: the win64 driver exited with status $status$([ "$shim" = 0 ] && echo " (run without the ProcessPrng shim)")"
    exit 1
fi

# --- compare --------------------------------------------------------------
"$python" - "$work/linux.csv" "$work/win.csv" <<'EOF'
import csv, struct, sys
TOL = 1e-12
def load(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(x) for x in r] for r in rows[1:]]
(h1, a), (h2, b) = load(sys.argv[1]), load(sys.argv[2])
bits = lambda x: struct.pack("<d", x)
if h1 != h2 or len(a) != len(b):
    print(f"FAIL: shapes differ: {len(h1)}x{len(a)} vs {len(h2)}x{len(b)}")
    sys.exit(1)
if any(bits(r[0]) != bits(s[0]) for r, s in zip(a, b)):
    print("FAIL: time columns differ")
    sys.exit(1)
worst, differing = 0.0, []
for j, name in enumerate(h1[1:], start=1):
    peak = max(abs(r[j]) for r in a)
    diff = max(abs(r[j] - s[j]) for r, s in zip(a, b))
    ndiff = sum(bits(r[j]) != bits(s[j]) for r, s in zip(a, b))
    rel = diff / peak if peak > 0 else (0.0 if diff == 0 else float("inf"))
    worst = max(worst, rel)
    if ndiff:
        first = next(i for i, (r, s) in enumerate(zip(a, b)) if bits(r[j]) != bits(s[j]))
        differing.append(name)
        print(f"  differs: {name}: {ndiff}/{len(a)} samples, first at t={a[first][0]:g} s, "
              f"max abs {diff:.3e}, max rel to peak ({peak:.3e}) {rel:.3e}")
print(f"{len(a)} samples x {len(h1) - 1} outputs; "
      + ("bit-identical: yes" if not differing else f"bit-identical: no ({len(differing)} outputs differ)"))
print(f"max relative difference (to each output's peak): {worst:.3e} (limit {TOL:g})")
if worst > TOL:
    print("FAIL: win64 and linux64 results differ by more than the limit")
    sys.exit(1)
print("PASS")
EOF
echo "total: $(elapsed "$t_start") s"
