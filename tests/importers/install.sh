#!/usr/bin/env bash
# Installs what tests/test_importers.py needs, on Debian as root: the project
# venv (validation/ensure_venv.sh), the importers' pinned Python packages in
# it, Debian's libtbb12 for ecos, and the run bit on ecos's bundled programs.
# With --with-fmi-sim it also builds fmi-sim (cargo install: 648 s of CPU,
# measured; needs Debian's libclang-dev), which the test command does not.
#
# Idempotent: it checks each thing first, installs only what is missing and
# prints one line per thing it installs; with everything there it takes about
# a second.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
venv="$root/.venv"
with_fmi_sim=0
for arg in "$@"; do
    case "$arg" in
        --with-fmi-sim) with_fmi_sim=1 ;;
        *) echo "usage: $0 [--with-fmi-sim]" >&2; exit 2 ;;
    esac
done

# Exact versions; the last three are fmu-manipulation-toolbox's dependencies.
PIP_PINS=(
    libcosimpy==0.0.6
    ecospy==0.7.2
    fmu-manipulation-toolbox==2.0
    colorama==0.4.6
    elementpath==5.1.4
    xmlschema==4.3.2
)
FMI_SIM_VERSION=0.7.0

say() { echo "importers/install.sh: $*"; }

apt_updated=0
apt_install() {  # apt_install PACKAGE: only if dpkg does not have it
    local pkg="$1"
    if dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
        return
    fi
    if [ "$(id -u)" != 0 ]; then
        echo "error: Debian package $pkg is missing; as root: apt-get install -y $pkg" >&2
        exit 1
    fi
    say "installing $pkg (apt-get)"
    if [ "$apt_updated" = 0 ]; then
        apt-get update -qq
        apt_updated=1
    fi
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$pkg" >/dev/null
}

# 1. The project venv with fmpy, numpy, pytest (fast when it is up to date).
bash "$root/validation/ensure_venv.sh"

# 2. ecos's native library links against oneTBB.
apt_install libtbb12

# 3. The importers' Python packages, pinned.
missing=$("$venv/bin/python" - "${PIP_PINS[@]}" <<'EOF'
import sys
from importlib.metadata import PackageNotFoundError, version
for pin in sys.argv[1:]:
    name, wanted = pin.split("==")
    try:
        if version(name) == wanted:
            continue
    except PackageNotFoundError:
        pass
    print(pin)
EOF
)
if [ -n "$missing" ]; then
    for pin in $missing; do say "installing $pin (pip)"; done
    # shellcheck disable=SC2086  # one argument per pin
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check $missing
fi

# 4. The ecospy wheel ships its programs (ecos, proxyfmu) without the run bit.
ecos_bin="$("$venv/bin/python" -c 'import importlib.util as u, pathlib as p; print(p.Path(u.find_spec("ecospy").origin).parent / "binaries")')"
for program in "$ecos_bin/ecos" "$ecos_bin/proxyfmu"; do
    if [ -f "$program" ] && [ ! -x "$program" ]; then
        say "setting the run bit of $program"
        chmod +x "$program"
    fi
done

# 5. Optional: fmi-sim, built from crates.io.
if [ "$with_fmi_sim" = 1 ]; then
    apt_install libclang-dev  # fmi-sim's build runs bindgen on the FMI headers
    # (not `fmi-sim --version`: 0.7.0 prints it as an error and exits 1)
    if ! cargo install --list | grep -q "^fmi-sim v$FMI_SIM_VERSION:"; then
        say "installing fmi-sim $FMI_SIM_VERSION (cargo install, several minutes)"
        cargo install --quiet --locked fmi-sim --version "$FMI_SIM_VERSION"
    fi
fi
