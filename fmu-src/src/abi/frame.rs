//! The common frame of every exported function that takes an instance, for
//! either standard: catch the panic, check the pointer and the state, hand
//! over to the instance, log a failure with the function's name, and move to
//! the error or fatal state. Each standard supplies its function enum and
//! its state table through [`Standard`] (state_table.rs).

use super::ptr;
pub use super::state_table::Standard;
use crate::instance::{Failure, Instance, Interface, Mode, Outcome};
use crate::logger::Category;
use crate::status::Status;
use std::any::Any;
use std::ffi::c_void;
use std::panic::{catch_unwind, AssertUnwindSafe};

fn panic_message(payload: &(dyn Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string())
}

/// Runs `f`, turning a panic into `fallback`.
pub fn guard<R>(fallback: R, f: impl FnOnce() -> R) -> R {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or(fallback)
}

fn interface_name(interface: Interface) -> &'static str {
    match interface {
        Interface::ModelExchange => "Model Exchange",
        Interface::CoSimulation => "Co-Simulation",
    }
}

/// Why `function` may not be called now.
fn refusal<S: Standard>(function: S::Function, inst: &Instance) -> String {
    let name = S::name(function);
    match S::interface_of(function) {
        Some(needed) if needed != inst.interface => format!(
            "{name}: a {} function, but the instance was instantiated for {}",
            interface_name(needed),
            interface_name(inst.interface)
        ),
        _ => format!("{name}: illegal call in state {}", S::mode_name(inst.mode)),
    }
}

/// # Safety
/// `c` must be NULL or a pointer returned by an instantiate call of this binary.
pub unsafe fn call<S: Standard>(
    c: *mut c_void,
    function: S::Function,
    body: impl FnOnce(&mut Instance) -> Outcome,
) -> Status {
    // One unwind guard on the hot path (every fmi2GetReal, every Model
    // Exchange call); what a panic leaves is handled out of line.
    match catch_unwind(AssertUnwindSafe(|| unsafe { checked_call::<S>(c, function, body) })) {
        Ok(status) => status,
        // SAFETY: as for this function; the reference the panic unwound is gone.
        Err(payload) => unsafe { after_panic::<S>(c, function, payload.as_ref()) },
    }
}

/// Checks the pointer and the state, runs `body`, and reports its failure.
///
/// # Safety
/// As for [`call`].
#[inline(always)]
unsafe fn checked_call<S: Standard>(
    c: *mut c_void,
    function: S::Function,
    body: impl FnOnce(&mut Instance) -> Outcome,
) -> Status {
    // SAFETY: `c` is NULL or came from an instantiate call (checked by magic).
    let Some(inst) = (unsafe { ptr::instance(c) }) else {
        return Status::Error;
    };
    if !S::allowed(function, inst.interface, inst.mode) {
        return refuse::<S>(function, inst);
    }
    match body(&mut *inst) {
        Ok(()) => Status::OK,
        Err(failure) => failed::<S>(function, inst, failure),
    }
}

#[cold]
#[inline(never)]
fn refuse<S: Standard>(function: S::Function, inst: &mut Instance) -> Status {
    inst.logger.error(&refusal::<S>(function, inst));
    if inst.mode != Mode::Fatal {
        inst.mode = Mode::Error;
    }
    Status::Error
}

/// Logs a failure with the function's name and moves to the state it calls for.
#[cold]
#[inline(never)]
fn failed<S: Standard>(function: S::Function, inst: &mut Instance, failure: Failure) -> Status {
    let name = S::name(function);
    match failure {
        Failure::Discard(message) => {
            inst.logger
                .log(Status::Discard, Category::Warning, &format!("{name}: {message}"));
            Status::Discard
        }
        Failure::Error(message) => {
            inst.logger.error(&format!("{name}: {message}"));
            inst.mode = Mode::Error;
            Status::Error
        }
        Failure::Fatal(message) => {
            inst.logger
                .log(Status::Fatal, Category::Fatal, &format!("{name}: {message}"));
            inst.mode = Mode::Fatal;
            Status::Fatal
        }
    }
}

/// A panic inside the frame: the instance (if `c` is one) is told and
/// becomes fatal. Logging may panic too; then only the status says it.
///
/// # Safety
/// As for [`call`].
#[cold]
#[inline(never)]
unsafe fn after_panic<S: Standard>(c: *mut c_void, function: S::Function, payload: &(dyn Any + Send)) -> Status {
    guard(Status::Fatal, || {
        // SAFETY: as for `call`.
        if let Some(inst) = unsafe { ptr::instance(c) } {
            let message = format!("{}: internal error: {}", S::name(function), panic_message(payload));
            inst.logger.log(Status::Fatal, Category::Fatal, &message);
            inst.mode = Mode::Fatal;
        }
        Status::Fatal
    })
}
