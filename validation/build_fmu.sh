#!/usr/bin/env bash
# Builds target/fmu/MRBDHalfCar.fmu with the independent reference's results
# inside (extra/org.fmi-standard.fmi-ls-ref/) and the explorer (explorer/build.sh:
# documentation/explorer/ in every FMU; left out, with a SKIP, when the
# wasm32-unknown-unknown target is not installed). Needs the venv
# (validation/ensure_venv.sh). Extra arguments go to the packaging tool,
# e.g. --validation-html validation/out/validation.html.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
# cargo-about for the FMUs' licence notices, only if missing (packaging warns without it, fails under CI).
bash packaging/install_license_tool.sh || echo "build_fmu: cargo-about could not be installed"
.venv/bin/mrbd-reference-results --out target/reference-results
bash explorer/build.sh
site="${CARGO_TARGET_DIR:-$root/target}/explorer/site"
explorer=()
[ -f "$site/model-wasm.js" ] && explorer=(--explorer "$site")
cargo run --release --quiet -p packaging -- --reference-results target/reference-results "${explorer[@]}" "$@"
