//! What the in-process C-ABI tests share: callbacks without a logger and
//! this build's GUID.

use std::ffi::CString;
use MRBDHalfCar::fmi2::types::fmi2CallbackFunctions;

#[allow(dead_code)]
pub const NO_LOGGER: fmi2CallbackFunctions = fmi2CallbackFunctions {
    logger: None,
    allocateMemory: None,
    freeMemory: None,
    stepFinished: None,
    componentEnvironment: std::ptr::null_mut(),
};

#[allow(dead_code)]
/// MRBDHalfCar's GUID as the binary holds it (computed at build time; computing it from the
/// table takes milliseconds, which thousands of instantiations would pay).
pub fn guid() -> CString {
    CString::new(MRBDHalfCar::guid::of(&model_description::HALF_CAR)).unwrap()
}

/// A small deterministic generator for test states (no dependency).
pub struct Lcg(u64);

#[allow(dead_code)]
impl Lcg {
    pub fn new(seed: u64) -> Self {
        Self(seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407))
    }

    /// Uniform on [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Roughly standard normal (sum of four uniforms, centred and scaled).
    pub fn normal(&mut self) -> f64 {
        ((0..4).map(|_| self.uniform()).sum::<f64>() - 2.0) * 3.0f64.sqrt()
    }
}

/// An FMI 3.0 instance of `model` named `name`, without a logger, in Model Exchange or
/// Co-Simulation (no event mode, no early return), just instantiated; null when refused.
///
/// # Safety
/// The returned instance is freed with `fmi3FreeInstance`.
#[allow(dead_code)]
pub unsafe fn fmi3_instantiate(
    model: &model_description::ModelInterface,
    name: &std::ffi::CStr,
    model_exchange: bool,
) -> MRBDHalfCar::fmi3::fmi3Instance {
    use std::ptr::{null, null_mut};
    use MRBDHalfCar::fmi3::*;
    let token = CString::new(MRBDHalfCar::guid::instantiation_token(model)).unwrap();
    // SAFETY: valid strings and no callbacks; the FMU copies what it keeps.
    unsafe {
        if model_exchange {
            fmi3InstantiateModelExchange(name.as_ptr(), token.as_ptr(), null(), false, false, null_mut(), None)
        } else {
            fmi3InstantiateCoSimulation(
                name.as_ptr(),
                token.as_ptr(),
                null(),
                false,
                false,
                false,
                false,
                null(),
                0,
                null_mut(),
                None,
                None,
            )
        }
    }
}

/// [`fmi3_instantiate`], then initialised from t = 0 with the stop time `stop_time`.
///
/// # Safety
/// As [`fmi3_instantiate`].
#[allow(dead_code)]
pub unsafe fn fmi3_initialized(
    model: &model_description::ModelInterface,
    name: &std::ffi::CStr,
    model_exchange: bool,
    stop_time: f64,
) -> MRBDHalfCar::fmi3::fmi3Instance {
    use MRBDHalfCar::fmi3::*;
    // SAFETY: the FMI 3.0 calling sequence on a fresh instance.
    unsafe {
        let i = fmi3_instantiate(model, name, model_exchange);
        assert!(!i.is_null());
        assert_eq!(
            fmi3EnterInitializationMode(i, false, 0.0, 0.0, true, stop_time),
            fmi3Status::OK
        );
        assert_eq!(fmi3ExitInitializationMode(i), fmi3Status::OK);
        i
    }
}
