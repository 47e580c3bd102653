//! GitHub-flavoured Markdown with GitHub-style math (`$...$`, `$$...$$` and
//! ```` ```math ```` blocks) to HTML whose formulas are MathML, so a browser
//! renders them natively: no script, no font, no network.
//!
//! What the page must do the same way as GitHub does it for `docs/`:
//! heading anchors (GitHub's slugs, so `model.md#front-mount-force` works in
//! both), links between pages (`x.md#y` becomes `x.html#y`) and images
//! relative to the page. Links that leave `docs/` (`../README.md`) or point
//! at a file that is neither a page nor a figure (a script) have no target
//! inside the FMU and become plain text.

use math_core::{LatexToMathML, MathCoreConfig, MathDisplay};
use pulldown_cmark::{CodeBlockKind, CowStr, Event, Options, Parser, Tag, TagEnd};
use std::collections::HashMap;

/// Files besides the pages that the documentation carries (`docs/figures/`).
pub const FIGURE_EXTENSIONS: [&str; 2] = ["svg", "png"];

/// One converted page.
pub struct Page {
    /// The first level-1 heading, for `<title>`.
    pub title: String,
    /// The body HTML.
    pub body: String,
    /// Every heading anchor of the page, in order.
    pub anchors: Vec<String>,
    /// Every link target that stays inside the documentation (`page.md#x`, `#x`, a figure).
    pub links: Vec<String>,
    /// Every image source, relative to the page.
    pub images: Vec<String>,
}

/// GitHub's anchor for a heading text: lower case, punctuation dropped,
/// spaces to hyphens.
pub fn slug(text: &str) -> String {
    text.chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .flat_map(char::to_lowercase)
        .collect()
}

/// Where a link goes once the page is HTML: `None` if it leaves the pages.
fn html_target(dest: &str) -> Option<String> {
    if dest.contains("://") || dest.starts_with("mailto:") {
        return Some(dest.to_string());
    }
    if dest.starts_with('#') {
        return Some(dest.to_string());
    }
    if dest.starts_with('/') || dest.starts_with("..") {
        return None;
    }
    let (path, fragment) = dest.split_once('#').map_or((dest, None), |(p, f)| (p, Some(f)));
    let path = match path.strip_suffix(".md") {
        Some(stem) => format!("{stem}.html"),
        None if FIGURE_EXTENSIONS.iter().any(|e| path.ends_with(&format!(".{e}"))) => path.to_string(),
        None => return None,
    };
    Some(match fragment {
        Some(f) => format!("{path}#{f}"),
        None => path,
    })
}

fn converter() -> Result<LatexToMathML, String> {
    // The LaTeX source rides along as an annotation: searchable, copyable,
    // and read by screen readers that do not speak MathML.
    let config = MathCoreConfig {
        annotation: true,
        ..Default::default()
    };
    LatexToMathML::new(config).map_err(|(e, i, m)| format!("math macro {i} ({m}): {e:?}"))
}

fn mathml(converter: &LatexToMathML, latex: &str, display: MathDisplay, source: &str) -> Result<String, String> {
    converter
        .convert_with_local_state(latex, display)
        .map(|r| r.mathml)
        .map_err(|e| {
            format!(
                "{source}: the formula `{}` cannot be converted to MathML: {e:?}",
                latex.trim()
            )
        })
}

/// Converts `markdown` (named `source` in errors) to HTML. A formula the
/// converter does not know is an error, never silently shown as LaTeX.
pub fn to_html(markdown: &str, source: &str) -> Result<Page, String> {
    let options =
        Options::ENABLE_MATH | Options::ENABLE_TABLES | Options::ENABLE_STRIKETHROUGH | Options::ENABLE_FOOTNOTES;
    let events: Vec<Event> = Parser::new_ext(markdown, options).collect();
    let converter = converter()?;
    let mut out: Vec<Event> = Vec::with_capacity(events.len());
    let (mut title, mut anchors, mut links, mut images) = (String::new(), Vec::new(), Vec::new(), Vec::new());
    let mut seen: HashMap<String, usize> = HashMap::new();
    // Link ends to drop (their link left the pages), innermost last.
    let mut dropped_links: Vec<bool> = Vec::new();
    let mut i = 0;
    while i < events.len() {
        match &events[i] {
            Event::Start(Tag::Heading {
                level, classes, attrs, ..
            }) => {
                let text = heading_text(&events[i + 1..]);
                let base = slug(&text);
                let count = seen.entry(base.clone()).or_insert(0);
                let anchor = if *count == 0 {
                    base.clone()
                } else {
                    format!("{base}-{count}")
                };
                *count += 1;
                if *level == pulldown_cmark::HeadingLevel::H1 && title.is_empty() {
                    title = text;
                }
                anchors.push(anchor.clone());
                out.push(Event::Start(Tag::Heading {
                    level: *level,
                    id: Some(CowStr::from(anchor)),
                    classes: classes.clone(),
                    attrs: attrs.clone(),
                }));
            }
            Event::Start(Tag::Link {
                link_type,
                dest_url,
                title: link_title,
                id,
            }) => match html_target(dest_url) {
                Some(target) => {
                    if !target.contains("://") {
                        links.push(dest_url.to_string());
                    }
                    dropped_links.push(false);
                    out.push(Event::Start(Tag::Link {
                        link_type: *link_type,
                        dest_url: CowStr::from(target),
                        title: link_title.clone(),
                        id: id.clone(),
                    }));
                }
                None => dropped_links.push(true),
            },
            Event::Start(Tag::Image { dest_url, .. }) => {
                images.push(dest_url.to_string());
                out.push(events[i].clone());
            }
            Event::End(TagEnd::Link) => {
                if !dropped_links.pop().unwrap_or(false) {
                    out.push(Event::End(TagEnd::Link));
                }
            }
            Event::Start(Tag::CodeBlock(CodeBlockKind::Fenced(lang))) if lang.as_ref() == "math" => {
                let mut latex = String::new();
                i += 1;
                while let Some(Event::Text(t)) = events.get(i) {
                    latex.push_str(t);
                    i += 1;
                }
                // events[i] is the code block's end.
                out.push(Event::Html(CowStr::from(mathml(
                    &converter,
                    &latex,
                    MathDisplay::Block,
                    source,
                )?)));
            }
            Event::InlineMath(latex) => {
                out.push(Event::InlineHtml(CowStr::from(mathml(
                    &converter,
                    latex,
                    MathDisplay::Inline,
                    source,
                )?)));
            }
            Event::DisplayMath(latex) => {
                out.push(Event::InlineHtml(CowStr::from(mathml(
                    &converter,
                    latex,
                    MathDisplay::Block,
                    source,
                )?)));
            }
            other => out.push(other.clone()),
        }
        i += 1;
    }
    let mut body = String::new();
    pulldown_cmark::html::push_html(&mut body, out.into_iter());
    Ok(Page {
        title,
        body,
        anchors,
        links,
        images,
    })
}

