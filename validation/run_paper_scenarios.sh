#!/usr/bin/env bash
# The main job: build the FMU, then simulate the paper's nine scenarios with it
# through fmpy. Extra arguments go to mrbd-paper-scenarios (mrbd_validation.paper.scenarios)
# (for example --parameter-set paper_units).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash validation/ensure_venv.sh
bash validation/build_fmu.sh
.venv/bin/mrbd-paper-scenarios "$@"
