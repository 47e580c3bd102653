//! The ISO 8608 road as a table over the distance s (docs/road.md#how-the-random-road-is-evaluated):
//! knots every h metres hold the height and its first three derivatives of
//! the cosine sum, and between two knots the road is their Hermite
//! interpolant of degree 7. Its error against the sum is bounded by the
//! eighth derivative, M8 = Σ a_i k_i⁸ ≥ max |z⁽⁸⁾|:
//!
//!   |Δz| ≤ M8 h⁸ / 10 321 920,   |Δ dz/ds| ≤ M8 h⁷ / 322 560
//!
//! (the Hermite remainder f⁽⁸⁾ x⁴(x−h)⁴/8!; the slope's error vanishes three
//! times at each knot and once in between, so it is f⁽⁸⁾ x³(x−c)(x−h)³/7!),
//! and h is chosen from M8 and the speed so that heights are within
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
use crate::model::math;
use std::cell::RefCell;

/// Height error bound of the table [m].
pub const HEIGHT_BOUND: f64 = 1e-12;
/// Rate error bound of the table [m/s].
pub const RATE_BOUND: f64 = 1e-10;
/// Intervals per chunk (a chunk holds CHUNK + 1 knots).
pub const CHUNK: usize = 64;
/// Chunks kept (direct-mapped by chunk index): 16 chunks of 64 knot
/// intervals span 9–22 m of the classes' roads, so the rear tyre 2.25 m
/// behind finds the chunks the front filled (were the wheelbase a multiple
/// of 16 chunks, the tyres would refill each other's slots: slower, the same values).
pub const SLOTS: usize = 16;
/// Beyond this many knots per simulated second the table would cost more
/// than it saves (a knot costs about a tenth of a direct evaluation, and the
/// integrator evaluates the road 4000–6000 times a simulated second on the
/// classes' roads): the road is then evaluated directly.
pub const MAX_KNOTS_PER_SECOND: f64 = 50_000.0;

/// Height and its first three derivatives at one knot.
type Knot = [f64; 4];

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
    /// Knot spacing [m] and its inverse.
    h: f64,
    per_metre: f64,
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

/// M8 = Σ a_i k_i⁸ [1/m⁷]: a bound on the eighth derivative of the road.
pub(super) fn eighth_derivative_bound(blocks: &[Block]) -> f64 {
    blocks
        .iter()
        .flat_map(|b| {
            (0..LANES).map(|j| {
                let k2 = b.k[j] * b.k[j];
                b.amplitude(j) * (k2 * k2) * (k2 * k2)
            })
        })
        .sum()
}

/// The knot spacing [m] that keeps the table within its bounds at `speed`
/// [m/s] for a road whose eighth derivative is at most `m8`, rounded down
/// to a multiple of 2⁻²⁰ m (about a micrometre): the knots stay at the same places on every
/// platform even where the last bit of libm's powf differs.
pub fn spacing(m8: f64, speed: f64) -> f64 {
    let height = math::powf(10_321_920.0 * HEIGHT_BOUND / m8, 1.0 / 8.0);
    let slope = math::powf(322_560.0 * RATE_BOUND / (speed * m8), 1.0 / 7.0);
    const QUANTUM: f64 = 1.0 / 1_048_576.0;
    (height.min(slope) / QUANTUM).floor() * QUANTUM
}

