#!/usr/bin/env bash
# Creates (or reuses) the project's Python venv at <repo>/.venv and installs
# validation/requirements.txt into it. Re-runs pip only when that file changes.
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

stamp="$venv/.requirements.sha256"
want="$(sha256sum "$requirements" | cut -d' ' -f1)"
if [ "$(cat "$stamp" 2>/dev/null || true)" != "$want" ]; then
    echo "ensure_venv: installing $(grep -cv '^#' "$requirements") packages into $venv" >&2
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r "$requirements"
    echo "$want" > "$stamp"
fi
