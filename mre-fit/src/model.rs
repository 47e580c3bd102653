//! The fitted law in the test rig's units (displacement in mm, as the CSV):
//! `F = k0·x + c0·ẋ + α·sinh(β·x) + F0` (paper Eq. 3-4, docs/mre-mount.md), and the
//! objective of paper Eq. 5, the RMSE of the force over the data.

pub use crate::sinh::sinh;
use serde::Serialize;

/// k0 [N/mm], c0 [N·s/mm], α [N], β [1/mm], F0 [N].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Params {
    pub k0: f64,
    pub c0: f64,
    pub alpha: f64,
    pub beta: f64,
    pub f0: f64,
}

/// Gene order of the GA's chromosome; F0 is the fifth gene only with an offset.
pub const GENE_NAMES: [&str; 5] = ["k0", "c0", "alpha", "beta", "f0"];

impl Params {
    #[inline(always)]
    pub fn force(&self, x: f64, v: f64) -> f64 {
        self.k0 * x + self.c0 * v + self.alpha * sinh(self.beta * x) + self.f0
    }

    /// From a chromosome of 4 genes (F0 = 0) or 5.
    pub fn from_genes(g: &[f64]) -> Self {
        let gene = |i: usize| g.get(i).copied().unwrap_or(0.0);
        Self {
            k0: gene(0),
            c0: gene(1),
            alpha: gene(2),
            beta: gene(3),
            f0: gene(4),
        }
    }

    pub fn genes(&self, with_offset: bool) -> Vec<f64> {
        let all = [self.k0, self.c0, self.alpha, self.beta, self.f0];
        all[..if with_offset { 5 } else { 4 }].to_vec()
    }
}

/// The samples of one or more records at one current, in SoA layout.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Dataset {
    /// Displacement [mm]
    pub x: Vec<f64>,
    /// Velocity [mm/s] from the smoothing derivative
    pub v: Vec<f64>,
    /// Measured force [N]
    pub f: Vec<f64>,
}

impl Dataset {
    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Paper Eq. 5: sqrt(mean((F_exp − F_model)²)) [N].
    pub fn rmse(&self, p: &Params) -> f64 {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
            // SAFETY: the CPU has AVX2 and FMA, checked just above.
            return unsafe { self.rmse_avx2(p) };
        }
        self.rmse_with::<false>(p)
    }

    /// The same loop compiled for AVX2 and FMA: four lanes instead of SSE2's two.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn rmse_avx2(&self, p: &Params) -> f64 {
        self.rmse_with::<true>(p)
    }

    #[inline(always)]
    fn rmse_with<const FMA: bool>(&self, p: &Params) -> f64 {
        let residual = |x: f64, v: f64, f: f64| {
            f - (p.k0 * x + p.c0 * v + p.alpha * crate::sinh::sinh_with::<FMA>(p.beta * x) + p.f0)
        };
        // Eight independent partial sums let the compiler vectorise the
        // loop (a single running sum fixes the order of the additions).
        const LANES: usize = 8;
        let mut acc = [0.0; LANES];
        let (x, v, f) = (
            self.x.chunks_exact(LANES),
            self.v.chunks_exact(LANES),
            self.f.chunks_exact(LANES),
        );
        let tail: f64 = x
            .remainder()
            .iter()
            .zip(v.remainder())
            .zip(f.remainder())
            .map(|((&x, &v), &f)| residual(x, v, f).powi(2))
            .sum();
        for ((x, v), f) in x.zip(v).zip(f) {
            for l in 0..LANES {
                let r = residual(x[l], v[l], f[l]);
                acc[l] += r * r;
            }
        }
        ((acc.iter().sum::<f64>() + tail) / self.len() as f64).sqrt()
    }

    /// Largest |x| [mm] and |F| [N]: the scales of the data.
    pub fn peaks(&self) -> (f64, f64) {
        let peak = |s: &[f64]| s.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        (peak(&self.x), peak(&self.f))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_and_rmse() {
        let p = Params {
            k0: 18.02,
            c0: 0.713,
            alpha: 4.174,
            beta: 1.35,
            f0: 0.5,
        };
        let expected = 18.02 * 2.0 + 0.713 * 10.0 + 4.174 * (2.7f64).sinh() + 0.5;
        assert!((p.force(2.0, 10.0) - expected).abs() < 1e-12);
        let data = Dataset {
            x: vec![2.0, 0.0],
            v: vec![10.0, 0.0],
            f: vec![expected + 3.0, 0.5 - 4.0],
        };
        assert!((data.rmse(&p) - 12.5f64.sqrt()).abs() < 1e-12);
        assert_eq!(data.peaks(), (2.0, expected + 3.0));
    }

    #[test]
    fn genes_round_trip() {
        let p = Params {
            k0: 1.0,
            c0: 2.0,
            alpha: 3.0,
            beta: 4.0,
            f0: 5.0,
        };
        assert_eq!(Params::from_genes(&p.genes(true)), p);
        assert_eq!(Params::from_genes(&p.genes(false)), Params { f0: 0.0, ..p });
    }
}
