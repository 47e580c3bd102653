#!/usr/bin/env bash
# Every test: installs what the tests need (a venv under the repo), then runs
# clippy, cargo test, packages the FMU and runs pytest against the .fmu.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
start=$(date +%s)

bash validation/ensure_venv.sh

if cargo clippy --version >/dev/null 2>&1; then
    echo "== cargo clippy (warnings are errors)"
    cargo clippy --workspace --all-targets --all-features --quiet -- -D warnings
else
    echo "== cargo clippy is not installed: skipped (rustup component add clippy)"
fi

echo "== cargo test"
cargo test --workspace --all-features

echo "== packaging"
cargo run --release --quiet -p packaging

echo "== pytest"
.venv/bin/python -m pytest tests validation

echo "== all tests passed in $(( $(date +%s) - start )) s"
