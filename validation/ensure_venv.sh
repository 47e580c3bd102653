#!/usr/bin/env bash
# Creates (or reuses) the project's Python venv at <repo>/.venv, installs
# validation/requirements.txt into it and the project's two packages editable on
# top: the library (python/, mrbd; cargo builds its compiled stepping loop) and
# the study (validation/, mrbd_validation). That puts the console scripts
# (mrbd-sweep, mrbd-paper-scenarios, ...) in .venv/bin. Re-runs pip only when the
# requirements or a package's build inputs change.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$root/.venv"
requirements="$root/validation/requirements.txt"
python="${PYTHON:-python3}"

if ! command -v "$python" >/dev/null; then
    echo "error: $python not found; install Python 3 (apt-get install -y python3)" >&2
    exit 1
fi

if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -m pip --version >/dev/null 2>&1; then
    rm -rf "$venv"
    if ! "$python" -m venv "$venv" >/dev/null 2>&1; then
        # Debian's python3 has no venv/ensurepip until python3-venv is installed.
        rm -rf "$venv"
        if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
            echo "ensure_venv: installing python3-venv with apt-get" >&2
            apt-get update -qq
            DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3-venv >/dev/null
            "$python" -m venv "$venv"
        else
            echo "error: '$python -m venv' failed; install python3-venv (as root: apt-get install -y python3-venv)" >&2
            exit 1
        fi
    fi
fi

# The pinned packages, re-installed when validation/requirements.txt changes. They
# go through a wheelhouse in the venv (.venv/wheels), from which tests/test_wheel.py
# installs the mrbd wheel into an empty venv without downloading everything again.
stamp="$venv/.requirements.sha256"
want="$(sha256sum "$requirements" | cut -d' ' -f1)"
if [ "$(cat "$stamp" 2>/dev/null || true)" != "$want" ]; then
    echo "ensure_venv: installing $(grep -cv '^#' "$requirements") packages into $venv" >&2
    "$venv/bin/python" -m pip wheel --quiet --disable-pip-version-check -r "$requirements" -w "$venv/wheels" \
        --find-links "$venv/wheels"
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check --no-index \
        --find-links "$venv/wheels" -r "$requirements"
    echo "$want" > "$stamp"
    rm -f "$venv/.mrbd.sha256" "$venv/.mrbd_validation.sha256"
fi

# The project's package, editable (--no-deps: the pins above are its dependencies),
# re-installed when its build configuration or the sources of its compiled part
# (python/stepper/, which cargo builds into the package) change; its Python
# sources need no reinstall.
stamp="$venv/.mrbd.sha256"
want="$(cat "$root/python/pyproject.toml" "$root/python/stepper/Cargo.toml" \
    "$root"/python/stepper/src/*.rs | sha256sum | cut -d' ' -f1)"
if [ "$(cat "$stamp" 2>/dev/null || true)" != "$want" ] || ! "$venv/bin/python" -c "import mrbd.stepper as s; s.library()" 2>/dev/null; then
    echo "ensure_venv: installing the mrbd package (python/, editable; cargo builds its stepping loop)" >&2
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation \
        -e "$root/python"
    echo "$want" > "$stamp"
fi

# The study's package, editable and --no-deps as well (it depends on mrbd and the pins above),
# re-installed when its build configuration changes.
stamp="$venv/.mrbd_validation.sha256"
want="$(sha256sum "$root/validation/pyproject.toml" | cut -d' ' -f1)"
if [ "$(cat "$stamp" 2>/dev/null || true)" != "$want" ] || ! "$venv/bin/python" -c "import mrbd_validation" 2>/dev/null; then
    echo "ensure_venv: installing the mrbd_validation package (validation/, editable)" >&2
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation \
        -e "$root/validation"
    echo "$want" > "$stamp"
fi
