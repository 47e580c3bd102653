//! sin and cos of one argument in plain IEEE arithmetic (no libm): the
//! random road evaluates a few hundred cosines per right-hand side, where
//! the C library's sincos cost ~45 ns each here, and arithmetic alone gives
//! the same bits on every platform (Rust never fuses a·b + c unless asked).
//!
//! Reduction by π/2 in three parts (fdlibm's constants: the first two have
//! 33 significant bits, so n·part is exact for n < 2^20), then fdlibm's
//! minimax polynomials on [−π/4, π/4] (__kernel_sin, __kernel_cos), whose
//! error is below one unit in the last place there. For |θ| up to ~10^6 rad
//! (a 2.83 cycles/m line at 56 km) the result is within a few 1e-16 of the
//! exact sine and cosine of the double θ; beyond, the reduction loses digits
//! gradually, far less than θ = k·x itself carries (its rounding is
//! ulp(θ) ≈ 1e-10 rad there).

// fdlibm's constants digit for digit as published (k_sin.c, k_cos.c,
// e_rem_pio2.c), so they can be checked against the source; each parses to
// the double fdlibm uses.
#![allow(clippy::excessive_precision)]

const FRAC_2_PI: f64 = std::f64::consts::FRAC_2_PI;
const PIO2_1: f64 = 1.570_796_326_734_125_614_17e+00;
const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
const PIO2_3: f64 = 2.022_266_248_711_166_455_80e-21;
/// 1.5·2^52: adding and subtracting it rounds a double below 2^51 to an integer.
const ROUND: f64 = 6_755_399_441_055_744.0;

const S1: f64 = -1.666_666_666_666_663_243_48e-01;
const S2: f64 = 8.333_333_333_322_489_461_24e-03;
const S3: f64 = -1.984_126_982_985_794_931_34e-04;
const S4: f64 = 2.755_731_370_707_006_767_89e-06;
const S5: f64 = -2.505_076_025_340_686_341_95e-08;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;
const C1: f64 = 4.166_666_666_666_660_190_37e-02;
const C2: f64 = -1.388_888_888_887_410_957_49e-03;
const C3: f64 = 2.480_158_728_947_672_941_78e-05;
const C4: f64 = -2.755_731_435_139_066_330_35e-07;
const C5: f64 = 2.087_572_321_298_174_827_90e-09;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// (sin θ, cos θ) for finite θ with |θ| < 2^51·π/2.
#[inline(always)]
pub fn sin_cos(theta: f64) -> (f64, f64) {
    let n = (theta * FRAC_2_PI + ROUND) - ROUND;
    let r = ((theta - n * PIO2_1) - n * PIO2_2) - n * PIO2_3;
    let z = r * r;
    let s = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
    let c = 1.0 - 0.5 * z + z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    // The quadrant q = n mod 4 rotates (s, c) by q·π/2: (s, c), (c, −s),
    // (−s, −c), (−c, s). Without branches (the quadrants of a road's lines
    // are random, and mispredicted branches cost more than the polynomials).
    let q = n as i64 as u64;
    let swap = (q & 1).wrapping_neg();
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let (a, b) = ((sb & !swap) | (cb & swap), (cb & !swap) | (sb & swap));
    (
        f64::from_bits(a ^ ((q & 2) << 62)),
        f64::from_bits(b ^ ((q.wrapping_add(1) & 2) << 62)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn it_agrees_with_the_c_library_to_a_few_ulps() {
        let mut worst: f64 = 0.0;
        let mut theta = -40.0;
        while theta < 2e6 {
            let (s, c) = sin_cos(theta);
            let (s0, c0) = theta.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
            // Evenly over [-40, 40] rad, then geometrically up to 2e6 rad.
            theta = if theta < 40.0 {
                theta + 0.013_1
            } else {
                theta * 1.000_37
            };
        }
        // Measured 3.3e-16 over this sweep (up to 2e6 rad).
        assert!(worst < 2e-15, "{worst:e}");
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
    }
}
