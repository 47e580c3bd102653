//! The C ABI under stress, called in-process as an importer would: FMU
//! state serialisation round trips, random and corrupted inputs, and many
//! instances on many threads.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::{guid, NO_LOGGER};
use model_description::{Causality, Var, VarType, VARIABLES};
use std::ffi::{c_int, CString};
use MRBDHalfCar::fmi2::*;

/// xorshift64*: a tiny deterministic generator, enough to drive fuzzing.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn real(&mut self) -> f64 {
        match self.below(8) {
            0 => f64::NAN,
            1 => f64::INFINITY * if self.below(2) == 0 { 1.0 } else { -1.0 },
            2 => f64::from_bits(self.next()),
            3 => 0.0,
            _ => (self.below(2_000_001) as f64 - 1e6) * 1e-4,
        }
    }
}

unsafe fn instantiate(name: &str) -> fmi2Component {
    let name = CString::new(name).unwrap();
    let c = unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            fmi2CoSimulation,
            guid().as_ptr(),
            std::ptr::null(),
            &NO_LOGGER,
            0,
            0,
        )
    };
    assert!(!c.is_null());
    c
}

/// An initialised instance of the default scenario at a given speed.
unsafe fn started(name: &str, speed: f64) -> fmi2Component {
    unsafe { start(instantiate(name), speed) }
}

/// Initialises an instantiated (or reset) instance at a given speed.
unsafe fn start(c: fmi2Component, speed: f64) -> fmi2Component {
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2Status::OK);
        let vr = model_description::HALF_CAR.vr(Var::Speed).unwrap();
        assert_eq!(fmi2SetReal(c, &vr, 1, &speed), fmi2Status::OK);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2Status::OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2Status::OK);
        c
    }
}

fn output_refs() -> Vec<u32> {
    (0u32..)
        .zip(VARIABLES)
        .filter(|(_, v)| v.causality == Causality::Output && v.var_type == VarType::Real)
        .map(|(vr, _)| vr)
        .collect()
}

/// Steps `c` from `t0` in `n` steps of `h` and returns all outputs after each.
unsafe fn run(c: fmi2Component, t0: f64, n: u32, h: f64) -> Vec<f64> {
    let refs = output_refs();
    let mut all = vec![];
    for k in 0..n {
        let t = t0 + f64::from(k) * h;
        assert_eq!(unsafe { fmi2DoStep(c, t, h, 0) }, fmi2Status::OK);
        let mut values = vec![0.0; refs.len()];
        assert_eq!(
            unsafe { fmi2GetReal(c, refs.as_ptr(), refs.len(), values.as_mut_ptr()) },
            fmi2Status::OK
        );
        all.extend(values);
    }
    all
}

unsafe fn serialize(c: fmi2Component, state: fmi2FMUstate) -> Vec<u8> {
    unsafe {
        let mut size = 0usize;
        assert_eq!(fmi2SerializedFMUstateSize(c, state, &mut size), fmi2Status::OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(
            fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr().cast(), size),
            fmi2Status::OK
        );
        bytes
    }
}

#[test]
fn a_restored_state_continues_bit_identically_in_place_and_in_a_new_instance() {
    unsafe {
        let c = started("replay", 20.0 / 3.6);
        run(c, 0.0, 500, 1e-2); // to t = 5 s
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut state), fmi2Status::OK);
        let first = run(c, 5.0, 500, 1e-2);
        assert_eq!(fmi2SetFMUstate(c, state), fmi2Status::OK);
        let again = run(c, 5.0, 500, 1e-2);
        assert_eq!(first, again);

        let bytes = serialize(c, state);
        let fresh = instantiate("fresh");
        let mut restored: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(fresh, bytes.as_ptr().cast(), bytes.len(), &mut restored),
            fmi2Status::OK
        );
        assert_eq!(fmi2SetFMUstate(fresh, restored), fmi2Status::OK);
        let elsewhere = run(fresh, 5.0, 500, 1e-2);
        assert_eq!(first, elsewhere);
        // Serialising the restored state gives the same bytes.
        assert_eq!(serialize(fresh, restored), bytes);

        for (inst, mut s) in [(c, state), (fresh, restored)] {
            assert_eq!(fmi2FreeFMUstate(inst, &mut s), fmi2Status::OK);
            assert!(s.is_null());
        }
        fmi2FreeInstance(c);
        fmi2FreeInstance(fresh);
    }
}

