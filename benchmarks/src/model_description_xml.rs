//! The parts of a packaged FMU's modelDescription.xml the benches need: the
//! GUID and each variable's name, value reference, type and causality. The
//! benches take these from the .fmu rather than from the source tree, so
//! they measure what the archive declares.

use crate::error::Error;
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    pub name: String,
    pub vr: u32,
    pub causality: String,
    /// `Real`, `Integer`, `Enumeration`, `Boolean` or `String`.
    pub kind: String,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    pub guid: String,
    pub variables: Vec<ScalarVariable>,
    /// Entries of `<ModelStructure><Derivatives>`: the number of continuous states.
    pub states: usize,
}

fn attribute(e: &BytesStart, key: &[u8]) -> Result<Option<String>, Error> {
    for a in e.attributes() {
        let a = a.map_err(|err| Error::BadAttribute(err.to_string()))?;
        if a.key.as_ref() == key {
            return a
                .unescape_value()
                .map(|v| Some(v.into_owned()))
                .map_err(|err| Error::BadAttributeValue(err.to_string()));
        }
    }
    Ok(None)
}

const TYPES: [&[u8]; 5] = [b"Real", b"Integer", b"Enumeration", b"Boolean", b"String"];

impl ModelDescription {
    pub fn parse(xml: &str) -> Result<Self, Error> {
        let mut reader = Reader::from_str(xml);
        let mut guid = None;
        let mut variables = Vec::new();
        // The variable whose element is open, waiting for its type child.
        let mut open: Option<(String, u32, String)> = None;
        let (mut in_derivatives, mut states) = (false, 0);
        loop {
            match reader.read_event().map_err(|e| Error::Xml(e.to_string()))? {
                Event::End(e) if e.name().as_ref() == b"Derivatives" => in_derivatives = false,
                Event::Start(e) | Event::Empty(e) => match e.name().as_ref() {
                    b"fmiModelDescription" => guid = attribute(&e, b"guid")?,
                    b"Derivatives" => in_derivatives = true,
                    b"Unknown" if in_derivatives => states += 1,
                    b"ScalarVariable" => {
                        let name = attribute(&e, b"name")?.ok_or(Error::NoName)?;
                        let vr = attribute(&e, b"valueReference")?
                            .and_then(|v| v.parse().ok())
                            .ok_or_else(|| Error::NoValueReference(name.clone()))?;
                        let causality = attribute(&e, b"causality")?.unwrap_or_else(|| "local".to_string());
                        open = Some((name, vr, causality));
                    }
                    t if TYPES.contains(&t) => {
                        if let Some((name, vr, causality)) = open.take() {
                            let kind = String::from_utf8_lossy(t).into_owned();
                            variables.push(ScalarVariable {
                                name,
                                vr,
                                causality,
                                kind,
                            });
                        }
                    }
                    _ => {}
                },
                Event::Eof => break,
                _ => {}
            }
        }
        let guid = guid.ok_or(Error::NoGuid)?;
        Ok(Self {
            guid,
            variables,
            states,
        })
    }

    pub fn find(&self, name: &str) -> Option<&ScalarVariable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// Value references of every Real output, in declaration order.
    pub fn real_outputs(&self) -> Vec<u32> {
        self.variables
            .iter()
            .filter(|v| v.causality == "output" && v.kind == "Real")
            .map(|v| v.vr)
            .collect()
    }
}
