//! FMU states of fmi3Functions.h (the bodies are shared with FMI 2.0:
//! abi/fmu_state.rs). A state taken by an instance of one interface is
//! refused by an instance of the other.

use super::call;
use super::state::Function;
use super::types::*;
use crate::abi::fmu_state;

#[no_mangle]
pub unsafe extern "C" fn fmi3GetFMUState(instance: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    unsafe { call(instance, Function::GetFMUState, |inst| fmu_state::get(inst, state)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(instance: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    unsafe { call(instance, Function::SetFMUState, |inst| fmu_state::set(inst, state)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeFMUState(instance: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    unsafe { call(instance, Function::FreeFMUState, |_| fmu_state::free(state)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    unsafe {
        call(instance, Function::SerializedFMUStateSize, |inst| {
            fmu_state::serialized_size(inst, state, size)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    state: fmi3FMUState,
    out: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    unsafe {
        call(instance, Function::SerializeFMUState, |inst| {
            fmu_state::serialize(inst, state, out, size)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    bytes: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    unsafe {
        call(instance, Function::DeserializeFMUState, |inst| {
            fmu_state::deserialize(inst, bytes, size, state)
        })
    }
}