/// Re-seals mutated bytes (length and checksum) so the fuzzer reaches the parser.
fn reseal(bytes: &mut [u8]) {
    if bytes.len() < 28 {
        return;
    }
    let n = bytes.len() as u64;
    bytes[12..20].copy_from_slice(&n.to_le_bytes());
    let end = bytes.len() - 8;
    let sum = bytes[..end].iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    bytes[end..].copy_from_slice(&sum.to_le_bytes());
}

#[test]
fn corrupted_truncated_and_foreign_state_bytes_are_refused_without_crashing() {
    unsafe {
        let c = started("fuzz-state", 30.0 / 3.6);
        run(c, 0.0, 100, 1e-2);
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut state), fmi2Status::OK);
        let good = serialize(c, state);
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let (mut refused, mut accepted) = (0, 0);
        for case in 0..20_000 {
            let mut bytes = good.clone();
            match case % 5 {
                0 => bytes.truncate(rng.below(good.len() as u64) as usize),
                1 => {
                    let i = rng.below(bytes.len() as u64) as usize;
                    bytes[i] ^= 1 << rng.below(8);
                }
                2 => bytes = (0..rng.below(600)).map(|_| rng.next() as u8).collect(),
                _ => {
                    // Past the checksum: random words in the payload.
                    for _ in 0..1 + rng.below(4) {
                        let i = 24 + 38 + 8 * rng.below(((good.len() - 70) / 8) as u64) as usize;
                        bytes[i..i + 8].copy_from_slice(&rng.real().to_le_bytes());
                    }
                    reseal(&mut bytes);
                }
            }
            let fresh = instantiate("fuzz-target");
            let mut restored: fmi2FMUstate = std::ptr::null_mut();
            let status = fmi2DeSerializeFMUstate(fresh, bytes.as_ptr().cast(), bytes.len(), &mut restored);
            match status {
                fmi2Status::OK => {
                    accepted += 1;
                    // Whatever was accepted must be usable or refused cleanly, never crash.
                    if fmi2SetFMUstate(fresh, restored) == fmi2Status::OK {
                        let t = 1.0;
                        let s = fmi2DoStep(fresh, t, 1e-2, 0);
                        assert!(matches!(s, fmi2Status::OK | fmi2Status::Error), "{s:?}");
                    }
                    fmi2FreeFMUstate(fresh, &mut restored);
                }
                fmi2Status::Error => refused += 1,
                other => panic!("case {case}: {other:?}"),
            }
            fmi2FreeInstance(fresh);
        }
        eprintln!("state fuzzing: 20000 cases, {refused} refused, {accepted} accepted");
        assert!(refused > 10_000, "{refused}");
        fmi2FreeFMUstate(c, &mut state);
        fmi2FreeInstance(c);
    }
}

