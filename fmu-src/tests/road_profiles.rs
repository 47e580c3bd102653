//! The road profiles inside the simulation: every kink is a segment
//! boundary in Co-Simulation and a time event in Model Exchange, the tyres
//! see what the profile says (the rear the front's road L/v later), and an
//! ISO 8608 road is one fixed function of its seed.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use MRBDHalfCar::model::parameters::RoadProfile;
use MRBDHalfCar::model::road::bump::BumpShape;
use MRBDHalfCar::model::{ModelParameters, Simulation, Stepping};

fn bump(shape: BumpShape) -> ModelParameters {
    ModelParameters {
        road_profile: RoadProfile::Bump,
        bump_shape: shape,
        speed: 20.0 / 3.6,
        ..Default::default()
    }
}

fn iso(seed: i32) -> ModelParameters {
    ModelParameters {
        road_profile: RoadProfile::Iso8608,
        iso_seed: seed,
        speed: 60.0 / 3.6,
        ..Default::default()
    }
}

/// Runs `p` in Co-Simulation to `stop` at 1 ms, returning the road heights
/// and rates of both tyres at every step and the integrator's statistics.
fn run(p: &ModelParameters, stop: f64) -> (Vec<[f64; 4]>, MRBDHalfCar::model::integrator::Statistics) {
    let mut sim = Simulation::new(p, 0.0).unwrap();
    let n = (stop / 1e-3).round() as usize;
    let mut rows = vec![];
    for k in 1..=n {
        sim.advance(k as f64 * 1e-3).unwrap();
        let o = sim.outputs();
        rows.push([o.road[0], o.road[1], o.road_rate[0], o.road_rate[1]]);
    }
    (rows, sim.statistics())
}

#[test]
fn the_bump_ends_are_time_events_in_time_order() {
    let p = bump(BumpShape::HalfSine);
    let mut sim = Simulation::with_stepping(&p, 0.5, Stepping::ModelExchange).unwrap();
    let v = p.speed;
    let l = p.vehicle.wheelbase();
    let expected = [5.0 / v, 5.5 / v, (5.0 + l) / v, (5.5 + l) / v].map(|t| 0.5 + t);
    for te in expected {
        assert_eq!(sim.next_event_time(), Some(te));
        sim.set_time(te - 1e-6);
        assert!(sim.update_discrete_states().is_empty(), "handled before it is due");
        sim.set_time(te);
        assert_eq!(sim.update_discrete_states().len(), 1);
    }
    assert_eq!(sim.next_event_time(), None);
}

/// Battery acceleration every 1 ms over `stop` at `tolerance`.
fn battery_acceleration(p: &ModelParameters, tolerance: f64, stop: f64) -> Vec<f64> {
    let mut sim = Simulation::new(&ModelParameters { tolerance, ..p.clone() }, 0.0).unwrap();
    (1..=(stop / 1e-3).round() as usize)
        .map(|k| {
            sim.advance(k as f64 * 1e-3).unwrap();
            sim.outputs().battery[2]
        })
        .collect()
}

#[test]
fn the_integrator_stops_at_every_kink_so_it_never_steps_across_one() {
    // Stepping across a bump's end with the piece of the step's start would
    // apply the flat road (or the bump) for part of a step: an error of the
    // step's size, not the tolerance's: from the quiet approach the
    // integrator's step outgrows the 90 ms bump, and without the stops it
    // steps over the whole bump (peak 0: the car never sees it). With them
    // the default tolerance is within 1.2e-8 (half-sine) and 9.4e-9 (cosine)
    // of a run at 1e-12 (measured); 10x that.
    for shape in [BumpShape::HalfSine, BumpShape::Cosine] {
        let p = bump(shape);
        let (default, tight) = (
            battery_acceleration(&p, 1e-8, 3.0),
            battery_acceleration(&p, 1e-12, 3.0),
        );
        let peak = tight.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        let worst = default
            .iter()
            .zip(&tight)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
            / peak;
        assert!(
            peak > 1.0 && worst < 1.2e-7,
            "{shape:?}: {worst:.2e} of the peak {peak} m/s2"
        );
    }
}

#[test]
fn the_tyres_see_the_bump_as_set_and_the_rear_sees_it_l_over_v_later() {
    let p = ModelParameters {
        speed: 2.25 / 0.45,
        ..bump(BumpShape::HalfSine)
    };
    let (rows, _) = run(&p, 3.0);
    let delay = 450; // steps of 1 ms: L/v = 0.45 s
    let peak = rows.iter().map(|r| r[0]).fold(f64::MIN, f64::max);
    // On a 1 ms grid (5 mm) the crest is sampled 1 mm from its top at worst.
    assert!((peak - p.bump_height).abs() < 1e-5 * p.bump_height, "{peak}");
    let on: Vec<usize> = (0..rows.len()).filter(|&k| rows[k][0] != 0.0).collect();
    let length = (on.len() + 1) as f64 * 1e-3 * p.speed;
    assert!((length - p.bump_length).abs() <= 1e-3 * p.speed + 1e-12, "{length} m");
    for k in delay..rows.len() {
        let (front, rear) = (rows[k - delay], rows[k]);
        assert!(
            (front[0] - rear[1]).abs() < 1e-12 && (front[2] - rear[3]).abs() < 1e-12,
            "{k}: {front:?} {rear:?}"
        );
    }
}

#[test]
fn an_iso_road_is_a_function_of_its_seed_and_the_rear_follows_the_front() {
    // 60 km/h, L/v = 0.135 s = 135 steps of 1 ms.
    let (a, _) = run(&iso(5), 1.0);
    let (b, _) = run(&iso(5), 1.0);
    let (c, _) = run(&iso(6), 1.0);
    assert!(a
        .iter()
        .zip(&b)
        .all(|(x, y)| x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits())));
    assert!(a.iter().zip(&c).any(|(x, y)| (x[0] - y[0]).abs() > 1e-4));
    for k in 135..a.len() {
        assert!(
            (a[k - 135][0] - a[k][1]).abs() < 1e-12 && (a[k - 135][2] - a[k][3]).abs() < 1e-12,
            "{k}"
        );
    }
    assert!(
        a[..134].iter().all(|r| r[1] == 0.0 && r[3] == 0.0),
        "the rear tyre is on the flat approach before L/v"
    );
    assert!(
        a[0][0].abs() < 1e-3 && a[0][0] != 0.0,
        "the road starts at 0, continuously"
    );
}
