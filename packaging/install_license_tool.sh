#!/usr/bin/env bash
# Installs cargo-about, which writes the third-party licence notices packed into every FMU
# (documentation/licenses/third-party-licenses.html; packaging/src/licenses.rs), only if it is missing.
# Built from crates.io with its locked dependencies, once per machine: 7 min 19 s of CPU time (measured;
# about 4 minutes on 2 idle cores, estimated from it).
# Exits 1 with the reason if it cannot be installed; the caller decides whether that is fatal.
set -uo pipefail
version=0.9.3
if cargo about --version 2>/dev/null | grep -qx "cargo-about $version"; then
    exit 0
fi
echo "install_license_tool: cargo install cargo-about --version $version --locked --features cli"
start=$(date +%s)
# The binary needs the feature cli. Its release profile's fat LTO is turned off: a long single-threaded
# link, for a tool that runs 10 s per dependency graph either way.
if ! CARGO_PROFILE_RELEASE_LTO=false cargo install cargo-about --version "$version" --locked --features cli --quiet; then
    echo "install_license_tool: cargo install cargo-about $version failed" >&2
    exit 1
fi
echo "install_license_tool: cargo-about $version installed in $(( $(date +%s) - start )) s"
