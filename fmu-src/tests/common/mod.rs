//! What the in-process C-ABI tests share: callbacks without a logger and
//! this build's GUID.

use std::ffi::CString;
use MRBDHalfCar::fmi2::types::fmi2CallbackFunctions;

pub const NO_LOGGER: fmi2CallbackFunctions = fmi2CallbackFunctions {
    logger: None,
    allocateMemory: None,
    freeMemory: None,
    stepFinished: None,
    componentEnvironment: std::ptr::null_mut(),
};

pub fn guid() -> CString {
    CString::new(model_description::guid::guid(&model_description::HALF_CAR)).unwrap()
}
