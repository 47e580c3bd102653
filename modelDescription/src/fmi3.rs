//! The FMI 3.0 view of a model's variable table, shared by the FMI 3.0
//! `modelDescription.xml` writer and the binary's fmi3 functions, so that
//! both number the variables alike without a second table.
//!
//! - Every table row becomes one FMI 3.0 variable with the row's FMI 2.0
//!   value reference (Real → Float64, Integer → Int32, Enumeration →
//!   Enumeration, read and written with fmi3GetInt64/fmi3SetInt64), except
//!   the rows of an [`ARRAYS`] entry (`modes.frequency[1..6]`,
//!   `modes.dampingRatio[1..6]`), which become one array variable of 6
//!   elements (`<Dimension start="6"/>`) with the value reference of its
//!   first element. The references of its other elements are not FMI 3.0
//!   value references: [`lookup`] refuses them.
//! - FMI 3.0 requires the independent variable: `time`, value reference
//!   [`TIME_VALUE_REFERENCE`], far above every table so that rows appended
//!   later never collide with it.
//!
//! The dependencies of `<ModelStructure>` follow FMI 3.0 section 2.4.8: at a
//! communication point and in event and continuous-time mode the knowns are
//! the inputs, the continuous states, the parameters that can still change
//! (the tunable ones; fixed parameters are "frozen" and not listed) and the
//! independent variable. States and inputs come from
//! [`ModelInterface::knowns`], as in FMI 2.0; the tunable parameters from
//! [`TUNABLE_DEPENDENCIES`]; time where the internal road makes a value an
//! explicit function of time ([`depends_on_time`]).

use crate::interface::ModelInterface;
use crate::variables::{Causality, Var, VarType, Variability, Variable};
use std::ops::Range;

/// Value reference of the independent variable `time` in every FMU of the
/// workspace. FMI 2.0 value references are row indices (about a hundred);
/// one million leaves room for any table and fits a signed 32-bit integer,
/// which some importers use for value references.
pub const TIME_VALUE_REFERENCE: u32 = 1_000_000;

pub const TIME_NAME: &str = "time";
pub const TIME_DESCRIPTION: &str = "Simulation time (the independent variable)";
pub const TIME_UNIT: &str = "s";

/// An FMI 3.0 array variable over `len` consecutive quantities of [`Var`],
/// which a table lists in consecutive rows in the same order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ArrayOf {
    /// The array's FMI 3.0 name; the FMI 2.0 rows are `name[1]` .. `name[len]`.
    pub name: &'static str,
    pub first: Var,
    pub len: usize,
}

impl ArrayOf {
    /// The element index (0-based) of `var` in this array.
    fn position(&self, var: Var) -> Option<usize> {
        let offset = (var as u32).wrapping_sub(self.first as u32) as usize;
        (offset < self.len).then_some(offset)
    }
}

pub const ARRAYS: [ArrayOf; 2] = [
    ArrayOf {
        name: "modes.frequency",
        first: Var::ModesFrequency1,
        len: 6,
    },
    ArrayOf {
        name: "modes.dampingRatio",
        first: Var::ModesDampingRatio1,
        len: 6,
    },
];

/// The FMI 3.0 type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fmi3Type {
    Float64,
    Int32,
    /// An enumeration of `<TypeDefinitions>` (its `<EnumerationType>` name).
    Enumeration(&'static str),
}

impl Fmi3Type {
    pub fn of(t: VarType) -> Self {
        match t {
            VarType::Real => Self::Float64,
            VarType::Integer => Self::Int32,
            VarType::Enumeration(name) => Self::Enumeration(name),
        }
    }

    /// The fmi3Get{..}/fmi3Set{..} family that serves the type: FMI 3.0
    /// reads and writes enumerations as Int64.
    pub fn accessor(&self) -> &'static str {
        match self {
            Self::Float64 => "Float64",
            Self::Int32 => "Int32",
            Self::Enumeration(_) => "Int64",
        }
    }

    /// The element name in `<ModelVariables>`.
    pub fn element(&self) -> &'static str {
        match self {
            Self::Float64 => "Float64",
            Self::Int32 => "Int32",
            Self::Enumeration(_) => "Enumeration",
        }
    }
}

/// Where an FMI 3.0 variable's values come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// The independent variable: the instance's current time.
    Time,
    /// The table rows `first .. first + count`: 1 for a scalar, the array's
    /// length for an array (its elements in order).
    Rows { first: usize, count: usize },
}

