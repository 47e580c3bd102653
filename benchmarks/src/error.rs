//! Why the benches cannot load the FMU or run a configuration; each
//! variant's `Display` is the message they print.

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A file, archive entry or library symbol, and what went wrong with it.
    #[error("{what}: {message}")]
    At { what: String, message: String },
    #[error("{path}: {message} (build it with `bash validation/build_fmu.sh`)")]
    NoFmu { path: String, message: String },
    #[error("{0}")]
    NotUtf8(String),
    #[error("bad attribute: {0}")]
    BadAttribute(String),
    #[error("bad attribute value: {0}")]
    BadAttributeValue(String),
    #[error("modelDescription.xml: {0}")]
    Xml(String),
    #[error("a ScalarVariable without name")]
    NoName,
    #[error("{0}: no valid valueReference")]
    NoValueReference(String),
    #[error("modelDescription.xml has no guid")]
    NoGuid,
    #[error("the FMU has no variable {0}")]
    NoVariable(String),
    #[error("no variable {0}")]
    UnknownName(String),
}

impl Error {
    /// `what` (a path, an entry, a symbol) failed with `e`.
    pub fn at(what: impl std::fmt::Display, e: impl std::fmt::Display) -> Error {
        Error::At {
            what: what.to_string(),
            message: e.to_string(),
        }
    }
}
