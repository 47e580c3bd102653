//! Where the variable table meets the model: which field each value
//! reference reads or writes. The accessors are written from the declarations
//! (modelDescription/src/declarations.rs), each a match that is exhaustive over
//! [`Var`], so a variable cannot be declared without being wired (or the other
//! way round); a test checks that each is wired as its causality and type ask.

use crate::error::{Error, Result};
use crate::model::control::{Adaptation, ControlMode};
use crate::model::inputs::Input;
use crate::model::linear::LinearModel;
use crate::model::parameters::{CarLayout, RoadProfile};
use crate::model::road::bump::BumpShape;
use crate::model::road::tracks::BumpSides;
use crate::model::segment::Depth;
use crate::model::tyre::TyreContact;
use crate::model::validity::Monitor;
use crate::model::{HalfCar, ModelParameters, Mount, Outputs, ParameterSet};
use model_description::{ModelInterface, Var};

/// An Enumeration parameter's model type and its FMI value.
pub trait Enumerated: Sized {
    fn from_value(value: i32) -> Option<Self>;
    fn value(self) -> i32;
}

macro_rules! enumerated {
    ($($t:ty),*) => {$(
        impl Enumerated for $t {
            fn from_value(value: i32) -> Option<Self> {
                <$t>::from_value(value)
            }
            fn value(self) -> i32 {
                <$t>::value(self)
            }
        }
    )*};
}
enumerated!(
    ParameterSet,
    ControlMode,
    Adaptation,
    RoadProfile,
    BumpShape,
    BumpSides,
    TyreContact
);

impl Enumerated for Mount {
    fn from_value(value: i32) -> Option<Self> {
        match value {
            1 => Some(Mount::Bolted),
            2 => Some(Mount::Mre),
            _ => None,
        }
    }
    fn value(self) -> i32 {
        match self {
            Mount::Bolted => 1,
            Mount::Mre => 2,
        }
    }
}

// One helper per accessor: each picks its binding out of an entry's list
// (`real(speed)`, `state(battery[0], Z_B) input(ChassisZ)`, ...) or gives the
// accessor's "not this kind".
macro_rules! real_field {
    ($p:ident;) => { None };
    ($p:ident; real($($f:ident).+) $($rest:tt)*) => { Some(&mut $p.$($f).+) };
    ($p:ident; $kind:ident $args:tt $($rest:tt)*) => { real_field!($p; $($rest)*) };
}
macro_rules! integer_field {
    ($p:ident;) => { None };
    ($p:ident; integer($f:ident) $($rest:tt)*) => { Some($p.$f) };
    ($p:ident; choice($($f:ident).+) $($rest:tt)*) => { Some(Enumerated::value($p.$($f).+)) };
    ($p:ident; switch($f:ident) $($rest:tt)*) => { Some(if $p.$f { 2 } else { 1 }) };
    ($p:ident; $kind:ident $args:tt $($rest:tt)*) => { integer_field!($p; $($rest)*) };
}
macro_rules! set_integer_field {
    ($p:ident, $v:ident, $var:ident;) => { return Err(Error::NotAnInteger(Var::$var)) };
    ($p:ident, $v:ident, $var:ident; integer($f:ident) $($rest:tt)*) => { $p.$f = $v };
    ($p:ident, $v:ident, $var:ident; choice($($f:ident).+) $($rest:tt)*) => {
        $p.$($f).+ = Enumerated::from_value($v)
            .ok_or(Error::NotAnItem { var: Var::$var, value: $v })?
    };
    ($p:ident, $v:ident, $var:ident; switch($f:ident) $($rest:tt)*) => { $p.$f = $v == 2 };
    ($p:ident, $v:ident, $var:ident; $kind:ident $args:tt $($rest:tt)*) => {
        set_integer_field!($p, $v, $var; $($rest)*)
    };
}
macro_rules! output_field {
    () => { None };
    (output($f:ident $([$i:literal])?) $($rest:tt)*) => { Some(|o: &Outputs| o.$f$([$i])?) };
    (rate($f:ident $([$i:literal])?) $($rest:tt)*) => { Some(|o: &Outputs| o.$f$([$i])?) };
    (state($f:ident $([$i:literal])?, $slot:expr) $($rest:tt)*) => { Some(|o: &Outputs| o.$f$([$i])?) };
    ($kind:ident $args:tt $($rest:tt)*) => { output_field!($($rest)*) };
}
macro_rules! depth_of {
    () => { Depth::Forces };
    (rate $args:tt $($rest:tt)*) => { Depth::Rates };
    (state $args:tt $($rest:tt)*) => { Depth::Nothing };
    ($kind:ident $args:tt $($rest:tt)*) => { depth_of!($($rest)*) };
}
macro_rules! state_slot {
    () => { None };
    (state($f:ident $([$i:literal])?, $slot:expr) $($rest:tt)*) => { Some($slot) };
    ($kind:ident $args:tt $($rest:tt)*) => { state_slot!($($rest)*) };
}
macro_rules! input_of {
    () => { None };
    (input($i:ident) $($rest:tt)*) => { Some(Input::$i) };
    ($kind:ident $args:tt $($rest:tt)*) => { input_of!($($rest)*) };
}
macro_rules! calculation_of {
    () => { None };
    (mode($row:literal, $i:literal) $($rest:tt)*) => { Some(Calculation::Mode($row, $i)) };
    (derived($f:ident) $($rest:tt)*) => { Some(Calculation::Derived($f)) };
    ($kind:ident $args:tt $($rest:tt)*) => { calculation_of!($($rest)*) };
}
macro_rules! count_of {
    () => { None };
    (count($m:ident) $($rest:tt)*) => { Some(Monitor::$m) };
    ($kind:ident $args:tt $($rest:tt)*) => { count_of!($($rest)*) };
}

