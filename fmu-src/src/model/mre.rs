//! The MRE pad force law (paper Eq. 3-4), the current rule and the three
//! parameter sets of Table 1 (docs/mre-mount.md).

use super::dual::Real;
use super::math;

/// Maximum coil current; the current rule is valid on [0, I_MAX].
pub const I_MAX: f64 = 2.0;

/// Coefficients of one MRE pad, SI: `F = k0·δ + c0·δ' + α·sinh(β·δ)`.
/// Generic so that they can carry a derivative with respect to the coil
/// current when the current is a state (model/dual.rs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MreCoefficients<T = f64> {
    /// Linear stiffness [N/m]
    pub k0: T,
    /// Viscous damping [N·s/m]
    pub c0: T,
    /// Strain-stiffening force scale [N]
    pub alpha: T,
    /// Strain-stiffening rate [1/m]
    pub beta: T,
}

impl<T: Real> MreCoefficients<T> {
    /// Pad force [N] at deflection `d` [m] and deflection rate `d_dot` [m/s].
    /// Eq. 4's Z = (1 − e^{−2βδ}) / (2e^{−βδ}) is exactly sinh(βδ).
    #[inline]
    pub fn force(&self, d: T, d_dot: T) -> T {
        d * self.k0 + d_dot * self.c0 + fast_sinh(d * self.beta) * self.alpha
    }
}

impl MreCoefficients {
    /// The same coefficients as constants of another scalar type.
    pub fn lift<T: Real>(&self) -> MreCoefficients<T> {
        MreCoefficients {
            k0: T::constant(self.k0),
            c0: T::constant(self.c0),
            alpha: T::constant(self.alpha),
            beta: T::constant(self.beta),
        }
    }

    /// Table 1 is in the test rig's units (N/mm, N·s/mm, N, 1/mm); only that
    /// reading reproduces Table 3. Converts them to SI.
    pub const fn from_test_rig_units(k0: f64, c0: f64, alpha: f64, beta: f64) -> Self {
        Self {
            k0: k0 * 1e3,
            c0: c0 * 1e3,
            alpha,
            beta: beta * 1e3,
        }
    }

    /// Elastic energy stored in the pad [J]: the integral of the
    /// non-viscous part of the force over the deflection.
    pub fn potential(&self, d: f64) -> f64 {
        let stiffening = if self.beta == 0.0 {
            0.0
        } else {
            self.alpha * (math::cosh(self.beta * d) - 1.0) / self.beta
        };
        0.5 * self.k0 * d * d + stiffening
    }

    /// Stiffness of the pad linearised at δ = 0 [N/m] (docs/linear-analysis.md).
    pub fn small_signal_stiffness(&self) -> f64 {
        self.k0 + self.alpha * self.beta
    }
}

/// sinh from one exp: libm's sinh is several times slower and this is the
/// hottest call of the right-hand side. Near 0 the difference cancels to an
/// absolute error of ~1e-16, far below anything α·sinh contributes to the
/// force; large arguments overflow to ±inf as sinh does.
#[inline]
fn fast_sinh<T: Real>(u: T) -> T {
    let e = u.exp();
    (e - e.recip()) * 0.5
}

/// Which column pair of Table 1 is used, and in which units it is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParameterSet {
    Optimized,
    Yu2016,
    /// The "Optimized" numbers taken literally as SI. Unphysical (the pack
    /// would sag about 4 m under gravity); exists only to reproduce the
    /// paper's vehicle-level figures.
    PaperUnits,
}

impl ParameterSet {
    /// The enumeration value used in the FMU interface.
    pub fn from_value(value: i32) -> Option<Self> {
        match value {
            1 => Some(Self::Optimized),
            2 => Some(Self::Yu2016),
            3 => Some(Self::PaperUnits),
            _ => None,
        }
    }

    pub fn value(self) -> i32 {
        match self {
            Self::Optimized => 1,
            Self::Yu2016 => 2,
            Self::PaperUnits => 3,
        }
    }

    /// Coefficients at 1 A and at 2 A, SI.
    pub fn at_1a_and_2a(self) -> [MreCoefficients; 2] {
        match self {
            // Table 1 "Optimized" 1A*/2A* unless `packaging --mre-params`
            // built fitted values in (model_description::mre_optimized).
            Self::Optimized => model_description::mre_optimized::AT_1A_AND_2A
                .map(|[k0, c0, alpha, beta]| MreCoefficients::from_test_rig_units(k0, c0, alpha, beta)),
            Self::Yu2016 => [
                MreCoefficients::from_test_rig_units(16.382, 0.648, 3.795, 1.227),
                MreCoefficients::from_test_rig_units(21.093, 1.063, 31.803, 0.640),
            ],
            Self::PaperUnits => [
                MreCoefficients {
                    k0: 18.02,
                    c0: 0.713,
                    alpha: 4.174,
                    beta: 1.350,
                },
                MreCoefficients {
                    k0: 22.096,
                    c0: 1.063,
                    alpha: 33.916,
                    beta: 0.648,
                },
            ],
        }
    }