/// The plain text of a heading, from the events after its start.
fn heading_text(events: &[Event]) -> String {
    let mut text = String::new();
    for e in events {
        match e {
            Event::End(TagEnd::Heading(_)) => break,
            Event::Text(t) | Event::Code(t) | Event::InlineMath(t) => text.push_str(t),
            _ => {}
        }
    }
    text
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::panic)]
mod tests {
    use super::*;

    #[test]
    fn slugs_are_githubs() {
        assert_eq!(
            slug("Where this model differs from the paper, and why"),
            "where-this-model-differs-from-the-paper-and-why"
        );
        assert_eq!(slug("Table 1: units (N/mm)"), "table-1-units-nmm");
        assert_eq!(slug("The `current` rule"), "the-current-rule");
        assert_eq!(slug("α(I) rule"), "αi-rule");
    }

    #[test]
    fn links_between_pages_become_html_and_outside_links_text() {
        let page = to_html("# T\n\n[a](road.md#delay) [b](../README.md) [c](#x) [d](https://example.org/a.md) [e](figures/draw.py) [f](figures/f.svg)\n", "t.md")
            .unwrap();
        assert!(
            page.body.contains(r#"<a href="road.html#delay">a</a>"#),
            "{}",
            page.body
        );
        assert!(
            page.body.contains(" b ") && !page.body.contains("README"),
            "{}",
            page.body
        );
        assert!(page.body.contains(r##"<a href="#x">c</a>"##));
        assert!(page.body.contains(r#"href="https://example.org/a.md""#));
        assert!(
            page.body.contains(" e ") && !page.body.contains("draw.py"),
            "{}",
            page.body
        );
        assert!(page.body.contains(r#"<a href="figures/f.svg">f</a>"#));
        assert_eq!(page.links, ["road.md#delay", "#x", "figures/f.svg"]);
    }

    #[test]
    fn headings_get_unique_anchors_and_the_title_is_the_first_h1() {
        let page = to_html("# The model\n\n## Notes\n\n## Notes\n", "t.md").unwrap();
        assert_eq!(page.title, "The model");
        assert_eq!(page.anchors, ["the-model", "notes", "notes-1"]);
        assert!(page.body.contains(r#"<h2 id="notes-1">"#), "{}", page.body);
    }

    #[test]
    fn math_becomes_mathml_in_all_three_spellings() {
        let md = "Inline $F_1 = k_0\\,\\delta_1$.\n\n$$\n\\ddot z_b = \\frac{F_1 + F_2}{m_b}\n$$\n\n```math\n\\begin{bmatrix} 1 & 0 \\\\ 0 & 1 \\end{bmatrix}\n```\n";
        let page = to_html(md, "t.md").unwrap();
        assert_eq!(page.body.matches("<math").count(), 3, "{}", page.body);
        assert_eq!(page.body.matches(r#"<math display="block""#).count(), 2);
        assert!(page.body.contains("<mfrac>") && page.body.contains("<mtable"));
        assert!(!page.body.contains("$$") && !page.body.contains("```"));
    }

    #[test]
    fn an_unknown_command_is_an_error_naming_the_file_and_formula() {
        let err = match to_html("$\\notacommand{x}$", "docs/x.md") {
            Ok(_) => panic!("accepted an unknown command"),
            Err(e) => e,
        };
        assert!(err.contains("docs/x.md") && err.contains("\\notacommand{x}"), "{err}");
    }
}
