#!/usr/bin/env bash
# Every test: installs what the tests need (a venv under the repo), then runs
# clippy, cargo test, packages the FMU and runs pytest against the .fmu.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
start=$(date +%s)

bash validation/ensure_venv.sh
echo "== cross toolchains: portable linux64, win64 (+ Wine), aarch64-linux (+ qemu), darwin (+ llvm)"
bash packaging/install_toolchains.sh
echo "== importers for tests/test_importers.py: libcosim, ecos, fmu-manipulation-toolbox"
bash tests/importers/install.sh
echo "== headless chromium for tests/test_documentation_render.py"
bash tests/install_chromium.sh
if ! command -v valgrind >/dev/null && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "== installing valgrind for the leak check"
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq valgrind >/dev/null
fi

if cargo clippy --version >/dev/null 2>&1; then
    echo "== cargo clippy (warnings are errors)"
    cargo clippy --workspace --all-targets --all-features --quiet -- -D warnings
else
    echo "== cargo clippy is not installed: skipped (rustup component add clippy)"
fi

echo "== cargo test"
cargo test --workspace --all-features

echo "== packaging (with the reference results inside)"
bash validation/build_fmu.sh

echo "== leak check under valgrind: FMI 2.0 1000 Co-Simulation cycles (100 steps) and 1000 Model Exchange cycles (100 right-hand sides); FMI 3.0 50 of each"
bash tests/leak/leak_check.sh 1000 50

echo "== pytest"
.venv/bin/python -m pytest tests

echo "== all tests passed in $(( $(date +%s) - start )) s"
