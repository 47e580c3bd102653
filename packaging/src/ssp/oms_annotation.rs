//! OpenModelica OMSimulator's vendor annotation on `ssd:System`: the one
//! place its SSP importer reads the system type and its solver from. SSP 1.0
//! has no element for either; OMSimulator takes a system without this
//! annotation for "no type" and stops with "[NewSystem] internal error".
//! Every other importer (fmpy among them) skips an `ssc:Annotation` whose
//! `type` it does not know, as the SSP standard asks.
//!
//! What OMSimulator reads (src/OMSimulatorLib, see README, Co-simulation):
//! `ssd:Annotations/ssc:Annotation[@type="org.openmodelica"]/oms:Annotations/
//! oms:SimulationInformation`, holding `oms:FixedStepMaster` (a weakly coupled
//! system, Co-Simulation FMUs, master "oms-ma") or `oms:VariableStepSolver` (a
//! strongly coupled system, Model Exchange FMUs, one solver "cvode" for all
//! states). It matches the prefixed names literally, so the prefixes are
//! `ssc:` and `oms:`, and it keeps the system type only if `description`
//! names the solver. The attributes are those `schema/oms.xsd` requires, as
//! xs:decimal numbers (no exponent).

use serde::Serialize;

pub const ANNOTATION_TYPE: &str = "org.openmodelica";
/// The namespace OMSimulator declares for `oms:` in the files it writes (the
/// target namespace of its oms.xsd); its importer does not check it.
pub const NAMESPACE: &str = "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd";

/// How OMSimulator is to run the system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Master {
    /// Weakly coupled system: OMSimulator's fixed-step master ("oms-ma")
    /// steps the Co-Simulation FMUs; `relative_tolerance` goes to each FMU's
    /// fmi2SetupExperiment.
    FixedStep { step_size: f64, relative_tolerance: f64 },
    /// Strongly coupled system: CVODE (BDF, dense Newton) integrates the
    /// states of all Model Exchange FMUs as one ODE, with absolute tolerance
    /// `relative_tolerance` × each state's nominal. `maximum_step_size` is
    /// also the interval at which OMSimulator records results.
    Cvode {
        relative_tolerance: f64,
        minimum_step_size: f64,
        maximum_step_size: f64,
        initial_step_size: f64,
    },
}

#[derive(Serialize)]
pub struct Annotation {
    #[serde(rename = "@type")]
    kind: &'static str,
    #[serde(rename = "oms:Annotations")]
    content: OmsAnnotations,
}

#[derive(Serialize)]
struct OmsAnnotations {
    #[serde(rename = "@xmlns:oms")]
    xmlns_oms: &'static str,
    #[serde(rename = "oms:SimulationInformation")]
    simulation_information: SimulationInformation,
}

// oms.xsd's order: VariableStepSolver, then FixedStepMaster; one of them here.
#[derive(Serialize)]
struct SimulationInformation {
    #[serde(rename = "oms:VariableStepSolver", skip_serializing_if = "Option::is_none")]
    variable_step_solver: Option<VariableStepSolver>,
    #[serde(rename = "oms:FixedStepMaster", skip_serializing_if = "Option::is_none")]
    fixed_step_master: Option<FixedStepMaster>,
}

#[derive(Serialize)]
struct FixedStepMaster {
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "@stepSize")]
    step_size: String,
    #[serde(rename = "@relativeTolerance")]
    relative_tolerance: String,
}

#[derive(Serialize)]
struct VariableStepSolver {
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "@relativeTolerance")]
    relative_tolerance: String,
    #[serde(rename = "@minimumStepSize")]
    minimum_step_size: String,
    #[serde(rename = "@maximumStepSize")]
    maximum_step_size: String,
    #[serde(rename = "@initialStepSize")]
    initial_step_size: String,
}

/// An xs:decimal: Rust prints an f64 in full positional notation, never
/// with an exponent (1e-12 → "0.000000000001").
fn decimal(x: f64) -> String {
    format!("{x}")
}

impl Annotation {
    pub fn new(master: Master) -> Self {
        let simulation_information = match master {
            Master::FixedStep {
                step_size,
                relative_tolerance,
            } => SimulationInformation {
                variable_step_solver: None,
                fixed_step_master: Some(FixedStepMaster {
                    description: "oms-ma",
                    step_size: decimal(step_size),
                    relative_tolerance: decimal(relative_tolerance),
                }),
            },
            Master::Cvode {
                relative_tolerance,
                minimum_step_size,
                maximum_step_size,
                initial_step_size,
            } => SimulationInformation {
                variable_step_solver: Some(VariableStepSolver {
                    description: "cvode",
                    relative_tolerance: decimal(relative_tolerance),
                    minimum_step_size: decimal(minimum_step_size),
                    maximum_step_size: decimal(maximum_step_size),
                    initial_step_size: decimal(initial_step_size),
                }),
                fixed_step_master: None,
            },
        };
        Annotation {
            kind: ANNOTATION_TYPE,
            content: OmsAnnotations {
                xmlns_oms: NAMESPACE,
                simulation_information,
            },
        }
    }
}
