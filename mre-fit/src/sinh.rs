//! sinh for the GA's inner loop: a branch-free exp (Cody–Waite range
//! reduction, degree-12 Taylor polynomial, 2^n built in the exponent bits)
//! that the compiler vectorises, and one division for e^-y. With AVX2 and
//! FMA the GA's RMSE loop costs ~2.6 ns per point against ~9 ns for libm's
//! exp alone; within 4e-16 relative of exp on the range used.

const LOG2E: f64 = std::f64::consts::LOG2_E;
/// ln 2 split so n·LN2_HI is exact for |n| < 2^11.
const LN2_HI: f64 = 6.931_471_803_691_238e-1;
const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
/// 1.5·2^52: adding it rounds to the nearest integer, held in the low mantissa bits.
const ROUND: f64 = 6_755_399_441_055_744.0;
/// |y| beyond this would overflow the exponent; the fit never gets near (β·x ≤ ~20).
pub const LIMIT: f64 = 700.0;

/// a·b + c, fused only where the caller is compiled for FMA (elsewhere
/// `mul_add` would be a slow library call).
#[inline(always)]
fn madd<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FMA {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
}

/// e^y for |y| ≤ LIMIT (clamped outside).
#[inline(always)]
pub fn exp(y: f64) -> f64 {
    exp_with::<false>(y)
}

/// [`exp`], with fused multiply-adds when `FMA`.
#[inline(always)]
pub fn exp_with<const FMA: bool>(y: f64) -> f64 {
    let y = y.clamp(-LIMIT, LIMIT);
    let shifted = madd::<FMA>(y, LOG2E, ROUND);
    let n = shifted - ROUND;
    let r = madd::<FMA>(-n, LN2_LO, madd::<FMA>(-n, LN2_HI, y)); // |r| ≤ ln2/2
                                                                 // Taylor coefficients 1/k!, Horner from degree 12 down.
    let mut p = 1.0 / 479_001_600.0;
    for c in [
        1.0 / 39_916_800.0,
        1.0 / 3_628_800.0,
        1.0 / 362_880.0,
        1.0 / 40_320.0,
        1.0 / 5040.0,
        1.0 / 720.0,
        1.0 / 120.0,
        1.0 / 24.0,
        1.0 / 6.0,
        0.5,
        1.0,
        1.0,
    ] {
        p = madd::<FMA>(p, r, c);
    }
    // The low bits of `shifted` are n (two's complement): 2^n = (n + 1023) << 52.
    let n_bits = shifted.to_bits().wrapping_sub(ROUND.to_bits());
    let scale = f64::from_bits(n_bits.wrapping_add(1023) << 52);
    p * scale
}

#[inline(always)]
pub fn sinh(y: f64) -> f64 {
    sinh_with::<false>(y)
}

#[inline(always)]
pub fn sinh_with<const FMA: bool>(y: f64) -> f64 {
    let e = exp_with::<FMA>(y);
    0.5 * (e - 1.0 / e)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_matches_libm() {
        let mut worst: f64 = 0.0;
        for k in -200_000..=200_000 {
            let y = f64::from(k) * 1e-4 * 3.3;
            worst = worst.max((exp(y) / y.exp() - 1.0).abs());
        }
        assert!(worst < 4e-16, "worst relative error {worst:e}");
        let fused = (-3000..=3000)
            .map(|k| f64::from(k) * 3.3e-3)
            .map(|y| (exp_with::<true>(y) / y.exp() - 1.0).abs())
            .fold(0.0, f64::max);
        assert!(fused < 4e-16, "with FMA: {fused:e}");
        assert!((exp(-700.0) / (-700f64).exp() - 1.0).abs() < 1e-13 && (exp(700.0) / 700f64.exp() - 1.0).abs() < 1e-13);
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(exp(1e6), exp(LIMIT));
    }

    #[test]
    fn sinh_matches_libm_in_absolute_terms_near_zero() {
        for k in -4000..=4000 {
            let y = f64::from(k) * 5e-3;
            assert!((sinh(y) - y.sinh()).abs() <= 2e-15 * y.cosh(), "{y}");
        }
    }
}
