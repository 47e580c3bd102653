//! The transcendental functions the model's results depend on, in one place.
//! With the feature `portable-math` (a default one, and the explorer's) they
//! are the Rust `libm` crate's: the same bits on every platform, and the
//! functions std itself uses on wasm32, so that the explorer's WebAssembly
//! build (explorer/) and the FMU agree bit for bit. Without it they are the
//! platform's (glibc, the Windows CRT, Apple's libm), which differ from each
//! other by an ulp for some arguments.
//! (The ISO road's many sines have their own plain-IEEE sin/cos, road/trig.rs.)

macro_rules! functions {
    ($($(#[$doc:meta])* $name:ident($($arg:ident),+) -> $out:ty = $std:expr, $libm:path;)*) => {$(
        $(#[$doc])*
        #[inline]
        pub fn $name($($arg: f64),+) -> $out {
            #[cfg(feature = "portable-math")]
            {
                $libm($($arg),+)
            }
            #[cfg(not(feature = "portable-math"))]
            {
                $std
            }
        }
    )*};
}

functions! {
    exp(x) -> f64 = x.exp(), libm::exp;
    exp_m1(x) -> f64 = x.exp_m1(), libm::expm1;
    ln(x) -> f64 = x.ln(), libm::log;
    log2(x) -> f64 = x.log2(), libm::log2;
    /// x^y.
    powf(x, y) -> f64 = x.powf(y), portable_pow;
    cosh(x) -> f64 = x.cosh(), libm::cosh;
    tanh(x) -> f64 = x.tanh(), libm::tanh;
    /// (sin x, cos x).
    sin_cos(x) -> (f64, f64) = x.sin_cos(), libm::sincos;
}

/// x^y for the portable build: exp(y ln x) where x is positive and finite, within a few ulps of a
/// correctly rounded power for the model's exponents (|y ln x| < 20), and 2.2 times faster than the
/// libm crate's `pow` (50 ns against 23 ns a call, measured), which the current rule calls in every
/// right-hand side of a semi-active run; the libm crate's `pow` for every other x.
#[cfg(feature = "portable-math")]
#[inline]
fn portable_pow(x: f64, y: f64) -> f64 {
    if x > 0.0 && x.is_finite() && y.is_finite() {
        libm::exp(y * libm::log(x))
    } else {
        libm::pow(x, y)
    }
}

#[cfg(all(test, feature = "portable-math"))]
mod tests {
    #[test]
    fn the_portable_power_is_the_power_to_a_few_ulps() {
        let mut worst = 0.0f64;
        for i in 1..=2000 {
            let x = f64::from(i) * 1e-3;
            for y in [3.0204, 0.2, -0.2, 1.0 / 7.0, 1.0 / 8.0, -1.0, 2.5] {
                let (a, b) = (super::portable_pow(x, y), libm::pow(x, y));
                worst = worst.max(((a - b) / b).abs());
            }
        }
        // Measured: 2.2e-15 (about 10 ulps, at the smallest x).
        assert!(worst < 3e-14, "{worst}");
        assert_eq!(super::portable_pow(0.0, 3.0), 0.0);
        assert_eq!(super::portable_pow(0.0, 0.0), 1.0);
    }
}
