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
//!
//! The same annotation under `ssd:DefaultExperiment` is where OMSimulator
//! keeps its own experiment settings (Model::importFromSnapshot, SSP 1.0 and
//! 2.0): `oms:SimulationInformation` with the attributes `resultFile`,
//! `loggingInterval`, `bufferSize` and `signalFilter` (all optional in
//! oms.xsd). A DefaultExperiment without it loads, but with the warning
//! "Wrong/deprecated content detected but successfully loaded". It reads a
//! missing attribute as empty or zero rather than as its default, so the
//! annotation carries OMSimulator's own defaults: result file
//! `<system name>_res.mat`, logging interval 0 (every step), buffer size 10;
//! no signal filter (every signal is recorded), as OMSimulator writes it
//! for a model without one.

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

// oms.xsd's order: VariableStepSolver, then FixedStepMaster; one of them under
// ssd:System, none and the experiment's attributes under ssd:DefaultExperiment.
#[derive(Serialize)]
struct SimulationInformation {
    #[serde(rename = "@resultFile", skip_serializing_if = "Option::is_none")]
    result_file: Option<String>,
    #[serde(rename = "@loggingInterval", skip_serializing_if = "Option::is_none")]
    logging_interval: Option<String>,
    #[serde(rename = "@bufferSize", skip_serializing_if = "Option::is_none")]
    buffer_size: Option<u32>,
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

impl SimulationInformation {
    fn solver(variable_step_solver: Option<VariableStepSolver>, fixed_step_master: Option<FixedStepMaster>) -> Self {
        Self {
            result_file: None,
            logging_interval: None,
            buffer_size: None,
            variable_step_solver,
            fixed_step_master,
        }
    }
}

/// OMSimulator's defaults (Model.h): its buffer of result rows.
const BUFFER_SIZE: u32 = 10;

impl Annotation {
    fn of(simulation_information: SimulationInformation) -> Self {
        Annotation {
            kind: ANNOTATION_TYPE,
            content: OmsAnnotations {
                xmlns_oms: NAMESPACE,
                simulation_information,
            },
        }
    }

    /// The annotation of `ssd:System`: system type and solver.
    pub fn new(master: Master) -> Self {
        Self::of(match master {
            Master::FixedStep {
                step_size,
                relative_tolerance,
            } => SimulationInformation::solver(
                None,
                Some(FixedStepMaster {
                    description: "oms-ma",
                    step_size: decimal(step_size),
                    relative_tolerance: decimal(relative_tolerance),
                }),
            ),
            Master::Cvode {
                relative_tolerance,
                minimum_step_size,
                maximum_step_size,
                initial_step_size,
            } => SimulationInformation::solver(
                Some(VariableStepSolver {
                    description: "cvode",
                    relative_tolerance: decimal(relative_tolerance),
                    minimum_step_size: decimal(minimum_step_size),
                    maximum_step_size: decimal(maximum_step_size),
                    initial_step_size: decimal(initial_step_size),
                }),
                None,
            ),
        })
    }

    /// The annotation of `ssd:DefaultExperiment` for the system `system_name`
    /// (the SSD's name, which OMSimulator names the model after).
    pub fn default_experiment(system_name: &str) -> Self {
        Self::of(SimulationInformation {
            result_file: Some(format!("{system_name}_res.mat")),
            logging_interval: Some(decimal(0.0)),
            buffer_size: Some(BUFFER_SIZE),
            variable_step_solver: None,
            fixed_step_master: None,
        })
    }
}
