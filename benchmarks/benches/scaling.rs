//! Many instances on all cores (issue 7, part f): 1000 instances of the
//! packaged FMU, each thread creating and stepping its own share in lockstep
//! (all instances one communication step, then the next), against one
//! instance on one thread and against the 1000 on one thread (which shows
//! what the cache costs apart from threading). Reports simulated seconds per
//! CPU second (process CPU time) and per wall second, medians of a few
//! repeats; printed and written to target/bench/scaling.json.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use mrbd_bench::configurations::{named, StartValues, REFERENCE_CONFIGURATION};
use mrbd_bench::cpu_clock::process_cpu;
use mrbd_bench::fmu_library::{default_fmu_path, Fmu};
use mrbd_bench::results::{self, number, object};
use std::sync::Barrier;
use std::time::Instant;

const INSTANCES: usize = 1000;
/// Simulated per instance [s] at 1 ms steps; covers the rear wheel's entry at 0.4 s.
const SPAN: f64 = 1.0;
const H: f64 = 1e-3;
const REPEATS: usize = 3;

struct Throughput {
    per_cpu_s: f64,
    per_wall_s: f64,
}

/// `instances` instances split over `threads` threads, stepped in lockstep;
/// only the stepping is timed (barriers keep instantiation and freeing out).
fn run(fmu: &Fmu, starts: &StartValues, instances: usize, threads: usize) -> Throughput {
    let start_line = Barrier::new(threads + 1);
    let finish_line = Barrier::new(threads + 1);
    let steps = (SPAN / H).round() as u32;
    let (wall, cpu) = std::thread::scope(|scope| {
        for t in 0..threads {
            let share = instances / threads + usize::from(t < instances % threads);
            let (start_line, finish_line) = (&start_line, &finish_line);
            scope.spawn(move || {
                let mut own: Vec<_> = (0..share).map(|_| fmu.start(starts, SPAN)).collect();
                let mut values = vec![0.0; fmu.outputs.len()];
                start_line.wait();
                for k in 0..steps {
                    for instance in own.iter_mut() {
                        instance.step(f64::from(k) * H, H, &mut values);
                    }
                }
                finish_line.wait();
                own.clear();
            });
        }
        start_line.wait();
        let (wall, cpu) = (Instant::now(), process_cpu());
        finish_line.wait();
        (wall.elapsed(), process_cpu().saturating_sub(cpu))
    });
    let simulated = instances as f64 * SPAN;
    Throughput {
        per_cpu_s: simulated / cpu.as_secs_f64(),
        per_wall_s: simulated / wall.as_secs_f64(),
    }
}

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    xs[xs.len() / 2]
}

/// Medians over `repeats` runs.
fn measure(fmu: &Fmu, starts: &StartValues, instances: usize, threads: usize, repeats: usize) -> Throughput {
    let runs: Vec<Throughput> = (0..repeats).map(|_| run(fmu, starts, instances, threads)).collect();
    Throughput {
        per_cpu_s: median(runs.iter().map(|r| r.per_cpu_s).collect()),
        per_wall_s: median(runs.iter().map(|r| r.per_wall_s).collect()),
    }
}

fn main() {
    let fmu = Fmu::open(&default_fmu_path()).unwrap_or_else(|e| panic!("{e}"));
    let starts = named(REFERENCE_CONFIGURATION)
        .resolve(&fmu.description)
        .unwrap_or_else(|e| panic!("{e}"));
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    // Warm the library and the page cache before anything is timed.
    run(&fmu, &starts, 1, 1);
    let cases = [
        ("single", 1, 1, 21),
        ("many_one_thread", INSTANCES, 1, REPEATS),
        ("many_all_cores", INSTANCES, cores, REPEATS),
    ];
    let mut fields = vec![
        ("cores", cores.to_string()),
        ("instances", INSTANCES.to_string()),
        ("simulated_per_instance_s", number(SPAN)),
    ];
    for (name, instances, threads, repeats) in cases {
        let t = measure(&fmu, &starts, instances, threads, repeats);
        println!(
            "scaling: {instances:4} instance(s) on {threads} thread(s): {:.0} simulated s per CPU s, {:.0} per wall s",
            t.per_cpu_s, t.per_wall_s
        );
        fields.push((
            name,
            object(&[
                ("threads", threads.to_string()),
                ("per_cpu_s", number(t.per_cpu_s)),
                ("per_wall_s", number(t.per_wall_s)),
            ]),
        ));
    }
    results::write("scaling.json", &object(&fields));
}
