//! The sinusoidal road of docs/road.md: z_r(x) = A·sin(2πx/λ) for x ≥ 0,
//! flat before.

use super::Spatial;
use crate::model::math;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sine {
    /// A [m]
    pub amplitude: f64,
    /// λ [m]
    pub wavelength: f64,
    /// The rear tyre's phase lag k·L as (sin, cos): computed once, so that
    /// both tyres cost one sin_cos per right-hand side.
    rear_lag: (f64, f64),
}

impl Sine {
    pub fn new(amplitude: f64, wavelength: f64, wheelbase: f64) -> Self {
        let k = 2.0 * std::f64::consts::PI / wavelength;
        Self {
            amplitude,
            wavelength,
            rear_lag: math::sin_cos(k * wheelbase),
        }
    }

    fn wavenumber(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.wavelength
    }

    #[inline]
    fn point(&self, k: f64, s: f64, c: f64) -> Spatial {
        Spatial {
            z: self.amplitude * s,
            slope: self.amplitude * k * c,
        }
    }

    /// Both tyres at the front tyre's distance `x` [m], the rear on the sine
    /// when `rear_on`: its phase from the front's by the angle difference
    /// formula.
    #[inline]
    pub fn both(&self, x: f64, rear_on: bool) -> [Spatial; 2] {
        let k = self.wavenumber();
        let (s, c) = math::sin_cos(k * x);
        let front = self.point(k, s, c);
        if rear_on {
            let (sl, cl) = self.rear_lag;
            [front, self.point(k, s * cl - c * sl, c * cl + s * sl)]
        } else {
            [front, Spatial::default()]
        }
    }

    /// At distance `x` [m] on the sine.
    pub fn at(&self, x: f64) -> Spatial {
        let k = self.wavenumber();
        let (s, c) = math::sin_cos(k * x);
        self.point(k, s, c)
    }
}
