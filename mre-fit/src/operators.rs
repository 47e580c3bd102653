//! The GA's operators as the paper names them (Sec. 2.3, step 4), in the
//! bounded forms of Deb's reference code (the same as pymoo's): binary
//! tournament, simulated binary crossover (SBX) and polynomial mutation.

use crate::bounds::Bounds;
use crate::rng::Rng;

/// Tournament selection. Competitors are drawn from shuffled permutations
/// of the population (as pymoo does), so every individual competes about
/// equally often; the fittest (lowest RMSE) of `size` wins, the first drawn
/// on a tie.
pub struct Tournament {
    size: usize,
    pool: Vec<usize>,
}

impl Tournament {
    pub fn new(size: usize) -> Self {
        Self { size, pool: vec![] }
    }

    fn draw(&mut self, n: usize, rng: &mut Rng) -> usize {
        if self.pool.is_empty() {
            // Fisher–Yates.
            self.pool = (0..n).collect();
            for i in (1..n).rev() {
                self.pool.swap(i, rng.index(i + 1));
            }
        }
        self.pool.pop().unwrap_or(0)
    }

    pub fn select(&mut self, fitness: &[f64], rng: &mut Rng) -> usize {
        let mut best = self.draw(fitness.len(), rng);
        for _ in 1..self.size {
            let other = self.draw(fitness.len(), rng);
            if fitness[other] < fitness[best] {
                best = other;
            }
        }
        best
    }
}

/// SBX spread factor for one side, bounded so the child stays in the box.
fn spread(rand: f64, beta: f64, eta: f64) -> f64 {
    let alpha = 2.0 - beta.powf(-(eta + 1.0));
    if rand <= 1.0 / alpha {
        (rand * alpha).powf(1.0 / (eta + 1.0))
    } else {
        (1.0 / (2.0 - rand * alpha)).powf(1.0 / (eta + 1.0))
    }
}

/// Bounded SBX with distribution index `eta`. Each gene is recombined with
/// probability 1/2 (Deb's and pymoo's default) and the two children's genes
/// are swapped with probability 1/2.
pub fn sbx(p1: &[f64], p2: &[f64], bounds: &Bounds, eta: f64, rng: &mut Rng) -> (Vec<f64>, Vec<f64>) {
    let (mut c1, mut c2) = (p1.to_vec(), p2.to_vec());
    for i in 0..p1.len() {
        if rng.uniform() > 0.5 || (p1[i] - p2[i]).abs() <= 1e-14 {
            continue;
        }
        let (xl, xu) = (bounds.lower[i], bounds.upper[i]);
        let (y1, y2) = (p1[i].min(p2[i]), p1[i].max(p2[i]));
        let rand = rng.uniform();
        let low = 0.5 * ((y1 + y2) - spread(rand, 1.0 + 2.0 * (y1 - xl) / (y2 - y1), eta) * (y2 - y1));
        let high = 0.5 * ((y1 + y2) + spread(rand, 1.0 + 2.0 * (xu - y2) / (y2 - y1), eta) * (y2 - y1));
        let (low, high) = (low.clamp(xl, xu), high.clamp(xl, xu));
        if rng.uniform() < 0.5 {
            (c1[i], c2[i]) = (high, low);
        } else {
            (c1[i], c2[i]) = (low, high);
        }
    }
    (c1, c2)
}

/// Polynomial mutation with distribution index `eta`; each gene mutates
/// with probability `prob`.
pub fn polynomial_mutation(x: &mut [f64], bounds: &Bounds, eta: f64, prob: f64, rng: &mut Rng) {
    let power = 1.0 / (eta + 1.0);
    for (i, y) in x.iter_mut().enumerate() {
        if rng.uniform() >= prob {
            continue;
        }
        let (xl, xu) = (bounds.lower[i], bounds.upper[i]);
        let (d1, d2) = ((*y - xl) / (xu - xl), (xu - *y) / (xu - xl));
        let r = rng.uniform();
        let dq = if r < 0.5 {
            let v = 2.0 * r + (1.0 - 2.0 * r) * (1.0 - d1).powf(eta + 1.0);
            v.powf(power) - 1.0
        } else {
            let v = 2.0 * (1.0 - r) + 2.0 * (r - 0.5) * (1.0 - d2).powf(eta + 1.0);
            1.0 - v.powf(power)
        };
        *y = (*y + dq * (xu - xl)).clamp(xl, xu);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box(n: usize) -> Bounds {
        Bounds {
            lower: vec![0.0; n],
            upper: vec![1.0; n],
        }
    }

    #[test]
    fn tournament_of_two_prefers_the_fitter() {
        let fitness = [3.0, 1.0, 2.0, 0.5];
        let mut rng = Rng::new(1);
        let mut t = Tournament::new(2);
        let mut wins = [0usize; 4];
        for _ in 0..16_000 {
            wins[t.select(&fitness, &mut rng)] += 1;
        }
        // Pairs from permutations of 4: the best wins its pair every time (1/2 of
        // all tournaments), the worst never; 2nd and 3rd win 1/3 and 1/6.
        assert_eq!((wins[0], wins[3]), (0, 8000), "{wins:?}");
        // Sampling bounds: 300 is 5.0 and 6.4 sigma of the binomial counts (60, 47).
        assert!(
            (wins[1] as f64 - 5333.0).abs() < 300.0 && (wins[2] as f64 - 2667.0).abs() < 300.0,
            "{wins:?}"
        );
    }

    #[test]
    fn sbx_children_stay_in_the_box_and_keep_the_mean() {
        let b = unit_box(1);
        let mut rng = Rng::new(3);
        let (mut n, mut spread_sum) = (0usize, 0.0);
        for _ in 0..20_000 {
            let (c1, c2) = sbx(&[0.4], &[0.6], &b, 10.0, &mut rng);
            assert!(b.contains(&c1) && b.contains(&c2));
            if c1[0] != 0.4 && c1[0] != 0.6 {
                // Far from the bounds SBX preserves the parents' mean.
                assert!((c1[0] + c2[0] - 1.0).abs() < 1e-12);
                spread_sum += (c1[0] - c2[0]).abs();
                n += 1;
            }
        }
        // A sampling bound: 5.7 sigma of the crossed fraction (sigma 0.0035).
        assert!((n as f64 / 20_000.0 - 0.5).abs() < 0.02, "crossed {n}");
        // With η = 10 the children's spread averages close to the parents' 0.2.
        let mean = spread_sum / n as f64;
        assert!((0.17..0.23).contains(&mean), "mean spread {mean}");
    }

    #[test]
    fn mutation_rate_and_box() {
        let b = unit_box(10);
        let mut rng = Rng::new(5);
        let mut changed = 0;
        for _ in 0..2000 {
            let mut x = vec![0.999; 10];
            polynomial_mutation(&mut x, &b, 20.0, 0.1, &mut rng);
            assert!(b.contains(&x));
            changed += x.iter().filter(|&&v| v != 0.999).count();
        }
        // A sampling bound: 4.7 sigma of the mutated fraction (sigma 0.0021).
        assert!((changed as f64 / 20_000.0 - 0.1).abs() < 0.01, "{changed}");
    }
}
