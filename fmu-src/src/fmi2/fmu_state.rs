//! FMU states: fmi2GetFMUstate, fmi2SetFMUstate, fmi2FreeFMUstate and
//! their serialisation, for both interfaces (the bodies are shared with
//! FMI 3.0: abi/fmu_state.rs).

use super::call;
use super::state::Function;
use super::types::*;
use crate::abi::fmu_state;

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    unsafe { call(c, Function::GetFMUstate, |inst| fmu_state::get(inst, state)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    unsafe { call(c, Function::SetFMUstate, |inst| fmu_state::set(inst, state)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    unsafe { call(c, Function::FreeFMUstate, |_| fmu_state::free(state)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe {
        call(c, Function::SerializedFMUstateSize, |inst| {
            fmu_state::serialized_size(inst, state, size)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    state: fmi2FMUstate,
    out: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe {
        call(c, Function::SerializeFMUstate, |inst| {
            fmu_state::serialize(inst, state, out.cast(), size)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        call(c, Function::DeSerializeFMUstate, |inst| {
            fmu_state::deserialize(inst, bytes.cast(), size, state)
        })
    }
}
