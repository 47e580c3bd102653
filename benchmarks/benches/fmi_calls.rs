//! The cost of an FMI call (issue 18), through the packaged FMU's C ABI as
//! an importer loads it, CPU time of the benchmarking thread, MRE 2 A at
//! 20 km/h:
//! - `co_simulation_20s/1 ms steps`: 20 s in 1 ms fmi2DoStep calls, nothing read;
//! - `.../1 ms steps+positions`: the same and fmi2GetReal of six position
//!   outputs after each step (no right-hand side needed), `...+one position` of one;
//! - `.../1 ms steps+all outputs`: the same and fmi2GetReal of every output;
//! - `.../one call`: the same 20 s in one fmi2DoStep;
//! - `model_exchange/set states+derivatives`: fmi2SetTime,
//!   fmi2SetContinuousStates and fmi2GetDerivatives at a new state;
//!   `.../states+derivatives` the pair without fmi2SetTime;
//! - `model_exchange/set states+all outputs` and `.../set states`: fmi2GetReal
//!   of every output at a new state, and the setting alone;
//! - `lifecycle/instantiate+free`.
//!
//! The differences (a call's own cost, the overhead per communication point,
//! the ratios to one right-hand side of `--bench ode_floor`) are computed by
//! mrbd_validation.bench.table (part h). Each iteration of the per-call benches is
//! a batch of calls (BATCH), so the thread clock's resolution does not matter.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use criterion::{BenchmarkId, Criterion, SamplingMode};
use mrbd_bench::configurations::{named, SIMULATED};
use mrbd_bench::cpu_clock::{thread_cpu, ThreadCpuTime};
use mrbd_bench::fmu_library::{default_fmu_path, Fmu};
use std::hint::black_box;
use std::time::Duration;

const BATCH: u32 = 1000;
const H: f64 = 1e-3;
/// Read without a right-hand side: positions and pitch angles.
const POSITIONS: [&str; 6] = [
    "battery.z",
    "battery.theta",
    "chassis.z",
    "chassis.theta",
    "wheel.front.z",
    "wheel.rear.z",
];

fn criterion() -> Criterion<ThreadCpuTime> {
    Criterion::default()
        .with_measurement(ThreadCpuTime)
        .sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2))
        .configure_from_args()
}

/// CPU time of `iterations` runs of 20 s at 1 ms steps, each step followed
/// by a read of `refs` (instantiation and initialisation not counted).
fn runs_at_1ms(fmu: &Fmu, refs: &[u32], iterations: u64) -> Duration {
    let starts = named("MRE 2 A").resolve(&fmu.description).unwrap();
    let mut values = vec![0.0; refs.len()];
    let steps = (SIMULATED / H).round() as u32;
    let mut total = Duration::ZERO;
    for _ in 0..iterations {
        let mut instance = fmu.start(&starts, SIMULATED);
        let start = thread_cpu();
        for k in 0..steps {
            instance.do_step(f64::from(k) * H, H);
            if !refs.is_empty() {
                instance.get(refs, &mut values);
            }
        }
        total += thread_cpu().saturating_sub(start);
        black_box(&values);
    }
    total
}

