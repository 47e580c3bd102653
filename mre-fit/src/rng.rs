//! The GA's random numbers: PCG 64 (the same stream on every platform)
//! seeded from `--seed`, drawn only on the main thread, so a seed gives the
//! same run whatever rayon's scheduling.

use rand_core::{RngCore, SeedableRng};
use rand_pcg::Pcg64Mcg;

pub struct Rng(Pcg64Mcg);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(Pcg64Mcg::seed_from_u64(seed))
    }

    /// Uniform on [0, 1), 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform on 0..n (Lemire's multiply-shift; the bias is below 2^-57 for n ≤ 100).
    pub fn index(&mut self, n: usize) -> usize {
        ((u128::from(self.0.next_u64()) * n as u128) >> 64) as usize
    }

    /// Standard normal (Box–Muller), for synthetic noise.
    pub fn normal(&mut self) -> f64 {
        let u = 1.0 - self.uniform(); // (0, 1]: ln is finite
        let v = self.uniform();
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_stream_and_sane_moments() {
        let (mut a, mut b) = (Rng::new(7), Rng::new(7));
        let xs: Vec<f64> = (0..20_000).map(|_| a.uniform()).collect();
        assert!(xs.iter().zip((0..20_000).map(|_| b.uniform())).all(|(x, y)| *x == y));
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        // Sampling bounds, not measured ones: 0.01 is 4.9 sigma of the mean of
        // 20 000 uniforms (sigma 0.0020), 0.03 is 3 sigma of mean z^2 (sigma 0.010).
        assert!((mean - 0.5).abs() < 0.01 && xs.iter().all(|&x| (0.0..1.0).contains(&x)));
        let mut c = Rng::new(8);
        let zs: Vec<f64> = (0..20_000).map(|_| c.normal()).collect();
        let var = zs.iter().map(|z| z * z).sum::<f64>() / zs.len() as f64;
        assert!((var - 1.0).abs() < 0.03, "variance {var}");
        let mut counts = [0usize; 3];
        for _ in 0..3000 {
            counts[c.index(3)] += 1;
        }
        assert!(counts.iter().all(|&k| (900..1100).contains(&k)), "{counts:?}");
    }
}
