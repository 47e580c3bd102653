//! The same packaged binary through its FMI 3.0 functions (one binary
//! exports both standards), looked up by name as an FMI 3.0 importer does,
//! so that a bench can call both standards' twins side by side.

use crate::configurations::StartValues;
use crate::error::Error;
use crate::fmu_library::{symbol, Fmu};
use model_description::fmi3;
use std::ffi::{c_void, CString};
use MRBDHalfCar::fmi3::types::*;

type InstantiateCoSimulation = unsafe extern "C" fn(
    fmi3String,
    fmi3String,
    fmi3String,
    fmi3Boolean,
    fmi3Boolean,
    fmi3Boolean,
    fmi3Boolean,
    *const fmi3ValueReference,
    usize,
    fmi3InstanceEnvironment,
    fmi3LogMessageCallback,
    fmi3IntermediateUpdateCallback,
) -> fmi3Instance;
type InstantiateModelExchange = unsafe extern "C" fn(
    fmi3String,
    fmi3String,
    fmi3String,
    fmi3Boolean,
    fmi3Boolean,
    fmi3InstanceEnvironment,
    fmi3LogMessageCallback,
) -> fmi3Instance;
type EnterInitialization =
    unsafe extern "C" fn(fmi3Instance, fmi3Boolean, fmi3Float64, fmi3Float64, fmi3Boolean, fmi3Float64) -> fmi3Status;
type Lifecycle = unsafe extern "C" fn(fmi3Instance) -> fmi3Status;
type FreeInstance = unsafe extern "C" fn(fmi3Instance);
type Get<T> = unsafe extern "C" fn(fmi3Instance, *const fmi3ValueReference, usize, *mut T, usize) -> fmi3Status;
type Set<T> = unsafe extern "C" fn(fmi3Instance, *const fmi3ValueReference, usize, *const T, usize) -> fmi3Status;
type DoStep = unsafe extern "C" fn(
    fmi3Instance,
    fmi3Float64,
    fmi3Float64,
    fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Float64,
) -> fmi3Status;
type UpdateDiscreteStates = unsafe extern "C" fn(
    fmi3Instance,
    *mut fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Float64,
) -> fmi3Status;
type SetTime = unsafe extern "C" fn(fmi3Instance, fmi3Float64) -> fmi3Status;
type States = unsafe extern "C" fn(fmi3Instance, *mut fmi3Float64, usize) -> fmi3Status;
type SetStates = unsafe extern "C" fn(fmi3Instance, *const fmi3Float64, usize) -> fmi3Status;

/// The FMI 3.0 functions of a loaded FMU binary.
pub struct Fmu3<'a> {
    pub fmu: &'a Fmu,
    token: CString,
    instantiate_co_simulation: InstantiateCoSimulation,
    instantiate_model_exchange: InstantiateModelExchange,
    enter_initialization: EnterInitialization,
    exit_initialization: Lifecycle,
    terminate: Lifecycle,
    free_instance: FreeInstance,
    get_float64: Get<fmi3Float64>,
    set_float64: Set<fmi3Float64>,
    set_int32: Set<fmi3Int32>,
    set_int64: Set<fmi3Int64>,
    do_step: DoStep,
    update_discrete_states: UpdateDiscreteStates,
    enter_continuous_time_mode: Lifecycle,
    set_time: SetTime,
    set_continuous_states: SetStates,
    get_continuous_states: States,
    get_derivatives: States,
}

