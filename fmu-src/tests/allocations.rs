//! The step path does not touch the heap, and an instance is small
//! (issue 7, part e). A counting global allocator, per thread so the test
//! harness's own allocations on other threads do not count, watches the C
//! ABI called in-process as an importer calls it.
//!
//! When a step allocates, the test repeats the run up to that step and
//! records a backtrace of each allocation in it, so the failure names the
//! line that allocated.
//!
//! With `MRBD_BENCH_OUT=DIR` the numbers are also written to
//! DIR/allocations.json for the benchmark table.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::{guid, NO_LOGGER};
use model_description::{Causality, Var, VarType, VARIABLES};
use std::alloc::{GlobalAlloc, Layout, System};
use std::backtrace::Backtrace;
use std::cell::Cell;
use std::sync::Mutex;
use MRBDHalfCar::fmi2::*;

struct Counting;

thread_local! {
    // `const` and Drop-free: reachable from inside the allocator at any time.
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
    static LIVE_BYTES: Cell<i64> = const { Cell::new(0) };
    /// While set, each allocation of this thread leaves a backtrace in TRAPPED.
    static TRAPPING: Cell<bool> = const { Cell::new(false) };
}

static TRAPPED: Mutex<Vec<String>> = Mutex::new(Vec::new());

fn record(allocations: u64, bytes: i64) {
    ALLOCATIONS.with(|a| a.set(a.get() + allocations));
    LIVE_BYTES.with(|b| b.set(b.get() + bytes));
    if allocations > 0 && TRAPPING.with(|t| t.replace(false)) {
        // Capturing allocates too; TRAPPING is off meanwhile, so it does not recurse.
        let frames: Vec<String> = Backtrace::force_capture()
            .to_string()
            .lines()
            .filter(|l| l.contains("MRBDHalfCar::") || l.contains("./src/"))
            .take(4)
            .map(|l| l.trim().to_string())
            .collect();
        if let Ok(mut t) = TRAPPED.lock() {
            t.push(frames.join(" <- "));
        }
        TRAPPING.with(|t| t.set(true));
    }
}

// SAFETY: every call is forwarded to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        record(1, layout.size() as i64);
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        record(1, layout.size() as i64);
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        record(0, -(layout.size() as i64));
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        record(1, new_size as i64 - layout.size() as i64);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

fn live_bytes() -> i64 {
    LIVE_BYTES.with(Cell::get)
}

// Measured: 4838 bytes, initialised and after 20 s (3.4x below this).
const MAX_INSTANCE_BYTES: i64 = 16 * 1024;

fn outputs() -> Vec<u32> {
    (0u32..)
        .zip(VARIABLES)
        .filter(|(_, v)| v.causality == Causality::Output && v.var_type == VarType::Real)
        .map(|(vr, _)| vr)
        .collect()
}

/// An initialised instance for 20 s with `mount` (1 bolted, 2 MRE), logging off.
unsafe fn started(mount: i32) -> fmi2Component {
    let guid = guid();
    unsafe {
        let c = fmi2Instantiate(
            c"alloc".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            std::ptr::null(),
            &NO_LOGGER,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 20.0), fmi2Status::OK);
        let vr = model_description::HALF_CAR.vr(Var::Mount).unwrap();
        assert_eq!(fmi2SetInteger(c, &vr, 1, &mount), fmi2Status::OK);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2Status::OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2Status::OK);
        c
    }
}

/// The front mount's current command, a Real input (acts only with
/// control.mode = external; set every step as a coupled master would).
fn an_input() -> u32 {
    model_description::HALF_CAR.vr(Var::MountFrontCurrentCommand).unwrap()
}

/// Step `k` of `h` seconds after setting an input, and a read of every output.
unsafe fn step(c: fmi2Component, k: u32, h: f64, refs: &[u32], values: &mut [f64]) {
    unsafe {
        assert_eq!(fmi2SetReal(c, &an_input(), 1, &1.5), fmi2Status::OK);
        assert_eq!(fmi2DoStep(c, f64::from(k) * h, h, 1), fmi2Status::OK);
        assert_eq!(
            fmi2GetReal(c, refs.as_ptr(), refs.len(), values.as_mut_ptr()),
            fmi2Status::OK
        );
    }
}

