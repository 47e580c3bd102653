//! The dependencies the XML declares (modelDescription/src/variables.rs,
//! `depends_on`) are exactly what the equations show: at random states and
//! inputs, in every mode of every FMU and both interfaces, each computed
//! value's exact derivative with respect to each known (continuous state or
//! input) is taken, and the set of knowns with a non-zero derivative, joined
//! over all cases, must equal the declared set. A missing declaration would
//! let an importer miss an algebraic loop; a spurious one costs it speed.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[allow(dead_code)]
mod common;

use common::Lcg;
use model_description::{Causality, ModelInterface, ModelKind, Var, VarType, MODELS};
use std::collections::{BTreeMap, BTreeSet};
use MRBDHalfCar::binding;
use MRBDHalfCar::model::control::{ControlMode, ControllerGains};
use MRBDHalfCar::model::half_car::{Mount, N_STATES, RHO_HAT};
use MRBDHalfCar::model::inputs::{Input, N_INPUTS};
use MRBDHalfCar::model::{ModelParameters, Simulation, Stepping};

/// Every mode this FMU has: mounts, control modes and road sources.
fn cases(model: &ModelInterface) -> Vec<ModelParameters> {
    let has = |var| model.variables.iter().any(|v| v.var == var);
    let mounts: &[Mount] = if has(Var::Mount) {
        &[Mount::Mre, Mount::Bolted]
    } else {
        &[Mount::Mre]
    };
    let roads: &[bool] = if has(Var::RoadSource) { &[false, true] } else { &[false] };
    let controls: &[ControlMode] = if has(Var::ControlMode) {
        &[ControlMode::Passive, ControlMode::SemiActive, ControlMode::External]
    } else {
        &[ControlMode::Passive]
    };
    let mut all = vec![];
    for &mount in mounts {
        for &external_road in roads {
            for &control in controls {
                // A wide smoothing keeps the on-off switch in its linear range, so
                // that its dependencies do not vanish in a saturated tanh.
                let gains = ControllerGains {
                    epsilon_h: 1e12,
                    ..ModelParameters::default().gains
                };
                let subsystem = binding::subsystem(model);
                all.push(ModelParameters {
                    mount,
                    external_road,
                    control,
                    gains,
                    subsystem,
                    layout: binding::layout(model),
                    ..binding::parameters_from_table(model).unwrap()
                });
            }
        }
    }
    all
}

/// A simulation at a random state with random inputs set a millisecond ago
/// (so that Co-Simulation extrapolates the positions with their velocities).
fn random_simulation(p: &ModelParameters, stepping: Stepping, rng: &mut Lcg) -> Simulation {
    let mut sim = Simulation::with_stepping(p, 0.0, stepping).unwrap();
    for input in Input::ALL {
        // Commands inside (0, 2) A, where the clamp passes them on.
        let command = matches!(
            input,
            Input::CommandFront
                | Input::CommandRear
                | Input::CommandFrontLeft
                | Input::CommandFrontRight
                | Input::CommandRearLeft
                | Input::CommandRearRight
        );
        let value = if command {
            0.5 + rng.uniform()
        } else {
            1e-3 * rng.normal()
        };
        sim.set_input(input, value);
    }
    match stepping {
        Stepping::CoSimulation => sim.advance(1e-3).unwrap(),
        Stepping::ModelExchange => sim.set_time(1e-3),
    }
    let y = sim.state_mut();
    for (i, v) in y.iter_mut().enumerate() {
        *v = 1e-3 * rng.normal();
        if i >= RHO_HAT {
            // Estimates and coil currents well inside their ranges (above the rho_hat floor).
            *v = 0.01 + rng.uniform();
        }
    }
    sim
}

/// The knowns of `model` with the direction that moves each.
fn knowns(model: &ModelInterface) -> Vec<(Var, [f64; N_STATES], [f64; N_INPUTS])> {
    let mut all = vec![];
    for v in model.variables {
        let (mut s, mut i) = ([0.0; N_STATES], [0.0; N_INPUTS]);
        if v.causality == Causality::Input {
            i[binding::input(v.var).unwrap().index()] = 1.0;
        } else if model.is_state(v.var) {
            s[binding::state_index(v.var).unwrap()] = 1.0;
        } else {
            continue;
        }
        all.push((v.var, s, i));
    }
    all
}

fn observed(model: &'static ModelInterface) -> BTreeMap<&'static str, BTreeSet<String>> {
    let mut seen: BTreeMap<&str, BTreeSet<String>> = BTreeMap::new();
    let computed: Vec<_> = model
        .variables
        .iter()
        .filter(|v| matches!(v.causality, Causality::Output | Causality::Local) && v.var_type == VarType::Real)
        .collect();
    let mut rng = Lcg::new(7);
    for p in cases(model) {
        for stepping in [Stepping::CoSimulation, Stepping::ModelExchange] {
            for _ in 0..3 {
                let sim = random_simulation(&p, stepping, &mut rng);
                for (known, s, i) in knowns(model) {
                    let d = sim.directional(&s, &i);
                    for v in &computed {
                        let entry = seen.entry(v.name).or_default();
                        if binding::output(&d, v.var).unwrap() != 0.0 {
                            entry.insert(format!("{known:?}"));
                        }
                    }
                }
            }
        }
    }
    seen
}

#[test]
fn declared_dependencies_are_exactly_those_of_the_equations() {
    let mut wrong = vec![];
    for model in MODELS {
        let seen = observed(model);
        for v in model
            .variables
            .iter()
            .filter(|v| matches!(v.causality, Causality::Output | Causality::Local) && v.var_type == VarType::Real)
        {
            let declared: BTreeSet<String> = model.knowns(v).map(|k| format!("{:?}", k.var)).collect();
            let found = &seen[v.name];
            let missing: Vec<_> = found.difference(&declared).collect();
            let spurious: Vec<_> = declared.difference(found).collect();
            if !missing.is_empty() || !spurious.is_empty() {
                wrong.push(format!(
                    "{} {}: undeclared {missing:?}, never observed {spurious:?}",
                    model.identifier, v.name
                ));
            }
        }
        // Every FMU: nothing is left unchecked.
        assert!(matches!(
            model.kind,
            ModelKind::HalfCar
                | ModelKind::Pack
                | ModelKind::Body
                | ModelKind::FullCar
                | ModelKind::Pack4
                | ModelKind::FullBody
        ));
    }
    assert!(wrong.is_empty(), "\n{}", wrong.join("\n"));
}
