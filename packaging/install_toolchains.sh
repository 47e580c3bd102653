#!/usr/bin/env bash
# Installs the cross-build toolchains of the multi-platform FMU, each only if
# missing:
#   linux64 (portable)  cargo-zigbuild + ziglang into .venv
#   win64               Rust target x86_64-pc-windows-gnu, Debian's mingw-w64; wine64 to test the DLL
#   aarch64-linux       Rust target aarch64-unknown-linux-gnu, cargo-zigbuild; to test the .so:
#                       Debian's qemu-user, gcc-aarch64-linux-gnu and libc6-dev-arm64-cross
#   darwin              Rust targets x86_64- and aarch64-apple-darwin, rustup's rust-lld, zig's
#                       libSystem.tbd (ziglang); Debian's llvm (llvm-objdump, llvm-nm) to check them
#   licences (all)      cargo-about, for the third-party notices in every FMU (install_license_tool.sh)
# A toolchain that cannot be installed is reported on one line
#   SKIP <platform>[/<test tool>]: <reason>
# and the packaging tool then leaves that platform out (or its test skips).
# With CI=true (or 1, yes) every platform is promised by the test command, so a
# SKIP is a failure: the script reports them all and exits 1.
# Needs the venv (validation/ensure_venv.sh) first.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$root/.venv"

skipped=()
skip() {  # skip "<platform>[/<tool>]: <reason>"
    echo "SKIP $1"
    skipped+=("$1")
}

if ! "$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r "$root/packaging/requirements-build.txt"; then
    skip "portable linux64: pip could not install packaging/requirements-build.txt (linux64 is built natively)"
    skip "aarch64-linux: pip could not install cargo-zigbuild (packaging/requirements-build.txt)"
    skip "darwin: pip could not install ziglang, whose libSystem.tbd the darwin link needs"
fi

bash "$root/packaging/install_license_tool.sh" \
    || skip "licences: cargo-about could not be installed (packaging/install_license_tool.sh), so the FMUs go without their third-party notices"

# Rust targets, per platform.
installed="$(rustup target list --installed 2>/dev/null || true)"
add_targets() {
    local platform="$1" target
    shift
    for target in "$@"; do
        grep -qx "$target" <<<"$installed" && continue
        echo "install_toolchains: rustup target add $target"
        rustup target add "$target" >/dev/null 2>&1 || { skip "$platform: rustup could not add the target $target"; return; }
    done
}
add_targets win64 x86_64-pc-windows-gnu
add_targets aarch64-linux aarch64-unknown-linux-gnu
add_targets darwin x86_64-apple-darwin aarch64-apple-darwin
if sysroot="$(rustc --print sysroot 2>/dev/null)"; then
    lld="$sysroot/lib/rustlib/$(rustc -vV | sed -n 's/^host: //p')/bin/rust-lld"
    [ -x "$lld" ] || skip "darwin: $lld is missing (rustup's rustc ships it; reinstall the toolchain)"
else
    skip "darwin: rustc not found, so neither is its rust-lld"
fi

# Debian packages, per platform: "<platform>|<packages...>".
groups=()
missing=()
command -v x86_64-w64-mingw32-gcc >/dev/null || missing+=(gcc-mingw-w64-x86-64)
command -v x86_64-w64-mingw32-objdump >/dev/null || missing+=(binutils-mingw-w64-x86-64)
[ -x /usr/lib/wine/wine64 ] || command -v wine64 >/dev/null || missing+=(wine64)
[ ${#missing[@]} -gt 0 ] && groups+=("win64/wine|${missing[*]}")
missing=()
command -v qemu-aarch64 >/dev/null || missing+=(qemu-user)
command -v aarch64-linux-gnu-gcc >/dev/null || missing+=(gcc-aarch64-linux-gnu)
[ -f /usr/aarch64-linux-gnu/lib/libc.so.6 ] || missing+=(libc6-dev-arm64-cross)
[ ${#missing[@]} -gt 0 ] && groups+=("aarch64-linux/qemu|${missing[*]}")
if ! command -v llvm-objdump >/dev/null || ! command -v llvm-nm >/dev/null; then groups+=("darwin|llvm"); fi

if [ ${#groups[@]} -gt 0 ]; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
        apt-get update -qq
        for g in "${groups[@]}"; do
            read -ra p <<<"${g#*|}"
            # wine64 as before with its recommends; the others without (qemu-user would
            # bring qemu-user-binfmt, which registers qemu for every foreign executable).
            flags=(-y -qq)
            [ "${g%%|*}" = win64/wine ] || flags+=(--no-install-recommends)
            echo "install_toolchains: apt-get install ${p[*]}"
            DEBIAN_FRONTEND=noninteractive apt-get install "${flags[@]}" "${p[@]}" >/dev/null \
                || skip "${g%%|*}: apt-get could not install ${p[*]}"
        done
    else
        for g in "${groups[@]}"; do skip "${g%%|*}: ${g#*|} missing and not root to install them"; done
    fi
fi
CI="${CI:-}"
case "${CI,,}" in
    true | 1 | yes)
        if [ ${#skipped[@]} -gt 0 ]; then
            echo "install_toolchains: FAIL: CI=$CI and the test command promises every platform, but ${#skipped[@]} toolchain(s) could not be installed:" >&2
            printf '  %s\n' "${skipped[@]}" >&2
            exit 1
        fi
        ;;
esac
exit 0
