//! MRBDPack and HalfCarBody at the model level: the pack's exact
//! sensitivities against central differences, and the two coupled with
//! exchanged derivatives against the whole half-car.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use MRBDHalfCar::model::control::ControlMode;
use MRBDHalfCar::model::half_car::Subsystem;
use MRBDHalfCar::model::inputs::Input;
use MRBDHalfCar::model::{ModelParameters, Outputs, Simulation};

const CHASSIS: [Input; 4] = [
    Input::ChassisZ,
    Input::ChassisTheta,
    Input::ChassisV,
    Input::ChassisOmega,
];

fn flat(o: &Outputs) -> Vec<f64> {
    let mut v = vec![o.battery[2], o.mount_power];
    v.extend(
        o.mount_deflection
            .iter()
            .chain(&o.mount_deflection_rate)
            .chain(&o.mount_force)
            .chain(&o.pack),
    );
    v.extend(&o.current_command);
    v
}

#[test]
fn the_packs_exact_sensitivities_match_central_differences() {
    for control in [ControlMode::Passive, ControlMode::SemiActive] {
        let p = ModelParameters {
            subsystem: Subsystem::Pack,
            control,
            ..Default::default()
        };
        let mut sim = Simulation::new(&p, 0.0).unwrap();
        // Drive the pack with a chassis motion that deflects the mounts by millimetres.
        for k in 0..200 {
            let t = f64::from(k) * 1e-3;
            let w = 2.0 * std::f64::consts::PI * 3.0;
            sim.set_input(Input::ChassisZ, 0.01 * (w * t).sin());
            sim.set_input(Input::ChassisV, 0.01 * w * (w * t).cos());
            sim.set_input(Input::ChassisTheta, 0.004 * (w * t).cos());
            sim.set_input(Input::ChassisOmega, -0.004 * w * (w * t).sin());
            sim.advance(t + 1e-3).unwrap();
        }
        for input in CHASSIS {
            let exact = flat(&sim.input_sensitivities(input));
            let numeric = flat(&sim.sensitivities_by_difference(input, 1e-7));
            let scale = exact.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            assert!(scale > 0.0);
            for (a, b) in exact.iter().zip(&numeric) {
                // Measured: at most 1.1e-9 of the scale (central differences of 1e-7).
                assert!(
                    (a - b).abs() <= 1.1e-8 * scale,
                    "{control:?} {input:?}: exact {a}, numeric {b}"
                );
            }
        }
    }
}

/// Max |Δ battery.a| / peak of HalfCarBody + MRBDPack (Jacobi, output
/// derivatives passed on as input derivatives) against the whole half-car.
fn coupling_error(h: f64, stop: f64) -> f64 {
    let whole = ModelParameters::default();
    let mut mono = Simulation::new(&whole, 0.0).unwrap();
    let mut body = Simulation::new(
        &ModelParameters {
            subsystem: Subsystem::Body,
            ..whole.clone()
        },
        0.0,
    )
    .unwrap();
    let mut pack = Simulation::new(
        &ModelParameters {
            subsystem: Subsystem::Pack,
            ..whole
        },
        0.0,
    )
    .unwrap();
    let (mut worst, mut peak) = (0.0f64, 0.0f64);
    for k in 0..(stop / h).round() as u32 {
        let t = f64::from(k) * h;
        // Read both sides first: setting an input clears its derivative.
        let (b, db, pk, dp) = (
            body.outputs(),
            body.output_derivatives(),
            pack.outputs(),
            pack.output_derivatives(),
        );
        let chassis = [b.chassis[0], b.chassis[3], b.chassis[1], b.chassis[4]];
        let rates = [db.chassis[0], db.chassis[3], db.chassis[1], db.chassis[4]];
        for ((input, x), dx) in CHASSIS.into_iter().zip(chassis).zip(rates) {
            pack.set_input(input, x);
            pack.set_input_derivative(input, dx);
        }
        for ((input, x), dx) in [Input::PackForce, Input::PackMoment]
            .into_iter()
            .zip(pk.pack)
            .zip(dp.pack)
        {
            body.set_input(input, x);
            body.set_input_derivative(input, dx);
        }
        for sim in [&mut mono, &mut body, &mut pack] {
            sim.advance(t + h).unwrap();
        }
        let (a, a_ref) = (pack.outputs().battery[2], mono.outputs().battery[2]);
        worst = worst.max((a - a_ref).abs());
        peak = peak.max(a_ref.abs());
    }
    worst / peak
}

#[test]
fn body_and_pack_coupled_with_derivatives_converge_at_second_order_to_the_half_car() {
    let (coarse, fine) = (coupling_error(2e-3, 2.0), coupling_error(1e-3, 2.0));
    let order = (coarse / fine).log2();
    eprintln!("coupling error {coarse:.3e} at 2 ms, {fine:.3e} at 1 ms: order {order:.2}");
    // Measured: 4.1e-4 at 1 ms (1.6e-3 at 2 ms), order 1.97.
    assert!(fine < 1e-3, "error at 1 ms: {fine:.2e} of peak");
    assert!(
        order > 1.8,
        "observed order {order:.2} ({coarse:.2e} at 2 ms, {fine:.2e} at 1 ms)"
    );
}
