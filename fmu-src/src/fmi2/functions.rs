//! The 34 functions of `fmi2Functions.h` for Co-Simulation. Each one
//! catches panics, checks its pointers and the instance's state, and hands
//! over to `Instance`. No panic crosses this boundary: a panic becomes
//! `fmi2Fatal`, and the instance refuses everything but fmi2FreeInstance.
//!
//! # Safety
//! The importer must pass pointers as the FMI 2.0 standard prescribes:
//! `c` from `fmi2Instantiate`, arrays of the announced lengths, and
//! NUL-terminated strings. NULL where a value is required is reported as an
//! error, never dereferenced.
#![allow(clippy::missing_safety_doc, clippy::too_many_arguments, non_upper_case_globals)]

use super::instance::{Failure, Instance, Outcome, Value};
use super::snapshot::Snapshot;
use super::logger::{Category, Logger};
use super::ptr;
use super::state::{self, State};
use super::types::*;
use model_description::{guid, ModelInterface, MODELS};
use std::any::Any;
use std::ffi::{c_char, c_int};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr::null_mut;

fn panic_message(payload: &(dyn Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string())
}

/// Runs `f`, turning a panic into `fallback`.
fn guard<R>(fallback: R, f: impl FnOnce() -> R) -> R {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or(fallback)
}

/// The common frame of every function that takes an instance: pointer and
/// state checks, panic catching, logging the failure with the function's
/// name, and the transition to the error or fatal state.
unsafe fn call(c: fmi2Component, function: &'static str, body: impl FnOnce(&mut Instance) -> Outcome) -> fmi2Status {
    guard(fmi2Status::Fatal, || {
        // SAFETY: `c` is NULL or came from fmi2Instantiate (checked by magic).
        let Some(inst) = (unsafe { ptr::instance(c) }) else {
            return fmi2Status::Error;
        };
        if !state::allowed(function, inst.state) {
            inst.logger.error(&format!("{function}: illegal call in state {}", inst.state.name()));
            if inst.state != State::Fatal {
                inst.state = State::Error;
            }
            return fmi2Status::Error;
        }
        let result = catch_unwind(AssertUnwindSafe(|| body(&mut *inst)));
        match result {
            Ok(Ok(())) => fmi2Status::OK,
            Ok(Err(Failure::Error(message))) => {
                inst.logger.error(&format!("{function}: {message}"));
                inst.state = State::Error;
                fmi2Status::Error
            }
            Ok(Err(Failure::Fatal(message))) => {
                inst.logger.log(fmi2Status::Fatal, Category::Fatal, &format!("{function}: {message}"));
                inst.state = State::Fatal;
                fmi2Status::Fatal
            }
            Err(payload) => {
                let message = format!("{function}: internal error: {}", panic_message(payload.as_ref()));
                inst.logger.log(fmi2Status::Fatal, Category::Fatal, &message);
                inst.state = State::Fatal;
                fmi2Status::Fatal
            }
        }
    })
}

fn fail<T>(message: impl Into<String>) -> Outcome<T> {
    Err(Failure::Error(message.into()))
}

/// An optional capability this FMU does not provide.
unsafe fn unsupported(c: fmi2Component, function: &'static str, why: &'static str) -> fmi2Status {
    unsafe { call(c, function, |_| fail(why)) }
}

// ---------------------------------------------------------------- inquiry

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

// ------------------------------------------------------------- lifecycle

/// Computed per call (microseconds): a cached String would outlive
/// dlclose of the library and show up as a leak.
fn model_guid(model: &ModelInterface) -> String {
    guid::guid(model)
}

/// The one binary serves all the workspace's FMUs (copied under each
/// model identifier); the GUID in the importer's XML says which.
fn model_of(given: Option<&str>) -> Option<&'static ModelInterface> {
    MODELS.into_iter().find(|m| given == Some(model_guid(m).as_str()))
}

