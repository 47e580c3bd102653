//! The Co-Simulation functions of fmi2Functions.h: stepping, input and
//! output derivatives, and the status queries.

use super::state::Function;
use super::types::*;
use super::{call, fail, unsupported};
use crate::abi::ptr;
use crate::instance::{Failure, Outcome};

/// The value references and derivative orders of the two derivative calls.
unsafe fn refs_and_orders<'a>(
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
) -> Outcome<(&'a [u32], &'a [i32])> {
    // SAFETY: by contract `nvr` readable elements each, checked for NULL.
    unsafe {
        Ok((
            ptr::slice(vr, nvr, "vr").map_err(Failure::from)?,
            ptr::slice(order, nvr, "order").map_err(Failure::from)?,
        ))
    }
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
        call(c, Function::SetRealInputDerivatives, |inst| {
            let (refs, orders) = refs_and_orders(vr, nvr, order)?;
            let values = ptr::slice(value, nvr, "value").map_err(Failure::from)?;
            inst.set_input_derivatives(refs, orders, values, "fmi2SetRealInputDerivatives")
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
        call(c, Function::GetRealOutputDerivatives, |inst| {
            let (refs, orders) = refs_and_orders(vr, nvr, order)?;
            let values = ptr::slice_mut(value, nvr, "value").map_err(Failure::from)?;
            inst.output_derivatives(refs, orders, values, "fmi2GetRealOutputDerivatives")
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
    unsafe {
        call(c, Function::DoStep, |inst| {
            inst.do_step(current_communication_point, communication_step_size)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // Allowed in no state: fmi2DoStep never returns fmi2Pending.
    unsafe { call(c, Function::CancelStep, |_| Ok(())) }
}

const NOT_ASYNCHRONOUS: &str =
    "fmi2DoStep never runs asynchronously (canRunAsynchronuously=\"false\"), so there is no such status";

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, _kind: fmi2StatusKind, _value: *mut fmi2Status) -> fmi2Status {
    unsafe { unsupported(c, Function::GetStatus, NOT_ASYNCHRONOUS) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    unsafe {
        call(c, Function::GetRealStatus, |inst| match kind {
            fmi2LastSuccessfulTime => ptr::write(value, inst.last_successful_time()).map_err(Failure::from),
            _ => fail(format!(
                "status kind {kind} is not a Real status; fmi2LastSuccessfulTime (2) is"
            )),
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    _kind: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe { unsupported(c, Function::GetIntegerStatus, "FMI 2.0 defines no Integer status") }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        call(c, Function::GetBooleanStatus, |_| match kind {
            // The model never asks to end the simulation early.
            fmi2Terminated => ptr::write(value, fmi2False).map_err(Failure::from),
            _ => fail(format!(
                "status kind {kind} is not a Boolean status; fmi2Terminated (3) is"
            )),
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    _kind: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    unsafe { unsupported(c, Function::GetStringStatus, NOT_ASYNCHRONOUS) }
}
