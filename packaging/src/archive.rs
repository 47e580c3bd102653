//! The .fmu is a zip archive with a fixed layout (FMI 2.0, section 2.3).

use std::io::Write;
use std::path::Path;
use zip::write::SimpleFileOptions;
use zip::CompressionMethod;

/// `binaries/<platform>/` of the host the library was built for.
fn platform_folder() -> Result<&'static str, String> {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("linux", "x86_64") => Ok("linux64"),
        ("linux", "x86") => Ok("linux32"),
        ("windows", "x86_64") => Ok("win64"),
        ("macos", _) => Ok("darwin64"),
        (os, arch) => Err(format!("no FMI 2.0 platform folder for {os}/{arch}")),
    }
}

/// The binary's path inside the archive, `binaries/<platform>/<id>.<ext>`.
pub fn binary_entry(library: &Path) -> Result<String, String> {
    let id = model_description::MODEL_IDENTIFIER;
    let extension = library.extension().and_then(|e| e.to_str()).unwrap_or("so");
    Ok(format!("binaries/{}/{id}.{extension}", platform_folder()?))
}

/// Writes the archive with `entries` (path inside the archive, content).
pub fn write_fmu(out: &Path, entries: &[(String, Vec<u8>)]) -> Result<(), String> {
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
    }
    // Write to a temporary name first so a failed run never leaves a broken .fmu.
    let partial = out.with_extension("fmu.partial");
    let file = std::fs::File::create(&partial).map_err(|e| format!("creating {}: {e}", partial.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    for (name, data) in entries {
        zip.start_file(name.as_str(), options).map_err(|e| format!("adding {name}: {e}"))?;
        zip.write_all(data).map_err(|e| format!("writing {name}: {e}"))?;
    }
    zip.finish().map_err(|e| format!("finishing the archive: {e}"))?;
    std::fs::rename(&partial, out).map_err(|e| format!("moving the archive to {}: {e}", out.display()))?;
    for (name, data) in entries {
        eprintln!("packaging:   {name} ({} bytes)", data.len());
    }
    Ok(())
}
