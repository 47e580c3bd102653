#!/usr/bin/env bash
# The validation: builds the FMU, compares it with the paper (Tables 3-6,
# Figs. 7-12) in validation/out/report.md and validation/out/validation.html,
# then re-packages the FMU with that HTML inside as documentation/validation.html.
# Packaging goes through validation/build_fmu.sh, so the FMU also keeps the
# independent reference's results (extra/org.fmi-standard.fmi-ls-ref/).
# Extra arguments go to mrbd-report (mrbd_validation.report.main; e.g. --stop-time 5).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
start=$(date +%s)

echo "== venv"
bash validation/ensure_venv.sh
echo "== packaging the FMU (cargo run --release -p packaging, via validation/build_fmu.sh)"
bash validation/build_fmu.sh
echo "== example parameter study (mrbd-sweep, validation/studies/isolation_map.toml; --resume reuses finished cases)"
.venv/bin/mrbd-sweep validation/studies/isolation_map.toml --resume
echo "== validation report"
.venv/bin/mrbd-report --out validation/out "$@"
echo "== re-packaging the FMU with documentation/validation.html"
bash validation/build_fmu.sh --validation-html validation/out/validation.html

fmu="${CARGO_TARGET_DIR:-$root/target}/fmu/MRBDHalfCar.fmu"
echo "== done in $(( $(date +%s) - start )) s"
echo "report (Markdown): $root/validation/out/report.md"
echo "report (HTML):     $root/validation/out/validation.html"
echo "FMU with report:   $fmu"
