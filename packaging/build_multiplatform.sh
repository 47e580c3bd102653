#!/usr/bin/env bash
# One command for the multi-platform FMU: installs the cross toolchains it can
# (packaging/install_toolchains.sh) and packages linux64 and aarch64-linux
# (glibc >= 2.17), win64 and darwin (universal x86_64 + arm64) into
# target/fmu/MRBDHalfCar.fmu, with the reference results inside.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash validation/ensure_venv.sh
bash packaging/install_toolchains.sh
bash validation/build_fmu.sh "$@"