impl<'a> Fmu3<'a> {
    /// The FMI 3.0 side of `fmu`'s binary; its token is the one this crate's FMU was built with.
    pub fn of(fmu: &'a Fmu) -> Result<Self, Error> {
        let library = fmu.library();
        let token = MRBDHalfCar::guid::instantiation_token(&model_description::HALF_CAR);
        Ok(Self {
            fmu,
            token: CString::new(token).expect("token with a NUL"),
            instantiate_co_simulation: symbol(library, "fmi3InstantiateCoSimulation")?,
            instantiate_model_exchange: symbol(library, "fmi3InstantiateModelExchange")?,
            enter_initialization: symbol(library, "fmi3EnterInitializationMode")?,
            exit_initialization: symbol(library, "fmi3ExitInitializationMode")?,
            terminate: symbol(library, "fmi3Terminate")?,
            free_instance: symbol(library, "fmi3FreeInstance")?,
            get_float64: symbol(library, "fmi3GetFloat64")?,
            set_float64: symbol(library, "fmi3SetFloat64")?,
            set_int32: symbol(library, "fmi3SetInt32")?,
            set_int64: symbol(library, "fmi3SetInt64")?,
            do_step: symbol(library, "fmi3DoStep")?,
            update_discrete_states: symbol(library, "fmi3UpdateDiscreteStates")?,
            enter_continuous_time_mode: symbol(library, "fmi3EnterContinuousTimeMode")?,
            set_time: symbol(library, "fmi3SetTime")?,
            set_continuous_states: symbol(library, "fmi3SetContinuousStates")?,
            get_continuous_states: symbol(library, "fmi3GetContinuousStates")?,
            get_derivatives: symbol(library, "fmi3GetContinuousStateDerivatives")?,
        })
    }

    fn instantiate(&self, model_exchange: bool) -> fmi3Instance {
        let env = std::ptr::null_mut::<c_void>();
        // SAFETY: arguments as fmi3Functions.h prescribes; the strings live across the call.
        let c = unsafe {
            if model_exchange {
                (self.instantiate_model_exchange)(
                    c"bench".as_ptr(),
                    self.token.as_ptr(),
                    std::ptr::null(),
                    false,
                    false,
                    env,
                    None,
                )
            } else {
                (self.instantiate_co_simulation)(
                    c"bench".as_ptr(),
                    self.token.as_ptr(),
                    std::ptr::null(),
                    false,
                    false,
                    false,
                    false,
                    std::ptr::null(),
                    0,
                    env,
                    None,
                    None,
                )
            }
        };
        assert!(!c.is_null(), "fmi3Instantiate failed");
        c
    }

    /// fmi3InstantiateCoSimulation then fmi3FreeInstance.
    pub fn instantiate_and_free(&self) {
        let c = self.instantiate(false);
        // SAFETY: a live instance, freed once.
        unsafe { (self.free_instance)(c) };
    }

    /// A Co-Simulation instance initialised with `starts` for `stop_time` seconds from 0.
    pub fn start(&self, starts: &StartValues, stop_time: f64) -> Instance3<'_, 'a> {
        self.start_as(false, starts, stop_time)
    }

    /// The same for Model Exchange, in continuous-time mode at t = 0.
    pub fn start_model_exchange(&self, starts: &StartValues, stop_time: f64) -> Instance3<'_, 'a> {
        let instance = self.start_as(true, starts, stop_time);
        let (mut a, mut b, mut c, mut d, mut e, mut next) = (false, false, false, false, false, 0.0);
        // SAFETY: a live instance in event mode; every pointer lives across the call.
        unsafe {
            let status = (self.update_discrete_states)(instance.c, &mut a, &mut b, &mut c, &mut d, &mut e, &mut next);
            assert_eq!(status, fmi3Status::OK);
            assert_eq!((self.enter_continuous_time_mode)(instance.c), fmi3Status::OK);
        }
        instance
    }