#[test]
fn random_get_and_set_calls_never_crash_and_errors_are_sticky() {
    unsafe {
        let mut rng = Rng(0x1234_5678_9abc_def1);
        let mut statuses = [0usize; 6];
        let current = model_description::HALF_CAR.vr(Var::Current).unwrap();
        let battery_z = model_description::HALF_CAR.vr(Var::BatteryZ).unwrap();
        let mut sticky_checks = 0;
        for round in 0..400 {
            let running = round % 2 == 1;
            let c = if running {
                started("fuzz-vars", 10.0)
            } else {
                instantiate("fuzz-vars")
            };
            // The instance's time, to tell a step refused for the error state
            // from one refused for its communication point.
            let mut time = 0.0;
            for _ in 0..50 {
                let vr = rng.below(VARIABLES.len() as u64 + 20) as u32;
                let status = match rng.below(6) {
                    0 => {
                        let x = rng.real();
                        fmi2SetReal(c, &vr, 1, &x)
                    }
                    1 => {
                        let x = rng.next() as c_int;
                        fmi2SetInteger(c, &vr, 1, &x)
                    }
                    2 => {
                        let mut x = 0.0;
                        fmi2GetReal(c, &vr, 1, &mut x)
                    }
                    3 => {
                        let mut x: c_int = 0;
                        fmi2GetInteger(c, &vr, 1, &mut x)
                    }
                    4 => {
                        // Invalid sizes, or valid ones short enough to keep the test fast.
                        let h = rng.real();
                        let h = if h > 0.0 && h.is_finite() { h.min(0.1) } else { h };
                        let status = fmi2DoStep(c, 0.0, h, 0);
                        if status == fmi2Status::OK {
                            time += h;
                        }
                        status
                    }
                    _ => fmi2SetReal(c, &vr, 1, std::ptr::null()),
                };
                statuses[status as usize] += 1;
                if status == fmi2Status::Error {
                    // After an error only a few calls are accepted. Setting a valid
                    // current is accepted in every state before the error, a step
                    // from the instance's time in step mode: neither is now.
                    assert_eq!(fmi2SetReal(c, &current, 1, &1.0), fmi2Status::Error);
                    if running {
                        assert_eq!(fmi2DoStep(c, time, 1e-3, 0), fmi2Status::Error);
                        // Reading is still accepted.
                        let mut z = f64::NAN;
                        assert_eq!(fmi2GetReal(c, &battery_z, 1, &mut z), fmi2Status::OK);
                        assert!(z.is_finite());
                    }
                    sticky_checks += 1;
                    assert_eq!(fmi2Reset(c), fmi2Status::OK);
                    time = 0.0;
                    if running {
                        assert_eq!(fmi2EnterInitializationMode(c), fmi2Status::OK);
                        assert_eq!(fmi2ExitInitializationMode(c), fmi2Status::OK);
                    }
                }
                assert!(matches!(status, fmi2Status::OK | fmi2Status::Error), "{status:?}");
            }
            fmi2FreeInstance(c);
        }
        eprintln!(
            "variable fuzzing: 20000 calls, {} OK, {} errors",
            statuses[0], statuses[3]
        );
        // Measured: 2273 OK, 17727 errors (fixed by the seed); the lower
        // bounds only make sure both outcomes are exercised.
        assert!(statuses[0] > 500 && statuses[3] > 1000, "{statuses:?}");
        assert_eq!(sticky_checks, statuses[3]);
    }
}

