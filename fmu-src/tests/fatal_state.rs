//! The fatal state, in both standards and both interfaces. No importer's
//! call reaches it any more (every inconsistency that once led there is an
//! error now), so a fault is injected: a panic inside the common frame, as
//! a bug in the model would raise. The frame must return fatal, after which
//! every function but the free is refused with an error and the instance
//! stays fatal ("It is not possible to call any other function", FMI 2.0,
//! 2.1.3; FMI 3.0, 2.2.3), and the free still frees.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::{guid, NO_LOGGER};
use model_description::{Var, HALF_CAR};
use std::ffi::CString;
use std::ptr::{null, null_mut};
use MRBDHalfCar::abi::frame;
use MRBDHalfCar::abi::status::Status;
use MRBDHalfCar::instance::{Instance, Mode};
use MRBDHalfCar::{fmi2, fmi3};

fn mode(c: *mut std::ffi::c_void) -> Mode {
    // SAFETY: a live instance of this binary.
    unsafe { (*c.cast::<Instance>()).mode }
}

/// Every function of one standard through the real frame with a body that
/// would succeed: each must be refused (the free is not a frame call).
fn every_function_is_refused<S: frame::Standard>(c: *mut std::ffi::c_void, all: &[S::Function], free: S::Function)
where
    S::Function: PartialEq + Copy + std::fmt::Debug,
{
    for &f in all.iter().filter(|&&f| f != free) {
        // SAFETY: a live instance of this binary.
        let status = unsafe { frame::call::<S>(c, f, |_| Ok(())) };
        assert_eq!(status, Status::Error, "{f:?} in the fatal state");
        assert_eq!(mode(c), Mode::Fatal, "{f:?} left the fatal state");
    }
}

fn inject_fault<S: frame::Standard>(c: *mut std::ffi::c_void, f: S::Function) {
    // SAFETY: a live instance of this binary.
    let status = unsafe { frame::call::<S>(c, f, |_| panic!("injected fault")) };
    assert_eq!(status, Status::Fatal);
    assert_eq!(mode(c), Mode::Fatal);
}

#[test]
fn fmi2_fatal_refuses_everything_but_free() {
    use fmi2::state::{Fmi2, Function};
    use fmi2::*;
    for kind in [fmi2CoSimulation, fmi2ModelExchange] {
        let name = CString::new("fatal").unwrap();
        // SAFETY: the FMI 2.0 calling sequence with valid arguments.
        unsafe {
            let c = fmi2Instantiate(name.as_ptr(), kind, guid().as_ptr(), null(), &NO_LOGGER, 0, 0);
            assert!(!c.is_null());
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2Status::OK);
            assert_eq!(fmi2EnterInitializationMode(c), fmi2Status::OK);
            assert_eq!(fmi2ExitInitializationMode(c), fmi2Status::OK);
            inject_fault::<Fmi2>(c, Function::GetReal);
            // The exported functions themselves, with valid arguments.
            let vr = HALF_CAR.vr(Var::BatteryZ).unwrap();
            let mut x = f64::NAN;
            assert_eq!(fmi2GetReal(c, &vr, 1, &mut x), fmi2Status::Error);
            assert!(x.is_nan(), "nothing written");
            assert_eq!(fmi2Reset(c), fmi2Status::Error);
            assert_eq!(fmi2Terminate(c), fmi2Status::Error);
            let mut state = null_mut();
            assert_eq!(fmi2GetFMUstate(c, &mut state), fmi2Status::Error);
            assert!(state.is_null());
            if kind == fmi2CoSimulation {
                assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 1), fmi2Status::Error);
            } else {
                assert_eq!(fmi2SetTime(c, 1e-3), fmi2Status::Error);
            }
            every_function_is_refused::<Fmi2>(c, Function::ALL, Function::FreeInstance);
            fmi2FreeInstance(c);
        }
    }
}

#[test]
fn fmi3_fatal_refuses_everything_but_free() {
    use fmi3::state::{Fmi3, Function};
    use fmi3::*;
    for cs in [true, false] {
        // SAFETY: the FMI 3.0 calling sequence with valid arguments.
        unsafe {
            let i = common::fmi3_initialized(&HALF_CAR, c"fatal", !cs, 10.0);
            inject_fault::<Fmi3>(i, Function::GetFloat64);
            let vr = HALF_CAR.vr(Var::BatteryZ).unwrap();
            let mut x = f64::NAN;
            assert_eq!(fmi3GetFloat64(i, &vr, 1, &mut x, 1), fmi3Status::Error);
            assert!(x.is_nan(), "nothing written");
            assert_eq!(fmi3Reset(i), fmi3Status::Error);
            let mut state = null_mut();
            assert_eq!(fmi3GetFMUState(i, &mut state), fmi3Status::Error);
            assert!(state.is_null());
            every_function_is_refused::<Fmi3>(i, Function::ALL, Function::FreeInstance);
            fmi3FreeInstance(i);
        }
    }
}
