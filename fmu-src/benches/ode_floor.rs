//! The floor under the FMU's cost: nanoseconds per right-hand-side
//! evaluation, evaluations per simulated second at each tolerance, and
//! their product, for a 20 s run of the default scenario in one call.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::hint::black_box;
use std::time::Instant;
use MRBDHalfCar::model::half_car::{RoadInput, N_STATES};
use MRBDHalfCar::model::{ModelParameters, Mount, Simulation};

fn ns_per_rhs(p: &ModelParameters) -> f64 {
    let car = p.half_car();
    let mut y = [0.0; N_STATES];
    for (i, v) in y.iter_mut().enumerate() {
        *v = 1e-3 * (i as f64 + 1.0).sin();
    }
    let road = RoadInput::default();
    let mut dy = [0.0; N_STATES];
    let n = 2_000_000;
    let start = Instant::now();
    for k in 0..n {
        y[0] = black_box(1e-3 * f64::from(k % 7));
        car.derivative(black_box(&y), black_box(&road), &mut dy);
        black_box(&dy);
    }
    start.elapsed().as_secs_f64() * 1e9 / f64::from(n)
}

fn main() {
    for (label, mount) in [("MRE 2 A", Mount::Mre), ("bolted", Mount::Bolted)] {
        let base = ModelParameters { mount, ..Default::default() };
        let ns = ns_per_rhs(&base);
        println!("{label}: {ns:.1} ns per right-hand-side evaluation");
        for tolerance in [1e-6, 1e-8, 1e-10, 1e-12] {
            let p = ModelParameters { tolerance, ..base.clone() };
            let mut sim = Simulation::new(&p, 0.0).unwrap();
            let start = Instant::now();
            sim.advance(20.0).unwrap();
            let cpu = start.elapsed().as_secs_f64();
            let s = sim.statistics();
            println!(
                "  tolerance {tolerance:.0e}: {:.0} RHS/simulated s, floor {:.2} ms per 20 s, one-call run {:.2} ms ({} steps, {} rejected)",
                s.rhs_evaluations as f64 / 20.0,
                s.rhs_evaluations as f64 * ns * 1e-6,
                cpu * 1e3,
                s.accepted_steps,
                s.rejected_steps
            );
        }
    }
}
