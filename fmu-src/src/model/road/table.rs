//! The ISO 8608 road as a table over the distance s (docs/road.md#how-the-random-road-is-evaluated):
//! knots every h metres hold the height, slope and curvature of the cosine
//! sum, and between two knots the road is their quintic Hermite
//! interpolant. Its error against the sum is bounded by the sixth
//! derivative, M6 = Σ a_i k_i⁶ ≥ max |z⁽⁶⁾|:
//!
//!   |Δz| ≤ M6 h⁶ / 46080,   |Δ dz/ds| ≤ M6 h⁵ / 1920,
//!
//! and h is chosen from M6 and the speed so that heights are within
//! HEIGHT_BOUND and rates (v·dz/ds) within RATE_BOUND of the sum.
//!
//! The knots are filled lazily, CHUNK intervals at a time, into a small
//! direct-mapped cache allocated at instantiation (no allocation while
//! stepping): a chunk is computed from its index alone (each line's angle
//! anchored by one sin_cos at the chunk's start, then advanced knot by knot
//! by the exact rotation through k·h), so the table's values do not depend
//! on the order in which the tyres visit it. Both tyres read the same table,
//! the rear at s = x − L.

use super::iso8608::{Block, LANES};
use super::trig::sin_cos;
use super::Spatial;
use std::cell::RefCell;

/// Height error bound of the table [m].
pub const HEIGHT_BOUND: f64 = 1e-9;
/// Rate error bound of the table [m/s].
pub const RATE_BOUND: f64 = 1e-8;
/// Intervals per chunk (a chunk holds CHUNK + 1 knots).
pub const CHUNK: usize = 64;
/// Chunks kept: enough for both tyres 2.25 m apart with knots every few mm.
pub const SLOTS: usize = 16;
/// Beyond this many knots per simulated second the table would cost more
/// than it saves (its knots cost about a tenth of a direct evaluation each,
/// the integrator evaluates ~10⁴ times a second on a rough road): the road
/// is then evaluated directly.
pub const MAX_KNOTS_PER_SECOND: f64 = 50_000.0;

/// Height, slope and curvature at one knot.
type Knot = [f64; 3];

#[derive(Debug, Clone)]
struct Slot {
    /// The chunk held, or u64::MAX for none.
    chunk: u64,
    knots: [Knot; CHUNK + 1],
}

/// cos kh and sin kh of each line, by blocks of LANES.
#[derive(Debug, Clone, Copy, Default)]
struct Rotation {
    cos: [f64; LANES],
    sin: [f64; LANES],
}

#[derive(Debug, Clone)]
pub struct Table {
    /// Knot spacing [m].
    h: f64,
    rotations: Vec<Rotation>,
    slots: RefCell<Box<[Slot]>>,
}

/// Two tables are the same road when their knots are at the same places
/// (what the cache holds is not part of the value).
impl PartialEq for Table {
    fn eq(&self, other: &Self) -> bool {
        self.h == other.h
    }
}

/// M6 = Σ a_i k_i⁶ [1/m⁵]: a bound on the sixth derivative of the road.
pub fn sixth_derivative_bound(blocks: &[Block]) -> f64 {
    blocks
        .iter()
        .flat_map(|b| (0..LANES).map(|j| b.amplitude(j) * b.k[j].powi(6)))
        .sum()
}

/// The knot spacing [m] that keeps the table within its bounds at `speed`
/// [m/s] for a road whose sixth derivative is at most `m6`.
pub fn spacing(m6: f64, speed: f64) -> f64 {
    let height = (46080.0 * HEIGHT_BOUND / m6).powf(1.0 / 6.0);
    let slope = (1920.0 * RATE_BOUND / (speed * m6)).powf(1.0 / 5.0);
    height.min(slope)
}

impl Table {
    /// The table for the lines `blocks` at `speed` [m/s], or None when a
    /// direct evaluation is cheaper (very rough or very fine roads, high speeds).
    pub fn new(blocks: &[Block], speed: f64) -> Option<Self> {
        let m6 = sixth_derivative_bound(blocks);
        let h = spacing(m6, speed);
        if !(h.is_finite() && h > 0.0) || speed / h > MAX_KNOTS_PER_SECOND {
            return None;
        }
        let rotations = blocks
            .iter()
            .map(|b| {
                let mut r = Rotation::default();
                for j in 0..LANES {
                    (r.sin[j], r.cos[j]) = sin_cos(b.k[j] * h);
                }
                r
            })
            .collect();
        let empty = Slot {
            chunk: u64::MAX,
            knots: [[0.0; 3]; CHUNK + 1],
        };
        Some(Self {
            h,
            rotations,
            slots: RefCell::new(vec![empty; SLOTS].into_boxed_slice()),
        })
    }

    /// The knot spacing [m].
    pub fn spacing(&self) -> f64 {
        self.h
    }

    /// Memory of the cache [bytes].
    pub fn cache_bytes(&self) -> usize {
        SLOTS * std::mem::size_of::<Slot>()
    }

    /// Height and slope at distance `s` ≥ 0 [m], or None where the table
    /// does not serve (s < 0, or the cache is in use, which cannot happen
    /// within one thread's call).
    #[inline]
    pub fn at(&self, blocks: &[Block], offset: f64, s: f64) -> Option<Spatial> {
        let u = s / self.h;
        if !(u >= 0.0 && u < 1e18) {
            return None;
        }
        let m = u.floor();
        let t = u - m;
        let m = m as u64;
        let (chunk, local) = (m / CHUNK as u64, (m % CHUNK as u64) as usize);
        let mut slots = self.slots.try_borrow_mut().ok()?;
        let slot = &mut slots[(chunk % SLOTS as u64) as usize];
        if slot.chunk != chunk {
            self.fill(blocks, offset, chunk, &mut slot.knots);
            slot.chunk = chunk;
        }
        Some(quintic(&slot.knots[local], &slot.knots[local + 1], t, self.h))
    }

