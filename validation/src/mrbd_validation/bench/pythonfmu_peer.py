"""Builds the pythonfmu peer FMU (pythonfmu_model/) into a scratch dir.

pythonfmu's binary calls the Python C API without linking libpython: it
binds to the libpython symbols already in the process, which fmpy's Python
provides when it is a shared-library build (pyenv's, python.org's) or
exports its symbols (Debian's python3). check_libpython() tests exactly that.
"""

import ctypes
from pathlib import Path

HERE = Path(__file__).resolve().parent
MODEL = HERE / "pythonfmu_model" / "mrbd_halfcar_py.py"
REFERENCE = HERE.parent / "reference.py"


def check_libpython():
    """None if pythonfmu's binary can find the Python C API in this process, else why not."""
    if hasattr(ctypes.CDLL(None), "Py_IsInitialized"):  # what the dynamic linker resolves for pythonfmu
        return None
    return (
        "this Python neither links libpython dynamically nor exports its symbols, so pythonfmu's "
        "binary cannot bind the Python C API; build the venv from a shared-library Python "
        "(Debian: apt-get install python3 python3-venv) or preload it (LD_PRELOAD=libpython3.X.so.1.0)"
    )


def build(out_dir):
    """The peer .fmu, built into out_dir; returns its path."""
    from pythonfmu.builder import FmuBuilder

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    return Path(FmuBuilder.build_FMU(MODEL, dest=out_dir, project_files=[REFERENCE]))
