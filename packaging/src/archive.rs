//! The .fmu (FMI 2.0, section 2.3) and the .ssp (SSP 1.0) are zip
//! archives with a fixed layout.

use std::io::Write;
use std::path::Path;
use zip::write::SimpleFileOptions;
use zip::CompressionMethod;

/// Writes the archive with `entries` (path inside the archive, content).
pub fn write_zip(out: &Path, entries: &[(String, Vec<u8>)]) -> Result<(), String> {
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
    }
    // Write to a temporary name first so a failed run never leaves a broken archive.
    let mut partial = out.as_os_str().to_owned();
    partial.push(".partial");
    let partial = std::path::PathBuf::from(partial);
    let file = std::fs::File::create(&partial).map_err(|e| format!("creating {}: {e}", partial.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    for (name, data) in entries {
        zip.start_file(name.as_str(), options)
            .map_err(|e| format!("adding {name}: {e}"))?;
        zip.write_all(data).map_err(|e| format!("writing {name}: {e}"))?;
    }
    zip.finish().map_err(|e| format!("finishing the archive: {e}"))?;
    std::fs::rename(&partial, out).map_err(|e| format!("moving the archive to {}: {e}", out.display()))?;
    for (name, data) in entries {
        eprintln!("packaging:   {name} ({} bytes)", data.len());
    }
    Ok(())
}