#[test]
fn sixty_four_instances_on_threads_equal_sequential_runs() {
    let speeds: Vec<f64> = (0..64).map(|i| 1.0 + f64::from(i) * 0.15).collect();
    let one = |speed: f64| unsafe {
        let c = started("thread", speed);
        let out = run(c, 0.0, 200, 1e-2);
        fmi2FreeInstance(c);
        out
    };
    let sequential: Vec<Vec<f64>> = speeds.iter().map(|&s| one(s)).collect();
    let threaded: Vec<Vec<f64>> = std::thread::scope(|scope| {
        let handles: Vec<_> = speeds
            .chunks(8)
            .map(|chunk| scope.spawn(move || chunk.iter().map(|&s| one(s)).collect::<Vec<_>>()))
            .collect();
        handles.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(sequential, threaded);
}

#[test]
fn integer_and_enumeration_types_are_told_apart_from_reals() {
    unsafe {
        let c = instantiate("types");
        for (vr, v) in (0u32..).zip(VARIABLES) {
            let (mut x, mut i) = (0.0, 0 as c_int);
            let real = fmi2GetReal(c, &vr, 1, &mut x);
            fmi2Reset(c);
            let int = fmi2GetInteger(c, &vr, 1, &mut i);
            fmi2Reset(c);
            // A state check, not a type check: reading before initialisation is not allowed at all.
            assert_eq!((real, int), (fmi2Status::Error, fmi2Status::Error), "{}", v.name);
        }
        fmi2FreeInstance(c);
        // Running, each getter serves exactly the variables of its own type
        // (Integer and Enumeration share fmi2GetInteger), and neither serves the other's.
        let s = started("types-2", 5.0);
        let (mut reals, mut integers) = (0, 0);
        for (vr, v) in (0u32..).zip(VARIABLES) {
            let is_real = v.var_type == VarType::Real;
            let (mut x, mut i) = (f64::NAN, c_int::MIN);
            let real = fmi2GetReal(s, &vr, 1, &mut x);
            if real != fmi2Status::OK {
                // The refusal is an error, which the instance keeps: start again.
                assert_eq!(fmi2Reset(s), fmi2Status::OK);
                start(s, 5.0);
            }
            let int = fmi2GetInteger(s, &vr, 1, &mut i);
            if int != fmi2Status::OK {
                assert_eq!(fmi2Reset(s), fmi2Status::OK);
                start(s, 5.0);
            }
            assert_eq!(
                (real, int),
                if is_real {
                    (fmi2Status::OK, fmi2Status::Error)
                } else {
                    (fmi2Status::Error, fmi2Status::OK)
                },
                "{}",
                v.name
            );
            if is_real {
                reals += 1;
                assert!(x.is_finite(), "{} = {x}", v.name);
            } else {
                integers += 1;
                // A parameter reads back its start; a count (validity.*) starts at 0.
                let expected = if v.causality == Causality::Output {
                    Some(0)
                } else {
                    v.start.map(|x| x as c_int)
                };
                assert_eq!(expected, Some(i), "{}", v.name);
            }
        }
        assert!(
            reals >= 100 && integers >= 5,
            "{reals} Real, {integers} Integer/Enumeration variables"
        );
        fmi2FreeInstance(s);
    }
}

/// Every FMU, each with its own state layout, takes back the state it serialised after stepping
/// (a range check once read every state through MRBDHalfCar's table and refused the full car's).
#[test]
fn every_model_restores_its_own_stepped_state() {
    for model in model_description::MODELS {
        let guid = CString::new(MRBDHalfCar::guid::of(model)).unwrap();
        let refs: Vec<u32> = (0u32..)
            .zip(model.variables)
            .filter(|(_, v)| v.causality == Causality::Output && v.var_type == VarType::Real)
            .map(|(vr, _)| vr)
            .collect();
        unsafe {
            let make = |name: &str| {
                let name = CString::new(name).unwrap();
                let c = fmi2Instantiate(
                    name.as_ptr(),
                    fmi2CoSimulation,
                    guid.as_ptr(),
                    std::ptr::null(),
                    &NO_LOGGER,
                    0,
                    0,
                );
                assert!(!c.is_null(), "{}", model.identifier);
                assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2Status::OK);
                assert_eq!(fmi2EnterInitializationMode(c), fmi2Status::OK);
                assert_eq!(fmi2ExitInitializationMode(c), fmi2Status::OK);
                c
            };
            let steps = |c: fmi2Component, t0: f64| {
                let mut all = vec![];
                for k in 0..50 {
                    let t = t0 + f64::from(k) * 1e-2;
                    assert_eq!(fmi2DoStep(c, t, 1e-2, 0), fmi2Status::OK, "{}", model.identifier);
                    let mut values = vec![0.0; refs.len()];
                    assert_eq!(
                        fmi2GetReal(c, refs.as_ptr(), refs.len(), values.as_mut_ptr()),
                        fmi2Status::OK
                    );
                    all.extend(values);
                }
                all
            };
            // Each input a different small constant (its value reference times 1 mm, 1 N, 1 mA…),
            // so that a part driven only by its inputs moves, pitches and rolls too.
            let inputs: Vec<(u32, f64)> = (0u32..)
                .zip(model.variables)
                .filter(|(_, v)| v.causality == Causality::Input)
                .map(|(vr, _)| (vr, 1e-3 * f64::from(vr % 7 + 1)))
                .collect();
            let drive = |c: fmi2Component| {
                for &(vr, value) in &inputs {
                    assert_eq!(fmi2SetReal(c, &vr, 1, &value), fmi2Status::OK);
                }
            };
            let c = make("stepped");
            drive(c);
            steps(c, 0.0); // to t = 0.5 s: the car moves, its coils and estimates too
            let mut state: fmi2FMUstate = std::ptr::null_mut();
            assert_eq!(fmi2GetFMUstate(c, &mut state), fmi2Status::OK);
            let bytes = serialize(c, state);
            let first = steps(c, 0.5);
            let fresh = make("fresh");
            let mut restored: fmi2FMUstate = std::ptr::null_mut();
            assert_eq!(
                fmi2DeSerializeFMUstate(fresh, bytes.as_ptr().cast(), bytes.len(), &mut restored),
                fmi2Status::OK,
                "{} refuses its own stepped state",
                model.identifier
            );
            assert_eq!(fmi2SetFMUstate(fresh, restored), fmi2Status::OK);
            // The inputs are part of the state (set again, they would restart their lines).
            assert_eq!(steps(fresh, 0.5), first, "{}", model.identifier);
            for (inst, mut s) in [(c, state), (fresh, restored)] {
                assert_eq!(fmi2FreeFMUstate(inst, &mut s), fmi2Status::OK);
            }
            fmi2FreeInstance(c);
            fmi2FreeInstance(fresh);
        }
    }
}