    /// The knots of `chunk`: one sin_cos per line at its start, then the
    /// rotation through k·h per knot.
    fn fill(&self, blocks: &[Block], offset: f64, chunk: u64, knots: &mut [Knot; CHUNK + 1]) {
        let s0 = (chunk * CHUNK as u64) as f64 * self.h;
        let mut sums = [[[0.0; LANES]; 3]; CHUNK + 1];
        for (b, r) in blocks.iter().zip(&self.rotations) {
            let mut sin = [0.0; LANES];
            let mut cos = [0.0; LANES];
            for j in 0..LANES {
                (sin[j], cos[j]) = sin_cos(b.k[j] * s0);
            }
            let [a, bs, ka, kb] = b.front;
            let mut k2 = [0.0; LANES];
            for j in 0..LANES {
                k2[j] = b.k[j] * b.k[j];
            }
            for sum in sums.iter_mut() {
                for j in 0..LANES {
                    let z = a[j] * cos[j] + bs[j] * sin[j];
                    sum[0][j] += z;
                    sum[1][j] += kb[j] * cos[j] - ka[j] * sin[j];
                    sum[2][j] -= k2[j] * z;
                    let c = cos[j] * r.cos[j] - sin[j] * r.sin[j];
                    sin[j] = sin[j] * r.cos[j] + cos[j] * r.sin[j];
                    cos[j] = c;
                }
            }
        }
        let total = |s: &[f64; LANES]| (s[0] + s[1]) + (s[2] + s[3]);
        for (knot, sum) in knots.iter_mut().zip(&sums) {
            *knot = [total(&sum[0]) - offset, total(&sum[1]), total(&sum[2])];
        }
    }
}

/// The quintic matching height, slope and curvature at both ends of an
/// interval of length `h`, at the fraction `t` of the way.
#[inline(always)]
fn quintic(p0: &Knot, p1: &Knot, t: f64, h: f64) -> Spatial {
    let (d0, d1) = (p0[1] * h, p1[1] * h);
    let (s0, s1) = (p0[2] * h * h, p1[2] * h * h);
    let dz = p1[0] - p0[0] - d0 - 0.5 * s0;
    let dd = d1 - d0 - s0;
    let ds = s1 - s0;
    let c3 = 10.0 * dz - 4.0 * dd + 0.5 * ds;
    let c4 = -15.0 * dz + 7.0 * dd - ds;
    let c5 = 6.0 * dz - 3.0 * dd + 0.5 * ds;
    let c2 = 0.5 * s0;
    let z = p0[0] + t * (d0 + t * (c2 + t * (c3 + t * (c4 + t * c5))));
    let dzdt = d0 + t * (2.0 * c2 + t * (3.0 * c3 + t * (4.0 * c4 + t * 5.0 * c5)));
    Spatial { z, slope: dzdt / h }
}

#[cfg(test)]
mod tests {
    use super::super::iso8608::{class_roughness, Iso8608, IsoParameters};
    use super::*;

    fn road(class: i32, seed: u64, speed: f64) -> Iso8608 {
        let p = IsoParameters {
            roughness: class_roughness(class).unwrap(),
            waviness: 2.0,
            n_min: 0.011,
            n_max: 2.83,
            seed,
        };
        Iso8608::new(&p, 2.25, speed)
    }

    /// The largest height and rate differences between the table and the
    /// sum over 4 km, both tyres, at 200 000 distances spread irregularly
    /// (a step of 2 cm times a golden-ratio jitter, so no knot pattern repeats).
    fn worst(road: &Iso8608, speed: f64) -> (f64, f64) {
        let (mut dz, mut dv) = (0.0f64, 0.0f64);
        let mut jitter = 0.0;
        let mut x = 0.0;
        while x < 4000.0 {
            jitter = (jitter + 0.618_033_988_749_895) % 1.0;
            let at = x + 0.02 * jitter;
            let (table, exact) = (road.both(at, at >= 2.25), road.exact(at, at >= 2.25));
            for tyre in 0..2 {
                dz = dz.max((table[tyre].z - exact[tyre].z).abs());
                dv = dv.max(speed * (table[tyre].slope - exact[tyre].slope).abs());
            }
            x += 0.02;
        }
        (dz, dv)
    }

    #[test]
    fn the_table_is_the_cosine_sum_within_its_bounds_over_4_km() {
        for (class, kmh) in [(3, 60.0), (8, 20.0)] {
            let speed = kmh / 3.6;
            let road = road(class, 11, speed);
            let table = road.table().unwrap();
            let (dz, dv) = worst(&road, speed);
            // Measured: class C at 60 km/h (h = 7.6 mm) 1.4e-13 m, 1.03e-9 m/s;
            // class H at 20 km/h (h = 4.7 mm) 9.7e-13 m, 1.04e-9 m/s. The rate
            // is held to its bound (RATE_BOUND = 1e-8 m/s, a tenth of it
            // reached: a few lines near n_max dominate M6), the height far below its own.
            println!(
                "class {class} at {kmh} km/h, h = {} m: {dz:e} m, {dv:e} m/s",
                table.spacing()
            );
            assert!(dz <= 1e-11 && dv <= RATE_BOUND, "class {class}: {dz:e} m, {dv:e} m/s");
            // The rear reads the same table L behind.
            let (x, l) = (123.456, 2.25);
            let (front, rear) = (road.both(x, true)[0], road.both(x + l, true)[1]);
            assert!((front.z - rear.z).abs() < 1e-15 && (front.slope - rear.slope).abs() < 1e-12);
        }
    }
}
