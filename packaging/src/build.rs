//! Builds the cdylib with the same cargo that runs the packaging tool.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The shared library's file name that cargo produces on this host.
fn library_file_name() -> String {
    let id = model_description::MODEL_IDENTIFIER;
    format!("{}{id}{}", std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX)
}

pub fn build_cdylib(root: &Path, target: &Path) -> Result<PathBuf, String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        .current_dir(root)
        .args(["build", "--release", "-p", "mrbd-fmu", "--lib"])
        .env("CARGO_TARGET_DIR", target)
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if !status.success() {
        return Err(format!("cargo build of the cdylib failed ({status})"));
    }
    let library = target.join("release").join(library_file_name());
    if !library.is_file() {
        return Err(format!("the build did not produce {}", library.display()));
    }
    Ok(library)
}
