"""Builds the workspace's Rust tools that the study calls (cargo, in the checkout)."""

import subprocess
from pathlib import Path

from mrbd import paths

LINEAR_BIN = "mrbd-linear"


def build_linear_tool(log=None) -> Path | None:
    """Builds the Rust tool once (cargo build --release -p mrbd-fmu --bin
    mrbd-linear) and returns the binary, or None if that fails."""
    cmd = ["cargo", "build", "--release", "-q", "-p", "mrbd-fmu", "--bin", LINEAR_BIN]
    try:
        p = subprocess.run(
            cmd, cwd=paths.require_checkout(LINEAR_BIN), capture_output=True, text=True, timeout=900
        )
    except (OSError, subprocess.TimeoutExpired, paths.CheckoutError) as e:
        if log:
            log(f"cannot build {LINEAR_BIN}: {e}")
        return None
    exe = paths.target_dir() / "release" / LINEAR_BIN
    if p.returncode != 0 or not exe.is_file():
        if log:
            log(f"cannot build {LINEAR_BIN} (exit {p.returncode}): {p.stderr.strip()[-400:]}")
        return None
    return exe
