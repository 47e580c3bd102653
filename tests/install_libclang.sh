#!/usr/bin/env bash
# Installs Debian's libclang-dev, as root with apt-get, when missing: the
# dev-dependency fmi-sys runs bindgen over the official FMI 2.0 and 3.0
# headers when the crate's tests are built (fmu-src/tests/header_signatures.rs),
# and bindgen needs libclang. Without root or apt-get it only says what is
# missing (the test build then fails with bindgen's message). Idempotent.
set -euo pipefail

say() { echo "install_libclang.sh: $*"; }

if dpkg-query -W -f='${Status}' libclang-dev 2>/dev/null | grep -q "install ok installed"; then
    exit 0
fi
if [ "$(id -u)" != 0 ] || ! command -v apt-get >/dev/null; then
    say "missing libclang-dev; as root: apt-get install -y --no-install-recommends libclang-dev"
    exit 0
fi
start=$(date +%s)
say "installing libclang-dev (apt-get, no recommends)"
apt-get update -qq
DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends libclang-dev >/dev/null
say "installed in $(( $(date +%s) - start )) s"