unsafe fn instantiate(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    functions: *const fmi2CallbackFunctions,
    logging_on: fmi2Boolean,
) -> Option<Box<Instance>> {
    if functions.is_null() {
        // Without callbacks there is no logger: say it where a person can see it.
        eprintln!("fmi2Instantiate: functions is NULL; an FMU needs the importer's callback functions");
        return None;
    }
    // Copied: some importers pass a struct that lives on their stack.
    // SAFETY: non-null, and by contract a valid fmi2CallbackFunctions.
    let callbacks = unsafe { *functions };
    // SAFETY: NULL or a NUL-terminated string, by contract.
    let name = unsafe { ptr::text(instance_name) }.unwrap_or_default();
    let logger = Logger::new(callbacks.logger, callbacks.componentEnvironment, &name, logging_on != fmi2False);
    let refuse = |message: String| {
        logger.error(&format!("fmi2Instantiate: {message}"));
        None
    };
    if name.is_empty() {
        return refuse("instanceName must be a non-empty string".to_string());
    }
    if fmu_type != fmi2CoSimulation {
        return refuse(format!("fmuType = {fmu_type}: this FMU supports Co-Simulation (1) only, not Model Exchange"));
    }
    // SAFETY: as above.
    let given = unsafe { ptr::text(fmu_guid) };
    let Some(model) = model_of(given.as_deref()) else {
        let known: Vec<String> = MODELS.iter().map(|m| format!("{} {}", m.identifier, model_guid(m))).collect();
        return refuse(format!(
            "GUID {} does not match this binary's ({}): the modelDescription.xml belongs to another build",
            given.unwrap_or_else(|| "NULL".to_string()),
            known.join(", ")
        ));
    };
    match Instance::new(model, logger.clone()) {
        Ok(inst) => Some(Box::new(inst)),
        Err(Failure::Error(m) | Failure::Fatal(m)) => refuse(m),
    }
}

