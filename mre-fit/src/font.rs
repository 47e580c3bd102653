//! A TrueType font for the plots' text, found at run time so no font file is
//! shipped: `MRBD_FIT_FONT` (a .ttf path, or `none`), else DejaVu Sans or
//! Liberation Sans under /usr/share/fonts (Debian: fonts-dejavu-core).
//! Without one the plots are drawn without text.

use crate::error::Error;
use plotters::style::FontStyle;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

const WANTED: [&str; 3] = ["DejaVuSans.ttf", "LiberationSans-Regular.ttf", "FreeSans.ttf"];
const ROOTS: [&str; 3] = ["/usr/share/fonts", "/usr/local/share/fonts", "/usr/X11R6/lib/X11/fonts"];

fn search(dir: &Path, name: &str, depth: usize) -> Option<PathBuf> {
    let entries = std::fs::read_dir(dir).ok()?;
    let mut subdirs = vec![];
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            subdirs.push(path);
        } else if path.file_name().is_some_and(|n| n == name) {
            return Some(path);
        }
    }
    if depth == 0 {
        return None;
    }
    subdirs.sort();
    subdirs.iter().find_map(|d| search(d, name, depth - 1))
}

fn find() -> Result<PathBuf, Error> {
    if let Some(path) = std::env::var_os("MRBD_FIT_FONT") {
        if path == "none" {
            return Err(Error::FontOff);
        }
        return Ok(PathBuf::from(path));
    }
    WANTED
        .iter()
        .find_map(|name| ROOTS.iter().find_map(|root| search(Path::new(root), name, 4)))
        .ok_or(Error::NoFont)
}

/// Registers the font as plotters' "sans-serif" once per process; Err says
/// why there is none.
pub fn register() -> Result<PathBuf, Error> {
    static REGISTERED: OnceLock<Result<PathBuf, Error>> = OnceLock::new();
    REGISTERED.get_or_init(load).clone()
}

fn load() -> Result<PathBuf, Error> {
    let path = find()?;
    let bytes = std::fs::read(&path).map_err(|e| Error::read(&path, e))?;
    // plotters keeps fonts for the life of the process.
    let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
    plotters::style::register_font("sans-serif", FontStyle::Normal, bytes)
        .map_err(|_| Error::BadFont(path.display().to_string()))?;
    Ok(path)
}
