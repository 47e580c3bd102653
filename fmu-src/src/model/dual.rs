//! Forward-mode automatic differentiation with one direction: a dual number
//! a + b·ε with ε² = 0. The equations of motion are written once, generic
//! over [`Real`]; evaluated with f64 they are the simulation, evaluated with
//! [`Dual`] seeded along a direction they give the exact directional
//! derivative J·v in one pass (fmi2GetDirectionalDerivative), with no
//! difference quotient and no hand-written Jacobian to keep in step with
//! the model.
//!
//! Hand-written rather than a crate: the model needs seven operations, and
//! the generic bounds of num-dual (Signed, Display, Sum, ... and a trait
//! that changed shape between 0.14 and 0.15) would cost more than they save.

use super::math;
use std::fmt::Debug;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// The scalar the equations are generic over. Operations with an f64 on the
/// right keep parameters plain numbers.
pub trait Real:
    Copy
    + Debug
    + Default
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    fn constant(x: f64) -> Self;
    /// The value (the real part).
    fn re(self) -> f64;
    fn recip(self) -> Self;
    fn exp(self) -> Self;
    fn tanh(self) -> Self;
    fn powf(self, p: f64) -> Self;

    /// The larger of self and a constant, decided on the values.
    fn max_constant(self, floor: f64) -> Self {
        if self.re() >= floor {
            self
        } else {
            Self::constant(floor)
        }
    }
}

impl Real for f64 {
    #[inline]
    fn constant(x: f64) -> Self {
        x
    }
    #[inline]
    fn re(self) -> f64 {
        self
    }
    #[inline]
    fn recip(self) -> Self {
        1.0 / self
    }
    #[inline]
    fn exp(self) -> Self {
        math::exp(self)
    }
    #[inline]
    fn tanh(self) -> Self {
        math::tanh(self)
    }
    #[inline]
    fn powf(self, p: f64) -> Self {
        math::powf(self, p)
    }
    #[inline]
    fn max_constant(self, floor: f64) -> Self {
        self.max(floor)
    }
}

/// re + eps·ε.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Dual {
    pub re: f64,
    pub eps: f64,
}

impl Dual {
    pub const fn new(re: f64, eps: f64) -> Self {
        Self { re, eps }
    }
}

impl Add for Dual {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self::new(self.re + o.re, self.eps + o.eps)
    }
}

impl Sub for Dual {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self::new(self.re - o.re, self.eps - o.eps)
    }
}

impl Mul for Dual {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Self::new(self.re * o.re, self.re * o.eps + self.eps * o.re)
    }
}

impl Div for Dual {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        Self::new(self.re / o.re, (self.eps * o.re - self.re * o.eps) / (o.re * o.re))
    }
}

impl Neg for Dual {
    type Output = Self;
    fn neg(self) -> Self {
        Self::new(-self.re, -self.eps)
    }
}

impl Add<f64> for Dual {
    type Output = Self;
    fn add(self, k: f64) -> Self {
        Self::new(self.re + k, self.eps)
    }
}

impl Sub<f64> for Dual {
    type Output = Self;
    fn sub(self, k: f64) -> Self {
        Self::new(self.re - k, self.eps)
    }
}

impl Mul<f64> for Dual {
    type Output = Self;
    fn mul(self, k: f64) -> Self {
        Self::new(self.re * k, self.eps * k)
    }
}

impl Div<f64> for Dual {
    type Output = Self;
    fn div(self, k: f64) -> Self {
        Self::new(self.re / k, self.eps / k)
    }
}

impl Real for Dual {
    fn constant(x: f64) -> Self {
        Self::new(x, 0.0)
    }
    fn re(self) -> f64 {
        self.re
    }
    fn recip(self) -> Self {
        Self::new(1.0 / self.re, -self.eps / (self.re * self.re))
    }
    fn exp(self) -> Self {
        let e = math::exp(self.re);
        Self::new(e, e * self.eps)
    }
    fn tanh(self) -> Self {
        let t = math::tanh(self.re);
        Self::new(t, (1.0 - t * t) * self.eps)
    }
    fn powf(self, p: f64) -> Self {
        if self.re == 0.0 {
            // d(x^p)/dx at 0 is 0 for p > 1, the only exponents the current rule uses.
            return Self::new(
                math::powf(self.re, p),
                if p > 1.0 { 0.0 } else { f64::INFINITY * self.eps },
            );
        }
        // p x^(p-1) = p x^p / x: one power, not two.
        let power = math::powf(self.re, p);
        Self::new(power, p * power / self.re * self.eps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A function using every operation, generic like the model.
    fn f<T: Real>(x: T) -> T {
        let a = (x * 3.0 + 1.0) / (x - 7.0);
        let b = x.exp() * x.tanh() - x.powf(3.1) * 0.5;
        (a * b + x.recip()).max_constant(-1e9) - (-x) / 2.0
    }

    #[test]
    fn derivatives_match_central_differences() {
        for &x in &[0.3, 1.1, 2.7] {
            let exact = f(Dual::new(x, 1.0));
            let h = 1e-6;
            let numeric = (f(x + h) - f(x - h)) / (2.0 * h);
            assert_eq!(exact.re, f(x), "the value is the f64 evaluation, bit for bit");
            // Measured: 8.5e-11 (the central difference's rounding at h = 1e-6).
            assert!(
                (exact.eps - numeric).abs() < 1e-9 * numeric.abs().max(1.0),
                "{x}: {} vs {numeric}",
                exact.eps
            );
        }
    }
}