/// `fmuResourceLocation` and `visible` are not needed: the model has no
/// resources and no user interface.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    _fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    guard(null_mut(), || {
        // SAFETY: pointers as passed by the importer, checked inside.
        match unsafe { instantiate(instance_name, fmu_type, fmu_guid, functions, logging_on) } {
            Some(inst) => Box::into_raw(inst).cast(),
            None => null_mut(),
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    guard((), || {
        // SAFETY: checked by magic; the box came from fmi2Instantiate.
        if let Some(inst) = unsafe { ptr::instance(c) } {
            if state::allowed("fmi2FreeInstance", inst.state) {
                inst.magic = 0;
                // SAFETY: `c` is the pointer Box::into_raw gave out, freed once
                // (the magic is cleared first, so a second free is ignored).
                drop(unsafe { Box::from_raw(c.cast::<Instance>()) });
            }
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    unsafe {
        call(c, "fmi2SetDebugLogging", |inst| {
            let on = logging_on != fmi2False;
            let names = ptr::slice(categories, n_categories, "categories").map_err(Failure::Error)?;
            if names.is_empty() {
                inst.logger.set_all(on);
            }
            for &name in names {
                let name = ptr::text(name).ok_or_else(|| Failure::Error("a category name is NULL".to_string()))?;
                inst.logger.set_category(&name, on).map_err(Failure::Error)?;
            }
            Ok(())
        })
    }
}

/// The importer's tolerance is not used: accuracy is set by the parameter
/// `solver.tolerance`, so that a result does not depend on the importer.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    unsafe {
        call(c, "fmi2SetupExperiment", |inst| {
            inst.setup_experiment(start_time, (stop_time_defined != fmi2False).then_some(stop_time))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    unsafe { call(c, "fmi2EnterInitializationMode", Instance::enter_initialization_mode) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    unsafe { call(c, "fmi2ExitInitializationMode", Instance::exit_initialization_mode) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    unsafe { call(c, "fmi2Terminate", Instance::terminate) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    unsafe { call(c, "fmi2Reset", Instance::reset) }
}

// ------------------------------------------------------ getters and setters

/// The frame of every fmi2Get*: checks the two arrays, then reads into `value`.
unsafe fn get_values<T>(
    c: fmi2Component,
    function: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    read: impl FnOnce(&mut Instance, &[u32], &mut [T]) -> Outcome,
) -> fmi2Status {
    unsafe {
        call(c, function, |inst| {
            let refs = ptr::slice(vr, nvr, "vr").map_err(Failure::Error)?;
            let values = ptr::slice_mut(value, nvr, "value").map_err(Failure::Error)?;
            read(inst, refs, values)
        })
    }
}

/// The frame of every fmi2Set*: checks the two arrays, then writes from `value`.
unsafe fn set_values<T>(
    c: fmi2Component,
    function: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    write: impl FnOnce(&mut Instance, &[u32], &[T]) -> Outcome,
) -> fmi2Status {
    unsafe {
        call(c, function, |inst| {
            let refs = ptr::slice(vr, nvr, "vr").map_err(Failure::Error)?;
            let values = ptr::slice(value, nvr, "value").map_err(Failure::Error)?;
            write(inst, refs, values)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Real) -> fmi2Status {
    unsafe { get_values(c, "fmi2GetReal", vr, nvr, value, |inst, refs, values| inst.get_real(refs, values)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Integer) -> fmi2Status {
    unsafe { get_values(c, "fmi2GetInteger", vr, nvr, value, |inst, refs, values| inst.get_integer(refs, values)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Boolean) -> fmi2Status {
    unsafe { get_values(c, "fmi2GetBoolean", vr, nvr, value, |inst, refs, _| inst.no_variables_of(refs, "Boolean")) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) -> fmi2Status {
    unsafe { get_values(c, "fmi2GetString", vr, nvr, value, |inst, refs, _| inst.no_variables_of(refs, "String")) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real) -> fmi2Status {
    unsafe {
        set_values(c, "fmi2SetReal", vr, nvr, value, |inst, refs, values| {
            let values: Vec<Value> = values.iter().map(|&x| Value::Real(x)).collect();
            inst.set(refs, &values, "Real")
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Integer) -> fmi2Status {
    unsafe {
        set_values(c, "fmi2SetInteger", vr, nvr, value, |inst, refs, values| {
            let values: Vec<Value> = values.iter().map(|&x| Value::Integer(x)).collect();
            inst.set(refs, &values, "Integer")
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Boolean) -> fmi2Status {
    unsafe { set_values(c, "fmi2SetBoolean", vr, nvr, value, |inst, refs, _| inst.no_variables_of(refs, "Boolean")) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2String) -> fmi2Status {
    unsafe { set_values(c, "fmi2SetString", vr, nvr, value, |inst, refs, _| inst.no_variables_of(refs, "String")) }
}

// ------------------------------------------------------------ FMU state

/// The snapshot behind an importer's FMU-state pointer, if it is one of ours.
unsafe fn snapshot<'a>(s: fmi2FMUstate) -> Option<&'a mut Snapshot> {
    let p = s.cast::<Snapshot>();
    if p.is_null() || !p.is_aligned() {
        return None;
    }
    // SAFETY: by contract a pointer from fmi2GetFMUstate; the magic is checked.
    let snap = unsafe { &mut *p };
    snap.is_valid().then_some(snap)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, fmu_state: *mut fmi2FMUstate) -> fmi2Status {
    unsafe {
        call(c, "fmi2GetFMUstate", |inst| {
            if fmu_state.is_null() {
                return fail("FMUstate is NULL");
            }
            let existing = *fmu_state;
            if existing.is_null() {
                *fmu_state = Box::into_raw(Box::new(inst.snapshot())).cast();
            } else {
                // The standard lets an importer pass a state to overwrite.
                let snap = snapshot(existing).ok_or_else(|| Failure::Error("*FMUstate is not a state of this FMU".to_string()))?;
                *snap = inst.snapshot();
            }
            Ok(())
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, fmu_state: fmi2FMUstate) -> fmi2Status {
    unsafe {
        call(c, "fmi2SetFMUstate", |inst| {
            let snap = snapshot(fmu_state).ok_or_else(|| Failure::Error("FMUstate is NULL or not a state of this FMU".to_string()))?;
            inst.restore(snap);
            Ok(())
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, fmu_state: *mut fmi2FMUstate) -> fmi2Status {
    unsafe {
        call(c, "fmi2FreeFMUstate", |_| {
            if fmu_state.is_null() || (*fmu_state).is_null() {
                return Ok(());
            }
            let snap = snapshot(*fmu_state).ok_or_else(|| Failure::Error("*FMUstate is not a state of this FMU".to_string()))?;
            // Clear the magic so a second free of the same pointer is caught.
            snap.invalidate();
            drop(Box::from_raw((*fmu_state).cast::<Snapshot>()));
            *fmu_state = null_mut();
            Ok(())
        })
    }
}

/// The snapshot behind `s`, or an error naming the argument.
unsafe fn known_snapshot<'a>(s: fmi2FMUstate) -> Outcome<&'a mut Snapshot> {
    unsafe { snapshot(s) }.ok_or_else(|| Failure::Error("FMUstate is NULL or not a state of this FMU".to_string()))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: fmi2Component, s: fmi2FMUstate, size: *mut usize) -> fmi2Status {
    unsafe {
        call(c, "fmi2SerializedFMUstateSize", |inst| {
            let bytes = known_snapshot(s)?.to_bytes(&model_guid(inst.model)).map_err(Failure::Error)?;
            ptr::write(size, bytes.len()).map_err(Failure::Error)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(c: fmi2Component, s: fmi2FMUstate, out: *mut fmi2Byte, size: usize) -> fmi2Status {
    unsafe {
        call(c, "fmi2SerializeFMUstate", |inst| {
            let bytes = known_snapshot(s)?.to_bytes(&model_guid(inst.model)).map_err(Failure::Error)?;
            if size < bytes.len() {
                return fail(format!("the buffer holds {size} bytes but the state needs {}", bytes.len()));
            }
            let target = ptr::slice_mut(out.cast::<u8>(), bytes.len(), "serializedState").map_err(Failure::Error)?;
            target.copy_from_slice(&bytes);
            Ok(())
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(c: fmi2Component, bytes: *const fmi2Byte, size: usize, s: *mut fmi2FMUstate) -> fmi2Status {
    unsafe {
        call(c, "fmi2DeSerializeFMUstate", |inst| {
            if s.is_null() {
                return fail("FMUstate is NULL");
            }
            if bytes.is_null() {
                return fail("serializedState is NULL");
            }
            let data = ptr::slice(bytes.cast::<u8>(), size, "serializedState").map_err(Failure::Error)?;
            let restored = Snapshot::from_bytes(data, inst.model).map_err(|m| Failure::Error(format!("cannot read the state: {m}")))?;
            match snapshot(*s) {
                // An existing state of ours is overwritten, as fmi2GetFMUstate does.
                Some(existing) => *existing = restored,
                None => *s = Box::into_raw(Box::new(restored)).cast(),
            }
            Ok(())
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    unknown_refs: *const fmi2ValueReference,
    n_unknown: usize,
    known_refs: *const fmi2ValueReference,
    n_known: usize,
    dv_known: *const fmi2Real,
    dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        call(c, "fmi2GetDirectionalDerivative", |inst| {
            if !inst.model.capabilities.provides_directional_derivative {
                return fail("directional derivatives are not provided (providesDirectionalDerivative=\"false\")");
            }
            let unknowns = ptr::slice(unknown_refs, n_unknown, "vUnknown_ref").map_err(Failure::Error)?;
            let knowns = ptr::slice(known_refs, n_known, "vKnown_ref").map_err(Failure::Error)?;
            let seed = ptr::slice(dv_known, n_known, "dvKnown").map_err(Failure::Error)?;
            let result = ptr::slice_mut(dv_unknown, n_unknown, "dvUnknown").map_err(Failure::Error)?;
            inst.directional_derivative(unknowns, knowns, seed, result)
        })
    }
}

// ------------------------------------------------------- co-simulation

/// The value references and derivative orders of the two derivative calls.
unsafe fn refs_and_orders<'a>(vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer) -> Outcome<(&'a [u32], &'a [i32])> {
    // SAFETY: by contract `nvr` readable elements each, checked for NULL.
    unsafe { Ok((ptr::slice(vr, nvr, "vr").map_err(Failure::Error)?, ptr::slice(order, nvr, "order").map_err(Failure::Error)?)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        call(c, "fmi2SetRealInputDerivatives", |inst| {
            let (refs, orders) = refs_and_orders(vr, nvr, order)?;
            let values = ptr::slice(value, nvr, "value").map_err(Failure::Error)?;
            inst.set_input_derivatives(refs, orders, values)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        call(c, "fmi2GetRealOutputDerivatives", |inst| {
            let (refs, orders) = refs_and_orders(vr, nvr, order)?;
            let values = ptr::slice_mut(value, nvr, "value").map_err(Failure::Error)?;
            inst.output_derivatives(refs, orders, values)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    unsafe { call(c, "fmi2DoStep", |inst| inst.do_step(current_communication_point, communication_step_size)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // Allowed in no state: fmi2DoStep never returns fmi2Pending.
    unsafe { call(c, "fmi2CancelStep", |_| Ok(())) }
}

const NOT_ASYNCHRONOUS: &str = "fmi2DoStep never runs asynchronously (canRunAsynchronuously=\"false\"), so there is no such status";

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, _kind: fmi2StatusKind, _value: *mut c_int) -> fmi2Status {
    unsafe { unsupported(c, "fmi2GetStatus", NOT_ASYNCHRONOUS) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    unsafe {
        call(c, "fmi2GetRealStatus", |inst| match kind {
            fmi2LastSuccessfulTime => ptr::write(value, inst.last_successful_time()).map_err(Failure::Error),
            _ => fail(format!("status kind {kind} is not a Real status; fmi2LastSuccessfulTime (2) is")),
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(c: fmi2Component, _kind: fmi2StatusKind, _value: *mut fmi2Integer) -> fmi2Status {
    unsafe { unsupported(c, "fmi2GetIntegerStatus", "FMI 2.0 defines no Integer status") }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
    unsafe {
        call(c, "fmi2GetBooleanStatus", |_| match kind {
            // The model never asks to end the simulation early.
            fmi2Terminated => ptr::write(value, fmi2False).map_err(Failure::Error),
            _ => fail(format!("status kind {kind} is not a Boolean status; fmi2Terminated (3) is")),
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(c: fmi2Component, _kind: fmi2StatusKind, _value: *mut fmi2String) -> fmi2Status {
    unsafe { unsupported(c, "fmi2GetStringStatus", NOT_ASYNCHRONOUS) }
}