    /// Coefficients at coil current `current` [A] (docs/mre-mount.md): k0, c0 and
    /// β are linear through the 1 A and 2 A values; α = α1·I^p with
    /// p = log2(α2/α1), exact at 1 A and 2 A and zero at 0 A (the literal
    /// linear rule would make α negative below about 0.86 A).
    pub fn at_current(self, current: f64) -> MreCoefficients {
        let [p1, p2] = self.at_1a_and_2a();
        let linear = |a: f64, b: f64| a + (current - 1.0) * (b - a);
        let exponent = math::log2(p2.alpha / p1.alpha);
        MreCoefficients {
            k0: linear(p1.k0, p2.k0),
            c0: linear(p1.c0, p2.c0),
            alpha: p1.alpha * math::powf(current, exponent),
            beta: linear(p1.beta, p2.beta),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_sinh_matches_libm_to_rounding() {
        let mut worst = 0.0_f64;
        for i in -4000..=4000 {
            let u = f64::from(i) * 5e-3 + 1e-7;
            let err = (fast_sinh(u) - u.sinh()).abs() / u.sinh().abs().max(1.0);
            worst = worst.max(err);
        }
        assert!(worst < 1e-15, "worst {worst}");
        assert_eq!(fast_sinh(800.0), f64::INFINITY);
        assert_eq!(fast_sinh(-800.0), f64::NEG_INFINITY);
        assert_eq!(fast_sinh(0.0), 0.0);
    }

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs().max(1e-300)
    }

    #[test]
    fn table1_is_converted_from_test_rig_units() {
        let [one, two] = ParameterSet::Optimized.at_1a_and_2a();
        assert_eq!(
            one,
            MreCoefficients {
                k0: 18_020.0,
                c0: 713.0,
                alpha: 4.174,
                beta: 1_350.0
            }
        );
        assert!(close(two.k0, 22_096.0, 1e-15) && close(two.beta, 648.0, 1e-15));
        let [yu1, yu2] = ParameterSet::Yu2016.at_1a_and_2a();
        assert!(close(yu1.k0, 16_382.0, 1e-15) && close(yu1.c0, 648.0, 1e-15));
        assert!(close(yu2.alpha, 31.803, 1e-15) && close(yu2.beta, 640.0, 1e-15));
        let [pu1, _] = ParameterSet::PaperUnits.at_1a_and_2a();
        assert_eq!(pu1.k0, 18.02);
    }

    #[test]
    fn current_rule_at_0_1_1p5_2_amperes() {
        let set = ParameterSet::Optimized;
        let [one, two] = set.at_1a_and_2a();
        assert_eq!(set.at_current(1.0), one);
        let at2 = set.at_current(2.0);
        for (a, b) in [
            (at2.k0, two.k0),
            (at2.c0, two.c0),
            (at2.alpha, two.alpha),
            (at2.beta, two.beta),
        ] {
            assert!(close(a, b, 1e-14), "{a} vs {b}");
        }
        // 1.5 A: midpoint for k0, c0, β; geometric mean for α (α1·1.5^p).
        let mid = set.at_current(1.5);
        assert!(close(mid.k0, 20_058.0, 1e-14));
        assert!(close(mid.c0, 888.0, 1e-14));
        assert!(close(mid.beta, 999.0, 1e-14));
        let p = (33.916f64 / 4.174).log2();
        assert!(close(mid.alpha, 4.174 * 1.5f64.powf(p), 1e-14));
        assert!(close(p, 3.0224, 1e-4), "p = {p}");
        // 0 A: no field stiffening; everything else stays positive.
        let zero = set.at_current(0.0);
        assert_eq!(zero.alpha, 0.0);
        assert!(close(zero.k0, 13_944.0, 1e-14) && close(zero.c0, 363.0, 1e-13) && close(zero.beta, 2_052.0, 1e-14));
        for s in [ParameterSet::Optimized, ParameterSet::Yu2016, ParameterSet::PaperUnits] {
            for i in 0..=20 {
                let c = s.at_current(f64::from(i) * 0.1);
                assert!(
                    c.k0 > 0.0 && c.c0 > 0.0 && c.beta > 0.0 && c.alpha >= 0.0,
                    "{s:?} at {i}"
                );
                assert!(c.small_signal_stiffness() > 0.0);
            }
        }
    }

    #[test]
    fn sinh_term_equals_eq4() {
        let c = ParameterSet::Optimized.at_current(2.0);
        let d = 1.7e-3;
        let z = (1.0 - (-2.0 * c.beta * d).exp()) / (2.0 * (-c.beta * d).exp());
        assert!(close(c.force(d, 0.0), c.k0 * d + c.alpha * z, 1e-13));
    }

    #[test]
    fn potential_is_the_integral_of_the_elastic_force() {
        let c = ParameterSet::Yu2016.at_current(1.3);
        let (d, h) = (2.5e-3, 1e-7);
        let numeric = (c.potential(d + h) - c.potential(d - h)) / (2.0 * h);
        // Measured: 1.0e-9 (the central difference at h = 1e-7 m).
        assert!(close(numeric, c.force(d, 0.0), 1e-8));
    }
}
