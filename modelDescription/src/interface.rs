//! Model-level facts shared by the binary and the XML: the six FMUs of
//! the workspace with their identifiers, variable tables, capability flags,
//! log categories and default experiments.

use crate::variables::{
    Causality, Var, Variable, BODY_VARIABLES, FULL_BODY_VARIABLES, FULL_CAR_VARIABLES, HALF_CAR_VARIABLES,
    PACK4_VARIABLES, PACK_VARIABLES,
};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelKind {
    /// The whole half-car with its battery pack (MRBDHalfCar).
    HalfCar,
    /// The battery pack on its mounts, driven by the chassis motion (MRBDPack).
    Pack,
    /// The half-car without the pack, loaded by the pack's force and moment (HalfCarBody).
    Body,
    /// The full car (heave, pitch, roll; four wheels) with its pack on four pads (MRBDFullCar).
    FullCar,
    /// The four-pad pack alone, driven by its four chassis attachment points (MRBDPack4).
    Pack4,
    /// The full car without its pack, loaded by the four pad forces (FullCarBody).
    FullBody,
}

/// How many FMUs the workspace builds.
pub const N_MODELS: usize = 6;

#[derive(Debug)]
pub struct ModelInterface {
    pub kind: ModelKind,
    pub identifier: &'static str,
    pub description: &'static str,
    pub variables: &'static [Variable],
    pub capabilities: Capabilities,
}

impl ModelInterface {
    /// The variable with value reference `vr`, if there is one.
    pub fn variable(&self, vr: u32) -> Option<&'static Variable> {
        self.variables.get(vr as usize)
    }

    /// The value reference of a quantity in this FMU.
    pub fn vr(&self, var: Var) -> Option<u32> {
        self.variables.iter().position(|v| v.var == var).map(|i| i as u32)
    }

    pub fn find(&self, name: &str) -> Option<&'static Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// Whether `var` is an input of this FMU.
    pub fn is_input(&self, var: Var) -> bool {
        self.variables
            .iter()
            .any(|v| v.var == var && v.causality == Causality::Input)
    }

    /// Whether `var` is a continuous state of this FMU: some variable of its
    /// table is the derivative of it.
    pub fn is_state(&self, var: Var) -> bool {
        self.variables.iter().any(|v| v.derivative == Some(var))
    }

    /// The continuous states as (state, derivative) in the order of the state
    /// vector, which is the order of the derivatives' value references (the
    /// order of `<ModelStructure><Derivatives>`).
    pub fn states(&self) -> impl Iterator<Item = (&'static Variable, &'static Variable)> + '_ {
        self.variables.iter().filter_map(|d| {
            d.derivative
                .and_then(|s| self.variables.iter().find(|v| v.var == s))
                .map(|s| (s, d))
        })
    }

    /// The knowns `row` depends on in this FMU, in table order: those of its
    /// quantities that are continuous states or inputs here (with the bolted
    /// battery's where `mount` exists). A position input brings its velocity
    /// input along: inside a Co-Simulation step it is extrapolated with it.
    pub fn knowns<'a>(&'a self, row: &'a Variable) -> impl Iterator<Item = &'static Variable> + 'a {
        let can_be_bolted = self.variables.iter().any(|v| v.var == Var::Mount);
        let listed =
            move |var: &Var| row.depends_on.contains(var) || (can_be_bolted && row.depends_when_bolted.contains(var));
        let direct = move |var: Var| listed(&var) && (self.is_input(var) || self.is_state(var));
        let through_velocity = move |var: Var| {
            self.is_input(var)
                && Var::ALL_POSITIONS
                    .iter()
                    .any(|p| listed(p) && p.extrapolated_by() == Some(var) && self.is_input(*p))
        };
        self.variables
            .iter()
            .filter(move |v| direct(v.var) || through_velocity(v.var))
    }

    /// The inputs `row` depends on in this FMU (a subset of [`ModelInterface::knowns`]).
    pub fn input_knowns<'a>(&'a self, row: &'a Variable) -> impl Iterator<Item = &'static Variable> + 'a {
        self.knowns(row).filter(|v| v.causality == Causality::Input)
    }

    /// The event indicators in the order of fmi2GetEventIndicators (FMI 3.0
    /// `<EventIndicator>`): each tyre's contact indicator, where the FMU has tyres.
    /// They exist whatever `tyre.contact` says, since their number is fixed by
    /// the model description (docs/model.md, "Tyres").
    pub fn event_indicators(&self) -> impl Iterator<Item = &'static Variable> + '_ {
        self.variables.iter().filter(|v| {
            matches!(
                v.var,
                Var::TyreFrontContact
                    | Var::TyreRearContact
                    | Var::TyreFrontLeftContact
                    | Var::TyreFrontRightContact
                    | Var::TyreRearLeftContact
                    | Var::TyreRearRightContact
            )
        })
    }

    /// How many event indicators there are (numberOfEventIndicators).
    pub fn event_indicator_count(&self) -> usize {
        self.event_indicators().count()
    }

    /// Whether `row` is an unknown of initialisation (`<InitialUnknowns>`,
    /// FMI 3.0 `<InitialUnknown>`): every output, calculated parameter, state
    /// and derivative, all of them initial="calculated".
    pub fn is_initial_unknown(&self, row: &Variable) -> bool {
        matches!(row.causality, Causality::Output | Causality::CalculatedParameter)
            || row.derivative.is_some()
            || self.is_state(row.var)
    }

    /// What an initial unknown depends on at initialisation, in table order:
    /// every parameter, and the inputs it feeds through from.
    pub fn initial_knowns<'a>(&'a self, row: &'a Variable) -> impl Iterator<Item = &'static Variable> + 'a {
        let inputs: Vec<Var> = self.input_knowns(row).map(|i| i.var).collect();
        self.variables
            .iter()
            .filter(move |k| k.is_parameter() || inputs.contains(&k.var))
    }
}

