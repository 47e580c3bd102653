//! The exact Jacobian (dual numbers, fmi2GetDirectionalDerivative) against
//! central differences of the outputs, with respect to every continuous
//! state and every input of each FMU, in every mode, at states a simulation
//! actually reaches.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use model_description::{Causality, ModelInterface, Var, VarType, MODELS};
use MRBDHalfCar::binding;
use MRBDHalfCar::model::control::ControlMode;
use MRBDHalfCar::model::half_car::{Mount, N_STATES};
use MRBDHalfCar::model::inputs::{Input, N_INPUTS};
use MRBDHalfCar::model::{ModelParameters, Outputs, Simulation, Stepping};

fn cases(model: &ModelInterface) -> Vec<ModelParameters> {
    let has = |var| model.variables.iter().any(|v| v.var == var);
    let mut all = vec![];
    for mount in [Mount::Mre, Mount::Bolted] {
        for control in [ControlMode::Passive, ControlMode::SemiActive, ControlMode::External] {
            if (mount == Mount::Bolted && !has(Var::Mount))
                || (control != ControlMode::Passive && !has(Var::ControlMode))
            {
                continue;
            }
            let external_road = has(Var::RoadSource) && control == ControlMode::External;
            all.push(ModelParameters {
                mount,
                control,
                external_road,
                subsystem: binding::subsystem(model),
                layout: binding::layout(model),
                ..binding::parameters_from_table(model).unwrap()
            });
        }
    }
    all
}

/// A simulation 0.6 s into the 20 km/h scenario, the inputs following a
/// road-like motion, the last set a millisecond before the present time.
fn reached(p: &ModelParameters, stepping: Stepping) -> Simulation {
    let mut sim = Simulation::new(p, 0.0).unwrap();
    let w = 2.0 * std::f64::consts::PI * 2.8;
    for k in 0..600 {
        let t = f64::from(k) * 1e-3;
        let (s, c) = (w * t).sin_cos();
        for (input, value) in [
            (Input::ChassisZ, 0.01 * s),
            (Input::ChassisV, 0.01 * w * c),
            (Input::ChassisTheta, 0.004 * c),
            (Input::ChassisOmega, -0.004 * w * s),
            (Input::RoadFrontZ, 0.035 * s),
            (Input::RoadFrontV, 0.035 * w * c),
            (Input::RoadRearZ, 0.035 * c),
            (Input::RoadRearV, -0.035 * w * s),
            (Input::PackForce, 300.0 * s),
            (Input::PackMoment, -200.0 * c),
            (Input::CommandFront, 1.0 + 0.5 * s),
            (Input::CommandRear, 1.0 - 0.5 * c),
            (Input::RoadFrontLeftZ, 0.035 * s),
            (Input::RoadFrontLeftV, 0.035 * w * c),
            (Input::RoadFrontRightZ, 0.02 * c),
            (Input::RoadFrontRightV, -0.02 * w * s),
            (Input::RoadRearLeftZ, 0.035 * c),
            (Input::RoadRearLeftV, -0.035 * w * s),
            (Input::RoadRearRightZ, -0.02 * s),
            (Input::RoadRearRightV, -0.02 * w * c),
            (Input::CommandFrontLeft, 1.0 + 0.5 * s),
            (Input::CommandFrontRight, 1.0 + 0.4 * c),
            (Input::CommandRearLeft, 1.0 - 0.5 * c),
            (Input::CommandRearRight, 1.0 - 0.3 * s),
            (Input::AttachmentFrontLeftZ, 0.01 * s),
            (Input::AttachmentFrontLeftV, 0.01 * w * c),
            (Input::AttachmentFrontRightZ, 0.008 * c),
            (Input::AttachmentFrontRightV, -0.008 * w * s),
            (Input::AttachmentRearLeftZ, -0.01 * s),
            (Input::AttachmentRearLeftV, -0.01 * w * c),
            (Input::AttachmentRearRightZ, 0.006 * c),
            (Input::AttachmentRearRightV, -0.006 * w * s),
            (Input::LoadFrontLeft, 150.0 * s),
            (Input::LoadFrontRight, -120.0 * c),
            (Input::LoadRearLeft, 100.0 * c),
            (Input::LoadRearRight, -90.0 * s),
        ] {
            sim.set_input(input, value);
        }
        sim.advance(t + 1e-3).unwrap();
    }
    if stepping == Stepping::CoSimulation {
        return sim;
    }
    let mut me = Simulation::with_stepping(p, 0.0, Stepping::ModelExchange).unwrap();
    *me.state_mut() = *sim.state();
    for input in Input::ALL {
        me.set_input(input, sim.inputs().value(input));
    }
    me.set_time(sim.time());
    me
}

fn flat(o: &Outputs, model: &ModelInterface) -> Vec<f64> {
    model
        .variables
        .iter()
        .filter(|v| matches!(v.causality, Causality::Output | Causality::Local) && v.var_type == VarType::Real)
        .map(|v| binding::output(o, v.var).unwrap())
        .collect()
}

#[test]
fn the_exact_jacobian_matches_central_differences() {
    let mut worst = 0.0f64;
    for model in MODELS {
        for p in cases(model) {
            for stepping in [Stepping::CoSimulation, Stepping::ModelExchange] {
                let sim = reached(&p, stepping);
                let mut columns = vec![];
                for (state, _) in model.states() {
                    let i = binding::state_index(state.var).unwrap();
                    let mut direction = [0.0; N_STATES];
                    direction[i] = 1.0;
                    let exact = flat(&sim.directional(&direction, &[0.0; N_INPUTS]), model);
                    let h = 1e-7 * sim.state()[i].abs().max(1e-3);
                    let moved = |delta: f64| {
                        let mut s = sim.clone();
                        s.state_mut()[i] += delta;
                        flat(&s.outputs(), model)
                    };
                    let (up, down) = (moved(h), moved(-h));
                    let numeric: Vec<f64> = up.iter().zip(&down).map(|(a, b)| (a - b) / (2.0 * h)).collect();
                    columns.push((state.name, exact, numeric));
                }
                for v in model.variables.iter().filter(|v| v.causality == Causality::Input) {
                    let input = binding::input(v.var).unwrap();
                    let exact = flat(&sim.input_sensitivities(input), model);
                    let h = 1e-7 * sim.inputs().value(input).abs().max(1e-3);
                    let numeric = flat(&sim.sensitivities_by_difference(input, h), model);
                    columns.push((v.name, exact, numeric));
                }
                // Compare row by row, on the scale of the row's largest entry.
                let rows = columns[0].1.len();
                for r in 0..rows {
                    let scale = columns.iter().map(|c| c.1[r].abs()).fold(0.0, f64::max);
                    for (name, exact, numeric) in &columns {
                        let e = (exact[r] - numeric[r]).abs() / scale.max(1e-300);
                        if scale > 0.0 {
                            worst = worst.max(e);
                        }
                        // Measured: worst 7.6e-8 of the row's scale (difference rounding at 1e-7 steps); 10x that.
                        assert!(
                            e < 8e-7,
                            "{} {:?} {:?} {:?}: d(row {r})/d({name}) exact {} numeric {}",
                            model.identifier,
                            stepping,
                            p.mount,
                            p.control,
                            exact[r],
                            numeric[r]
                        );
                    }
                }
            }
        }
    }
    println!("worst relative difference {worst:e}");
}
