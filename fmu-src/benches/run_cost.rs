//! CPU time of one 20 s simulation at 1 ms communication steps, through the
//! exported C functions (in-process, as an importer calls them), reading all
//! outputs after every step. Prints the median of several runs.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use model_description::{Causality, VARIABLES};
use std::ffi::c_int;
use std::time::Instant;
use MRBDHalfCar::fmi2::functions::*;
use MRBDHalfCar::fmi2::types::*;

fn run(mount: c_int, current: f64, outputs: &[u32], values: &mut [f64]) -> (f64, f64) {
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let guid = std::ffi::CString::new(model_description::guid::guid(&model_description::HALF_CAR)).unwrap();
    unsafe {
        let c = fmi2Instantiate(c"bench".as_ptr(), fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), &callbacks, 0, 0);
        assert!(!c.is_null());
        fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 20.0);
        let vr = |var| model_description::HALF_CAR.vr(var).unwrap();
        let (mount_vr, current_vr) = (vr(model_description::Var::Mount), vr(model_description::Var::Current));
        fmi2SetInteger(c, &mount_vr, 1, &mount);
        fmi2SetReal(c, &current_vr, 1, &current);
        fmi2EnterInitializationMode(c);
        fmi2ExitInitializationMode(c);
        let start = Instant::now();
        let h = 1e-3;
        for n in 0..20_000 {
            let status = fmi2DoStep(c, f64::from(n) * h, h, 1);
            assert_eq!(status, fmi2Status::OK);
            fmi2GetReal(c, outputs.as_ptr(), outputs.len(), values.as_mut_ptr());
        }
        let seconds = start.elapsed().as_secs_f64();
        let z = values[0];
        fmi2FreeInstance(c);
        (seconds, z)
    }
}

fn main() {
    let outputs: Vec<u32> = (0u32..).zip(VARIABLES).filter(|(_, v)| v.causality == Causality::Output).map(|(vr, _)| vr).collect();
    let mut values = vec![0.0; outputs.len()];
    for (label, mount, current) in [("MRE 2 A", 2, 2.0), ("MRE 1 A", 2, 1.0), ("bolted", 1, 2.0)] {
        let mut times: Vec<f64> = (0..7).map(|_| run(mount, current, &outputs, &mut values).0).collect();
        times.sort_by(f64::total_cmp);
        println!(
            "{label:8}: 20 s simulated at 1 ms steps, {} outputs read per step: median {:.1} ms CPU (min {:.1}, max {:.1})",
            outputs.len(),
            times[3] * 1e3,
            times[0] * 1e3,
            times[6] * 1e3
        );
    }
}
