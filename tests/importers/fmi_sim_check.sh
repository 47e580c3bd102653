#!/usr/bin/env bash
# fmi-sim against fmpy, outside the test suite: building fmi-sim takes about
# 11 minutes of CPU (measured 648 s; 24 min wall on this shared 2-core machine,
# at least ~6 min on a quiet one), too long for every CI run.
#
#   bash tests/importers/fmi_sim_check.sh [--install]
#
# --install first builds fmi-sim (tests/importers/install.sh --with-fmi-sim).
# Runs fmi-sim on target/fmu/MRBDHalfCar.fmu (packaging it if missing) for the
# default experiment, 20 s at 1 ms, and fmpy likewise; fails if fmi-sim prints
# a warning or an error or differs from fmpy by FMI_SIM_TOLERANCE (6e-13) of a
# signal's peak or more (measured 6.0e-14).
# tests/test_importers.py::test_fmi_sim does the same whenever fmi-sim is on PATH.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$root"

if [ "${1:-}" = --install ]; then
    bash tests/importers/install.sh --with-fmi-sim
fi
if ! command -v fmi-sim >/dev/null; then
    echo "error: fmi-sim is not on PATH; run: bash tests/importers/install.sh --with-fmi-sim" >&2
    exit 1
fi
if [ ! -f target/fmu/MRBDHalfCar.fmu ]; then
    cargo run --release --quiet -p packaging
fi

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
.venv/bin/python - target/fmu/MRBDHalfCar.fmu "$work" <<'EOF'
import sys
from pathlib import Path

sys.path.insert(0, "tests")
from importers.common import FMI_SIM_TOLERANCE, assert_agrees, check_covers_the_run, complaints, run_in_subprocess
from importers.fmi_sim import run_fmi_sim

fmu, work = sys.argv[1], Path(sys.argv[2])
reference, fmpy_log, _ = run_in_subprocess("run_fmpy.py", fmu, work / "fmpy")
assert not complaints(fmpy_log), "fmpy: " + "\n".join(complaints(fmpy_log))
(work / "fmi-sim").mkdir()
result, log, seconds = run_fmi_sim(fmu, work / "fmi-sim")
print(f"fmi-sim: {seconds:.1f} s")
found = complaints(log)
assert not found, "fmi-sim printed warnings or errors:\n" + "\n".join(found)
check_covers_the_run(result, first_time=0.0)
assert_agrees(result, reference, "fmi-sim", FMI_SIM_TOLERANCE)
print("fmi-sim check: passed")
EOF