/// Steps that allocated, as (index, allocations), over 20 s at `h`.
unsafe fn allocating_steps(c: fmi2Component, h: f64) -> (u32, Vec<(u32, u64)>) {
    let refs = outputs();
    let mut values = vec![0.0; refs.len()];
    let n = (20.0 / h).round() as u32;
    let mut found = Vec::new();
    for k in 0..n {
        let before = allocations();
        unsafe { step(c, k, h, &refs, &mut values) };
        let during = allocations() - before;
        if during > 0 {
            found.push((k, during));
        }
    }
    (n, found)
}

/// Where step `k` allocates: the run repeated up to it, with backtraces on.
unsafe fn where_step_allocates(mount: i32, h: f64, k: u32) -> Vec<String> {
    let refs = outputs();
    let mut values = vec![0.0; refs.len()];
    unsafe {
        let c = started(mount);
        for j in 0..k {
            step(c, j, h, &refs, &mut values);
        }
        TRAPPED.lock().unwrap().clear();
        TRAPPING.with(|t| t.set(true));
        step(c, k, h, &refs, &mut values);
        TRAPPING.with(|t| t.set(false));
        fmi2FreeInstance(c);
    }
    std::mem::take(&mut *TRAPPED.lock().unwrap())
}

fn report(name: &str, json: String) {
    println!("allocations: {name}: {json}");
    if let Some(dir) = std::env::var_os("MRBD_BENCH_OUT") {
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            std::path::Path::new(&dir).join(format!("allocations_{name}.json")),
            json,
        )
        .unwrap();
    }
}

#[test]
fn an_instance_holds_less_than_16_kib_of_heap_and_frees_it_all() {
    unsafe {
        let before = live_bytes();
        let c = started(2);
        let initialised = live_bytes() - before;
        let (_, _) = allocating_steps(c, 1e-2);
        let stepped = live_bytes() - before;
        fmi2Terminate(c);
        fmi2FreeInstance(c);
        let after_free = live_bytes() - before;
        report(
            "instance",
            format!("{{\"bytes_initialised\": {initialised}, \"bytes_after_20s\": {stepped}, \"bytes_after_free\": {after_free}}}"),
        );
        assert!(initialised > 0, "an instance must live on the heap");
        assert!(
            initialised < MAX_INSTANCE_BYTES,
            "an initialised instance holds {initialised} bytes"
        );
        assert!(
            stepped < MAX_INSTANCE_BYTES,
            "after 20 s an instance holds {stepped} bytes"
        );
        assert_eq!(after_free, 0, "fmi2FreeInstance left {after_free} bytes behind");
    }
}

#[test]
fn set_real_do_step_and_get_real_never_allocate() {
    let mut failures = Vec::new();
    for (label, mount, h) in [("MRE 2 A", 2, 1e-3), ("MRE 2 A", 2, 1e-2), ("bolted", 1, 1e-3)] {
        unsafe {
            let c = started(mount);
            let (steps, found) = allocating_steps(c, h);
            fmi2FreeInstance(c);
            let total: u64 = found.iter().map(|(_, n)| n).sum();
            let time = |k: u32| f64::from(k + 1) * h;
            let at: Vec<String> = found.iter().map(|&(k, n)| format!("[{:.6}, {n}]", time(k))).collect();
            report(
                &format!("steps_{}_{}ms", label.replace(' ', "_"), h * 1e3),
                format!(
                    "{{\"label\": \"{label}\", \"step_s\": {h:e}, \"steps\": {steps}, \"allocations\": {total}, \
                     \"per_step\": {:e}, \"allocating_steps\": [{}]}}",
                    total as f64 / f64::from(steps),
                    at.join(", ")
                ),
            );
            if let Some(&(k, n)) = found.first() {
                let mut sites = where_step_allocates(mount, h, k);
                sites.dedup();
                sites.truncate(3);
                failures.push(format!(
                    "{label} at {h} s steps: {total} allocation(s) in {} of {steps} steps; the first, \
                     {n} in the step ending at t = {:.6} s, from: {}",
                    found.len(),
                    time(k),
                    sites.join(" | ")
                ));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "fmi2SetReal + fmi2DoStep + fmi2GetReal allocated:\n{}",
        failures.join("\n")
    );
}

/// An ISO 8608 road fills its table's chunks while stepping, into the cache
/// allocated at instantiation: 20 s at 60 km/h (333 m of road) without an allocation.
#[test]
fn an_iso_road_never_allocates_while_stepping() {
    unsafe {
        let c = fmi2Instantiate(
            c"alloc".as_ptr(),
            fmi2CoSimulation,
            guid().as_ptr(),
            std::ptr::null(),
            &NO_LOGGER,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 20.0), fmi2Status::OK);
        let md = &model_description::HALF_CAR;
        let (profile, speed) = (md.vr(Var::RoadProfile).unwrap(), md.vr(Var::Speed).unwrap());
        assert_eq!(fmi2SetInteger(c, &profile, 1, &2), fmi2Status::OK);
        assert_eq!(fmi2SetReal(c, &speed, 1, &(60.0 / 3.6)), fmi2Status::OK);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2Status::OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2Status::OK);
        let (steps, found) = allocating_steps(c, 1e-3);
        fmi2FreeInstance(c);
        let first = &found[..found.len().min(5)];
        assert!(
            found.is_empty(),
            "{} of {steps} steps allocated, first (step, allocations): {first:?}",
            found.len()
        );
    }
}

