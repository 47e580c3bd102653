#!/usr/bin/env bash
# Installs the cross-build toolchains of the multi-platform FMU, each only if
# missing: cargo-zigbuild + ziglang into .venv (portable linux64), the Rust
# target x86_64-pc-windows-gnu and Debian's mingw-w64 (win64), and wine64
# (to test the DLL). A toolchain that cannot be installed is reported as
# SKIP with the reason; the packaging tool then leaves that platform out.
# Needs the venv (validation/ensure_venv.sh) first.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$root/.venv"

if ! "$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r "$root/packaging/requirements-build.txt"; then
    echo "SKIP portable linux64: pip could not install packaging/requirements-build.txt (linux64 is built natively)"
fi

if ! rustup target list --installed 2>/dev/null | grep -qx x86_64-pc-windows-gnu; then
    echo "install_toolchains: rustup target add x86_64-pc-windows-gnu"
    rustup target add x86_64-pc-windows-gnu >/dev/null 2>&1 || echo "SKIP win64: rustup could not add the target x86_64-pc-windows-gnu"
fi

missing=()
command -v x86_64-w64-mingw32-gcc >/dev/null || missing+=(gcc-mingw-w64-x86-64)
command -v x86_64-w64-mingw32-objdump >/dev/null || missing+=(binutils-mingw-w64-x86-64)
[ -x /usr/lib/wine/wine64 ] || command -v wine64 >/dev/null || missing+=(wine64)
if [ ${#missing[@]} -gt 0 ]; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
        echo "install_toolchains: apt-get install ${missing[*]}"
        { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null; } \
            || echo "SKIP win64/wine: apt-get could not install ${missing[*]}"
    else
        echo "SKIP win64/wine: ${missing[*]} missing and not root to install them"
    fi
fi
exit 0
