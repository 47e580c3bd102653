//! The two FMI versions packaging writes from one table and one binary:
//! FMI 2.0 under `target/fmu/`, FMI 3.0 under `target/fmu/fmi3/` with the
//! same file names. What differs between the two archives is here: the
//! model description, the instantiation token, the folders of the binaries
//! and the names of the functions the documentation speaks of.

use crate::build::Built;
use model_description::ModelInterface;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Standard {
    Fmi2,
    Fmi3,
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
        xml.map_err(|e| {
            format!(
                "writing the {} modelDescription.xml of {}: {e}",
                self.name(),
                model.identifier
            )
        })
    }

    /// The GUID (FMI 2.0) or instantiation token (FMI 3.0) and what it is called.
    pub fn token(self, model: &ModelInterface) -> (&'static str, String) {
        match self {
            Self::Fmi2 => ("GUID", model_description::guid::guid(model)),
            Self::Fmi3 => (
                "instantiation token",
                model_description::guid::instantiation_token(model),
            ),
        }
    }

    /// (folder under `binaries/`, library) of a built binary: FMI 2.0's one
    /// folder per platform (on macOS the universal binary), FMI 3.0's platform
    /// tuple per architecture (the platform table of build.rs).
    pub fn binaries(self, b: &Built) -> Vec<(&'static str, &Path)> {
        match self {
            Self::Fmi2 => vec![(b.folder, b.library.as_path())],
            Self::Fmi3 => b.fmi3_binaries(),
        }
    }

    /// `text`, written with FMI 2.0 function names, in this standard's names.
    pub fn functions(self, text: &str) -> String {
        match self {
            Self::Fmi2 => text.to_string(),
            Self::Fmi3 => FMI3_NAMES
                .iter()
                .fold(text.to_string(), |t, (fmi2, fmi3)| t.replace(fmi2, fmi3)),
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::build::Platform;

    /// A built platform as the packaging tool holds it, with made-up paths.
    pub(crate) fn built(platform: Platform) -> Built {
        let slices: Vec<PathBuf> = platform
            .row()
            .arches
            .iter()
            .map(|a| PathBuf::from(format!("/t/{}/lib", a.rust_target)))
            .collect();
        Built {
            platform,
            folder: platform.folder(),
            library: PathBuf::from("/t/universal"),
            slices,
            how: "cargo".to_string(),
            portable: true,
        }
    }

    #[test]
    fn fmi3_folders_are_platform_tuples_one_per_architecture() {
        let folders = |p| {
            Standard::Fmi3
                .binaries(&built(p))
                .into_iter()
                .map(|(f, _)| f)
                .collect::<Vec<_>>()
        };
        assert_eq!(folders(Platform::Linux64), ["x86_64-linux"]);
        assert_eq!(folders(Platform::Win64), ["x86_64-windows"]);
        assert_eq!(folders(Platform::Aarch64Linux), ["aarch64-linux"]);
        assert_eq!(folders(Platform::Darwin), ["x86_64-darwin", "aarch64-darwin"]);
        // FMI 2.0: the one folder, with the universal binary on macOS.
        assert_eq!(
            Standard::Fmi2.binaries(&built(Platform::Darwin)),
            [("darwin64", Path::new("/t/universal"))]
        );
        let darwin = built(Platform::Darwin);
        let thin = Standard::Fmi3.binaries(&darwin);
        assert_eq!(thin[1].1, Path::new("/t/aarch64-apple-darwin/lib"));
    }

    #[test]
    fn renames_whole_names_and_leaves_fmi2_text_alone() {
        let text = "fmi2SetFMUstate after fmi2Error; fmi2DoStep; fmpy.fmi2.FMU2Slave.setReal";
        assert_eq!(Standard::Fmi2.functions(text), text);
        assert_eq!(
            Standard::Fmi3.functions(text),
            "fmi3SetFMUState after fmi3Error; fmi3DoStep; fmpy.fmi3.FMU3Slave.setFloat64"
        );
    }
}
