//! One scenario of the FMI-call benchmarks (benches/fmi_calls.rs) as a plain
//! program, to count instructions with callgrind (deterministic, unlike the
//! thread clock on a shared machine) and to see where they go:
//!
//!     valgrind --tool=callgrind target/release/call_profile SCENARIO [FMU]
//!
//! Scenarios (MRE 2 A, 20 km/h, 4 s simulated): cs-all (1 ms steps, every
//! output read after each), cs-positions (six positions read), cs-steps
//! (nothing read), cs-one-call (one fmi2DoStep of 4 s), me-rhs (4000 Model
//! Exchange right-hand sides: set time, set states, get derivatives),
//! me-outputs (4000 states set and every output read), instantiate (1000
//! fmi2Instantiate + fmi2FreeInstance), noop (only opening the .fmu: subtract it).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use mrbd_bench::configurations::named;
use mrbd_bench::fmu_library::{default_fmu_path, Fmu};
use std::hint::black_box;
use std::path::PathBuf;

const SIMULATED: f64 = 4.0;
const H: f64 = 1e-3;
const POSITIONS: [&str; 6] = ["battery.z", "battery.theta", "chassis.z", "chassis.theta", "wheel.front.z", "wheel.rear.z"];

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let scenario = args.get(1).map(String::as_str).unwrap_or_else(|| panic!("usage: call_profile SCENARIO [FMU]"));
    let path = args.get(2).map(PathBuf::from).unwrap_or_else(default_fmu_path);
    let fmu = Fmu::open(&path).unwrap_or_else(|e| panic!("{e}"));
    let starts = named("MRE 2 A").resolve(&fmu.description).unwrap();
    let n = (SIMULATED / H).round() as u32;
    match scenario {
        "cs-all" | "cs-positions" | "cs-steps" => {
            let refs = match scenario {
                "cs-all" => fmu.outputs.clone(),
                "cs-positions" => fmu.references(&POSITIONS).unwrap(),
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
        "me-rhs" | "me-outputs" => {
            let mut instance = fmu.start_model_exchange(&starts, SIMULATED);
            let nx = fmu.description.states;
            let mut x = vec![0.0; nx];
            instance.states(&mut x);
            let mut dx = vec![0.0; nx];
            let mut outputs = vec![0.0; fmu.outputs.len()];
            // Two states off rest, alternated: every call is at a new state.
            let a: Vec<f64> = x.iter().enumerate().map(|(i, v)| v + 1e-3 * (i as f64 + 1.0).sin()).collect();
            let b: Vec<f64> = x.iter().enumerate().map(|(i, v)| v + 1e-3 * (i as f64 + 2.0).cos()).collect();
            for k in 0..n {
                instance.set_time(f64::from(k) * H);
                instance.set_states(if k % 2 == 0 { &a } else { &b });
                if scenario == "me-rhs" {
                    instance.derivatives(&mut dx);
                } else {
                    instance.get(&fmu.outputs, &mut outputs);
                }
            }
            black_box((&dx, &outputs));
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
