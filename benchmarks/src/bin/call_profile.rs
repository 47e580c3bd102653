//! One scenario of the FMI-call benchmarks (benches/fmi_calls.rs) as a plain
//! program, to count instructions with callgrind (deterministic, unlike the
//! thread clock on a shared machine) and to see where they go:
//!
//!     valgrind --tool=callgrind target/release/call_profile SCENARIO [FMU]
//!
//! Scenarios (MRE 2 A, 20 km/h, 4 s simulated): cs-all (1 ms steps, every
//! output read after each), cs-positions (six positions read),
//! cs-one-position (battery.z read), get-one-position and get-all (4000
//! fmi2GetReal of battery.z or of every output after one step: the call
//! alone, its data in cache), cs-steps
//! (nothing read), cs-one-call (one fmi2DoStep of 4 s), me-rhs (4000 Model
//! Exchange right-hand sides: set time, set states, get derivatives),
//! me-outputs (4000 states set and every output read), me-pair (as me-rhs
//! without fmi2SetTime), instantiate (1000 fmi2Instantiate +
//! fmi2FreeInstance), rhs (4000 right-hand sides through the rlib, as
//! benches/ode_floor.rs: the floor the ME calls are compared with), noop
//! (only opening the .fmu: subtract it); fmi3-get-all and fmi3-me-outputs
//! are get-all and me-outputs through fmi3GetFloat64.
//!
//! With `--time N` the scenario runs N times and the fastest run's thread
//! CPU time per point (per call) is printed: on a shared machine the minimum
//! is the figure least disturbed by other work (criterion's medians, in
//! benches/fmi_calls.rs, are the recorded ones).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use mrbd_bench::configurations::named;
use mrbd_bench::cpu_clock::thread_cpu;
use mrbd_bench::fmu_library::{default_fmu_path, Fmu};
use std::hint::black_box;
use std::path::PathBuf;

const SIMULATED: f64 = 4.0;
const H: f64 = 1e-3;
const POSITIONS: [&str; 6] = [
    "battery.z",
    "battery.theta",
    "chassis.z",
    "chassis.theta",
    "wheel.front.z",
    "wheel.rear.z",
];

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let runs = match args.iter().position(|a| a == "--time") {
        Some(i) => {
            let n = args
                .get(i + 1)
                .and_then(|n| n.parse::<u32>().ok())
                .unwrap_or_else(|| panic!("--time needs a count"));
            args.drain(i..i + 2);
            Some(n)
        }
        None => None,
    };
    let scenario = args
        .first()
        .map(String::as_str)
        .unwrap_or_else(|| panic!("usage: call_profile [--time N] SCENARIO [FMU]"));
    let path = args.get(1).map(PathBuf::from).unwrap_or_else(default_fmu_path);
    let fmu = Fmu::open(&path).unwrap_or_else(|e| panic!("{e}"));
    let n = (SIMULATED / H).round() as u32;
    match runs {
        None => run(&fmu, scenario, n),
        Some(runs) => {
            let mut best = f64::INFINITY;
            for _ in 0..runs {
                let start = thread_cpu();
                run(&fmu, scenario, n);
                best = best.min(thread_cpu().saturating_sub(start).as_secs_f64());
            }
            let per = if scenario == "instantiate" {
                1000.0
            } else {
                f64::from(n)
            };
            println!(
                "{scenario}: {:.1} ns per point or call (fastest of {runs} runs)",
                best * 1e9 / per
            );
        }
    }
}

