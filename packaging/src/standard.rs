//! The two FMI versions packaging writes from one table and one binary:
//! FMI 2.0 under `target/fmu/`, FMI 3.0 under `target/fmu/fmi3/` with the
//! same file names. What differs between the two archives is here: the
//! model description, the instantiation token, the folders of the binaries
//! and the names of the functions the documentation speaks of.

use crate::build::{Built, Platform};
use model_description::ModelInterface;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Standard {
    Fmi2,
    Fmi3,
}

/// The FMI 3.0 platform tuple folder under `binaries/` (FMI 3.0 section
/// 2.5.1.1) of a platform's binary: the same cdylib as FMI 2.0's.
pub fn fmi3_folder(platform: Platform) -> &'static str {
    match platform {
        Platform::Linux64 => "x86_64-linux",
        Platform::Win64 => "x86_64-windows",
        Platform::Darwin64 => "x86_64-darwin",
    }
}

/// FMI 2.0 names the documentation uses and their FMI 3.0 counterparts.
const FMI3_NAMES: [(&str, &str); 16] = [
    ("fmpy.fmi2.FMU2Slave.setReal", "fmpy.fmi3.FMU3Slave.setFloat64"),
    ("fmi2SetupExperiment", "fmi3EnterInitializationMode"),
    ("fmi2GetRealOutputDerivatives", "fmi3GetOutputDerivatives"),
    ("fmi2GetDirectionalDerivative", "fmi3GetDirectionalDerivative"),
    ("fmi2GetNominalsOfContinuousStates", "fmi3GetNominalsOfContinuousStates"),
    ("fmi2NewDiscreteStates", "fmi3UpdateDiscreteStates"),
    ("fmi2ModelExchange", "fmi3InstantiateModelExchange"),
    ("fmi2CompletedIntegratorStep", "fmi3CompletedIntegratorStep"),
    ("fmi2ExitInitializationMode", "fmi3ExitInitializationMode"),
    ("fmi2SetFMUstate", "fmi3SetFMUState"),
    ("fmi2FreeInstance", "fmi3FreeInstance"),
    ("fmi2Terminate", "fmi3Terminate"),
    ("fmi2Reset", "fmi3Reset"),
    ("fmi2DoStep", "fmi3DoStep"),
    ("fmi2Error", "fmi3Error"),
    ("fmi2Discard", "fmi3Discard"),
];

impl Standard {
    pub const ALL: [Standard; 2] = [Standard::Fmi2, Standard::Fmi3];

    pub fn name(self) -> &'static str {
        match self {
            Self::Fmi2 => "FMI 2.0",
            Self::Fmi3 => "FMI 3.0",
        }
    }

    /// Where this standard's FMUs and systems go, given the FMI 2.0 folder.
    pub fn folder(self, fmi2_folder: &Path) -> PathBuf {
        match self {
            Self::Fmi2 => fmi2_folder.to_path_buf(),
            Self::Fmi3 => fmi2_folder.join("fmi3"),
        }
    }

    pub fn model_description_xml(self, model: &ModelInterface, generated: &str) -> Result<String, String> {
        let xml = match self {
            Self::Fmi2 => model_description::xml::model_description_xml(model, generated),
            Self::Fmi3 => model_description::xml::fmi3::model_description_xml(model, generated),
        };
        xml.map_err(|e| format!("writing the {} modelDescription.xml of {}: {e}", self.name(), model.identifier))
    }

    /// The GUID (FMI 2.0) or instantiation token (FMI 3.0) and what it is called.
    pub fn token(self, model: &ModelInterface) -> (&'static str, String) {
        match self {
            Self::Fmi2 => ("GUID", model_description::guid::guid(model)),
            Self::Fmi3 => ("instantiation token", model_description::guid::instantiation_token(model)),
        }
    }

    /// (folder under `binaries/`, library) of a built binary.
    pub fn binaries(self, b: &Built) -> Vec<(&'static str, &Path)> {
        match self {
            Self::Fmi2 => vec![(b.platform.folder(), b.library.as_path())],
            Self::Fmi3 => vec![(fmi3_folder(b.platform), b.library.as_path())],
        }
    }

    /// `text`, written with FMI 2.0 function names, in this standard's names.
    pub fn functions(self, text: &str) -> String {
        match self {
            Self::Fmi2 => text.to_string(),
            Self::Fmi3 => FMI3_NAMES.iter().fold(text.to_string(), |t, (fmi2, fmi3)| t.replace(fmi2, fmi3)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fmi3_folders_are_platform_tuples() {
        assert_eq!(Platform::ALL.map(fmi3_folder), ["x86_64-linux", "x86_64-windows", "x86_64-darwin"]);
    }

    #[test]
    fn renames_whole_names_and_leaves_fmi2_text_alone() {
        let text = "fmi2SetFMUstate after fmi2Error; fmi2DoStep; fmpy.fmi2.FMU2Slave.setReal";
        assert_eq!(Standard::Fmi2.functions(text), text);
        assert_eq!(Standard::Fmi3.functions(text), "fmi3SetFMUState after fmi3Error; fmi3DoStep; fmpy.fmi3.FMU3Slave.setFloat64");
    }
}
