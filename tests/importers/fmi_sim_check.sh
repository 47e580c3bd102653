#!/usr/bin/env bash
# fmi-sim against fmpy, outside the test suite: building fmi-sim takes about
# 9.5 minutes on a 2-core machine, too long for every CI run.
#
#   bash tests/importers/fmi_sim_check.sh [--install]
#
# --install first builds fmi-sim (tests/importers/install.sh --with-fmi-sim).
# Runs the test suite's fmi-sim tests (tests/test_importers.py::test_fmi_sim and
# tests/test_importers_fmi3.py's, which run whenever fmi-sim is on PATH) on the
# packaged FMUs (packaging them if missing): FMI 2.0 and 3.0, both modes, against
# fmpy; fails if fmi-sim prints a warning or an error or differs.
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

# The fmi-sim tests of the test suite: FMI 2.0 CS against fmpy, FMI 2.0 and
# FMI 3.0 Model Exchange against fmpy's Euler, FMI 3.0 CS.
.venv/bin/python -m pytest -q -k fmi_sim \
    tests/test_importers.py tests/test_importers_fmi3.py
echo "fmi-sim check: passed"