pub const HALF_CAR: ModelInterface = ModelInterface {
    kind: ModelKind::HalfCar,
    identifier: "MRBDHalfCar",
    description: "Half-car (6-DOF) electric vehicle whose battery pack sits on semi-active \
magnetorheological-elastomer dampers (MRBD), or is bolted to the chassis (4-DOF WOMRBD), driven over a \
sine, an ISO 8608 random road or a bump, or by road inputs; passive, semi-active or externally commanded coil currents",
    variables: HALF_CAR_VARIABLES,
    capabilities: Capabilities {
        max_output_derivative_order: 1,
        can_interpolate_inputs: true,
        ..CAPABILITIES
    },
};

pub const PACK: ModelInterface = ModelInterface {
    kind: ModelKind::Pack,
    identifier: "MRBDPack",
    description: "The battery pack of MRBDHalfCar on its two MRE mounts, driven by the motion of the chassis \
CG; returns the force and moment on the chassis, for coupling to your own chassis model",
    variables: PACK_VARIABLES,
    capabilities: Capabilities {
        max_output_derivative_order: 1,
        can_interpolate_inputs: true,
        ..CAPABILITIES
    },
};

pub const BODY: ModelInterface = ModelInterface {
    kind: ModelKind::Body,
    identifier: "HalfCarBody",
    description: "The half-car of MRBDHalfCar without its battery pack (chassis and two wheels on the \
sine, ISO 8608 random road or bump), loaded by the pack's force and moment; stands in for a user's vehicle model",
    variables: BODY_VARIABLES,
    capabilities: Capabilities {
        max_output_derivative_order: 1,
        can_interpolate_inputs: true,
        ..CAPABILITIES
    },
};

pub const FULL_CAR: ModelInterface = ModelInterface {
    kind: ModelKind::FullCar,
    identifier: "MRBDFullCar",
    description: "Full-vehicle electric car (heave, pitch and roll; four wheels) whose battery pack heaves, pitches \
and rolls on four semi-active magnetorheological-elastomer pads, or is bolted to the chassis, driven over a sine with a \
left-right phase, ISO 8608 random roads per side, a bump on one or both sides, or by four road inputs",
    variables: FULL_CAR_VARIABLES,
    capabilities: Capabilities {
        max_output_derivative_order: 1,
        can_interpolate_inputs: true,
        ..CAPABILITIES
    },
};

pub const PACK4: ModelInterface = ModelInterface {
    kind: ModelKind::Pack4,
    identifier: "MRBDPack4",
    description: "The battery pack of MRBDFullCar on its four MRE pads, driven by the vertical motion of its four \
chassis attachment points; returns each pad's force on the chassis at its point, for coupling to a full-vehicle or \
multibody model",
    variables: PACK4_VARIABLES,
    capabilities: Capabilities {
        max_output_derivative_order: 1,
        can_interpolate_inputs: true,
        ..CAPABILITIES
    },
};

pub const FULL_BODY: ModelInterface = ModelInterface {
    kind: ModelKind::FullBody,
    identifier: "FullCarBody",
    description:
        "The full car of MRBDFullCar without its battery pack (chassis heave, pitch and roll on four wheels, a \
road per side), loaded by the four pad forces at the pack's attachment points, whose motion it returns; stands in for \
a user's full-vehicle model",
    variables: FULL_BODY_VARIABLES,
    capabilities: Capabilities {
        max_output_derivative_order: 1,
        can_interpolate_inputs: true,
        ..CAPABILITIES
    },
};

