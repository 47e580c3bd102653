//! The lifecycle functions of fmi2Functions.h, for both interfaces:
//! inquiry, instantiation, logging, experiment setup, initialisation,
//! termination and reset.

use super::call;
use super::state::{Fmi2, Function};
use super::types::*;
use crate::abi::categories;
use crate::abi::frame::guard;
use crate::abi::ptr;
use crate::abi::state_table::Standard;
use crate::guid;
use crate::instance::{Failure, Instance, Interface};
use crate::logger::{Logger, Sink};
use model_description::MODELS;
use std::ffi::c_char;
use std::ptr::null_mut;

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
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
    let logger = Logger::new(
        Sink::Fmi2(callbacks.logger),
        callbacks.componentEnvironment,
        &name,
        logging_on != fmi2False,
    );
    let refuse = |message: String| {
        logger.error(&format!("fmi2Instantiate: {message}"));
        None
    };
    if name.is_empty() {
        return refuse("instanceName must be a non-empty string".to_string());
    }
    let interface = match fmu_type {
        fmi2ModelExchange => Interface::ModelExchange,
        fmi2CoSimulation => Interface::CoSimulation,
        other => {
            return refuse(format!(
                "fmuType = {other} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"
            ))
        }
    };
    // SAFETY: as above.
    let given = unsafe { ptr::text(fmu_guid) };
    let Some(model) = given.as_deref().and_then(guid::model_of) else {
        let known: Vec<String> = MODELS
            .iter()
            .map(|m| format!("{} {}", m.identifier, guid::of(m)))
            .collect();
        return refuse(format!(
            "GUID {} does not match this binary's ({}): the modelDescription.xml belongs to another build",
            given.unwrap_or_else(|| "NULL".to_string()),
            known.join(", ")
        ));
    };
    match Instance::new(model, interface, logger.clone()) {
        Ok(inst) => Some(Box::new(inst)),
        Err(Failure::Error(m) | Failure::Fatal(m) | Failure::Discard(m)) => refuse(m),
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
            if Fmi2::allowed(Function::FreeInstance, inst.interface, inst.mode) {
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
        call(c, Function::SetDebugLogging, |inst| {
            categories::set_debug_logging(&mut inst.logger, logging_on != fmi2False, n_categories, categories)
                .map_err(Failure::from)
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
        call(c, Function::SetupExperiment, |inst| {
            inst.setup_experiment(start_time, (stop_time_defined != fmi2False).then_some(stop_time))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    unsafe {
        call(
            c,
            Function::EnterInitializationMode,
            Instance::enter_initialization_mode,
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    unsafe { call(c, Function::ExitInitializationMode, Instance::exit_initialization_mode) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    unsafe { call(c, Function::Terminate, Instance::terminate) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    unsafe { call(c, Function::Reset, Instance::reset) }
}
