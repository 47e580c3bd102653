//! The hot calls of FMI 2.0 and their FMI 3.0 twins side by side, through
//! the packaged binary's C ABI (one binary exports both), CPU time of the
//! benchmarking thread, MRE 2 A at 20 km/h. Each row is measured for FMI 2.0
//! and then FMI 3.0 (criterion value "FMI 2.0" / "FMI 3.0"), so both see the
//! same machine:
//! - `two_standards_cs/1 ms steps`, `...+one position`, `...+all outputs`,
//!   `one call`: 20 s in 1 ms DoStep calls reading nothing, one position or
//!   every output (fmi2GetReal / fmi3GetFloat64) after each step, and in one call;
//! - `two_standards_me/set states`, `states+derivatives`, `set states+derivatives`,
//!   `set states+all outputs`: SetTime + SetContinuousStates, the pair
//!   SetContinuousStates + derivatives, the pair after SetTime, and every
//!   output read at a new state (per call);
//! - `two_standards_lifecycle/instantiate+free` (Co-Simulation).
//!
//! mrbd_validation.bench.table (part i) prints them against each other.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use criterion::{BenchmarkId, Criterion, SamplingMode};
use mrbd_bench::configurations::{named, StartValues, SIMULATED};
use mrbd_bench::cpu_clock::{thread_cpu, ThreadCpuTime};
use mrbd_bench::fmu3_library::{Fmu3, Instance3};
use mrbd_bench::fmu_library::{default_fmu_path, Fmu, Instance};
use std::hint::black_box;
use std::time::Duration;

const BATCH: u32 = 1000;
const H: f64 = 1e-3;
const STANDARDS: [&str; 2] = ["FMI 2.0", "FMI 3.0"];

/// What the benches call, in either standard.
trait Calls {
    fn do_step(&mut self, t: f64, h: f64);
    fn get(&mut self, refs: &[u32], values: &mut [f64]);
    fn set_time(&mut self, t: f64);
    fn set_states(&mut self, x: &[f64]);
    fn derivatives(&mut self, dx: &mut [f64]);
    fn states(&mut self, x: &mut [f64]);
}

macro_rules! calls {
    ($t:ty) => {
        impl Calls for $t {
            #[inline]
            fn do_step(&mut self, t: f64, h: f64) {
                <$t>::do_step(self, t, h)
            }
            #[inline]
            fn get(&mut self, refs: &[u32], values: &mut [f64]) {
                <$t>::get(self, refs, values)
            }
            #[inline]
            fn set_time(&mut self, t: f64) {
                <$t>::set_time(self, t)
            }
            #[inline]
            fn set_states(&mut self, x: &[f64]) {
                <$t>::set_states(self, x)
            }
            #[inline]
            fn derivatives(&mut self, dx: &mut [f64]) {
                <$t>::derivatives(self, dx)
            }
            fn states(&mut self, x: &mut [f64]) {
                <$t>::states(self, x)
            }
        }
    };
}
calls!(Instance<'_>);
calls!(Instance3<'_, '_>);

/// One Model Exchange call sequence: instance, time, states.
type Body<'b> = &'b mut dyn FnMut(&mut dyn Calls, f64, &[f64]);

/// Both standards' instances of one FMU.
struct Both<'a> {
    fmi2: &'a Fmu,
    fmi3: Fmu3<'a>,
    starts: StartValues,
}

impl Both<'_> {
    /// A started instance of standard `s` (0: FMI 2.0, 1: FMI 3.0).
    fn start(&self, s: usize, model_exchange: bool) -> Box<dyn Calls + '_> {
        match (s, model_exchange) {
            (0, false) => Box::new(self.fmi2.start(&self.starts, SIMULATED)),
            (0, true) => Box::new(self.fmi2.start_model_exchange(&self.starts, SIMULATED)),
            (_, false) => Box::new(self.fmi3.start(&self.starts, SIMULATED)),
            (_, true) => Box::new(self.fmi3.start_model_exchange(&self.starts, SIMULATED)),
        }
    }
}

fn criterion() -> Criterion<ThreadCpuTime> {
    Criterion::default()
        .with_measurement(ThreadCpuTime)
        .sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2))
        .configure_from_args()
}