fn main() {
    let fmu = Fmu::open(&default_fmu_path()).unwrap_or_else(|e| panic!("{e}"));
    println!(
        "fmi_calls: {} ({} Real outputs, {} states)",
        fmu.path.display(),
        fmu.outputs.len(),
        fmu.description.states
    );
    let starts = named("MRE 2 A").resolve(&fmu.description).unwrap();
    let positions = fmu.references(&POSITIONS).unwrap();
    let mut c = criterion();

    // The same 20 s (start transient included) every way, so the ratios compare like with like.
    let mut group = c.benchmark_group("co_simulation_20s");
    group.sampling_mode(SamplingMode::Flat).sample_size(10);
    group.bench_function(BenchmarkId::new("1 ms steps", "20 s"), |b| {
        b.iter_custom(|n| runs_at_1ms(&fmu, &[], n))
    });
    group.bench_function(BenchmarkId::new("1 ms steps+one position", "20 s"), |b| {
        b.iter_custom(|n| runs_at_1ms(&fmu, &positions[..1], n))
    });
    group.bench_function(BenchmarkId::new("1 ms steps+positions", "20 s"), |b| {
        b.iter_custom(|n| runs_at_1ms(&fmu, &positions, n))
    });
    group.bench_function(BenchmarkId::new("1 ms steps+all outputs", "20 s"), |b| {
        b.iter_custom(|n| runs_at_1ms(&fmu, &fmu.outputs, n))
    });
    group.bench_function(BenchmarkId::new("one call", "20 s"), |b| {
        b.iter_custom(|n| {
            let mut total = Duration::ZERO;
            for _ in 0..n {
                let mut instance = fmu.start(&starts, SIMULATED);
                let start = thread_cpu();
                instance.do_step(0.0, SIMULATED);
                total += thread_cpu().saturating_sub(start);
            }
            total
        })
    });
    group.finish();

    if fmu.has_model_exchange() {
        let mut group = c.benchmark_group("model_exchange");
        let mut instance = fmu.start_model_exchange(&starts, SIMULATED);
        let nx = fmu.description.states;
        let mut x = vec![0.0; nx];
        instance.states(&mut x);
        // Two states off rest, alternated: every call is at a new state.
        let a: Vec<f64> = (0..nx).map(|i| x[i] + 1e-3 * (i as f64 + 1.0).sin()).collect();
        let b_: Vec<f64> = (0..nx).map(|i| x[i] + 1e-3 * (i as f64 + 2.0).cos()).collect();
        let mut dx = vec![0.0; nx];
        let mut outputs = vec![0.0; fmu.outputs.len()];
        // Every sample starts at t = 1 s (the time benches/ode_floor.rs
        // evaluates its RHS at: both tyres on the road) and moves on 0.1 µs
        // per call, so each bench sees the same stretch of road.
        let mut per_call = |what: &str, body: &mut dyn FnMut(&mut mrbd_bench::fmu_library::Instance, f64, &[f64])| {
            group.bench_function(BenchmarkId::new(what, "per call"), |bencher| {
                bencher.iter_custom(|n| {
                    instance.set_time(1.0);
                    let start = thread_cpu();
                    for k in 0..n * u64::from(BATCH) {
                        let t = 1.0 + 1e-7 * (k + 1) as f64;
                        body(&mut instance, t, if k % 2 == 0 { &a } else { &b_ });
                    }
                    thread_cpu().saturating_sub(start) / BATCH
                })
            });
        };
        per_call("set states", &mut |i, t, x| {
            i.set_time(t);
            i.set_states(x);
        });
        per_call("set states+derivatives", &mut |i, t, x| {
            i.set_time(t);
            i.set_states(x);
            i.derivatives(&mut dx);
            black_box(&dx);
        });
        // The pair of the target, at t = 1 s (a host's solver calls
        // fmi2SetTime too: the row above).
        per_call("states+derivatives", &mut |i, _, x| {
            i.set_states(x);
            i.derivatives(&mut dx);
            black_box(&dx);
        });
        let refs = fmu.outputs.clone();
        per_call("set states+all outputs", &mut |i, t, x| {
            i.set_time(t);
            i.set_states(x);
            i.get(&refs, &mut outputs);
            black_box(&outputs);
        });
        group.finish();
    } else {
        println!("fmi_calls: skipped model_exchange: the binary has no Model Exchange functions");
    }

    let mut group = c.benchmark_group("lifecycle");
    let guid = fmu.guid();
    group.bench_function(BenchmarkId::new("instantiate+free", "Co-Simulation"), |b| {
        b.iter(|| fmu.instantiate_and_free(&guid));
    });
    group.finish();
    c.final_summary();
}
