//! What each road costs, through the rlib: for the sine, ISO 8608 classes A,
//! C, E and the bump at 20 and 60 km/h (MRE 2 A, the FMU's defaults), 20 s
//! simulated in one `Simulation::advance`:
//! - CPU per 20 s (thread CPU time, best of ROUNDS, the configurations
//!   alternating round by round so that a burst of load hits all alike);
//! - right-hand sides and accepted steps per simulated second (the
//!   integrator's statistics) and CPU ns per right-hand side;
//! - ns per evaluation of the road alone (`Road::both`, both tyres, at the
//!   same number of instants spread over the 20 s): the road's share of the run;
//! - the cost of `Simulation::new` (instantiation's model part) per road, and
//!   of the first evaluation of a fresh road (for the ISO road: its table's
//!   first chunk); the ISO table's knot spacing and cache size.
//!
//! Target: ISO class C at most TARGET_VS_SINE x the sine's CPU at the same
//! speed. Printed and written to target/bench/road.json for the table.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use mrbd_bench::configurations::SIMULATED;
use mrbd_bench::cpu_clock::thread_cpu;
use mrbd_bench::results::{self, number, object, quoted};
use std::hint::black_box;
use MRBDHalfCar::model::parameters::RoadProfile;
use MRBDHalfCar::model::road::Profile;
use MRBDHalfCar::model::{ModelParameters, Simulation};

const ROUNDS: usize = 7;
const TARGET_VS_SINE: f64 = 2.0;
const SPEEDS_KMH: [f64; 2] = [20.0, 60.0];

/// (label, profile, ISO class)
const ROADS: [(&str, RoadProfile, i32); 5] = [
    ("sine", RoadProfile::Sine, 0),
    ("ISO A", RoadProfile::Iso8608, 1),
    ("ISO C", RoadProfile::Iso8608, 3),
    ("ISO E", RoadProfile::Iso8608, 5),
    ("bump", RoadProfile::Bump, 0),
];

fn parameters(defaults: &ModelParameters, profile: RoadProfile, class: i32, kmh: f64) -> ModelParameters {
    let mut p = ModelParameters {
        road_profile: profile,
        speed: kmh / 3.6,
        ..defaults.clone()
    };
    if class > 0 {
        p.iso_class = class;
    }
    p
}

#[derive(Default, Clone, Copy)]
struct Best {
    run_s: f64,
    road_ns: f64,
    new_us: f64,
    first_us: f64,
}

fn main() {
    let defaults = MRBDHalfCar::binding::parameters_from_table(&model_description::HALF_CAR).unwrap();
    let cases: Vec<(String, ModelParameters, f64)> = SPEEDS_KMH
        .iter()
        .flat_map(|&kmh| {
            ROADS
                .iter()
                .map(move |&(label, profile, class)| (label.to_string(), profile, class, kmh))
        })
        .map(|(label, profile, class, kmh)| (label, parameters(&defaults, profile, class, kmh), kmh))
        .collect();
    let mut best = vec![
        Best {
            run_s: f64::INFINITY,
            road_ns: f64::INFINITY,
            new_us: f64::INFINITY,
            first_us: f64::INFINITY,
        };
        cases.len()
    ];
    let mut counts = vec![(0u64, 0u64); cases.len()];
    for _ in 0..ROUNDS {
        for (i, (_, p, _)) in cases.iter().enumerate() {
            let t0 = thread_cpu();
            let mut sim = black_box(Simulation::new(p, 0.0).unwrap());
            let t1 = thread_cpu();
            sim.advance(SIMULATED).unwrap();
            let t2 = thread_cpu();
            let s = sim.statistics();
            counts[i] = (s.rhs_evaluations, s.accepted_steps);
            // The road alone at as many instants as the run evaluated it, in time order.
            let road = p.road();
            let t5 = thread_cpu();
            black_box(road.both(black_box(0.0), [1, 0]));
            let t6 = thread_cpu();
            let n = s.rhs_evaluations.max(1);
            let t3 = thread_cpu();
            let mut sum = 0.0;
            for k in 0..n {
                let t = SIMULATED * k as f64 / n as f64;
                // Each tyre on its piece, as the simulation has them (the rear on the flat until L/v).
                let [f, r] = road.both(black_box(t), road.pieces_at(t));
                sum += f.z + r.v;
            }
            black_box(sum);
            let t4 = thread_cpu();
            let b = &mut best[i];
            b.new_us = b.new_us.min((t1 - t0).as_secs_f64() * 1e6);
            b.first_us = b.first_us.min((t6 - t5).as_secs_f64() * 1e6);
            b.run_s = b.run_s.min((t2 - t1).as_secs_f64());
            b.road_ns = b.road_ns.min((t4 - t3).as_secs_f64() * 1e9 / n as f64);
        }
    }
    let mut rows = Vec::new();
    for (i, (label, p, kmh)) in cases.iter().enumerate() {
        let b = best[i];
        let (rhs, steps) = counts[i];
        let sine = cases
            .iter()
            .position(|(l, _, k)| l == "sine" && k == kmh)
            .map_or(f64::NAN, |j| best[j].run_s);
        let ratio = b.run_s / sine;
        let ns_per_rhs = b.run_s * 1e9 / rhs as f64;
        let (spacing, cache) = match &p.road().profile {
            Profile::Iso8608(r) => r.table().map_or((0.0, 0), |t| (t.spacing(), t.cache_bytes())),
            _ => (0.0, 0),
        };
        println!(
            "road: {label:6} {kmh:2.0} km/h: {:7.2} ms CPU per 20 s ({ratio:5.2}x the sine), {:6.0} RHS/s, \
             {:6.0} steps/s, {ns_per_rhs:6.0} ns/RHS, road {:6.0} ns/evaluation ({:3.0} % of the run), \
             Simulation::new {:6.1} µs, first evaluation {:5.1} µs{}",
            b.run_s * 1e3,
            rhs as f64 / SIMULATED,
            steps as f64 / SIMULATED,
            b.road_ns,
            100.0 * b.road_ns / ns_per_rhs,
            b.new_us,
            b.first_us,
            if cache > 0 {
                format!(
                    ", table: knots every {:.1} mm, cache {} KB",
                    spacing * 1e3,
                    cache / 1024
                )
            } else {
                String::new()
            },
        );
        rows.push(object(&[
            ("road", quoted(label)),
            ("speed_kmh", number(*kmh)),
            ("cpu_s", number(b.run_s)),
            ("vs_sine", number(ratio)),
            ("rhs_per_s", number(rhs as f64 / SIMULATED)),
            ("steps_per_s", number(steps as f64 / SIMULATED)),
            ("ns_per_rhs", number(ns_per_rhs)),
            ("road_ns_per_evaluation", number(b.road_ns)),
            ("new_us", number(b.new_us)),
            ("first_evaluation_us", number(b.first_us)),
            ("table_spacing_m", number(spacing)),
            ("table_cache_bytes", cache.to_string()),
        ]));
    }
    results::write(
        "road.json",
        &object(&[
            ("simulated_s", number(SIMULATED)),
            ("rounds", ROUNDS.to_string()),
            ("target_vs_sine", number(TARGET_VS_SINE)),
            ("runs", results::array(&rows)),
        ]),
    );
}
