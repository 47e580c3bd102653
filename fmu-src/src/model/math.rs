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
    powf(x, y) -> f64 = x.powf(y), libm::pow;
    cosh(x) -> f64 = x.cosh(), libm::cosh;
    tanh(x) -> f64 = x.tanh(), libm::tanh;
    /// (sin x, cos x).
    sin_cos(x) -> (f64, f64) = x.sin_cos(), libm::sincos;
}