/// One variable of the FMI 3.0 `<ModelVariables>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Fmi3Variable {
    pub value_reference: u32,
    pub name: &'static str,
    pub fmi3_type: Fmi3Type,
    pub source: Source,
    /// `Some(n)` for an array of n elements (`<Dimension start="n"/>`).
    pub dimension: Option<usize>,
}

impl Fmi3Variable {
    /// The table rows it covers (empty for `time`).
    pub fn rows(&self) -> Range<usize> {
        match self.source {
            Source::Time => 0..0,
            Source::Rows { first, count } => first..first + count,
        }
    }

    /// How many values fmi3Get/fmi3Set exchange for it (`nValues`).
    pub fn value_count(&self) -> usize {
        match self.source {
            Source::Time => 1,
            Source::Rows { count, .. } => count,
        }
    }

    pub fn is_time(&self) -> bool {
        self.source == Source::Time
    }

    /// The table row that describes it (its first element for an array):
    /// causality, variability, unit, start, description. `None` for `time`.
    pub fn row(&self, model: &ModelInterface) -> Option<&'static Variable> {
        match self.source {
            Source::Time => None,
            Source::Rows { first, .. } => model.variables.get(first),
        }
    }
}

/// The array `var` is an element of, and its position in it.
fn array_of(var: Var) -> Option<(&'static ArrayOf, usize)> {
    ARRAYS.iter().find_map(|a| a.position(var).map(|i| (a, i)))
}

fn time() -> Fmi3Variable {
    Fmi3Variable {
        value_reference: TIME_VALUE_REFERENCE,
        name: TIME_NAME,
        fmi3_type: Fmi3Type::Float64,
        source: Source::Time,
        dimension: None,
    }
}

/// The FMI 3.0 variable with value reference `vr`, if there is one: `time`,
/// a scalar row, or an array by its first element's reference. The other
/// elements' FMI 2.0 references are `None`. No allocation: cheap enough for
/// every fmi3Get/fmi3Set call.
pub fn lookup(model: &ModelInterface, vr: u32) -> Option<Fmi3Variable> {
    if vr == TIME_VALUE_REFERENCE {
        return Some(time());
    }
    let first = vr as usize;
    let row = model.variables.get(first)?;
    let (name, count, dimension) = match array_of(row.var) {
        Some((array, 0)) => (array.name, array.len, Some(array.len)),
        Some(_) => return None,
        None => (row.name, 1, None),
    };
    Some(Fmi3Variable {
        value_reference: vr,
        name,
        fmi3_type: Fmi3Type::of(row.var_type),
        source: Source::Rows { first, count },
        dimension,
    })
}

/// The FMI 3.0 variables in `<ModelVariables>` order: `time`, then the
/// table's rows in listing order (crate::listing: every state before its
/// derivative) with each array in place of its elements.
pub fn variables(model: &ModelInterface) -> impl Iterator<Item = Fmi3Variable> + '_ {
    std::iter::once(time()).chain(
        crate::listing::listing_order(model)
            .into_iter()
            .filter_map(move |row| lookup(model, row as u32)),
    )
}

/// The FMI 3.0 value reference of the variable that holds table row `row`
/// (the array's for an array element).
pub fn value_reference_of_row(model: &ModelInterface, row: usize) -> Option<u32> {
    let v = model.variables.get(row)?;
    let first = match array_of(v.var) {
        Some((_, i)) => row.checked_sub(i)?,
        None => row,
    };
    Some(first as u32)
}

/// The FMI 3.0 value reference of quantity `var` in this FMU.
pub fn value_reference(model: &ModelInterface, var: Var) -> Option<u32> {
    model
        .vr(var)
        .and_then(|row| value_reference_of_row(model, row as usize))
}

const LAW: [Var; 4] = [
    Var::ControlLambda,
    Var::ControlK,
    Var::ControlGamma,
    Var::ControlBoundaryLayer,
];
const COMMAND: [Var; 6] = [
    Var::Current,
    Var::ControlLambda,
    Var::ControlK,
    Var::ControlGamma,
    Var::ControlBoundaryLayer,
    Var::ControlEpsilonH,
];
const COIL_RATE: [Var; 6] = [
    Var::ControlLambda,
    Var::ControlK,
    Var::ControlGamma,
    Var::ControlBoundaryLayer,
    Var::ControlEpsilonH,
    Var::ControlCoilTimeConstant,
];
const G_HAT_RATE: [Var; 2] = [Var::ControlLambda, Var::ControlSigma2];

