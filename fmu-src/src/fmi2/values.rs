//! The getters and setters of fmi2Functions.h and fmi2GetDirectionalDerivative.

use super::state::Function;
use super::types::*;
use super::{call, fail};
use crate::abi::ptr;
use crate::instance::{Failure, Instance, Outcome, Value};

/// The frame of every fmi2Get*: checks the two arrays, then reads into `value`.
unsafe fn get_values<T>(
    c: fmi2Component,
    function: Function,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    read: impl FnOnce(&mut Instance, &[u32], &mut [T]) -> Outcome,
) -> fmi2Status {
    unsafe {
        call(c, function, |inst| {
            let refs = ptr::slice(vr, nvr, "vr").map_err(Failure::from)?;
            let values = ptr::slice_mut(value, nvr, "value").map_err(Failure::from)?;
            read(inst, refs, values)
        })
    }
}

/// The frame of every fmi2Set*: checks the two arrays, then writes from `value`.
unsafe fn set_values<T>(
    c: fmi2Component,
    function: Function,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    write: impl FnOnce(&mut Instance, &[u32], &[T]) -> Outcome,
) -> fmi2Status {
    unsafe {
        call(c, function, |inst| {
            let refs = ptr::slice(vr, nvr, "vr").map_err(Failure::from)?;
            let values = ptr::slice(value, nvr, "value").map_err(Failure::from)?;
            write(inst, refs, values)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        get_values(c, Function::GetReal, vr, nvr, value, |inst, refs, values| {
            inst.get_real(refs, values)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        get_values(c, Function::GetInteger, vr, nvr, value, |inst, refs, values| {
            inst.get_integer(refs, values)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        get_values(c, Function::GetBoolean, vr, nvr, value, |inst, refs, _| {
            inst.no_variables_of(refs, "Boolean")
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        get_values(c, Function::GetString, vr, nvr, value, |inst, refs, _| {
            inst.no_variables_of(refs, "String")
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        set_values(c, Function::SetReal, vr, nvr, value, |inst, refs, values| {
            inst.set(refs, values, "Real", Value::Real)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    unsafe {
        set_values(c, Function::SetInteger, vr, nvr, value, |inst, refs, values| {
            inst.set(refs, values, "Integer", Value::Integer)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    unsafe {
        set_values(c, Function::SetBoolean, vr, nvr, value, |inst, refs, _| {
            inst.no_variables_of(refs, "Boolean")
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    unsafe {
        set_values(c, Function::SetString, vr, nvr, value, |inst, refs, _| {
            inst.no_variables_of(refs, "String")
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
        call(c, Function::GetDirectionalDerivative, |inst| {
            if !inst.model.capabilities.provides_directional_derivative {
                return fail("directional derivatives are not provided (providesDirectionalDerivative=\"false\")");
            }
            let unknowns = ptr::slice(unknown_refs, n_unknown, "vUnknown_ref").map_err(Failure::from)?;
            let knowns = ptr::slice(known_refs, n_known, "vKnown_ref").map_err(Failure::from)?;
            let seed = ptr::slice(dv_known, n_known, "dvKnown").map_err(Failure::from)?;
            let result = ptr::slice_mut(dv_unknown, n_unknown, "dvUnknown").map_err(Failure::from)?;
            inst.directional_derivative(unknowns, knowns, seed, result)
        })
    }
}