pub const MODELS: [&ModelInterface; N_MODELS] = [&HALF_CAR, &PACK, &BODY, &FULL_CAR, &PACK4, &FULL_BODY];

pub const MODEL_IDENTIFIER: &str = HALF_CAR.identifier;

/// Capability flags of the `<CoSimulation>` and `<ModelExchange>` elements
/// (each takes the ones it has). The ABI reads the same constants to decide
/// what it supports, so the declaration stays truthful.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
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
    /// Model Exchange: fmi2CompletedIntegratorStep need not be called
    /// (FMI 3.0: needsCompletedIntegratorStep is its negation).
    pub completed_integrator_step_not_needed: bool,
    // FMI 3.0 only (`<ModelExchange>` and `<CoSimulation>` of the FMI 3.0
    // description). They are not part of the FMI 2.0 interface text
    // (guid.rs), so they leave the FMI 2.0 GUID alone.
    /// fmi3GetAdjointDerivative: the transposed Jacobian times a seed.
    pub provides_adjoint_derivatives: bool,
    /// fmi3GetNumberOfVariableDependencies / fmi3GetVariableDependencies.
    pub provides_per_element_dependencies: bool,
    /// fmi3EvaluateDiscreteStates.
    pub provides_evaluate_discrete_states: bool,
    /// Co-Simulation: the intermediate update callback is called inside fmi3DoStep.
    pub provides_intermediate_update: bool,
    /// Co-Simulation: fmi3DoStep may stop before the communication point.
    pub might_return_early_from_do_step: bool,
    pub can_return_early_after_intermediate_update: bool,
    /// Co-Simulation: fmi3DoStep may ask for event mode (eventHandlingNeeded).
    pub has_event_mode: bool,
}

/// The flags every FMU of the workspace shares; each model adjusts some.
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
    // Exact, from one evaluation of the equations in dual numbers: outputs
    // and state derivatives with respect to the inputs and (Model Exchange)
    // the continuous states.
    provides_directional_derivative: true,
    needs_execution_tool: false,
    // The validity monitors watch each accepted step of the host (the physics does not need it).
    completed_integrator_step_not_needed: false,
    // The chain rule of the directional derivatives, transposed (MRBDPack's
    // sensitivities of the force and moment to the chassis motion).
    provides_adjoint_derivatives: true,
    // Dependencies are declared per variable in <ModelStructure>; the two
    // arrays (the linear modes) are calculated parameters, never knowns.
    provides_per_element_dependencies: false,
    // No discrete states: the rear tyre's entry is a time event of the road.
    provides_evaluate_discrete_states: false,
    // fmi3DoStep integrates to the communication point in one call.
    provides_intermediate_update: false,
    might_return_early_from_do_step: false,
    can_return_early_after_intermediate_update: false,
    // The rear tyre's entry is handled inside fmi3DoStep (Co-Simulation
    // without event mode, as in FMI 2.0).
    has_event_mode: false,
};

/// Log categories declared in `<LogCategories>` and honoured by
/// `fmi2SetDebugLogging`. The first three are on from instantiation (they
/// carry warnings and errors); the rest only after debug logging is enabled.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logStatusWarning",
        "Warnings: questionable but accepted input (e.g. the paper_units parameter set)",
    ),
    (
        "logStatusError",
        "Errors: rejected calls, invalid values, integrator failures",
    ),
    ("logStatusFatal", "Fatal errors: the instance cannot continue"),
    (
        "logValidity",
        "Validity warnings: a tyre lifts off, a suspension exceeds its travel, an MRE mount leaves its \
         identified range (one per episode); parameters without effect in the chosen configuration",
    ),
    (
        "logEvents",
        "Lifecycle events: initialisation, reset, the wheels' arrivals at the road's kinks (entry, bump ends), \
         Model Exchange time past the stop time (once)",
    ),
    ("logAll", "Everything, including one line per fmi2DoStep"),
];

/// Number of categories that are enabled right after `fmi2Instantiate`.
pub const LOG_CATEGORIES_ON_BY_DEFAULT: usize = 4;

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_models_with_tyres_have_their_contact_indicators_as_event_indicators() {
        for model in [&HALF_CAR, &BODY] {
            let names: Vec<&str> = model.event_indicators().map(|v| v.name).collect();
            assert_eq!(names, ["tyre.front.contactIndicator", "tyre.rear.contactIndicator"]);
            assert_eq!(model.event_indicator_count(), 2);
        }
        assert_eq!(PACK.event_indicator_count(), 0);
    }
}
