//! Model-level facts shared by the binary and the XML: identifier,
//! capability flags, log categories and the default experiment.

pub const MODEL_IDENTIFIER: &str = "MRBDHalfCar";
pub const MODEL_DESCRIPTION: &str = "Half-car (6-DOF) electric vehicle whose battery pack sits on \
semi-active magnetorheological-elastomer dampers (MRBD), or is bolted to the chassis (4-DOF WOMRBD), \
driven over a sinusoidal road";

/// Capability flags of the `<CoSimulation>` element. The ABI reads the same
/// constants to decide what it supports, so the declaration stays truthful.
#[derive(Debug, Clone, Copy)]
pub struct Capabilities {
    pub can_handle_variable_communication_step_size: bool,
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: u32,
    pub can_run_asynchronuously: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub can_not_use_memory_management_functions: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
    pub needs_execution_tool: bool,
}

pub const CAPABILITIES: Capabilities = Capabilities {
    can_handle_variable_communication_step_size: true,
    can_interpolate_inputs: false,
    max_output_derivative_order: 0,
    can_run_asynchronuously: false,
    can_be_instantiated_only_once_per_process: false,
    // Instances live on the Rust heap; the importer's allocator is never used.
    can_not_use_memory_management_functions: true,
    can_get_and_set_fmu_state: true,
    can_serialize_fmu_state: true,
    provides_directional_derivative: false,
    needs_execution_tool: false,
};

/// Log categories declared in `<LogCategories>` and honoured by
/// `fmi2SetDebugLogging`. The first three are on from instantiation (they
/// carry warnings and errors); the rest only after debug logging is enabled.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logStatusWarning", "Warnings: questionable but accepted input (e.g. the paper_units parameter set)"),
    ("logStatusError", "Errors: rejected calls, invalid values, integrator failures"),
    ("logStatusFatal", "Fatal errors: the instance cannot continue"),
    ("logEvents", "Lifecycle events: initialisation, reset, the rear wheel's entry onto the road"),
    ("logAll", "Everything, including one line per fmi2DoStep"),
];

/// Number of categories that are enabled right after `fmi2Instantiate`.
pub const LOG_CATEGORIES_ON_BY_DEFAULT: usize = 3;

pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    pub tolerance: f64,
}

pub const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
    start_time: 0.0,
    stop_time: 20.0,
    step_size: 1e-3,
    tolerance: 1e-8,
};