/// Writes the accessors from the declarations (the rows are the table's concern).
macro_rules! declare_bindings {
    (
        $( var $var:ident [$($model:ident $vr:literal),+] $($bind:ident $bind_args:tt)* = $row:expr; )*
        $( view $view:ident [$($view_model:ident $view_vr:literal),+] = $view_row:expr; )*
    ) => {
        /// The Real parameter behind `var`, if it is one.
        pub fn real_parameter(p: &mut ModelParameters, var: Var) -> Option<&mut f64> {
            match var {
                $( Var::$var => real_field!(p; $($bind $bind_args)*), )*
            }
        }

        /// The Integer or Enumeration parameter behind `var`, if it is one.
        pub fn integer_parameter(p: &ModelParameters, var: Var) -> Option<i32> {
            match var {
                $( Var::$var => integer_field!(p; $($bind $bind_args)*), )*
            }
        }

        /// Writes an Integer or Enumeration parameter; the value has been checked
        /// against the table (range, enumeration items) before.
        pub fn set_integer_parameter(p: &mut ModelParameters, var: Var, value: i32) -> Result<()> {
            match var {
                $( Var::$var => set_integer_field!(p, value, $var; $($bind $bind_args)*), )*
            }
            Ok(())
        }

        /// How to read `var` from the outputs, if it is one: resolved once per
        /// variable when an instance is made, so that a read is one indirect call.
        pub fn output_reader(var: Var) -> Option<fn(&Outputs) -> f64> {
            match var {
                $( Var::$var => output_field!($($bind $bind_args)*), )*
            }
        }

        /// How deep the outputs must be computed to read `var` (model/segment.rs):
        /// nothing for an output that is a state (read with Simulation::state_output).
        pub fn output_depth(var: Var) -> Depth {
            match var {
                $( Var::$var => depth_of!($($bind $bind_args)*), )*
            }
        }

        /// The model's state slot behind a continuous-state quantity.
        pub const fn state_index(var: Var) -> Option<usize> {
            use crate::model::full_car as full;
            use crate::model::half_car::{COIL, ENERGY, G_HAT, N_DOF, RHO_HAT, THETA_B, THETA_S, Z_B, Z_S, Z_U1, Z_U2};
            match var {
                $( Var::$var => state_slot!($($bind $bind_args)*), )*
            }
        }

        /// The model input behind an input quantity.
        pub fn input(var: Var) -> Option<Input> {
            match var {
                $( Var::$var => input_of!($($bind $bind_args)*), )*
            }
        }

        /// The validity monitor whose episode count `var` is, if it is one.
        pub fn counter(var: Var) -> Option<Monitor> {
            match var {
                $( Var::$var => count_of!($($bind $bind_args)*), )*
            }
        }

        /// How the calculated parameter behind `var` is calculated, if it is one.
        pub fn calculation(var: Var) -> Option<Calculation> {
            match var {
                $( Var::$var => calculation_of!($($bind $bind_args)*), )*
            }
        }
    };
}
model_description::with_declared_variables!(declare_bindings);

/// The output behind `var`, if it is one.
#[inline]
pub fn output(o: &Outputs, var: Var) -> Option<f64> {
    output_reader(var).map(|read| read(o))
}

/// Where a calculated parameter comes from.
#[derive(Debug, Clone, Copy)]
pub enum Calculation {
    /// Entry (row, index) of the linear-analysis [`ModeTable`].
    Mode(usize, usize),
    /// A function of the parameters.
    Derived(fn(&ModelParameters) -> f64),
}

