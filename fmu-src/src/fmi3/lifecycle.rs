//! The lifecycle functions of fmi3Functions.h: version, instantiation (Model
//! Exchange and Co-Simulation; Scheduled Execution is refused), logging,
//! initialisation, event mode, termination and reset.

use super::call;
use super::state::{Fmi3, Function};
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
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// What both instantiate functions check: the name, the token, the logger.
/// `refusal` is a reason the interface's own arguments give to refuse.
unsafe fn instantiate(
    function: &str,
    interface: Interface,
    instance_name: fmi3String,
    token: fmi3String,
    logging_on: fmi3Boolean,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    refusal: Option<String>,
) -> fmi3Instance {
    // SAFETY: NULL or NUL-terminated strings, by contract.
    let name = unsafe { ptr::text(instance_name) }.unwrap_or_default();
    let logger = Logger::new(Sink::Fmi3(log_message), environment, &name, logging_on);
    let refuse = |message: String| {
        logger.error(&format!("{function}: {message}"));
        null_mut()
    };
    if name.trim().is_empty() {
        return refuse("instanceName must be a non-empty string".to_string());
    }
    if let Some(why) = refusal {
        return refuse(why);
    }
    let given = unsafe { ptr::text(token) };
    let Some(model) = given.as_deref().and_then(guid::model_of_token) else {
        let known: Vec<String> = MODELS
            .iter()
            .map(|m| format!("{} {}", m.identifier, guid::instantiation_token(m)))
            .collect();
        return refuse(format!(
            "instantiationToken {} does not match this binary's ({}): the modelDescription.xml belongs to another build",
            given.unwrap_or_else(|| "NULL".to_string()),
            known.join(", ")
        ));
    };
    match Instance::new(model, interface, logger.clone()) {
        Ok(inst) => Box::into_raw(Box::new(inst)).cast(),
        Err(Failure::Error(m) | Failure::Fatal(m) | Failure::Discard(m)) => refuse(m),
    }
}

/// `resourcePath` and `visible` are not needed: the model has no resources
/// and no user interface.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instance_name: fmi3String,
    token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    guard(null_mut(), || unsafe {
        instantiate(
            "fmi3InstantiateModelExchange",
            Interface::ModelExchange,
            instance_name,
            token,
            logging_on,
            environment,
            log_message,
            None,
        )
    })
}

/// Event mode, early return and intermediate update are not provided
/// (hasEventMode, mightReturnEarlyFromDoStep, providesIntermediateUpdate
/// are "false"): an instance that asks for event mode or intermediate
/// variables is refused; early return is simply never used.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: fmi3String,
    token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required_intermediate_variables: *const fmi3ValueReference,
    n_required_intermediate_variables: usize,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let refusal = if event_mode_used {
        Some("eventModeUsed = true, but this FMU has no event mode in Co-Simulation (hasEventMode=\"false\"): its events are handled inside fmi3DoStep".to_string())
    } else if n_required_intermediate_variables > 0 {
        Some(format!(
            "{n_required_intermediate_variables} required intermediate variables, but this FMU provides no intermediate update (providesIntermediateUpdate=\"false\")"
        ))
    } else {
        None
    };
    guard(null_mut(), || unsafe {
        instantiate(
            "fmi3InstantiateCoSimulation",
            Interface::CoSimulation,
            instance_name,
            token,
            logging_on,
            environment,
            log_message,
            refusal,
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instance_name: fmi3String,
    _token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _clock_update: fmi3ClockUpdateCallback,
    _lock_preemption: fmi3LockPreemptionCallback,
    _unlock_preemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    guard(null_mut(), || {
        let name = unsafe { ptr::text(instance_name) }.unwrap_or_default();
        Logger::new(Sink::Fmi3(log_message), environment, &name, logging_on)
            .error("fmi3InstantiateScheduledExecution: this FMU provides Model Exchange and Co-Simulation, not Scheduled Execution");
        null_mut()
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    guard((), || {
        // SAFETY: checked by magic; the box came from an instantiate function.
        if let Some(inst) = unsafe { ptr::instance(instance) } {
            if Fmi3::allowed(Function::FreeInstance, inst.interface, inst.mode) {
                inst.magic = 0;
                // SAFETY: the pointer Box::into_raw gave out, freed once (the
                // magic is cleared first, so a second free is ignored).
                drop(unsafe { Box::from_raw(instance.cast::<Instance>()) });
            }
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    logging_on: fmi3Boolean,
    n_categories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    unsafe {
        call(instance, Function::SetDebugLogging, |inst| {
            categories::set_debug_logging(&mut inst.logger, logging_on, n_categories, categories).map_err(Failure::from)
        })
    }
}

/// The importer's tolerance is not used: accuracy is set by the parameter
/// `solver.tolerance`, so that a result does not depend on the importer.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    _tolerance_defined: fmi3Boolean,
    _tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    unsafe {
        call(instance, Function::EnterInitializationMode, |inst| {
            inst.setup_experiment(start_time, stop_time_defined.then_some(stop_time))?;
            inst.enter_initialization_mode()
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    unsafe {
        call(
            instance,
            Function::ExitInitializationMode,
            Instance::exit_initialization_mode,
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    unsafe { call(instance, Function::EnterEventMode, Instance::enter_event_mode) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    unsafe { call(instance, Function::Terminate, Instance::terminate) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    unsafe { call(instance, Function::Reset, Instance::reset) }
}
