//! A random road of ISO 8608 (docs/road.md#iso-8608-random-road): one
//! realisation of the displacement PSD G_d(n) = G_d(n0)·(n/n0)^(−w),
//! n0 = 0.1 cycles/m, over the band [n_min, n_max], as a sum of cosines at
//! fixed spatial frequencies with random phases:
//!
//!   z(x) = Σ a_i [cos(2π n_i x + φ_i) − cos φ_i],   a_i = √(2 P_i),
//!
//! where the band is cut into N intervals of equal ratio (24 per octave),
//! n_i is the geometric centre of interval i and P_i the integral of G_d
//! over it, so the realisation carries exactly the class's variance in each
//! interval. The phases φ_i = 2π u_i come from SplitMix64 seeded with the
//! seed, in the order of the lines (lowest frequency first). Subtracting
//! Σ a_i cos φ_i (a constant, outside the band) makes the road start at 0.
//! The road is smooth (C∞) for x > 0; its slope jumps at x = 0 only, where
//! each tyre comes onto it. The cosines are computed by road/trig.rs in
//! plain arithmetic: the same bits on every platform, and fast.
//!
//! The model reads the road from a table of it (road/table.rs) whose error
//! against this sum is bounded (1e-9 m, 1e-8 m/s); `exact` evaluates the sum.

use super::splitmix::SplitMix64;
use super::table::Table;
use super::trig::sin_cos;
use super::Spatial;
use crate::model::math;

/// The reference spatial frequency of ISO 8608 [cycles/m].
pub const N0: f64 = 0.1;
/// Intervals (lines) per octave of the band.
pub const LINES_PER_OCTAVE: f64 = 24.0;
/// The widest band: n_max/n_min at most 2^20 (480 lines).
pub const MAX_BAND_RATIO: f64 = 1_048_576.0;

/// G_d(n0) [m³] of an ISO 8608 class (1 = A … 8 = H): the geometric mean of
/// the class, 16·10⁻⁶ m³ for A and four times more per class.
pub fn class_roughness(class: i32) -> Option<f64> {
    (1..=8).contains(&class).then(|| 16e-6 * 4f64.powi(class - 1))
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IsoParameters {
    /// G_d(n0) [m³]
    pub roughness: f64,
    /// w (ISO 8608: 2)
    pub waviness: f64,
    /// The band [cycles/m]
    pub n_min: f64,
    pub n_max: f64,
    pub seed: u64,
}

/// Lines are evaluated four at a time (the compiler packs the lanes into
/// vector registers); the last block is padded with lines of amplitude 0.
pub(super) const LANES: usize = 4;

/// Four cosines: wavenumbers k = 2πn [rad/m] and, per lane, the
/// coefficients A, B of cos(kx) and sin(kx) and kA, kB for the slope, for the
/// front tyre and for the rear one (whose phase is φ − kL).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct Block {
    pub(super) k: [f64; LANES],
    pub(super) front: [[f64; LANES]; 4],
    rear: [[f64; LANES]; 4],
}