/// One run of `scenario` (`n` points or calls).
fn run(fmu: &Fmu, scenario: &str, n: u32) {
    let starts = named("MRE 2 A").resolve(&fmu.description).unwrap();
    match scenario {
        "cs-all" | "cs-positions" | "cs-one-position" | "cs-steps" => {
            let refs = match scenario {
                "cs-all" => fmu.outputs.clone(),
                "cs-positions" => fmu.references(&POSITIONS).unwrap(),
                "cs-one-position" => fmu.references(&POSITIONS[..1]).unwrap(),
                _ => vec![],
            };
            let mut values = vec![0.0; refs.len()];
            let mut instance = fmu.start(&starts, SIMULATED);
            for k in 0..n {
                instance.do_step(f64::from(k) * H, H);
                if !refs.is_empty() {
                    instance.get(&refs, &mut values);
                }
            }
            black_box(&values);
        }
        "cs-one-call" => fmu.start(&starts, SIMULATED).do_step(0.0, SIMULATED),
        "get-one-position" | "get-all" => {
            let refs = if scenario == "get-all" {
                fmu.outputs.clone()
            } else {
                fmu.references(&POSITIONS[..1]).unwrap()
            };
            let mut values = vec![0.0; refs.len()];
            let mut instance = fmu.start(&starts, SIMULATED);
            instance.do_step(0.0, H);
            for _ in 0..n {
                instance.get(black_box(&refs), &mut values);
            }
            black_box(&values);
        }
        "me-rhs" | "me-pair" | "me-outputs" => {
            let mut instance = fmu.start_model_exchange(&starts, SIMULATED);
            let nx = fmu.description.states;
            let mut x = vec![0.0; nx];
            instance.states(&mut x);
            let mut dx = vec![0.0; nx];
            let mut outputs = vec![0.0; fmu.outputs.len()];
            // Two states off rest, alternated: every call is at a new state.
            let a: Vec<f64> = x
                .iter()
                .enumerate()
                .map(|(i, v)| v + 1e-3 * (i as f64 + 1.0).sin())
                .collect();
            let b: Vec<f64> = x
                .iter()
                .enumerate()
                .map(|(i, v)| v + 1e-3 * (i as f64 + 2.0).cos())
                .collect();
            instance.set_time(1.0);
            for k in 0..n {
                if scenario != "me-pair" {
                    instance.set_time(1.0 + f64::from(k) * 1e-7);
                }
                instance.set_states(if k % 2 == 0 { &a } else { &b });
                if scenario != "me-outputs" {
                    instance.derivatives(&mut dx);
                } else {
                    instance.get(&fmu.outputs, &mut outputs);
                }
            }
            black_box((&dx, &outputs));
        }
        // FMI 3.0's twins of get-all and me-outputs (fmi3GetFloat64).
        "fmi3-get-all" | "fmi3-me-outputs" => {
            let fmi3 = mrbd_bench::fmu3_library::Fmu3::of(fmu).unwrap();
            let mut values = vec![0.0; fmu.outputs.len()];
            if scenario == "fmi3-get-all" {
                let mut instance = fmi3.start(&starts, SIMULATED);
                instance.do_step(0.0, H);
                for _ in 0..n {
                    instance.get(black_box(&fmu.outputs), &mut values);
                }
            } else {
                let mut instance = fmi3.start_model_exchange(&starts, SIMULATED);
                let mut x = vec![0.0; fmu.description.states];
                instance.states(&mut x);
                let b: Vec<f64> = x.iter().map(|v| v + 1e-3).collect();
                for k in 0..n {
                    instance.set_time(1.0 + f64::from(k) * 1e-7);
                    instance.set_states(if k % 2 == 0 { &x } else { &b });
                    instance.get(&fmu.outputs, &mut values);
                }
            }
            black_box(&values);
        }
        "rhs" => {
            use MRBDHalfCar::model::{half_car::N_STATES, Simulation};
            let defaults = MRBDHalfCar::binding::parameters_from_table(&model_description::HALF_CAR).unwrap();
            let sim = Simulation::new(&defaults, 0.0).unwrap();
            let y: [f64; N_STATES] = std::array::from_fn(|i| 1e-3 * (i as f64 + 1.0).sin());
            let mut dy = [0.0; N_STATES];
            for k in 0..n {
                sim.derivative_at(black_box(1.0 + f64::from(k) * 1e-7), black_box(&y), &mut dy);
                black_box(&dy);
            }
        }
        // Opening the .fmu alone: what every scenario's count includes.
        "noop" => {}
        "instantiate" => {
            let guid = fmu.guid();
            for _ in 0..1000 {
                fmu.instantiate_and_free(&guid);
            }
        }
        other => panic!("unknown scenario {other}"),
    }
}
