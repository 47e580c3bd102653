//! The FMI 3.0 ABI in-process, where it differs from FMI 2.0: the adjoint
//! derivative is the directional one transposed, arrays are one reference
//! with nValues elements, `time` reads the instance's time, fmi3DoStep's
//! outputs, enumerations through Int64, and what is refused at
//! instantiation.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use model_description::{fmi3::TIME_VALUE_REFERENCE, ModelInterface, Var, HALF_CAR, PACK};
use std::ffi::CString;
use std::ptr::{null, null_mut};
use MRBDHalfCar::fmi3::*;

mod common;

fn token(model: &ModelInterface) -> CString {
    CString::new(model_description::guid::instantiation_token(model)).unwrap()
}

fn vr(model: &ModelInterface, var: Var) -> u32 {
    model.vr(var).unwrap()
}

unsafe fn model_exchange(model: &ModelInterface) -> fmi3Instance {
    // SAFETY: forwarded to the caller.
    unsafe { common::fmi3_initialized(model, c"me", true, 10.0) }
}

unsafe fn co_simulation(model: &ModelInterface) -> fmi3Instance {
    // SAFETY: forwarded to the caller.
    unsafe { common::fmi3_initialized(model, c"cs", false, 10.0) }
}

#[test]
fn the_adjoint_derivative_is_the_directional_derivative_transposed() {
    // MRBDPack in continuous-time mode at a state off rest, moved by its chassis inputs.
    let unknowns: Vec<u32> = [Var::PackForce, Var::PackMoment, Var::BatteryA, Var::MountFrontForce]
        .iter()
        .map(|&v| vr(&PACK, v))
        .collect();
    let knowns: Vec<u32> = [
        Var::ChassisZ,
        Var::ChassisV,
        Var::ChassisTheta,
        Var::ChassisOmega,
        Var::BatteryZ,
        Var::BatteryV,
    ]
    .iter()
    .map(|&v| vr(&PACK, v))
    .collect();
    unsafe {
        let i = model_exchange(&PACK);
        assert_eq!(fmi3EnterContinuousTimeMode(i), fmi3Status::OK);
        let mut n = 0;
        assert_eq!(fmi3GetNumberOfContinuousStates(i, &mut n), fmi3Status::OK);
        let mut x = vec![0.0; n];
        assert_eq!(fmi3GetContinuousStates(i, x.as_mut_ptr(), n), fmi3Status::OK);
        for (k, xk) in x.iter_mut().enumerate() {
            *xk += 1e-3 * (k as f64 + 1.0).sin();
        }
        assert_eq!(fmi3SetContinuousStates(i, x.as_ptr(), n), fmi3Status::OK);
        let inputs = [0.01, 0.05, 0.002, -0.01];
        let input_refs: Vec<u32> = knowns[..4].to_vec();
        assert_eq!(
            fmi3SetFloat64(i, input_refs.as_ptr(), 4, inputs.as_ptr(), 4),
            fmi3Status::OK
        );
        // J column by column from directional derivatives.
        let (nu, nk) = (unknowns.len(), knowns.len());
        let mut jacobian = vec![vec![0.0; nk]; nu];
        for k in 0..nk {
            let mut column = vec![0.0; nu];
            let status = fmi3GetDirectionalDerivative(
                i,
                unknowns.as_ptr(),
                nu,
                &knowns[k],
                1,
                &1.0,
                1,
                column.as_mut_ptr(),
                nu,
            );
            assert_eq!(status, fmi3Status::OK);
            for u in 0..nu {
                jacobian[u][k] = column[u];
            }
        }
        assert!(
            jacobian.iter().flatten().any(|&j| j.abs() > 1.0),
            "a Jacobian that is not trivially zero"
        );
        let seed = [0.7, -1.3, 2.1, 0.4];
        let mut adjoint = vec![0.0; nk];
        let status = fmi3GetAdjointDerivative(
            i,
            unknowns.as_ptr(),
            nu,
            knowns.as_ptr(),
            nk,
            seed.as_ptr(),
            nu,
            adjoint.as_mut_ptr(),
            nk,
        );
        assert_eq!(status, fmi3Status::OK);
        for k in 0..nk {
            let expected: f64 = (0..nu).map(|u| seed[u] * jacobian[u][k]).sum();
            // The same dual-number evaluations summed the same way: equal to rounding.
            // Measured: equal bit for bit; a rounding allowance.
            assert!(
                (adjoint[k] - expected).abs() <= 1e-12 * expected.abs().max(1.0),
                "known {k}: {} != {expected}",
                adjoint[k]
            );
        }
        // nSeed must be the unknowns' count for the adjoint (it is the knowns' for the directional one).
        let status = fmi3GetAdjointDerivative(
            i,
            unknowns.as_ptr(),
            nu,
            knowns.as_ptr(),
            nk,
            seed.as_ptr(),
            nk,
            adjoint.as_mut_ptr(),
            nk,
        );
        assert_eq!(status, fmi3Status::Error);
        fmi3FreeInstance(i);
    }
}

