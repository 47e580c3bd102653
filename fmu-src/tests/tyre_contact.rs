//! The unilateral tyre in Co-Simulation: it never pulls, it gives the linear tyre's results
//! bit for bit while no wheel leaves the road, and the integrator steps to each contact
//! change instead of across it.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use MRBDHalfCar::model::half_car::Subsystem;
use MRBDHalfCar::model::parameters::RoadProfile;
use MRBDHalfCar::model::tyre::TyreContact;
use MRBDHalfCar::model::{ModelParameters, Simulation};

/// A 0.2 m half-sine bump, 0.5 m long, at 80 km/h: both wheels hop, briefly.
fn hop(contact: TyreContact) -> ModelParameters {
    ModelParameters {
        road_profile: RoadProfile::Bump,
        bump_height: 0.2,
        bump_length: 0.5,
        bump_position: 2.0,
        speed: 80.0 / 3.6,
        tyre_contact: contact,
        ..Default::default()
    }
}

/// The contact indicators and the dynamic tyre forces every 1 ms up to `stop`.
fn run(p: &ModelParameters, stop: f64) -> Vec<([f64; 2], [f64; 2], [f64; 6])> {
    let mut sim = Simulation::new(p, 0.0).unwrap();
    let n = (stop / 1e-3).round() as usize;
    (1..=n)
        .map(|k| {
            sim.advance(k as f64 * 1e-3).unwrap();
            let r = sim.response().unwrap();
            (
                [sim.contact_indicators()[0], sim.contact_indicators()[1]],
                r.elements.tyre_force,
                sim.outputs().battery,
            )
        })
        .collect()
}

/// Sign changes of a sequence of indicators, per tyre (lift-offs, touch-downs).
fn crossings(rows: &[([f64; 2], [f64; 2], [f64; 6])]) -> [(usize, usize); 2] {
    std::array::from_fn(|i| {
        let mut off = 0;
        let mut on = 0;
        for w in rows.windows(2) {
            let (a, b) = (w[0].0[i] > 0.0, w[1].0[i] > 0.0);
            if a && !b {
                off += 1;
            }
            if !a && b {
                on += 1;
            }
        }
        (off, on)
    })
}

#[test]
fn the_unilateral_tyre_never_pulls_and_both_wheels_hop_over_the_bump() {
    let p = hop(TyreContact::Unilateral);
    let s = p.static_tyre_loads();
    let rows = run(&p, 1.0);
    for (_, force, _) in &rows {
        for i in 0..2 {
            assert!(s[i] + force[i] >= 0.0, "{force:?}");
        }
    }
    let c = crossings(&rows);
    eprintln!("lift-offs and touch-downs (front, rear): {c:?}");
    for (off, on) in c {
        assert!(off >= 1 && off == on, "{c:?}");
    }
    // The linear tyre pulls the wheels down where the unilateral one lets them fly.
    let linear = run(&hop(TyreContact::Linear), 1.0);
    assert!(linear
        .iter()
        .any(|(g, f, _)| (0..2).any(|i| g[i] < 0.0 && s[i] + f[i] < 0.0)));
}

#[test]
fn without_lift_off_unilateral_is_linear_bit_for_bit() {
    // The paper's road at the defaults: the tyres stay on it.
    let mut p = ModelParameters::default();
    let linear = run(&p, 2.0);
    p.tyre_contact = TyreContact::Unilateral;
    let unilateral = run(&p, 2.0);
    assert!(linear.iter().all(|(g, _, _)| g[0] > 0.0 && g[1] > 0.0));
    assert_eq!(linear, unilateral);
    // Over the bump, the same up to the first lift-off.
    let linear = run(&hop(TyreContact::Linear), 1.0);
    let unilateral = run(&hop(TyreContact::Unilateral), 1.0);
    let first = linear.iter().position(|(g, _, _)| g[0] <= 0.0 || g[1] <= 0.0).unwrap();
    assert!(first > 10);
    assert_eq!(linear[..first - 1], unilateral[..first - 1]);
}

#[test]
fn the_steps_to_the_contact_changes_do_not_depend_on_the_communication_points() {
    // The integrator's steps follow its error control and the contact changes, not the
    // communication points: one call to the end gives what 600 calls of 1 ms give, bit for bit.
    let p = ModelParameters {
        tolerance: 1e-10,
        ..hop(TyreContact::Unilateral)
    };
    let fine = run(&p, 0.6).last().unwrap().2;
    let mut sim = Simulation::new(&p, 0.0).unwrap();
    sim.advance(0.6).unwrap();
    assert_eq!(sim.outputs().battery, fine);
}

#[test]
fn half_car_body_has_the_same_unilateral_tyres() {
    // HalfCarBody with the pack's load at zero: its wheels hop over the bump too.
    let p = ModelParameters {
        subsystem: Subsystem::Body,
        ..hop(TyreContact::Unilateral)
    };
    let s = p.static_tyre_loads();
    let rows = run(&p, 1.0);
    assert!(rows.iter().all(|(_, f, _)| (0..2).all(|i| s[i] + f[i] >= 0.0)));
    for (off, on) in crossings(&rows) {
        assert!(off >= 1 && off == on);
    }
}