/// An initialised Model Exchange instance (MRE 2 A) in continuous-time mode,
/// and the time of its next event.
unsafe fn started_model_exchange() -> (fmi2Component, Option<f64>) {
    let guid = guid();
    unsafe {
        let c = fmi2Instantiate(
            c"alloc-me".as_ptr(),
            fmi2ModelExchange,
            guid.as_ptr(),
            std::ptr::null(),
            &NO_LOGGER,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 20.0), fmi2Status::OK);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2Status::OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2Status::OK);
        let next = settle_events(c);
        assert_eq!(fmi2EnterContinuousTimeMode(c), fmi2Status::OK);
        (c, next)
    }
}

/// The event iteration of event mode; the next time event, if any.
unsafe fn settle_events(c: fmi2Component) -> Option<f64> {
    let mut info = fmi2EventInfo {
        newDiscreteStatesNeeded: 1,
        terminateSimulation: 0,
        nominalsOfContinuousStatesChanged: 0,
        valuesOfContinuousStatesChanged: 0,
        nextEventTimeDefined: 0,
        nextEventTime: 0.0,
    };
    while info.newDiscreteStatesNeeded != 0 {
        assert_eq!(unsafe { fmi2NewDiscreteStates(c, &mut info) }, fmi2Status::OK);
    }
    (info.nextEventTimeDefined != 0).then_some(info.nextEventTime)
}

/// What a host solver calls per right-hand side: time, states, an input, derivatives.
unsafe fn derivatives(c: fmi2Component, t: f64, x: &[f64], dx: &mut [f64]) {
    unsafe {
        assert_eq!(fmi2SetTime(c, t), fmi2Status::OK);
        assert_eq!(fmi2SetReal(c, &an_input(), 1, &1.5), fmi2Status::OK);
        assert_eq!(fmi2SetContinuousStates(c, x.as_ptr(), x.len()), fmi2Status::OK);
        assert_eq!(fmi2GetDerivatives(c, dx.as_mut_ptr(), dx.len()), fmi2Status::OK);
    }
}

