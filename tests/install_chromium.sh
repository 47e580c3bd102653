#!/usr/bin/env bash
# Installs Debian's headless-capable Chromium and a math font for
# tests/test_documentation_render.py and tests/test_explorer_page.py, as root
# with apt-get, when missing.
# Without root or apt-get it only says what is missing; the test then skips
# (or fails, in CI). Idempotent: with everything there it takes well under a second.
set -euo pipefail

say() { echo "install_chromium.sh: $*"; }

# chromium: the browser; fonts-dejavu-extra: DejaVu Math TeX Gyre, an OpenType
# MATH font, so matrix brackets stretch; fonts-liberation: the text faces.
# Recommends (systemd, printing, desktop notifications) are not needed headless.
PACKAGES=(chromium fonts-dejavu-extra fonts-liberation)

missing=()
for pkg in "${PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$pkg")
    fi
done
if [ "${#missing[@]}" = 0 ]; then
    exit 0
fi
if [ "$(id -u)" != 0 ] || ! command -v apt-get >/dev/null; then
    say "missing ${missing[*]}; as root: apt-get install -y --no-install-recommends ${missing[*]}"
    exit 0
fi
start=$(date +%s)
say "installing ${missing[*]} (apt-get, no recommends)"
apt-get update -qq
DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
say "installed in $(( $(date +%s) - start )) s: $(chromium --version 2>/dev/null | head -1)"
