//! What the benches measure, as data: each configuration is a label and the
//! start values that make it. A configuration naming a variable the FMU does
//! not declare is skipped with the reason, so a mode can be listed here
//! before the FMU has it.

use crate::error::Error;
use crate::model_description_xml::ModelDescription;

pub struct Configuration {
    pub label: &'static str,
    pub integers: &'static [(&'static str, i32)],
    pub reals: &'static [(&'static str, f64)],
}

/// The configurations of the C-ABI cost table (issue 7, part a).
pub const CONFIGURATIONS: &[Configuration] = &[
    Configuration {
        label: "MRE 2 A",
        integers: &[("mount", 2)],
        reals: &[("current", 2.0)],
    },
    Configuration {
        label: "bolted",
        integers: &[("mount", 1)],
        reals: &[],
    },
    Configuration {
        label: "semi-active",
        integers: &[("mount", 2), ("control.mode", 2)],
        reals: &[],
    },
];

/// The configuration of the accuracy-versus-cost sweep and of the scaling run.
pub const REFERENCE_CONFIGURATION: &str = "MRE 2 A";

/// Simulated time of one run [s] and the communication steps [s].
pub const SIMULATED: f64 = 20.0;
pub const COMMUNICATION_STEPS: [f64; 3] = [1e-4, 1e-3, 1e-2];
/// `solver.tolerance` values of the accuracy sweep, each timed at 1 ms steps.
pub const ACCURACY_TOLERANCES: [f64; 5] = [1e-6, 1e-7, 1e-8, 1e-9, 1e-10];

/// Start values by value reference, ready for fmi2SetInteger/fmi2SetReal.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StartValues {
    pub integers: Vec<(u32, i32)>,
    pub reals: Vec<(u32, f64)>,
}

fn reference(md: &ModelDescription, name: &str) -> Result<u32, Error> {
    md.find(name)
        .map(|v| v.vr)
        .ok_or_else(|| Error::NoVariable(name.to_string()))
}

impl StartValues {
    /// Adds a Real start value by name.
    pub fn with_real(mut self, md: &ModelDescription, name: &str, value: f64) -> Result<Self, Error> {
        self.reals.push((reference(md, name)?, value));
        Ok(self)
    }
}

impl Configuration {
    /// The start values in this FMU, or why it cannot run this configuration.
    pub fn resolve(&self, md: &ModelDescription) -> Result<StartValues, Error> {
        let integers = self
            .integers
            .iter()
            .map(|&(n, v)| Ok((reference(md, n)?, v)))
            .collect::<Result<_, Error>>()?;
        let reals = self
            .reals
            .iter()
            .map(|&(n, v)| Ok((reference(md, n)?, v)))
            .collect::<Result<_, Error>>()?;
        Ok(StartValues { integers, reals })
    }
}

pub fn named(label: &str) -> &'static Configuration {
    CONFIGURATIONS
        .iter()
        .find(|c| c.label == label)
        .unwrap_or_else(|| panic!("no configuration {label}"))
}

/// "0.1 ms", "1 ms", "10 ms": the label of a communication step.
pub fn step_label(h: f64) -> String {
    format!("{} ms", h * 1e3)
}
