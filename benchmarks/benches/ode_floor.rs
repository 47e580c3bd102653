//! The floor under the FMU's cost (issue 7, part b), through the rlib:
//! - `rhs/<configuration>`: CPU time of one right-hand-side evaluation
//!   (`Simulation::derivative_at`: the equations, road included), by criterion;
//! - right-hand-side evaluations per simulated second from the integrator's
//!   statistics, for a 20 s run in one call (the floor) and in 1 ms
//!   communication steps, at the FMU's default tolerance and the accuracy
//!   sweep's; printed and written to target/bench/floor.json.
//!
//! - `simulation_20s/<configuration>/one call`: CPU time of the same 20 s in
//!   one `Simulation::advance` (the integrator's own overhead on top of the
//!   evaluations, without the C ABI and communication points).
//!
//! Floor CPU per 20 s = ns per evaluation × evaluations in one call.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use criterion::{BatchSize, BenchmarkId, Criterion, SamplingMode};
use mrbd_bench::configurations::{ACCURACY_TOLERANCES, SIMULATED};
use mrbd_bench::cpu_clock::ThreadCpuTime;
use mrbd_bench::results::{self, number, object, quoted};
use std::hint::black_box;
use std::time::Duration;
use MRBDHalfCar::model::half_car::N_STATES;
use MRBDHalfCar::model::{ModelParameters, Mount, Simulation};

/// The rlib counterparts of the C-ABI configurations that it can express.
const FLOOR_CONFIGURATIONS: [(&str, Mount); 2] = [("MRE 2 A", Mount::Mre), ("bolted", Mount::Bolted)];

/// Counters of a 20 s run, integrated to the end in `h`-second calls.
fn rhs_per_second(p: &ModelParameters, h: f64) -> (f64, u64, u64) {
    let mut sim = Simulation::new(p, 0.0).unwrap();
    let n = (SIMULATED / h).round() as u32;
    for k in 1..=n {
        sim.advance(f64::from(k) * h).unwrap();
    }
    let s = sim.statistics();
    (s.rhs_evaluations as f64 / SIMULATED, s.accepted_steps, s.rejected_steps)
}

fn statistics(defaults: &ModelParameters) -> String {
    let mut rows = Vec::new();
    let mut tolerances = vec![defaults.tolerance];
    tolerances.extend(
        ACCURACY_TOLERANCES
            .iter()
            .chain(&[1e-12])
            .filter(|&&t| t != defaults.tolerance),
    );
    for (label, mount) in FLOOR_CONFIGURATIONS {
        for &tolerance in &tolerances {
            let p = ModelParameters {
                mount,
                tolerance,
                ..defaults.clone()
            };
            let (one_call, accepted, rejected) = rhs_per_second(&p, SIMULATED);
            let (at_1ms, accepted_1ms, _) = rhs_per_second(&p, 1e-3);
            println!(
                "floor: {label:8} tolerance {tolerance:.0e}: {one_call:.0} RHS per simulated s in one call \
                 ({accepted} steps, {rejected} rejected), {at_1ms:.0} at 1 ms steps ({accepted_1ms} steps)"
            );
            rows.push(object(&[
                ("label", quoted(label)),
                ("tolerance", number(tolerance)),
                ("rhs_per_s_one_call", number(one_call)),
                ("rhs_per_s_1ms", number(at_1ms)),
                ("accepted_steps_one_call", accepted.to_string()),
                ("accepted_steps_1ms", accepted_1ms.to_string()),
            ]));
        }
    }
    object(&[
        ("default_tolerance", number(defaults.tolerance)),
        ("runs", results::array(&rows)),
    ])
}

fn main() {
    // The parameters fmi2Instantiate starts from, so "default" is the FMU's default.
    let defaults = MRBDHalfCar::binding::parameters_from_table(&model_description::HALF_CAR).unwrap();
    results::write("floor.json", &statistics(&defaults));

    let mut c = Criterion::default()
        .with_measurement(ThreadCpuTime)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1))
        .configure_from_args();
    let mut group = c.benchmark_group("rhs");
    for (label, mount) in FLOOR_CONFIGURATIONS {
        let sim = Simulation::new(
            &ModelParameters {
                mount,
                ..defaults.clone()
            },
            0.0,
        )
        .unwrap();
        // A state away from rest, so the sinh terms do real work; a time
        // after the rear tyre's entry, so both tyres' road is evaluated.
        let y: [f64; N_STATES] = std::array::from_fn(|i| 1e-3 * (i as f64 + 1.0).sin());
        let mut dy = [0.0; N_STATES];
        let mut t = 1.0;
        group.bench_function(BenchmarkId::new(label, "derivative"), |b| {
            b.iter(|| {
                t += 1e-6;
                sim.derivative_at(black_box(t), black_box(&y), &mut dy);
                black_box(&dy);
            })
        });
    }
    group.finish();

    let mut group = c.benchmark_group("simulation_20s");
    group.sampling_mode(SamplingMode::Flat);
    for (label, mount) in FLOOR_CONFIGURATIONS {
        let p = ModelParameters {
            mount,
            ..defaults.clone()
        };
        group.bench_function(BenchmarkId::new(label, "one call"), |b| {
            b.iter_batched(
                || Simulation::new(&p, 0.0).unwrap(),
                |mut sim| {
                    sim.advance(SIMULATED).unwrap();
                    sim
                },
                BatchSize::SmallInput,
            )
        });
    }
    group.finish();
    c.final_summary();
}