/// The tunable parameters each output and state derivative depends on
/// algebraically, the union over mounts and control modes (those absent
/// from an FMU do not count there). `current` is the coil current of a
/// passive run (the mount forces and everything they move, the reported
/// currents and commands); the controller's gains act through its law U =
/// k·S + ĝ·φ + λ·ż_b + Γ·tanh(S/φ_bl) with S = ż_b + λ·z_b (the force demand,
/// the on-off commands with ε_H, the coil rates with τ_coil, the adaptation
/// rates with σ1 and σ2). control.initialMassRatio only sets ρ̂'s start and
/// acts on nothing afterwards. tests/test_fmi3_model_description.py perturbs
/// each tunable parameter of the FMI 2.0 FMU in every control mode and mount
/// and checks that exactly these change.
pub const TUNABLE_DEPENDENCIES: &[(Var, &[Var])] = &[
    (Var::BatteryA, &[Var::Current]),
    (Var::BatteryAlpha, &[Var::Current]),
    (Var::ChassisA, &[Var::Current]),
    (Var::ChassisAlpha, &[Var::Current]),
    (Var::MountFrontForce, &[Var::Current]),
    (Var::MountRearForce, &[Var::Current]),
    (Var::MountFrontCurrent, &[Var::Current]),
    (Var::MountRearCurrent, &[Var::Current]),
    (Var::MountPower, &[Var::Current]),
    (Var::PackForce, &[Var::Current]),
    (Var::PackMoment, &[Var::Current]),
    (Var::ControlSurface, &[Var::ControlLambda]),
    (Var::ControlForceDemand, &LAW),
    (Var::ControlFrontCurrentCommand, &COMMAND),
    (Var::ControlRearCurrentCommand, &COMMAND),
    (
        Var::DerControlRhoHat,
        &[
            Var::ControlLambda,
            Var::ControlK,
            Var::ControlGamma,
            Var::ControlBoundaryLayer,
            Var::ControlSigma1,
        ],
    ),
    (Var::DerControlGHat1, &G_HAT_RATE),
    (Var::DerControlGHat2, &G_HAT_RATE),
    (Var::DerControlGHat3, &G_HAT_RATE),
    (Var::DerControlGHat4, &G_HAT_RATE),
    (Var::DerControlFrontCoilCurrent, &COIL_RATE),
    (Var::DerControlRearCoilCurrent, &COIL_RATE),
];

/// The tunable parameters of this FMU that `row` depends on, in table order.
pub fn tunable_knowns<'a>(
    model: &'a ModelInterface,
    row: &'a Variable,
) -> impl Iterator<Item = &'static Variable> + 'a {
    let listed = TUNABLE_DEPENDENCIES
        .iter()
        .find(|(var, _)| *var == row.var)
        .map_or(&[][..], |(_, params)| *params);
    model
        .variables
        .iter()
        .filter(move |p| p.is_parameter() && p.variability == Variability::Tunable && listed.contains(&p.var))
}

/// The road under the tyres, as the table's dependencies name it.
const ROAD: [Var; 4] = [Var::RoadFrontZ, Var::RoadRearZ, Var::RoadFrontV, Var::RoadRearV];

/// Whether `row` is an explicit function of time in this FMU: it depends on
/// the road and the FMU has the internal sine road (z_r = A·sin(2π·v·(t −
/// t0)/λ) under the front tyre, delayed by L/v under the rear one).
pub fn depends_on_time(model: &ModelInterface, row: &Variable) -> bool {
    let internal_road = model.vr(Var::Speed).is_some();
    internal_road
        && ROAD
            .iter()
            .any(|r| row.depends_on.contains(r) || row.depends_when_bolted.contains(r))
}

/// FMI 3.0 value references of `knowns`, ascending, each once (array
/// elements count as their array: FMI 3.0 dependencies are between whole
/// variables).
fn references<'a>(model: &ModelInterface, knowns: impl Iterator<Item = &'a Variable>) -> Vec<u32> {
    let mut refs: Vec<u32> = knowns.filter_map(|k| value_reference(model, k.var)).collect();
    refs.sort_unstable();
    refs.dedup();
    refs
}