#[test]
fn model_exchange_calls_never_allocate() {
    // A classic RK4 host at 1 ms over 5 s (20 000 right-hand sides), every
    // output read after each step, the rear tyre's time event handled on the way.
    const H: f64 = 1e-3;
    let nx = model_description::HALF_CAR.states().count();
    let refs = outputs();
    let (mut x, mut dx, mut k) = (
        vec![0.0; nx],
        vec![0.0; nx],
        [vec![0.0; nx], vec![0.0; nx], vec![0.0; nx], vec![0.0; nx]],
    );
    let mut values = vec![0.0; refs.len()];
    unsafe {
        let (c, mut next_event) = started_model_exchange();
        assert!(next_event.is_some(), "the rear tyre's entry is a time event");
        assert_eq!(fmi2GetContinuousStates(c, x.as_mut_ptr(), nx), fmi2Status::OK);
        TRAPPED.lock().unwrap().clear();
        TRAPPING.with(|t| t.set(true));
        let before = allocations();
        let (mut t, mut events) = (0.0, 0);
        while t < 5.0 - 1e-12 {
            let h = next_event.map_or(H, |te| H.min(te - t));
            derivatives(c, t, &x, &mut k[0]);
            let stage = |x: &[f64], k: &[f64], a: f64, out: &mut Vec<f64>| {
                out.clear();
                out.extend(x.iter().zip(k).map(|(xi, ki)| xi + a * ki));
            };
            stage(&x, &k[0], h / 2.0, &mut dx);
            derivatives(c, t + h / 2.0, &dx, &mut k[1]);
            stage(&x, &k[1], h / 2.0, &mut dx);
            derivatives(c, t + h / 2.0, &dx, &mut k[2]);
            stage(&x, &k[2], h, &mut dx);
            derivatives(c, t + h, &dx, &mut k[3]);
            for (i, xi) in x.iter_mut().enumerate() {
                *xi += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
            }
            t += h;
            assert_eq!(fmi2SetTime(c, t), fmi2Status::OK);
            assert_eq!(fmi2SetContinuousStates(c, x.as_ptr(), nx), fmi2Status::OK);
            let (mut enter, mut terminate) = (0, 0);
            assert_eq!(
                fmi2CompletedIntegratorStep(c, 1, &mut enter, &mut terminate),
                fmi2Status::OK
            );
            assert_eq!(
                fmi2GetReal(c, refs.as_ptr(), refs.len(), values.as_mut_ptr()),
                fmi2Status::OK
            );
            if next_event.is_some_and(|te| t >= te) {
                assert_eq!(fmi2EnterEventMode(c), fmi2Status::OK);
                next_event = settle_events(c);
                assert_eq!(fmi2EnterContinuousTimeMode(c), fmi2Status::OK);
                assert_eq!(fmi2GetContinuousStates(c, x.as_mut_ptr(), nx), fmi2Status::OK);
                events += 1;
            }
        }
        let during = allocations() - before;
        TRAPPING.with(|t| t.set(false));
        fmi2FreeInstance(c);
        report(
            "model_exchange",
            format!("{{\"rhs\": 20000, \"events\": {events}, \"allocations\": {during}}}"),
        );
        assert_eq!(events, 1, "the rear tyre's entry");
        assert!(values.iter().all(|v| v.is_finite()) && values.iter().any(|&v| v != 0.0));
        // Counted with backtraces on (capturing one allocates too): the sites, not the count, matter.
        let mut sites = std::mem::take(&mut *TRAPPED.lock().unwrap());
        sites.dedup();
        sites.truncate(3);
        assert_eq!(during, 0, "Model Exchange calls allocated, from: {}", sites.join(" | "));
    }
}

/// FMI 3.0's twins of the calls above, through their own functions.
mod fmi3 {
    use super::{allocations, an_input, outputs, report, TRAPPED, TRAPPING};
    use model_description::{fmi3::TIME_VALUE_REFERENCE, Var, HALF_CAR};
    use MRBDHalfCar::fmi3::*;

    /// An initialised instance for 20 s, logging off.
    unsafe fn started(model_exchange: bool) -> fmi3Instance {
        // SAFETY: forwarded to the caller.
        unsafe { super::common::fmi3_initialized(&HALF_CAR, c"alloc3", model_exchange, 20.0) }
    }

    /// The event iteration of event mode; the next time event, if any.
    unsafe fn settle_events(i: fmi3Instance) -> Option<f64> {
        let (mut again, mut terminate, mut nominals, mut values, mut defined, mut next) =
            (true, false, false, false, false, 0.0);
        while again {
            let status = unsafe {
                fmi3UpdateDiscreteStates(
                    i,
                    &mut again,
                    &mut terminate,
                    &mut nominals,
                    &mut values,
                    &mut defined,
                    &mut next,
                )
            };
            assert_eq!(status, fmi3Status::OK);
        }
        defined.then_some(next)
    }

    /// Every output, an array (modes.frequency) and time: each kind of fmi3GetFloat64.
    unsafe fn read_all(i: fmi3Instance, refs: &[u32], values: &mut [f64], array_and_time: &mut [f64; 7]) {
        let others = [HALF_CAR.vr(Var::ModesFrequency1).unwrap(), TIME_VALUE_REFERENCE];
        unsafe {
            let status = fmi3GetFloat64(i, refs.as_ptr(), refs.len(), values.as_mut_ptr(), values.len());
            assert_eq!(status, fmi3Status::OK);
            let status = fmi3GetFloat64(i, others.as_ptr(), 2, array_and_time.as_mut_ptr(), 7);
            assert_eq!(status, fmi3Status::OK);
        }
    }