fn front_static_load(p: &ModelParameters) -> f64 {
    p.static_tyre_loads()[0]
}

fn rear_static_load(p: &ModelParameters) -> f64 {
    p.static_tyre_loads()[1]
}

/// The full car's static load of corner `j` (docs/full-car.md, "Static loads").
fn corner_static_load(p: &ModelParameters, j: usize) -> f64 {
    p.full_car_parameters().static_tyre_loads(p.mount == Mount::Bolted)[j]
}

fn corner_static_load_0(p: &ModelParameters) -> f64 {
    corner_static_load(p, 0)
}

fn corner_static_load_1(p: &ModelParameters) -> f64 {
    corner_static_load(p, 1)
}

fn corner_static_load_2(p: &ModelParameters) -> f64 {
    corner_static_load(p, 2)
}

fn corner_static_load_3(p: &ModelParameters) -> f64 {
    corner_static_load(p, 3)
}

/// Frequencies [Hz] and damping ratios of up to six modes, zero-padded
/// (the bolted model has four).
pub type ModeTable = [[f64; 6]; 2];

pub fn mode_table(car: &HalfCar) -> Result<ModeTable> {
    let modes = LinearModel::new(car).modes().ok_or(Error::NotPositiveDefinite)?;
    let mut table = [[0.0; 6]; 2];
    for (i, m) in modes.iter().take(6).enumerate() {
        table[0][i] = m.frequency;
        table[1][i] = m.damping_ratio;
    }
    Ok(table)
}

pub fn subsystem(model: &ModelInterface) -> crate::model::half_car::Subsystem {
    use crate::model::half_car::Subsystem;
    match model.kind {
        model_description::ModelKind::HalfCar => Subsystem::Full,
        model_description::ModelKind::Pack => Subsystem::Pack,
        model_description::ModelKind::Body => Subsystem::Body,
        model_description::ModelKind::FullCar => Subsystem::Full,
        model_description::ModelKind::Pack4 => Subsystem::Pack,
        model_description::ModelKind::FullBody => Subsystem::Body,
    }
}

/// Which car the FMU `model` simulates.
pub fn layout(model: &ModelInterface) -> CarLayout {
    match model.kind {
        model_description::ModelKind::FullCar
        | model_description::ModelKind::Pack4
        | model_description::ModelKind::FullBody => CarLayout::Full,
        _ => CarLayout::Half,
    }
}

/// The defaults are MRBDHalfCar's start values: declared once, in the table.
impl Default for ModelParameters {
    fn default() -> Self {
        // The table's starts are valid (tested below), so the blank is never returned.
        with_starts(ModelParameters::blank(), &model_description::HALF_CAR).unwrap_or_else(|_| ModelParameters::blank())
    }
}

/// `p` with every parameter of `model` at its start value.
fn with_starts(mut p: ModelParameters, model: &ModelInterface) -> Result<ModelParameters> {
    for v in model.variables.iter().filter(|v| v.is_parameter()) {
        let start = v.start.ok_or(Error::NoStart(v.name))?;
        if let Some(slot) = real_parameter(&mut p, v.var) {
            *slot = start;
        } else {
            set_integer_parameter(&mut p, v.var, start as i32)?;
        }
    }
    Ok(p)
}

/// Parameters at the table's start values for the FMU `model` (MRBDHalfCar's or MRBDFullCar's
/// where `model` does not have a parameter).
pub fn parameters_from_table(model: &ModelInterface) -> Result<ModelParameters> {
    let p = ModelParameters {
        subsystem: subsystem(model),
        layout: layout(model),
        ..Default::default()
    };
    // The full car's parts take MRBDFullCar's values for what they do not have (its chassis for
    // the pack alone, its pack for the body alone), as the half car's parts take MRBDHalfCar's.
    let p = match layout(model) {
        CarLayout::Full => with_starts(p, &model_description::FULL_CAR)?,
        CarLayout::Half => p,
    };
    with_starts(p, model)
}

#[cfg(test)]
mod tests {
    use super::*;
    use model_description::{Causality, VarType, MODELS, VARIABLES};