#[test]
fn an_array_is_one_reference_with_all_its_elements_and_time_is_the_instance_s() {
    let first = vr(&HALF_CAR, Var::ModesFrequency1);
    unsafe {
        let i = co_simulation(&HALF_CAR);
        let mut modes = [0.0; 6];
        assert_eq!(fmi3GetFloat64(i, &first, 1, modes.as_mut_ptr(), 6), fmi3Status::OK);
        assert!(modes.windows(2).all(|w| w[0] <= w[1]) && modes[0] > 0.5, "{modes:?}");
        // The FMI 2.0 rows of the same binary hold the same values.
        let rows: Vec<u32> = (first..first + 6).collect();
        let mut fmi2 = [0.0; 6];
        let cs = instance_fmi2();
        assert_eq!(
            MRBDHalfCar::fmi2::fmi2GetReal(cs, rows.as_ptr(), 6, fmi2.as_mut_ptr()),
            MRBDHalfCar::fmi2::fmi2Status::OK
        );
        MRBDHalfCar::fmi2::fmi2FreeInstance(cs);
        assert_eq!(modes, fmi2);
        fmi3FreeInstance(i);
        // nValues must match, and an element's own FMI 2.0 reference is no FMI 3.0 reference.
        for (refs, n) in [(first, 5), (first + 1, 1)] {
            let i = co_simulation(&HALF_CAR);
            assert_eq!(
                fmi3GetFloat64(i, &refs, 1, modes.as_mut_ptr(), n),
                fmi3Status::Error,
                "{refs} with nValues {n}"
            );
            fmi3FreeInstance(i);
        }
        let i = co_simulation(&HALF_CAR);
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, 0.0);
        for k in 0..500 {
            let status = fmi3DoStep(
                i,
                f64::from(k) * 1e-3,
                1e-3,
                false,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            );
            assert_eq!(status, fmi3Status::OK);
        }
        assert_eq!((event, terminate, early), (false, false, false));
        assert!((last - 0.5).abs() < 1e-12, "lastSuccessfulTime {last}");
        let mut t = 0.0;
        assert_eq!(fmi3GetFloat64(i, &TIME_VALUE_REFERENCE, 1, &mut t, 1), fmi3Status::OK);
        assert_eq!(t, last);
        assert_eq!(fmi3SetFloat64(i, &TIME_VALUE_REFERENCE, 1, &1.0, 1), fmi3Status::Error);
        fmi3FreeInstance(i);
    }
}

/// An initialised FMI 2.0 Co-Simulation instance of MRBDHalfCar.
unsafe fn instance_fmi2() -> MRBDHalfCar::fmi2::fmi2Component {
    use MRBDHalfCar::fmi2::*;
    let guid = CString::new(model_description::guid::guid(&HALF_CAR)).unwrap();
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    };
    unsafe {
        let c = fmi2Instantiate(
            c"fmi2".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            null(),
            &callbacks,
            0,
            0,
        );
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 10.0), fmi2Status::OK);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2Status::OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2Status::OK);
        c
    }
}

#[test]
fn enumerations_are_int64_and_integers_int32() {
    let (mount, n_pad) = (vr(&HALF_CAR, Var::Mount), vr(&HALF_CAR, Var::MreNPad));
    unsafe {
        let i = common::fmi3_instantiate(&HALF_CAR, c"cs", false);
        assert_eq!(fmi3SetInt64(i, &mount, 1, &1, 1), fmi3Status::OK);
        assert_eq!(
            fmi3EnterInitializationMode(i, false, 0.0, 0.0, false, 0.0),
            fmi3Status::OK
        );
        let (mut m, mut p) = (0i64, 0i32);
        assert_eq!(fmi3GetInt64(i, &mount, 1, &mut m, 1), fmi3Status::OK);
        assert_eq!(fmi3GetInt32(i, &n_pad, 1, &mut p, 1), fmi3Status::OK);
        assert_eq!((m, p), (1, 2));
        let mut wrong = 0i32;
        assert_eq!(
            fmi3GetInt32(i, &mount, 1, &mut wrong, 1),
            fmi3Status::Error,
            "an enumeration is not an Int32"
        );
        fmi3FreeInstance(i);
        let i = common::fmi3_instantiate(&HALF_CAR, c"cs", false);
        assert_eq!(
            fmi3SetInt64(i, &mount, 1, &(1i64 << 40), 1),
            fmi3Status::Error,
            "a value beyond the enumeration"
        );
        fmi3FreeInstance(i);
    }
}

#[test]
fn what_is_not_provided_is_refused_at_instantiation() {
    let token = token(&HALF_CAR);
    unsafe {
        let event_mode = fmi3InstantiateCoSimulation(
            c"cs".as_ptr(),
            token.as_ptr(),
            null(),
            false,
            false,
            true,
            false,
            null(),
            0,
            null_mut(),
            None,
            None,
        );
        assert!(event_mode.is_null(), "eventModeUsed with hasEventMode=\"false\"");
        let scheduled = fmi3InstantiateScheduledExecution(
            c"se".as_ptr(),
            token.as_ptr(),
            null(),
            false,
            false,
            null_mut(),
            None,
            None,
            None,
            None,
        );
        assert!(scheduled.is_null());
        let fmi2_guid = CString::new(model_description::guid::guid(&HALF_CAR)).unwrap();
        let wrong = fmi3InstantiateModelExchange(
            c"me".as_ptr(),
            fmi2_guid.as_ptr(),
            null(),
            false,
            false,
            null_mut(),
            None,
        );
        assert!(wrong.is_null(), "the FMI 2.0 GUID is not the instantiation token");
    }
}
