#!/usr/bin/env bash
# Leak check: runs tests/leak/driver.c (FMI 2.0 Co-Simulation, then Model
# Exchange cycles) and tests/leak/driver_fmi3.c (the same for FMI 3.0, with
# arrays, derivatives and FMU states) under valgrind memcheck against the
# packaged FMUs' binaries: MRBDHalfCar, then MRBDFullCar, MRBDPack4 and
# FullCarBody with a tenth of the cycles (at least one) each. Fails on
# definite or indirect leaks, invalid reads or writes, or any other memcheck
# error.
# Usage: leak_check.sh [FMI 2.0 cycles of each interface, default 1000]
#                      [FMI 3.0 cycles of each interface, default 50: an FMI 3.0 cycle
#                      also takes derivatives and costs about 6x an FMI 2.0 one]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cycles="${1:-1000}"
cycles3="${2:-50}"
work="$root/target/leak-check"
python="$root/.venv/bin/python"
command -v valgrind >/dev/null || { echo "error: valgrind is not installed (apt-get install -y valgrind)" >&2; exit 1; }
mkdir -p "$work"
gcc -O1 -g -Wall -Wextra -Werror -o "$work/driver" "$root/tests/leak/driver.c" -ldl
gcc -O1 -g -Wall -Wextra -Werror -o "$work/driver_fmi3" "$root/tests/leak/driver_fmi3.c" -ldl
memcheck=(valgrind --tool=memcheck --leak-check=full --show-leak-kinds=definite,indirect
    --errors-for-leak-kinds=definite,indirect --error-exitcode=1)
summary="cycles|ERROR SUMMARY|definitely|indirectly|possibly|in use at exit|All heap blocks"

# check MODEL FMI2_CYCLES FMI3_CYCLES STATES: STATES is where the drivers take their FMU-state
# round trips ("stepped": after the steps; "start": right after initialisation).
check() {
    local model="$1" n2="$2" n3="$3" states="$4"
    local fmu="$root/target/fmu/$model.fmu" fmu3="$root/target/fmu/fmi3/$model.fmu"
    for f in "$fmu" "$fmu3"; do
        [ -f "$f" ] || { echo "error: $f missing; run cargo run --release -p packaging" >&2; exit 1; }
    done
    # Python's zipfile rather than unzip, which a minimal Debian may lack.
    rm -rf "$work/$model" && "$python" -m zipfile -e "$fmu" "$work/$model"
    rm -rf "$work/$model-fmi3" && "$python" -m zipfile -e "$fmu3" "$work/$model-fmi3"
    # GUID, continuous states, Real outputs, time events per cycle (tests/leak/model_args.py).
    local args
    mapfile -t args < <("$python" "$root/tests/leak/model_args.py" "$fmu")
    echo "$model FMI 2.0: $n2 cycles of each interface, $(( $(tr -cd , <<<"${args[2]}" | wc -c) + 1 )) outputs read"
    "${memcheck[@]}" "$work/driver" "$work/$model/binaries/linux64/$model.so" "${args[0]}" "$n2" "${args[1]}" \
        "${args[2]}" "$states" "${args[3]}" 2>&1 | tee "$work/valgrind-$model.log" | grep -E "$summary"
    # Token, continuous states, Float64 outputs, modes.frequency, an acceleration, an input, time events.
    mapfile -t args < <("$python" "$root/tests/leak/model_args.py" "$fmu3")
    echo "$model FMI 3.0: $n3 cycles of each interface"
    "${memcheck[@]}" "$work/driver_fmi3" "$work/$model-fmi3/binaries/x86_64-linux/$model.so" "${args[0]}" "$n3" \
        "${args[1]}" "${args[2]}" "${args[3]}" "${args[4]}" "${args[5]}" "$states" "${args[6]}" 2>&1 |
        tee "$work/valgrind_fmi3-$model.log" | grep -E "$summary"
}

check MRBDHalfCar "$cycles" "$cycles3" stepped
tenth="$(( cycles / 10 > 0 ? cycles / 10 : 1 ))" tenth3="$(( cycles3 / 10 > 0 ? cycles3 / 10 : 1 ))"
for model in MRBDFullCar MRBDPack4 FullCarBody; do
    check "$model" "$tenth" "$tenth3" stepped
done
