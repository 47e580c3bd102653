"""Where the project's files are: the checkout, its build outputs, the output folders.

The package also runs installed from its wheel, far from any checkout (a Dask worker,
a notebook), so nothing here assumes one. Inside an mrbd-fmu checkout the defaults are
the checkout's (target/fmu/MRBDHalfCar.fmu, validation/output/...): the checkout is
found from the working directory upwards, else from this package's own location (the
editable install of the project's venv). Outside a checkout outputs go below the working
directory (./mrbd-output/...), and the FMU must be named (--fmu).
"""

import os
from pathlib import Path


class CheckoutError(RuntimeError):
    """A command that needs an mrbd-fmu checkout ran outside one."""


def _is_checkout(folder: Path) -> bool:
    return (folder / "Cargo.toml").is_file() and (folder / "fmu-src" / "Cargo.toml").is_file()


def checkout(start=None) -> Path | None:
    """The mrbd-fmu checkout holding `start` (default: the working directory, then this
    package's own folder), or None."""
    starts = [Path(start)] if start is not None else [Path.cwd(), Path(__file__).parent]
    for s in starts:
        s = s.resolve()
        for folder in (s, *s.parents):
            if _is_checkout(folder):
                return folder
    return None


def require_checkout(what: str) -> Path:
    """The checkout, or a CheckoutError saying that `what` needs one."""
    root = checkout()
    if root is None:
        raise CheckoutError(
            f"{what} needs an mrbd-fmu checkout (it was run in {Path.cwd()}, which is not inside one)"
        )
    return root


def target_dir() -> Path:
    """Cargo's target folder: $CARGO_TARGET_DIR, else <checkout>/target, else ./target."""
    if os.environ.get("CARGO_TARGET_DIR"):
        return Path(os.environ["CARGO_TARGET_DIR"]).resolve()
    return (checkout() or Path.cwd()) / "target"


def default_fmu(name: str = "MRBDHalfCar") -> Path:
    """Where packaging writes the FMU `name`.fmu."""
    return target_dir() / "fmu" / f"{name}.fmu"


def output_dir(*parts: str) -> Path:
    """<checkout>/validation/output/<parts>, or ./mrbd-output/<parts> outside a checkout."""
    root = checkout()
    base = root / "validation" / "output" if root is not None else Path.cwd() / "mrbd-output"
    return base.joinpath(*parts)