    #[test]
    fn every_variable_is_wired_to_exactly_one_field_of_its_type() {
        let mut p = ModelParameters::default();
        let o = Outputs::default();
        for model in MODELS {
            for v in model.variables {
                let real = real_parameter(&mut p, v.var).is_some();
                let int = integer_parameter(&p, v.var).is_some();
                let out = output(&o, v.var).is_some();
                let calc = calculation(v.var).is_some();
                let inp = input(v.var).is_some();
                let expected = match (v.causality, v.var_type) {
                    (Causality::Parameter, VarType::Real) => [true, false, false, false],
                    (Causality::Parameter, _) => [false, true, false, false],
                    (Causality::Output | Causality::Local, VarType::Real) => [false, false, true, false],
                    (Causality::CalculatedParameter, VarType::Real) => [false, false, false, true],
                    (Causality::Output, VarType::Integer) => {
                        assert!(counter(v.var).is_some(), "{} is not wired to a counter", v.name);
                        [false, false, false, false]
                    }
                    (Causality::Input, VarType::Real) => {
                        assert!(inp, "{} is not wired to a model input", v.name);
                        [false, false, out, false]
                    }
                    _ => panic!(
                        "{}: only Real inputs, outputs and calculated parameters are wired",
                        v.name
                    ),
                };
                assert_eq!([real, int, out, calc], expected, "{}: {}", model.identifier, v.name);
            }
        }
    }

    #[test]
    fn every_state_is_wired_to_its_own_slot_and_derivatives_to_theirs() {
        for model in MODELS {
            let mut slots: Vec<usize> = model.states().map(|(s, _)| state_index(s.var).unwrap()).collect();
            let n = slots.len();
            slots.sort();
            slots.dedup();
            assert_eq!(slots.len(), n, "{}: two states share a slot", model.identifier);
        }
        // The internal layout puts each velocity N_DOF after its position.
        use crate::model::half_car::N_DOF;
        for (position, velocity) in [
            (Var::ChassisZ, Var::ChassisV),
            (Var::BatteryTheta, Var::BatteryOmega),
            (Var::WheelRearZ, Var::WheelRearV),
        ] {
            assert_eq!(state_index(position).unwrap() + N_DOF, state_index(velocity).unwrap());
        }
    }

    #[test]
    fn a_read_at_its_depth_equals_the_full_computation() {
        use crate::model::{Simulation, Stepping};
        for model in MODELS {
            for mount in [Mount::Mre, Mount::Bolted] {
                let p = ModelParameters {
                    mount,
                    control: crate::model::control::ControlMode::SemiActive,
                    subsystem: subsystem(model),
                    layout: layout(model),
                    ..parameters_from_table(model).unwrap()
                };
                let mut sim = Simulation::with_stepping(&p, 0.0, Stepping::CoSimulation).unwrap();
                sim.advance(0.7).unwrap();
                let full = sim.outputs();
                for depth in [Depth::Nothing, Depth::Forces, Depth::Rates] {
                    let mut shallow = Outputs::default();
                    sim.outputs_to(depth, &mut shallow);
                    for v in model
                        .variables
                        .iter()
                        .filter(|v| matches!(v.causality, Causality::Output | Causality::Local))
                        .filter(|v| v.var_type == VarType::Real)
                    {
                        let a = match output_depth(v.var) {
                            // A state output is read from the state, at every depth.
                            Depth::Nothing => sim.state_output(state_index(v.var).unwrap()),
                            d if d <= depth => output(&shallow, v.var).unwrap(),
                            _ => continue,
                        };
                        let b = output(&full, v.var).unwrap();
                        assert_eq!(
                            a.to_bits(),
                            b.to_bits(),
                            "{}: {} at {depth:?}",
                            model.identifier,
                            v.name
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn position_inputs_are_extrapolated_by_the_velocity_the_table_names() {
        use crate::model::inputs::Inputs;
        for position in Var::ALL_POSITIONS {
            let velocity = position.extrapolated_by().unwrap();
            let mut inputs = Inputs::new(0.0);
            inputs.set(input(velocity).unwrap(), 2.0, 0.0);
            assert_eq!(
                inputs.at(input(position).unwrap(), 0.5),
                1.0,
                "{position:?} is not extrapolated by {velocity:?}"
            );
        }
    }

    #[test]
    fn the_defaults_are_the_table_starts_and_every_field_is_set() {
        // Every parameter of the blank is overwritten: no field keeps its placeholder
        // except `subsystem`, which no table row sets.
        let defaults = ModelParameters::default();
        assert!(with_starts(ModelParameters::blank(), &model_description::HALF_CAR).is_ok());
        assert_ne!(defaults, ModelParameters::blank());
        let mut d = defaults.clone();
        for v in VARIABLES.iter().filter(|v| v.is_parameter()) {
            let from_model = match real_parameter(&mut d, v.var) {
                Some(x) => *x,
                None => f64::from(integer_parameter(&d, v.var).unwrap()),
            };
            assert_eq!(from_model, v.start.unwrap(), "{}", v.name);
        }
        assert!(defaults.check().is_ok());
        assert_eq!(defaults.vehicle.m_s, 850.0);
        assert_eq!(defaults.gains.coil_time_constant, 0.01);
    }
}