/// CPU time of `iterations` runs of 20 s in steps of `h`, each followed by a read of `refs`.
fn runs(both: &Both, s: usize, h: f64, refs: &[u32], iterations: u64) -> Duration {
    let mut values = vec![0.0; refs.len()];
    let steps = (SIMULATED / h).round() as u32;
    let mut total = Duration::ZERO;
    for _ in 0..iterations {
        let mut instance = both.start(s, false);
        let start = thread_cpu();
        for k in 0..steps {
            instance.do_step(f64::from(k) * h, h);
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
    let both = Both {
        fmi2: &fmu,
        fmi3: Fmu3::of(&fmu).unwrap_or_else(|e| panic!("{e}")),
        starts: named("MRE 2 A").resolve(&fmu.description).unwrap(),
    };
    println!(
        "two_standards: {} ({} Real outputs)",
        fmu.path.display(),
        fmu.outputs.len()
    );
    let one_position = fmu.references(&["chassis.z"]).unwrap();
    let outputs = fmu.outputs.clone();
    let mut c = criterion();

    let mut group = c.benchmark_group("two_standards_cs");
    group.sampling_mode(SamplingMode::Flat).sample_size(10);
    for (what, refs, h) in [
        ("1 ms steps", &[][..], H),
        ("1 ms steps+one position", &one_position[..], H),
        ("1 ms steps+all outputs", &outputs[..], H),
        ("one call", &[][..], SIMULATED),
    ] {
        for (s, standard) in STANDARDS.iter().enumerate() {
            group.bench_function(BenchmarkId::new(what, standard), |b| {
                b.iter_custom(|n| runs(&both, s, h, refs, n))
            });
        }
    }
    group.finish();

    let mut group = c.benchmark_group("two_standards_me");
    let nx = fmu.description.states;
    let (mut dx, mut values) = (vec![0.0; nx], vec![0.0; outputs.len()]);
    let mut per_call = |what: &str, body: Body| {
        for (s, standard) in STANDARDS.iter().enumerate() {
            let mut instance = both.start(s, true);
            let mut x = vec![0.0; nx];
            instance.states(&mut x);
            // Two states off rest, alternated: every call is at a new state.
            let a: Vec<f64> = (0..nx).map(|i| x[i] + 1e-3 * (i as f64 + 1.0).sin()).collect();
            let b_: Vec<f64> = (0..nx).map(|i| x[i] + 1e-3 * (i as f64 + 2.0).cos()).collect();
            // From t = 1 s (both tyres on the road), 0.1 µs on per call, as benches/fmi_calls.rs.
            group.bench_function(BenchmarkId::new(what, standard), |bencher| {
                bencher.iter_custom(|n| {
                    instance.set_time(1.0);
                    let start = thread_cpu();
                    for k in 0..n * u64::from(BATCH) {
                        let t = 1.0 + 1e-7 * (k + 1) as f64;
                        body(&mut *instance, t, if k % 2 == 0 { &a } else { &b_ });
                    }
                    thread_cpu().saturating_sub(start) / BATCH
                })
            });
        }
    };
    per_call("set states", &mut |i, t, x| {
        i.set_time(t);
        i.set_states(x);
    });
    per_call("states+derivatives", &mut |i, _, x| {
        i.set_states(x);
        i.derivatives(&mut dx);
        black_box(&dx);
    });
    per_call("set states+derivatives", &mut |i, t, x| {
        i.set_time(t);
        i.set_states(x);
        i.derivatives(&mut dx);
        black_box(&dx);
    });
    per_call("set states+all outputs", &mut |i, t, x| {
        i.set_time(t);
        i.set_states(x);
        i.get(&outputs, &mut values);
        black_box(&values);
    });
    group.finish();

    let mut group = c.benchmark_group("two_standards_lifecycle");
    let guid = fmu.guid();
    group.bench_function(BenchmarkId::new("instantiate+free", STANDARDS[0]), |b| {
        b.iter(|| fmu.instantiate_and_free(&guid));
    });
    group.bench_function(BenchmarkId::new("instantiate+free", STANDARDS[1]), |b| {
        b.iter(|| both.fmi3.instantiate_and_free());
    });
    group.finish();
    c.final_summary();
}
