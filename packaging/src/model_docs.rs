//! The model's documentation inside the FMU: every page of `docs/` as
//! `documentation/<page>.html` (from the same Markdown that GitHub shows)
//! and the figures of `docs/figures/` beside them. `model.html` is the
//! entry page; `index.html` links to it.
//!
//! Packaging fails on a formula that cannot be converted and on a link
//! between pages whose page or heading does not exist.

use crate::markdown::{self, Page, FIGURE_EXTENSIONS};
use std::collections::{BTreeMap, HashSet};
use std::path::Path;

/// The page `index.html` links to.
pub const ENTRY_PAGE: &str = "model.html";

/// The paragraph of `index.html` that leads to the model's pages.
pub fn index_link() -> String {
    format!(
        "<p>The model explained &mdash; degrees of freedom and schematic, equations of motion, MRE mount law, road, \
         controller, linear analysis, every parameter with its source, and where the model differs from the paper: \
         <a href=\"{ENTRY_PAGE}\">{ENTRY_PAGE}</a>.</p>"
    )
}

fn read_dir_sorted(dir: &Path) -> Result<Vec<std::path::PathBuf>, String> {
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .map_err(|e| format!("reading {}: {e}", dir.display()))?
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .collect();
    paths.sort();
    Ok(paths)
}

fn has_extension(path: &Path, extensions: &[&str]) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| extensions.contains(&e))
}

/// The Markdown pages of `docs` converted, by file stem.
pub fn pages(docs: &Path) -> Result<BTreeMap<String, Page>, String> {
    let mut pages = BTreeMap::new();
    for path in read_dir_sorted(docs)? {
        if !has_extension(&path, &["md"]) {
            continue;
        }
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or_default()
            .to_string();
        let text = std::fs::read_to_string(&path).map_err(|e| format!("reading {}: {e}", path.display()))?;
        pages.insert(stem, markdown::to_html(&text, &path.display().to_string())?);
    }
    if !pages.contains_key(ENTRY_PAGE.trim_end_matches(".html")) {
        return Err(format!(
            "{} has no {}",
            docs.display(),
            ENTRY_PAGE.replace(".html", ".md")
        ));
    }
    Ok(pages)
}

/// Every link between pages that points at a missing page or heading, and
/// every image or figure link whose file is not in `docs`.
pub fn broken_links(pages: &BTreeMap<String, Page>, docs: &Path) -> Vec<String> {
    let anchors: BTreeMap<&str, HashSet<&str>> = pages
        .iter()
        .map(|(stem, p)| (stem.as_str(), p.anchors.iter().map(String::as_str).collect()))
        .collect();
    let mut broken = vec![];
    for (stem, page) in pages {
        for link in &page.links {
            let (file, fragment) = link
                .split_once('#')
                .map_or((link.as_str(), None), |(f, a)| (f, Some(a)));
            let target = if file.is_empty() {
                Some(stem.as_str())
            } else {
                file.strip_suffix(".md")
            };
            let Some(target) = target else {
                if !docs.join(file).is_file() {
                    broken.push(format!("{stem}.md links to {link}: no file docs/{file}"));
                }
                continue;
            };
            match (anchors.get(target), fragment) {
                (None, _) => broken.push(format!("{stem}.md links to {link}: no page {target}.md")),
                (Some(a), Some(f)) if !a.contains(f) => {
                    broken.push(format!("{stem}.md links to {link}: no heading #{f}"))
                }
                _ => {}
            }
        }
        for image in &page.images {
            if image.contains("://") || !docs.join(image).is_file() {
                broken.push(format!("{stem}.md shows {image}: not a file of docs/"));
            }
        }
    }
    broken
}

