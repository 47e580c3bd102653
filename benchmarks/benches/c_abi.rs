//! CPU time of 20 s simulated through the packaged FMU's C ABI, loaded from
//! target/fmu/MRBDHalfCar.fmu as an importer loads it, with fmi2GetReal of
//! every output after every step (issue 7, parts a and c):
//! - `c_abi_20s/<configuration>/<step>`: each configuration of
//!   benchmarks/src/configurations.rs at 0.1, 1 and 10 ms communication steps;
//! - `tolerance_1ms/<configuration>/<solver.tolerance>`: the accuracy sweep;
//! - `full_car_20s/<FMU>/<configuration>/1 ms`: MRBDFullCar (target/fmu/MRBDFullCar.fmu, beside the
//!   half car's) next to MRBDHalfCar, both on their default sine road.
//!
//! Only the stepping loop is timed (instantiation and initialisation take
//! microseconds), as CPU time of the benchmarking thread.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use criterion::{BenchmarkId, Criterion, SamplingMode};
use mrbd_bench::configurations::{
    named, step_label, StartValues, ACCURACY_TOLERANCES, COMMUNICATION_STEPS, CONFIGURATIONS, REFERENCE_CONFIGURATION,
    SIMULATED,
};
use mrbd_bench::cpu_clock::{thread_cpu, ThreadCpuTime};
use mrbd_bench::fmu_library::{default_fmu_path, Fmu};
use mrbd_bench::results::{self, object, quoted};
use std::hint::black_box;
use std::time::Duration;

/// CPU time of `iterations` runs of SIMULATED seconds at steps of `h`.
fn runs(fmu: &Fmu, starts: &StartValues, h: f64, iterations: u64) -> Duration {
    let n = (SIMULATED / h).round() as u32;
    let mut values = vec![0.0; fmu.outputs.len()];
    let mut total = Duration::ZERO;
    for _ in 0..iterations {
        let mut instance = fmu.start(starts, SIMULATED);
        let start = thread_cpu();
        instance.run(n, h, &mut values);
        total += thread_cpu().saturating_sub(start);
        black_box(&values);
    }
    total
}

/// Criterion's time budget for a benchmark whose one run takes `probe`: room
/// for its 10 samples of one run each, so it need not warn and stretch.
fn budget(probe: Duration) -> Duration {
    (probe * 12).max(Duration::from_secs(1))
}

fn criterion() -> Criterion<ThreadCpuTime> {
    Criterion::default()
        .with_measurement(ThreadCpuTime)
        .sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .configure_from_args()
}

fn main() {
    let fmu = Fmu::open(&default_fmu_path()).unwrap_or_else(|e| panic!("{e}"));
    println!(
        "c_abi: {} ({} Real outputs read per step)",
        fmu.path.display(),
        fmu.outputs.len()
    );
    let mut c = criterion();
    let mut skipped = Vec::new();

    let mut group = c.benchmark_group("c_abi_20s");
    // One iteration is a whole run: sample it flat rather than in growing batches.
    group.sampling_mode(SamplingMode::Flat);
    for configuration in CONFIGURATIONS {
        let starts = match configuration.resolve(&fmu.description) {
            Ok(s) => s,
            Err(reason) => {
                println!("c_abi: {} skipped: {reason}", configuration.label);
                skipped.push(object(&[
                    ("label", quoted(configuration.label)),
                    ("reason", quoted(&reason.to_string())),
                ]));
                continue;
            }
        };
        for h in COMMUNICATION_STEPS {
            group.measurement_time(budget(runs(&fmu, &starts, h, 1)));
            group.bench_function(BenchmarkId::new(configuration.label, step_label(h)), |b| {
                b.iter_custom(|iterations| runs(&fmu, &starts, h, iterations))
            });
        }
    }
    group.finish();

    let base = named(REFERENCE_CONFIGURATION)
        .resolve(&fmu.description)
        .unwrap_or_else(|e| panic!("{e}"));
    let mut group = c.benchmark_group("tolerance_1ms");
    group.sampling_mode(SamplingMode::Flat);
    for tolerance in ACCURACY_TOLERANCES {
        let starts = base
            .clone()
            .with_real(&fmu.description, "solver.tolerance", tolerance)
            .unwrap_or_else(|e| panic!("{e}"));
        group.measurement_time(budget(runs(&fmu, &starts, 1e-3, 1)));
        group.bench_function(
            BenchmarkId::new(REFERENCE_CONFIGURATION, format!("{tolerance:e}")),
            |b| b.iter_custom(|iterations| runs(&fmu, &starts, 1e-3, iterations)),
        );
    }
    group.finish();

    // The full car beside the half car: the same configurations at 1 ms, every Real output read.
    let full_car = Fmu::open(&fmu.path.with_file_name("MRBDFullCar.fmu")).unwrap_or_else(|e| panic!("{e}"));
    let mut group = c.benchmark_group("full_car_20s");
    group.sampling_mode(SamplingMode::Flat);
    for (name, model) in [("MRBDHalfCar", &fmu), ("MRBDFullCar", &full_car)] {
        for configuration in CONFIGURATIONS {
            let starts = configuration
                .resolve(&model.description)
                .unwrap_or_else(|e| panic!("{e}"));
            group.measurement_time(budget(runs(model, &starts, 1e-3, 1)));
            group.bench_function(BenchmarkId::new(name, configuration.label), |b| {
                b.iter_custom(|iterations| runs(model, &starts, 1e-3, iterations))
            });
        }
    }
    group.finish();

    results::write(
        "c_abi.json",
        &object(&[
            ("fmu", quoted(&fmu.path.display().to_string())),
            ("outputs", fmu.outputs.len().to_string()),
            ("skipped", results::array(&skipped)),
            ("reference_configuration", quoted(REFERENCE_CONFIGURATION)),
            ("tolerances", results::array(&ACCURACY_TOLERANCES.map(results::number))),
        ]),
    );
    c.final_summary();
}
