//! The explorer's site folder (explorer/build.sh: the model core as
//! WebAssembly and the page that runs it) as archive entries under
//! documentation/explorer/, linked from documentation/index.html.

use std::path::Path;

/// Where the site goes inside every FMU.
pub const FOLDER: &str = "documentation/explorer";

/// Every file under `dir`, in name order, as (archive path, bytes).
pub fn entries(dir: &Path) -> Result<Vec<(String, Vec<u8>)>, String> {
    if !dir.join("index.html").is_file() {
        return Err(format!(
            "{} has no index.html: build the site with bash explorer/build.sh",
            dir.display()
        ));
    }
    let mut out = Vec::new();
    add(dir, FOLDER, &mut out)?;
    Ok(out)
}

fn add(dir: &Path, prefix: &str, out: &mut Vec<(String, Vec<u8>)>) -> Result<(), String> {
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .map_err(|e| format!("reading {}: {e}", dir.display()))?
        .map(|entry| entry.map(|e| e.path()))
        .collect::<Result<_, _>>()
        .map_err(|e| format!("reading {}: {e}", dir.display()))?;
    paths.sort();
    for path in paths {
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .ok_or_else(|| format!("{} is not a UTF-8 name", path.display()))?;
        let inside = format!("{prefix}/{name}");
        if path.is_dir() {
            add(&path, &inside, out)?;
        } else {
            out.push((
                inside,
                std::fs::read(&path).map_err(|e| format!("reading {}: {e}", path.display()))?,
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    #[test]
    fn the_site_goes_under_documentation_explorer_in_name_order() {
        let dir = std::env::temp_dir().join(format!("mrbd-explorer-entries-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("lib")).unwrap();
        std::fs::write(dir.join("index.html"), "<html>").unwrap();
        std::fs::write(dir.join("model.js"), "//").unwrap();
        std::fs::write(dir.join("lib").join("plot.js"), "//").unwrap();
        let names: Vec<String> = super::entries(&dir).unwrap().into_iter().map(|(n, _)| n).collect();
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(
            names,
            [
                "documentation/explorer/index.html",
                "documentation/explorer/lib/plot.js",
                "documentation/explorer/model.js"
            ]
        );
        assert!(super::entries(std::path::Path::new("/nonexistent")).is_err());
    }
}
