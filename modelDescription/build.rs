//! Chooses the coefficients of the MRE parameter set `optimized`: the
//! paper's Table 1 (src/mre_optimized_default.rs), or, when MRBD_MRE_PARAMS
//! names a file, that file; `packaging --mre-params` generates one from an
//! mrbd-fit result. Both the FMU binary and the modelDescription.xml writer
//! are compiled from the same file, so the two always agree.

use std::path::PathBuf;

fn main() -> Result<(), String> {
    println!("cargo:rerun-if-env-changed=MRBD_MRE_PARAMS");
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").ok_or("CARGO_MANIFEST_DIR is not set")?);
    let source = match std::env::var_os("MRBD_MRE_PARAMS").filter(|p| !p.is_empty()) {
        Some(path) => PathBuf::from(path),
        None => manifest.join("src").join("mre_optimized_default.rs"),
    };
    println!("cargo:rerun-if-changed={}", source.display());
    let out = PathBuf::from(std::env::var_os("OUT_DIR").ok_or("OUT_DIR is not set")?).join("mre_optimized.rs");
    std::fs::copy(&source, &out).map_err(|e| {
        format!(
            "MRBD_MRE_PARAMS: cannot copy {} to {}: {e}",
            source.display(),
            out.display()
        )
    })?;
    Ok(())
}
