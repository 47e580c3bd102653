#!/usr/bin/env bash
# Every test: installs what the tests need (a venv under the repo), then runs
# clippy, cargo test, packages the FMU and runs pytest against the .fmu.
# With CI=true (or 1, yes) every tool this promises must be there: a toolchain,
# clippy, valgrind or chromium that cannot be installed fails the run with the
# reason, and tests/conftest.py turns a pytest skip into a failure. Without CI
# such a tool is reported as SKIP and its check left out.
set -euo pipefail
CI="${CI:-}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
start=$(date +%s)
case "${CI,,}" in true | 1 | yes) ci=1 ;; *) ci=0 ;; esac
step() {  # step TITLE: a phase's title with the seconds since the start (where the time goes)
    echo "== $1 [$(( $(date +%s) - start )) s]"
}
missing() {  # missing WHAT REASON: fails in CI, else says what is skipped
    if [ "$ci" = 1 ]; then
        echo "FAIL: CI=$CI and the test command promises $1, but $2" >&2
        exit 1
    fi
    echo "== SKIP $1: $2"
}

bash validation/ensure_venv.sh
step "format and lint: cargo fmt --check, ruff check, ruff format --check (any finding fails the run)"
cargo fmt --all --check
.venv/bin/ruff check .
.venv/bin/ruff format --check .
step "cross toolchains: portable linux64, win64 (+ Wine), aarch64-linux (+ qemu), darwin (+ llvm)"
bash packaging/install_toolchains.sh
step "importers for tests/test_importers.py: libcosim, ecos, fmu-manipulation-toolbox"
bash tests/importers/install.sh
step "headless chromium for tests/test_documentation_render.py and tests/test_explorer_page.py"
bash tests/install_chromium.sh
step "libclang for bindgen (fmi-sys: fmu-src/tests/header_signatures.rs)"
bash tests/install_libclang.sh
if ! command -v valgrind >/dev/null && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    step "installing valgrind for the leak check"
    { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq valgrind >/dev/null; } \
        || echo "== apt-get could not install valgrind"
fi

if ! cargo clippy --version >/dev/null 2>&1 && command -v rustup >/dev/null; then
    step "installing clippy (rustup component add clippy)"
    rustup component add clippy >/dev/null 2>&1 || true
fi
# The explorer: its WebAssembly build (explorer/build.sh, run by validation/build_fmu.sh) and node
# for tests/test_explorer_model.py.
wasm_installed() { rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; }
if ! wasm_installed && command -v rustup >/dev/null; then
    step "installing the wasm32-unknown-unknown target for the explorer (rustup target add)"
    rustup target add wasm32-unknown-unknown >/dev/null 2>&1 || true
fi
wasm_installed || missing "the explorer" "the Rust target wasm32-unknown-unknown is not installed and rustup could not add it"
if ! command -v node >/dev/null && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    step "installing node for the explorer's model test"
    { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq nodejs >/dev/null; } \
        || echo "== apt-get could not install nodejs"
fi

if cargo clippy --version >/dev/null 2>&1; then
    step "cargo clippy (warnings are errors)"
    # --release: the build scripts and proc-macros it compiles (bindgen's among them) are the
    # ones cargo test --release below reuses, instead of a second set in the dev profile.
    cargo clippy --release --workspace --all-targets --all-features --quiet -- -D warnings
else
    missing "cargo clippy" "it is not installed and rustup could not add it (rustup component add clippy)"
fi

# --release: the test profile's optimisation (opt-level 3) without its debug info, and the later
# builds of packaging, mrbd-linear and mrbd-fit reuse what it built (measured from an empty target:
# 105 s + 47 s, against 187 s + 86 s with the test profile).
step "cargo test --release"
cargo test --release --workspace --all-features

step "packaging (with the reference results inside)"
bash validation/build_fmu.sh
bash packaging/release_bundle.sh  # dist/mrbd-fmu-<version>/ and its .tar.gz, for tests/test_release_bundle.py

# The leak check runs beside pytest: pytest keeps one core busy, valgrind the other.
leak_pid=
leak_log=target/leak_check.log
if command -v valgrind >/dev/null; then
    step "leak check under valgrind, beside pytest (log: $leak_log): FMI 2.0 1000 Co-Simulation cycles (100 steps) and 1000 Model Exchange cycles (100 right-hand sides); FMI 3.0 50 of each"
    bash tests/leak/leak_check.sh 1000 50 > "$leak_log" 2>&1 &
    leak_pid=$!
else
    missing "the valgrind leak check" "valgrind is not installed (as root: apt-get install -y valgrind)"
fi

step "pytest"
# -rs: the reason of every skip (in CI only the ones conftest.py allows remain).
.venv/bin/python -m pytest -rs tests

if [ -n "$leak_pid" ]; then
    if wait "$leak_pid"; then
        step "leak check passed"
        cat "$leak_log"
    else
        cat "$leak_log"
        echo "FAIL: the leak check under valgrind (above)" >&2
        exit 1
    fi
fi

echo "== all tests passed in $(( $(date +%s) - start )) s"
