//! The legal and version attributes of `<fmiModelDescription>` in both standards.
#![cfg(feature = "xml")]

use model_description::xml;

/// The start tag of the root element.
fn root(xml: &str) -> &str {
    let start = xml.find("<fmiModelDescription").unwrap_or(0);
    let end = xml[start..].find('>').map_or(xml.len(), |e| start + e);
    &xml[start..end]
}

#[test]
fn every_model_description_names_its_version_author_copyright_and_license() -> Result<(), quick_xml::SeError> {
    for model in model_description::MODELS {
        for text in [
            xml::model_description_xml(model, "2026-01-01T00:00:00Z")?,
            xml::fmi3::model_description_xml(model, "2026-01-01T00:00:00Z")?,
        ] {
            let root = root(&text);
            let version = format!("version=\"{}\"", env!("CARGO_PKG_VERSION"));
            for attribute in [
                version.as_str(),
                "author=\"mrbd-fmu contributors\"",
                "copyright=\"Copyright (c) 2026 mrbd-fmu contributors\"",
                "license=\"MIT\"",
            ] {
                assert!(
                    root.contains(attribute),
                    "{}: {attribute} missing in {root}",
                    model.identifier
                );
            }
        }
    }
    Ok(())
}
