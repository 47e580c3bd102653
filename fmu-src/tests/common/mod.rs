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