    fn start_as(&self, model_exchange: bool, starts: &StartValues, stop_time: f64) -> Instance3<'_, 'a> {
        let c = self.instantiate(model_exchange);
        let ok = |status: fmi3Status, what: &str| assert_eq!(status, fmi3Status::OK, "{what}");
        // SAFETY: a live instance; every pointer lives across its call.
        unsafe {
            for &(vr, value) in &starts.integers {
                // Enumerations are Int64 in FMI 3.0, the other integers Int32.
                let enumeration =
                    fmi3::lookup(&model_description::HALF_CAR, vr).is_some_and(|v| v.fmi3_type.accessor() == "Int64");
                if enumeration {
                    ok((self.set_int64)(c, &vr, 1, &i64::from(value), 1), "fmi3SetInt64");
                } else {
                    ok((self.set_int32)(c, &vr, 1, &value, 1), "fmi3SetInt32");
                }
            }
            for &(vr, value) in &starts.reals {
                ok((self.set_float64)(c, &vr, 1, &value, 1), "fmi3SetFloat64");
            }
            ok(
                (self.enter_initialization)(c, false, 0.0, 0.0, true, stop_time),
                "fmi3EnterInitializationMode",
            );
            ok((self.exit_initialization)(c), "fmi3ExitInitializationMode");
        }
        Instance3 { fmu: self, c }
    }
}

/// An initialised FMI 3.0 instance; terminated and freed on drop.
pub struct Instance3<'f, 'a> {
    fmu: &'f Fmu3<'a>,
    c: fmi3Instance,
}

impl Instance3<'_, '_> {
    /// One communication step from `t`, reading nothing.
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        // SAFETY: a live instance; every pointer lives across the call.
        let status =
            unsafe { (self.fmu.do_step)(self.c, t, h, true, &mut event, &mut terminate, &mut early, &mut last) };
        assert_eq!(status, fmi3Status::OK, "fmi3DoStep at t = {t}");
    }

    /// fmi3GetFloat64 of `refs` (scalars) into `values`.
    #[inline]
    pub fn get(&mut self, refs: &[u32], values: &mut [f64]) {
        // SAFETY: a live instance and arrays of the announced lengths.
        let status =
            unsafe { (self.fmu.get_float64)(self.c, refs.as_ptr(), refs.len(), values.as_mut_ptr(), values.len()) };
        assert_eq!(status, fmi3Status::OK, "fmi3GetFloat64");
    }

    /// fmi3SetFloat64 of `refs` (scalars) from `values`.
    #[inline]
    pub fn set(&mut self, refs: &[u32], values: &[f64]) {
        // SAFETY: a live instance and arrays of the announced lengths.
        let status =
            unsafe { (self.fmu.set_float64)(self.c, refs.as_ptr(), refs.len(), values.as_ptr(), values.len()) };
        assert_eq!(status, fmi3Status::OK, "fmi3SetFloat64");
    }

    /// Model Exchange: the continuous states now.
    pub fn states(&mut self, x: &mut [f64]) {
        // SAFETY: a live instance and an array of the announced length.
        let status = unsafe { (self.fmu.get_continuous_states)(self.c, x.as_mut_ptr(), x.len()) };
        assert_eq!(status, fmi3Status::OK);
    }

    /// Model Exchange: fmi3SetTime.
    #[inline]
    pub fn set_time(&mut self, t: f64) {
        // SAFETY: a live instance.
        assert_eq!(unsafe { (self.fmu.set_time)(self.c, t) }, fmi3Status::OK);
    }

    /// Model Exchange: fmi3SetContinuousStates.
    #[inline]
    pub fn set_states(&mut self, x: &[f64]) {
        // SAFETY: a live instance and an array of the announced length.
        let status = unsafe { (self.fmu.set_continuous_states)(self.c, x.as_ptr(), x.len()) };
        assert_eq!(status, fmi3Status::OK);
    }

    /// Model Exchange: fmi3GetContinuousStateDerivatives.
    #[inline]
    pub fn derivatives(&mut self, dx: &mut [f64]) {
        // SAFETY: a live instance and an array of the announced length.
        let status = unsafe { (self.fmu.get_derivatives)(self.c, dx.as_mut_ptr(), dx.len()) };
        assert_eq!(status, fmi3Status::OK);
    }
}

impl Drop for Instance3<'_, '_> {
    fn drop(&mut self) {
        // SAFETY: the instance came from an fmi3Instantiate function and is freed once.
        unsafe {
            (self.fmu.terminate)(self.c);
            (self.fmu.free_instance)(self.c);
        }
    }
}