/// The `dependencies` of an `<Output>` or `<ContinuousStateDerivative>`:
/// the states and inputs of [`ModelInterface::knowns`], the tunable
/// parameters of [`tunable_knowns`] and `time` where [`depends_on_time`].
pub fn dependencies(model: &ModelInterface, row: &Variable) -> Vec<u32> {
    let mut refs = references(model, model.knowns(row).chain(tunable_knowns(model, row)));
    if depends_on_time(model, row) {
        refs.push(TIME_VALUE_REFERENCE); // above every row's reference: still ascending
    }
    refs
}

/// The `dependencies` of an `<InitialUnknown>`: the parameters and the
/// inputs it feeds through from ([`ModelInterface::initial_knowns`], as in
/// FMI 2.0). Not time: every value at the start time is the same whatever
/// the start time (the road starts there).
pub fn initial_dependencies(model: &ModelInterface, row: &Variable) -> Vec<u32> {
    references(model, model.initial_knowns(row))
}

/// The FMI 3.0 variables of `<Output>`, in `<ModelVariables>` order.
pub fn outputs(model: &ModelInterface) -> impl Iterator<Item = Fmi3Variable> + '_ {
    variables(model).filter(move |v| v.row(model).is_some_and(|r| r.causality == Causality::Output))
}

/// The state derivatives of `<ContinuousStateDerivative>` in the order of the
/// state vector: the order of FMI 2.0's `<Derivatives>`, so that both
/// standards share one state vector.
pub fn state_derivatives(model: &ModelInterface) -> impl Iterator<Item = Fmi3Variable> + '_ {
    model
        .states()
        .filter_map(move |(_, d)| value_reference(model, d.var).and_then(|vr| lookup(model, vr)))
}