impl Block {
    /// a_i of lane `j` [m].
    pub(super) fn amplitude(&self, j: usize) -> f64 {
        // √(a² cos² φ + a² sin² φ) by IEEE arithmetic (sqrt is exact-rounded; hypot is libm's).
        (self.front[0][j] * self.front[0][j] + self.front[1][j] * self.front[1][j]).sqrt()
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Iso8608 {
    blocks: Vec<Block>,
    /// Σ a_i cos φ_i: the unshifted height at x = 0 [m].
    offset: f64,
    /// L [m]
    wheelbase: f64,
    /// The road as the model reads it; None: the sum is evaluated directly.
    table: Option<Table>,
}

/// The frequency n_i [cycles/m] and amplitude a_i [m] of each line.
pub fn spectrum(p: &IsoParameters) -> Vec<(f64, f64)> {
    let count = line_count(p.n_min, p.n_max);
    let ratio = math::powf(p.n_max / p.n_min, 1.0 / count as f64);
    let ln_r = math::ln(ratio);
    let u = (1.0 - p.waviness) * ln_r;
    // ∫ over [n_a, r·n_a] of G0 (n/n0)^-w dn = G0 n0 (n_a/n0)^(1-w) ln r · expm1(u)/u.
    let shape = if u == 0.0 { ln_r } else { ln_r * math::exp_m1(u) / u };
    (0..count)
        .map(|i| {
            let n_a = p.n_min * ratio.powi(i as i32);
            let power = p.roughness * N0 * math::powf(n_a / N0, 1.0 - p.waviness) * shape;
            (n_a * ratio.sqrt(), (2.0 * power).sqrt())
        })
        .collect()
}

/// The number of lines for the band [n_min, n_max].
pub fn line_count(n_min: f64, n_max: f64) -> usize {
    // A band a hair over a whole number of 24ths of an octave does not get a line more.
    ((LINES_PER_OCTAVE * math::log2(n_max / n_min) - 1e-9).ceil() as usize).max(1)
}

impl Iso8608 {
    /// The realisation for `p`, with the rear tyre `wheelbase` [m] behind the
    /// front, read from a table good for `speed` [m/s] where one pays.
    pub fn new(p: &IsoParameters, wheelbase: f64, speed: f64) -> Self {
        let mut phases = SplitMix64::new(p.seed);
        let tau = 2.0 * std::f64::consts::PI;
        let lines = spectrum(p);
        let mut blocks = vec![Block::default(); lines.len().div_ceil(LANES)];
        let mut offset = 0.0;
        for (i, &(n, a)) in lines.iter().enumerate() {
            let (block, lane) = (&mut blocks[i / LANES], i % LANES);
            let k = tau * n;
            let phase = tau * phases.next_unit();
            let set = |c: &mut [[f64; LANES]; 4], phi: f64| {
                let (s, cos) = sin_cos(phi);
                let (a_cos, b_sin) = (a * cos, -a * s);
                [c[0][lane], c[1][lane], c[2][lane], c[3][lane]] = [a_cos, b_sin, k * a_cos, k * b_sin];
            };
            set(&mut block.front, phase);
            set(&mut block.rear, phase - k * wheelbase);
            block.k[lane] = k;
            offset += block.front[0][lane];
        }
        let table = Table::new(&blocks, speed);
        Self {
            blocks,
            offset,
            wheelbase,
            table,
        }
    }

    /// The table the model reads, if any.
    pub fn table(&self) -> Option<&Table> {
        self.table.as_ref()
    }

    /// Both tyres at the front tyre's distance `x` [m] (the rear is on the
    /// road when `rear_on`), from the table where there is one.
    #[inline]
    pub fn both(&self, x: f64, rear_on: bool) -> [Spatial; 2] {
        if let Some(table) = &self.table {
            let front = table.at(&self.blocks, self.offset, x);
            let rear = if rear_on {
                table.at(&self.blocks, self.offset, x - self.wheelbase)
            } else {
                Some(Spatial::default())
            };
            if let (Some(front), Some(rear)) = (front, rear) {
                return [front, rear];
            }
        }
        self.exact(x, rear_on)
    }

    /// Both tyres from the cosine sum itself: one sine and cosine per line
    /// serve both.
    #[inline]
    pub fn exact(&self, x: f64, rear_on: bool) -> [Spatial; 2] {
        let mut sums = [[0.0; LANES]; 4];
        for b in &self.blocks {
            let mut sin = [0.0; LANES];
            let mut cos = [0.0; LANES];
            for j in 0..LANES {
                (sin[j], cos[j]) = sin_cos(b.k[j] * x);
            }
            accumulate(&mut sums, 0, &b.front, &sin, &cos);
            if rear_on {
                accumulate(&mut sums, 2, &b.rear, &sin, &cos);
            }
        }
        let total = |s: &[f64; LANES]| (s[0] + s[1]) + (s[2] + s[3]);
        let front = Spatial {
            z: total(&sums[0]) - self.offset,
            slope: total(&sums[1]),
        };
        let rear = if rear_on {
            Spatial {
                z: total(&sums[2]) - self.offset,
                slope: total(&sums[3]),
            }
        } else {
            Spatial::default()
        };
        [front, rear]
    }

    /// At distance `x` [m] on the road, from the cosine sum.
    pub fn at(&self, x: f64) -> Spatial {
        self.exact(x, false)[0]
    }
}

/// Lane by lane: z += A cos kx + B sin kx, slope += −kA sin kx + kB cos kx
/// into `sums[at]` and `sums[at + 1]`.
#[inline(always)]
fn accumulate(sums: &mut [[f64; LANES]; 4], at: usize, c: &[[f64; LANES]; 4], sin: &[f64; LANES], cos: &[f64; LANES]) {
    for j in 0..LANES {
        sums[at][j] += c[0][j] * cos[j] + c[1][j] * sin[j];
        sums[at + 1][j] += c[3][j] * cos[j] - c[2][j] * sin[j];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn class_c(seed: u64) -> IsoParameters {
        IsoParameters {
            roughness: class_roughness(3).unwrap(),
            waviness: 2.0,
            n_min: 0.011,
            n_max: 2.83,
            seed,
        }
    }

    #[test]
    fn the_lines_carry_the_class_variance_band_by_band() {
        let p = class_c(1);
        let lines = spectrum(&p);
        assert_eq!(lines.len(), 193);
        // Variance of the band: ∫ G0 (n0/n)^2 dn = G0 n0² (1/n_min − 1/n_max).
        let exact = p.roughness * N0 * N0 * (1.0 / p.n_min - 1.0 / p.n_max);
        let sum: f64 = lines.iter().map(|(_, a)| a * a / 2.0).sum();
        assert!((sum / exact - 1.0).abs() < 1e-12, "{sum} vs {exact}");
        // w = 1 takes the logarithmic branch of the same integral.
        let flat = IsoParameters { waviness: 1.0, ..p };
        let sum: f64 = spectrum(&flat).iter().map(|(_, a)| a * a / 2.0).sum();
        let exact = p.roughness * N0 * (p.n_max / p.n_min).ln();
        assert!((sum / exact - 1.0).abs() < 1e-12);
        // The lines are at the geometric centres, inside the band.
        assert!(lines[0].0 > p.n_min && lines[192].0 < p.n_max);
    }

    #[test]
    fn it_starts_at_zero_its_slope_is_the_derivative_and_the_rear_follows_at_l() {
        let road = Iso8608::new(&class_c(7), 2.25, 0.0);
        assert!(road.at(0.0).z.abs() < 1e-17);
        let (x, h) = (13.37, 1e-6);
        let numeric = (road.at(x + h).z - road.at(x - h).z) / (2.0 * h);
        assert!(
            (numeric - road.at(x).slope).abs() < 1e-8,
            "{numeric} vs {}",
            road.at(x).slope
        );
        let [_, rear] = road.exact(x + 2.25, true);
        let front = road.at(x);
        assert!((rear.z - front.z).abs() < 1e-15 && (rear.slope - front.slope).abs() < 1e-13);
        assert!(road.exact(x, true)[1].z.abs() > 0.0 && road.exact(x, false)[1] == Spatial::default());
        assert!(road.both(x, true)[1].z.abs() > 0.0 && road.both(x, false)[1] == Spatial::default());
    }

    #[test]
    fn a_seed_is_one_road_and_another_seed_another() {
        let (a, b, c) = (
            Iso8608::new(&class_c(3), 2.25, 0.0),
            Iso8608::new(&class_c(3), 2.25, 0.0),
            Iso8608::new(&class_c(4), 2.25, 0.0),
        );
        assert_eq!(a, b);
        assert!((a.at(40.0).z - c.at(40.0).z).abs() > 1e-6);
        assert_eq!(class_roughness(1), Some(16e-6));
        assert_eq!(class_roughness(8), Some(16e-6 * 16384.0));
        assert_eq!(class_roughness(9), None);
    }
}