fn html_page(page: &Page, model_identifier: &str) -> String {
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title} &mdash; {id}</title>
<style>body{{font-family:sans-serif;max-width:60em;margin:2em auto;padding:0 1em;line-height:1.5}}
table{{border-collapse:collapse;font-size:92%}}td,th{{border:1px solid #bbb;padding:2px 6px;vertical-align:top}}
code,pre{{background:#f4f4f4}}pre{{padding:.6em;overflow-x:auto}}img{{max-width:100%}}
math[display=block]{{overflow-x:auto;padding:.2em 0}}
math{{font-family:"STIX Two Math","Cambria Math","Latin Modern Math","DejaVu Math TeX Gyre",math}}nav{{font-size:90%;border-bottom:1px solid #ddd;padding-bottom:.4em}}</style>
</head><body>
<nav><a href="index.html">{id}: variables and interface</a> &middot; <a href="{entry}">the model</a></nav>
{body}</body></html>
"#,
        title = page.title,
        id = model_identifier,
        entry = ENTRY_PAGE,
        body = page.body,
    )
}

/// The archive entries: `documentation/<page>.html` and `documentation/figures/*`.
pub fn entries(root: &Path, model_identifier: &str) -> Result<Vec<(String, Vec<u8>)>, String> {
    let docs = root.join("docs");
    let pages = pages(&docs)?;
    let broken = broken_links(&pages, &docs);
    if !broken.is_empty() {
        return Err(format!("broken links in docs/: {}", broken.join("; ")));
    }
    let mut entries: Vec<(String, Vec<u8>)> = pages
        .iter()
        .map(|(stem, page)| {
            (
                format!("documentation/{stem}.html"),
                html_page(page, model_identifier).into_bytes(),
            )
        })
        .collect();
    for path in read_dir_sorted(&docs.join("figures"))? {
        if has_extension(&path, &FIGURE_EXTENSIONS) {
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
            let data = std::fs::read(&path).map_err(|e| format!("reading {}: {e}", path.display()))?;
            entries.push((format!("documentation/figures/{name}"), data));
        }
    }
    Ok(entries)
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::panic)]
mod tests {
    use super::*;

    fn root() -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
    }

    #[test]
    fn every_page_of_docs_converts_and_its_links_resolve() {
        let pages = pages(&root().join("docs")).unwrap();
        assert!(pages.len() >= 5, "{:?}", pages.keys());
        assert_eq!(broken_links(&pages, &root().join("docs")), Vec::<String>::new());
        for (stem, page) in &pages {
            assert!(!page.title.is_empty(), "{stem}.md has no level-1 heading");
            assert!(!page.body.contains("$$"), "{stem}.md: unconverted display math");
        }
    }

    #[test]
    fn the_readme_reaches_the_front_mount_force_in_one_click() {
        // README -> docs/model.md#front-mount-force (the equation) -> docs/parameters.md (the values).
        let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
        assert!(
            readme.contains("(docs/model.md#front-mount-force)"),
            "README does not link the front mount force"
        );
        let pages = pages(&root().join("docs")).unwrap();
        assert!(pages["model"].anchors.iter().any(|a| a == "front-mount-force"));
        assert!(pages["model"].links.iter().any(|l| l.starts_with("parameters.md")));
    }

    #[test]
    fn a_broken_link_is_reported_with_page_and_target() {
        let mut pages = BTreeMap::new();
        let md =
            "# M\n\n[x](road.md) [y](#nope) [z](figures/half_car.svg) [w](figures/gone.svg) ![i](figures/gone.png)\n";
        pages.insert("model".to_string(), markdown::to_html(md, "m").unwrap());
        let broken = broken_links(&pages, &root().join("docs"));
        assert_eq!(broken.len(), 4, "{broken:?}");
        assert!(
            broken[0].contains("no page road.md") && broken[1].contains("no heading #nope"),
            "{broken:?}"
        );
        assert!(
            broken[2].contains("no file docs/figures/gone.svg") && broken[3].contains("figures/gone.png"),
            "{broken:?}"
        );
    }

    #[test]
    fn the_entries_hold_the_pages_and_the_figure() {
        let entries = entries(&root(), "MRBDHalfCar").unwrap();
        let names: Vec<&str> = entries.iter().map(|(n, _)| n.as_str()).collect();
        assert!(names.contains(&"documentation/model.html"), "{names:?}");
        assert!(names.contains(&"documentation/figures/half_car.svg"), "{names:?}");
        let model = &entries.iter().find(|(n, _)| n == "documentation/model.html").unwrap().1;
        let html = String::from_utf8_lossy(model);
        assert!(html.contains(r#"src="figures/half_car.svg""#) && html.contains("<math"));
    }
}
