"""fmu-manipulation-toolbox's checker: `fmutool -input X.fmu -check`.

It prints one "LEVEL    | message" line per finding and, in version 2.0,
exits 7 when a check fails; older versions exit 0 whatever they find, so the
output is read as well as the exit code.
"""

import re
import shutil
import subprocess
import sys
from pathlib import Path

_LINE = re.compile(r"^(DEBUG|INFO|WARNING|ERROR|CRITICAL)\s*\|\s?(.*)$")
_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")
#: Both checkers must say they passed; missing either is a failure.
PASSED = ("This FMU seems to be compliant with FMI-2.0.", "No semantic error against the FMI-2 standard.")
PASSED_FMI3 = (
    "This FMU seems to be compliant with FMI-3.0.",
    "No semantic error against the FMI-3 standard.",
)


def executable():
    """fmutool of the running venv, else the first on PATH (None if absent)."""
    beside = Path(sys.executable).parent / "fmutool"
    return str(beside) if beside.is_file() else shutil.which("fmutool")


def run(fmu_path, timeout=300):
    """(exit code, printed text) of `fmutool -input FMU -check`."""
    proc = subprocess.run(
        [executable(), "-input", str(fmu_path), "-check"],
        capture_output=True,
        text=True,
        errors="replace",
        timeout=timeout,
    )
    return proc.returncode, proc.stdout + proc.stderr


def problems(output, passed=PASSED):
    """Everything in the checker's output that is not a clean pass (`passed`: the lines a pass prints)."""
    found, messages = [], []
    for raw in output.splitlines():
        line = _ANSI.sub("", raw).strip()
        if not line:
            continue
        match = _LINE.match(line)
        if match is None:
            found.append(f"unexpected output: {line}")  # e.g. a Python traceback
        elif match.group(1) not in ("DEBUG", "INFO"):
            found.append(line)
        else:
            messages.append(match.group(2).strip())
    found += [f"missing: {p}" for p in passed if p not in messages]
    return found