impl Table {
    /// The table for the lines `blocks` at `speed` [m/s], or None when a
    /// direct evaluation is cheaper (very rough or very fine roads, high speeds).
    pub(super) fn new(blocks: &[Block], speed: f64) -> Option<Self> {
        let h = spacing(eighth_derivative_bound(blocks), speed);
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
            knots: [[0.0; 4]; CHUNK + 1],
        };
        Some(Self {
            h,
            per_metre: 1.0 / h,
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
    pub(super) fn at(&self, blocks: &[Block], offset: f64, s: f64) -> Option<Spatial> {
        let u = s * self.per_metre;
        if !(0.0..1e18).contains(&u) {
            return None;
        }
        // u ≥ 0: truncation is the floor (without a call to libm's floor).
        let m = u as u64;
        let t = u - m as f64;
        let (chunk, local) = (m / CHUNK as u64, (m % CHUNK as u64) as usize);
        let mut slots = self.slots.try_borrow_mut().ok()?;
        let slot = &mut slots[(chunk % SLOTS as u64) as usize];
        if slot.chunk != chunk {
            self.fill(blocks, offset, chunk, &mut slot.knots);
            slot.chunk = chunk;
        }
        Some(septic(&slot.knots[local], &slot.knots[local + 1], t, self.h))
    }

    /// The knots of `chunk`: one sin_cos per line at its start, then the
    /// rotation through k·h per knot. Each line is carried as its phasor
    /// (p, q) = (A cos ks + B sin ks, B cos ks − A sin ks): height p, slope
    /// k·q, curvature −k²·p, third derivative −k³·q, and the rotation turns
    /// (p, q) itself.
    fn fill(&self, blocks: &[Block], offset: f64, chunk: u64, knots: &mut [Knot; CHUNK + 1]) {
        let s0 = (chunk * CHUNK as u64) as f64 * self.h;
        let mut sums = [[[0.0; LANES]; 4]; CHUNK + 1];
        for (b, r) in blocks.iter().zip(&self.rotations) {
            let [a, bs, ..] = b.front;
            let mut p = [0.0; LANES];
            let mut q = [0.0; LANES];
            let mut k2 = [0.0; LANES];
            let mut k3 = [0.0; LANES];
            for j in 0..LANES {
                let (sin, cos) = sin_cos(b.k[j] * s0);
                p[j] = a[j] * cos + bs[j] * sin;
                q[j] = bs[j] * cos - a[j] * sin;
                k2[j] = b.k[j] * b.k[j];
                k3[j] = k2[j] * b.k[j];
            }
            for sum in sums.iter_mut() {
                for j in 0..LANES {
                    sum[0][j] += p[j];
                    sum[1][j] += b.k[j] * q[j];
                    sum[2][j] -= k2[j] * p[j];
                    sum[3][j] -= k3[j] * q[j];
                    let turned = r.cos[j] * p[j] + r.sin[j] * q[j];
                    q[j] = r.cos[j] * q[j] - r.sin[j] * p[j];
                    p[j] = turned;
                }
            }
        }
        let total = |s: &[f64; LANES]| (s[0] + s[1]) + (s[2] + s[3]);
        for (knot, sum) in knots.iter_mut().zip(&sums) {
            *knot = [total(&sum[0]) - offset, total(&sum[1]), total(&sum[2]), total(&sum[3])];
        }
    }
}

/// The polynomial of degree 7 matching height and three derivatives at both
/// ends of an interval of length `h`, at the fraction `t` of the way.
#[inline(always)]
fn septic(p0: &Knot, p1: &Knot, t: f64, h: f64) -> Spatial {
    let (h2, h3) = (h * h, h * h * h);
    // The Taylor part from the left knot, in powers of t.
    let (c0, c1, c2, c3) = (p0[0], p0[1] * h, 0.5 * p0[2] * h2, p0[3] * h3 / 6.0);
    // What it leaves to match at the right knot (value, t-derivatives 1 to 3).
    let r0 = p1[0] - (c0 + c1 + c2 + c3);
    let r1 = p1[1] * h - (c1 + 2.0 * c2 + 3.0 * c3);
    let r2 = p1[2] * h2 - (2.0 * c2 + 6.0 * c3);
    let r3 = p1[3] * h3 - 6.0 * c3;
    let c4 = 35.0 * r0 - 15.0 * r1 + 2.5 * r2 - r3 / 6.0;
    let c5 = -84.0 * r0 + 39.0 * r1 - 7.0 * r2 + 0.5 * r3;
    let c6 = 70.0 * r0 - 34.0 * r1 + 6.5 * r2 - 0.5 * r3;
    let c7 = -20.0 * r0 + 10.0 * r1 - 2.0 * r2 + r3 / 6.0;
    // Estrin's scheme: shorter chains of dependent operations than Horner's.
    let (t2, t4) = (t * t, t * t * t * t);
    let z = (c0 + c1 * t) + t2 * (c2 + c3 * t) + t4 * ((c4 + c5 * t) + t2 * (c6 + c7 * t));
    let dzdt =
        (c1 + 2.0 * c2 * t) + t2 * (3.0 * c3 + 4.0 * c4 * t) + t4 * ((5.0 * c5 + 6.0 * c6 * t) + t2 * (7.0 * c7));
    Spatial { z, slope: dzdt / h }
}

#[cfg(test)]
mod tests {
    use super::super::iso8608::{class_roughness, Iso8608, IsoParameters};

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
            // Measured: class C at 60 km/h (h = 15.2 mm) 2.8e-14 m, 1.2e-11 m/s;
            // class H at 20 km/h (h = 10.8 mm) 1.1e-12 m, 6.2e-11 m/s. Within
            // the interpolation's bounds (1e-12 m, 1e-10 m/s) but for the
            // rounding both evaluations carry far out (k·x has an ulp of
            // 1e-11 rad at 4 km); 10x the measured values.
            println!(
                "class {class} at {kmh} km/h, h = {} m: {dz:e} m, {dv:e} m/s",
                table.spacing()
            );
            assert!(dz <= 1e-11 && dv <= 1e-9, "class {class}: {dz:e} m, {dv:e} m/s");
            // The rear reads the same table L behind.
            let (x, l) = (123.456, 2.25);
            let (front, rear) = (road.both(x, true)[0], road.both(x + l, true)[1]);
            assert!((front.z - rear.z).abs() < 1e-15 && (front.slope - rear.slope).abs() < 1e-12);
        }
    }
}