/// The FMI 3.0 variables of `<InitialUnknown>`, in `<ModelVariables>` order
/// (an array once).
pub fn initial_unknowns(model: &ModelInterface) -> impl Iterator<Item = Fmi3Variable> + '_ {
    variables(model).filter(move |v| v.row(model).is_some_and(|r| model.is_initial_unknown(r)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::MODELS;
    use std::collections::HashSet;

    #[test]
    fn every_row_is_covered_exactly_once() {
        for model in MODELS {
            let mut covered = vec![0; model.variables.len()];
            for v in variables(model) {
                for row in v.rows() {
                    covered[row] += 1;
                }
            }
            assert!(covered.iter().all(|&n| n == 1), "{}: {covered:?}", model.identifier);
        }
    }

    #[test]
    fn scalars_keep_their_fmi2_reference_and_arrays_take_their_first_element_s() {
        for model in MODELS {
            for v in variables(model).filter(|v| !v.is_time()) {
                let first = v.rows().start;
                assert_eq!(v.value_reference as usize, first, "{}", v.name);
                let row = &model.variables[first];
                match v.dimension {
                    None => assert_eq!(v.name, row.name),
                    Some(_) => assert_eq!(row.name, format!("{}[1]", v.name)),
                }
                assert_eq!(v.fmi3_type, Fmi3Type::of(row.var_type));
            }
        }
    }

    #[test]
    fn arrays_are_contiguous_in_order_and_share_their_first_row_s_attributes() {
        let half_car = &crate::HALF_CAR;
        let arrays: Vec<Fmi3Variable> = variables(half_car).filter(|v| v.dimension.is_some()).collect();
        assert_eq!(
            arrays.iter().map(|a| (a.name, a.value_count())).collect::<Vec<_>>(),
            [("modes.frequency", 6), ("modes.dampingRatio", 6)]
        );
        for model in MODELS {
            for array in &ARRAYS {
                let rows: Vec<usize> = model
                    .variables
                    .iter()
                    .enumerate()
                    .filter(|(_, v)| array.position(v.var).is_some())
                    .map(|(i, _)| i)
                    .collect();
                if rows.is_empty() {
                    continue;
                }
                assert_eq!(
                    rows.len(),
                    array.len,
                    "{}: {} is incomplete",
                    model.identifier,
                    array.name
                );
                for (k, &row) in rows.iter().enumerate() {
                    let v = &model.variables[row];
                    let first = &model.variables[rows[0]];
                    assert_eq!(
                        row,
                        rows[0] + k,
                        "{}: {} is not contiguous",
                        model.identifier,
                        array.name
                    );
                    assert_eq!(array.position(v.var), Some(k));
                    assert_eq!(v.name, format!("{}[{}]", array.name, k + 1));
                    assert_eq!(
                        (
                            v.var_type,
                            v.causality,
                            v.variability,
                            v.initial,
                            v.start,
                            v.unit,
                            v.description
                        ),
                        (
                            first.var_type,
                            first.causality,
                            first.variability,
                            first.initial,
                            first.start,
                            first.unit,
                            first.description
                        ),
                        "{}: an array's elements must agree",
                        v.name
                    );
                    assert_eq!(value_reference_of_row(model, row), Some(rows[0] as u32));
                    // Only the first element's reference is an FMI 3.0 value reference.
                    assert_eq!(lookup(model, row as u32).is_some(), k == 0, "{}", v.name);
                }
            }
        }
    }

    #[test]
    fn time_is_unique_and_above_every_table() {
        for model in MODELS {
            let all: Vec<Fmi3Variable> = variables(model).collect();
            let times: Vec<&Fmi3Variable> = all.iter().filter(|v| v.is_time()).collect();
            assert_eq!(times.len(), 1);
            assert_eq!(
                (times[0].value_reference, times[0].name, times[0].value_count()),
                (TIME_VALUE_REFERENCE, "time", 1)
            );
            assert!(
                model.variables.len() < TIME_VALUE_REFERENCE as usize / 1000,
                "keep time far above the table"
            );
            let refs: HashSet<u32> = all.iter().map(|v| v.value_reference).collect();
            let names: HashSet<&str> = all.iter().map(|v| v.name).collect();
            assert_eq!(
                (refs.len(), names.len()),
                (all.len(), all.len()),
                "{}: references and names are unique",
                model.identifier
            );
            assert!(model.find(TIME_NAME).is_none());
            assert!(i32::try_from(TIME_VALUE_REFERENCE).is_ok());
        }
    }

    #[test]
    fn lookup_answers_every_reference_of_the_list_and_nothing_else() {
        for model in MODELS {
            let listed: Vec<Fmi3Variable> = variables(model).collect();
            for v in &listed {
                assert_eq!(lookup(model, v.value_reference).as_ref(), Some(v));
            }
            let refs: HashSet<u32> = listed.iter().map(|v| v.value_reference).collect();
            for vr in (0..model.variables.len() as u32 + 10).chain([
                TIME_VALUE_REFERENCE - 1,
                TIME_VALUE_REFERENCE + 1,
                u32::MAX,
            ]) {
                assert_eq!(
                    lookup(model, vr).is_some(),
                    refs.contains(&vr),
                    "{} {vr}",
                    model.identifier
                );
            }
        }
        // The half-car: time, and its rows with 2 * 5 array elements folded away.
        let half_car = &crate::HALF_CAR;
        assert_eq!(variables(half_car).count(), 1 + half_car.variables.len() - 10);
        let frequency = lookup(half_car, half_car.vr(Var::ModesFrequency1).unwrap());
        assert_eq!(frequency.map(|v| (v.rows(), v.dimension)), Some((51..57, Some(6))));
        assert_eq!(
            lookup(half_car, half_car.vr(Var::Mount).unwrap()).map(|v| v.fmi3_type.accessor()),
            Some("Int64")
        );
        assert_eq!(
            lookup(half_car, half_car.vr(Var::MreNPad).unwrap()).map(|v| v.fmi3_type.accessor()),
            Some("Int32")
        );
    }

    #[test]
    fn dependencies_are_fmi3_references_of_knowns_ascending() {
        for model in MODELS {
            let knowns: HashSet<u32> = variables(model)
                .filter(|v| {
                    v.is_time()
                        || v.row(model).is_some_and(|r| {
                            r.causality == Causality::Input || model.is_state(r.var) || r.is_parameter()
                        })
                })
                .map(|v| v.value_reference)
                .collect();
            for row in model
                .variables
                .iter()
                .filter(|r| r.causality == Causality::Output || r.derivative.is_some())
            {
                let deps = dependencies(model, row);
                assert!(deps.windows(2).all(|w| w[0] < w[1]), "{}: {deps:?}", row.name);
                assert!(deps.iter().all(|d| knowns.contains(d)), "{}: {deps:?}", row.name);
                // The FMI 2.0 knowns (states and inputs) are all there, under the same references.
                for k in model.knowns(row) {
                    assert!(
                        model.vr(k.var).is_some_and(|vr| deps.contains(&vr)),
                        "{} lost {}",
                        row.name,
                        k.name
                    );
                }
                // Fixed parameters are frozen after initialisation: never listed.
                assert!(deps
                    .iter()
                    .filter_map(|&d| lookup(model, d))
                    .filter_map(|v| v.row(model))
                    .all(|r| r.variability != Variability::Fixed));
            }
            for v in initial_unknowns(model) {
                let row = v.row(model).expect("a table variable");
                let deps = initial_dependencies(model, row);
                assert!(deps.windows(2).all(|w| w[0] < w[1]) && !deps.contains(&TIME_VALUE_REFERENCE));
            }
        }
    }

    #[test]
    fn time_and_tunable_parameters_where_the_model_says() {
        let half_car = &crate::HALF_CAR;
        let deps = |name: &str| {
            half_car
                .find(name)
                .map(|r| dependencies(half_car, r))
                .unwrap_or_default()
        };
        let vr = |var: Var| half_car.vr(var).unwrap_or(u32::MAX);
        // The internal road: the road heights and the wheels' accelerations are functions of time.
        for name in ["road.front.height", "road.rear.height", "wheel.front.a", "wheel.rear.a"] {
            assert!(deps(name).contains(&TIME_VALUE_REFERENCE), "{name}");
        }
        assert!(
            !deps("battery.a").contains(&TIME_VALUE_REFERENCE) && !deps("battery.z").contains(&TIME_VALUE_REFERENCE)
        );
        assert!(
            deps("mount.front.force").contains(&vr(Var::Current))
                && !deps("mount.front.force").contains(&vr(Var::ControlK))
        );
        // Bolted, the battery's position follows the chassis's.
        assert_eq!(
            deps("battery.z"),
            vec![vr(Var::BatteryZ), vr(Var::ChassisZ), vr(Var::ChassisTheta)]
        );
        let pack = &crate::PACK;
        assert!(
            pack.variables.iter().all(|r| !depends_on_time(pack, r)),
            "MRBDPack has no road"
        );
        let body = &crate::BODY;
        let chassis_a = body
            .find("chassis.a")
            .map(|r| dependencies(body, r))
            .unwrap_or_default();
        assert!(
            chassis_a
                .iter()
                .all(|&d| body.variable(d).is_some_and(|r| r.variability != Variability::Tunable)),
            "HalfCarBody has no tunable parameters"
        );
        // Every listed quantity is an unknown of some FMU and every parameter a tunable one.
        for (var, params) in TUNABLE_DEPENDENCIES {
            assert!(
                MODELS.iter().any(|m| m
                    .variables
                    .iter()
                    .any(|r| r.var == *var && (r.causality == Causality::Output || r.derivative.is_some()))),
                "{var:?}"
            );
            for p in *params {
                assert!(
                    half_car
                        .vr(*p)
                        .and_then(|i| half_car.variable(i))
                        .is_some_and(|r| r.is_parameter() && r.variability == Variability::Tunable),
                    "{p:?}"
                );
            }
        }
    }

    #[test]
    fn model_structure_lists_have_the_fmi2_members() {
        for model in MODELS {
            let outputs: Vec<u32> = outputs(model).map(|v| v.value_reference).collect();
            let fmi2_outputs: Vec<u32> = crate::listing::listing_order(model)
                .into_iter()
                .filter(|&row| model.variables[row].causality == Causality::Output)
                .map(|row| row as u32)
                .collect();
            assert_eq!(outputs, fmi2_outputs, "no output is an array");
            let derivatives: Vec<u32> = state_derivatives(model).map(|v| v.value_reference).collect();
            let fmi2_derivatives: Vec<u32> = model.states().filter_map(|(_, d)| model.vr(d.var)).collect();
            assert_eq!(derivatives, fmi2_derivatives);
            let initial: HashSet<u32> = initial_unknowns(model).map(|v| v.value_reference).collect();
            let fmi2_initial: HashSet<u32> = model
                .variables
                .iter()
                .enumerate()
                .filter(|(_, r)| model.is_initial_unknown(r))
                .filter_map(|(i, _)| value_reference_of_row(model, i))
                .collect();
            assert_eq!(initial, fmi2_initial);
        }
        assert_eq!(
            initial_unknowns(&crate::HALF_CAR)
                .filter(|v| v.dimension.is_some())
                .count(),
            2
        );
    }
}