    #[test]
    fn fmi3_set_float64_do_step_get_float64_and_model_exchange_never_allocate() {
        const H: f64 = 1e-3;
        let refs = outputs();
        let (mut values, mut array_and_time) = (vec![0.0; refs.len()], [0.0; 7]);
        let nx = HALF_CAR.states().count();
        let (mut x, mut dx) = (vec![0.0; nx], vec![0.0; nx]);
        unsafe {
            // Co-Simulation: 20 s at 1 ms, an input set before and every output read after each step.
            let i = started(false);
            // The mode table (modes.frequency) is computed on its first read: not a per-step cost.
            read_all(i, &refs, &mut values, &mut array_and_time);
            TRAPPED.lock().unwrap().clear();
            TRAPPING.with(|t| t.set(true));
            let before = allocations();
            let steps = (20.0 / H).round() as u32;
            for k in 0..steps {
                let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
                assert_eq!(fmi3SetFloat64(i, &an_input(), 1, &1.5, 1), fmi3Status::OK);
                let t = f64::from(k) * H;
                let status = fmi3DoStep(i, t, H, true, &mut event, &mut terminate, &mut early, &mut last);
                assert_eq!(status, fmi3Status::OK);
                read_all(i, &refs, &mut values, &mut array_and_time);
            }
            let co_simulation = allocations() - before;
            // Instantiation allocates (the instance): not traced.
            TRAPPING.with(|t| t.set(false));
            assert!(
                (array_and_time[6] - 20.0).abs() < 1e-9,
                "time after 20 s: {}",
                array_and_time[6]
            );
            fmi3FreeInstance(i);

            // Model Exchange: an explicit Euler host at 1 ms over 5 s, the rear tyre's time event on the way.
            let (i, mut next_event) = {
                let i = started(true);
                let next = settle_events(i);
                assert_eq!(fmi3EnterContinuousTimeMode(i), fmi3Status::OK);
                (i, next)
            };
            assert!(next_event.is_some(), "the rear tyre's entry is a time event");
            assert_eq!(fmi3GetContinuousStates(i, x.as_mut_ptr(), nx), fmi3Status::OK);
            read_all(i, &refs, &mut values, &mut array_and_time);
            TRAPPING.with(|t| t.set(true));
            let before = allocations();
            let (mut t, mut rhs, mut events) = (0.0, 0, 0);
            while t < 5.0 - 1e-12 {
                let h = next_event.map_or(H, |te| H.min(te - t));
                assert_eq!(fmi3SetTime(i, t), fmi3Status::OK);
                assert_eq!(fmi3SetFloat64(i, &an_input(), 1, &1.5, 1), fmi3Status::OK);
                assert_eq!(fmi3SetContinuousStates(i, x.as_ptr(), nx), fmi3Status::OK);
                assert_eq!(
                    fmi3GetContinuousStateDerivatives(i, dx.as_mut_ptr(), nx),
                    fmi3Status::OK
                );
                read_all(i, &refs, &mut values, &mut array_and_time);
                rhs += 1;
                for (xi, di) in x.iter_mut().zip(&dx) {
                    *xi += h * di;
                }
                t += h;
                if next_event.is_some_and(|te| t >= te) {
                    assert_eq!(fmi3SetTime(i, t), fmi3Status::OK);
                    assert_eq!(fmi3SetContinuousStates(i, x.as_ptr(), nx), fmi3Status::OK);
                    assert_eq!(fmi3EnterEventMode(i), fmi3Status::OK);
                    next_event = settle_events(i);
                    assert_eq!(fmi3EnterContinuousTimeMode(i), fmi3Status::OK);
                    assert_eq!(fmi3GetContinuousStates(i, x.as_mut_ptr(), nx), fmi3Status::OK);
                    events += 1;
                }
            }
            let model_exchange = allocations() - before;
            TRAPPING.with(|t| t.set(false));
            fmi3FreeInstance(i);
            report(
                "fmi3",
                format!(
                    "{{\"steps\": {steps}, \"co_simulation\": {co_simulation}, \"rhs\": {rhs}, \"events\": {events}, \
                     \"model_exchange\": {model_exchange}}}"
                ),
            );
            assert_eq!(events, 1, "the rear tyre's entry");
            assert!(values.iter().all(|v| v.is_finite()) && values.iter().any(|&v| v != 0.0));
            let mut sites = std::mem::take(&mut *TRAPPED.lock().unwrap());
            sites.dedup();
            sites.truncate(3);
            assert_eq!(
                (co_simulation, model_exchange),
                (0, 0),
                "FMI 3.0 calls allocated (Co-Simulation, Model Exchange), from: {}",
                sites.join(" | ")
            );
        }
    }
}
