#!/usr/bin/env bash
# Leak check: runs tests/leak/driver.c (FMI 2.0 Co-Simulation, then Model
# Exchange cycles) and tests/leak/driver_fmi3.c (the same for FMI 3.0, with
# arrays, derivatives and FMU states) under valgrind memcheck against the
# packaged FMUs' binaries. Fails on definite or indirect leaks, invalid reads
# or writes, or any other memcheck error.
# Usage: leak_check.sh [FMI 2.0 cycles of each interface, default 1000]
#                      [FMI 3.0 cycles of each interface, default 50: an FMI 3.0 cycle
#                      also takes derivatives and costs about 6x an FMI 2.0 one]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cycles="${1:-1000}"
cycles3="${2:-50}"
fmu="$root/target/fmu/MRBDHalfCar.fmu"
fmu3="$root/target/fmu/fmi3/MRBDHalfCar.fmu"
work="$root/target/leak-check"
for f in "$fmu" "$fmu3"; do
    [ -f "$f" ] || { echo "error: $f missing; run cargo run --release -p packaging" >&2; exit 1; }
done
command -v valgrind >/dev/null || { echo "error: valgrind is not installed (apt-get install -y valgrind)" >&2; exit 1; }
mkdir -p "$work"
# Python's zipfile rather than unzip, which a minimal Debian may lack.
rm -rf "$work/fmu" && "$root/.venv/bin/python" -m zipfile -e "$fmu" "$work/fmu"
rm -rf "$work/fmu3" && "$root/.venv/bin/python" -m zipfile -e "$fmu3" "$work/fmu3"
gcc -O1 -g -Wall -Wextra -Werror -o "$work/driver" "$root/tests/leak/driver.c" -ldl
gcc -O1 -g -Wall -Wextra -Werror -o "$work/driver_fmi3" "$root/tests/leak/driver_fmi3.c" -ldl
guid="$("$root/.venv/bin/python" -c 'import sys, zipfile, re; print(re.search(r"guid=\"([^\"]*)\"", zipfile.ZipFile(sys.argv[1]).read("modelDescription.xml").decode()).group(1))' "$fmu")"
# The number of continuous states: the <Unknown> elements of <Derivatives>.
nx="$("$root/.venv/bin/python" -c 'import sys, zipfile, re; xml = zipfile.ZipFile(sys.argv[1]).read("modelDescription.xml").decode(); print(len(re.findall(r"<Unknown ", re.search(r"<Derivatives>(.*?)</Derivatives>", xml, re.S).group(1))))' "$fmu")"
# The generated outputs vr list in driver.c must match the table: 23 outputs from vr 28.
valgrind --tool=memcheck --leak-check=full --show-leak-kinds=definite,indirect \
    --errors-for-leak-kinds=definite,indirect --error-exitcode=1 \
    "$work/driver" "$work/fmu/binaries/linux64/MRBDHalfCar.so" "$guid" "$cycles" "$nx" 2>&1 | tee "$work/valgrind.log" | grep -E "cycles|ERROR SUMMARY|definitely|indirectly|possibly|in use at exit|All heap blocks"
# FMI 3.0: the instantiation token and the <ContinuousStateDerivative> elements of the FMI 3.0 description.
token="$("$root/.venv/bin/python" -c 'import sys, zipfile, re; print(re.search(r"instantiationToken=\"([^\"]*)\"", zipfile.ZipFile(sys.argv[1]).read("modelDescription.xml").decode()).group(1))' "$fmu3")"
nx3="$("$root/.venv/bin/python" -c 'import sys, zipfile; print(zipfile.ZipFile(sys.argv[1]).read("modelDescription.xml").decode().count("<ContinuousStateDerivative "))' "$fmu3")"
valgrind --tool=memcheck --leak-check=full --show-leak-kinds=definite,indirect \
    --errors-for-leak-kinds=definite,indirect --error-exitcode=1 \
    "$work/driver_fmi3" "$work/fmu3/binaries/x86_64-linux/MRBDHalfCar.so" "$token" "$cycles3" "$nx3" 2>&1 | tee "$work/valgrind_fmi3.log" | grep -E "cycles|ERROR SUMMARY|definitely|indirectly|possibly|in use at exit|All heap blocks"
