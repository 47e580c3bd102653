//! The full car's two tracks (docs/full-car.md#roads): the left tyres run on
//! the left track, the right tyres on the right one, each a road of the half
//! car's kinds (model/road/mod.rs), so each rear tyre sees what the front
//! tyre of its side saw L/v earlier.
//!
//! - Sine: the left track is the half car's sine; the right track is the
//!   same sine delayed along the road by d = λ·φ_LR/(2π): its front tyre is
//!   at x = v·t − d on the same profile, so it starts on the flat approach
//!   and reaches the sine d/v after the left one.
//! - ISO 8608: the same class, band and waviness, the left track the
//!   realisation of the left seed, the right track that of the right seed.
//! - Bump: under both tracks, the left only or the right only; the other
//!   track is flat (no road, no events).
//!
//! Corners are in the full car's order: frontLeft, frontRight, rearLeft,
//! rearRight (model/full_car.rs, `CORNERS`). The tracks allocate at
//! construction only (the ISO tables' caches); evaluating them does not.

use super::bump::Bump;
use super::iso8608::{Iso8608, IsoParameters};
use super::sine::Sine;
use super::{Profile, Road, RoadEvent, RoadPoint, MAX_EVENTS};
use crate::error::{Error, Result};
use crate::model::full_car::CORNERS;
use crate::model::parameters::RoadProfile;

/// Which piece of its track's profile each tyre is on, in corner order: the
/// number of breakpoints it has passed (0 = still on the flat approach).
pub type Pieces4 = [u8; 4];

/// At most two breakpoints per tyre, four tyres.
pub const MAX_EVENTS4: usize = 2 * MAX_EVENTS;

/// Which tracks the bump lies on (`road.bump.sides`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BumpSides {
    Both,
    Left,
    Right,
}

impl BumpSides {
    pub fn from_value(value: i32) -> Option<Self> {
        match value {
            1 => Some(Self::Both),
            2 => Some(Self::Left),
            3 => Some(Self::Right),
            _ => None,
        }
    }

    pub fn value(self) -> i32 {
        match self {
            Self::Both => 1,
            Self::Left => 2,
            Self::Right => 3,
        }
    }
}

/// A tyre's arrival at a breakpoint of its track, `time` after the start [s].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RoadEvent4 {
    pub time: f64,
    /// The corner: 0 frontLeft, 1 frontRight, 2 rearLeft, 3 rearRight.
    pub tyre: usize,
    /// What happens, for the log ("reached the road").
    pub what: &'static str,
}

impl RoadEvent4 {
    /// "frontLeft", "frontRight", "rearLeft" or "rearRight".
    pub fn tyre_name(&self) -> &'static str {
        tyre_name(self.tyre)
    }
}

/// The name of corner `tyre` for the log ("frontLeft", …; "" beyond the four).
pub fn tyre_name(tyre: usize) -> &'static str {
    CORNERS.get(tyre).copied().unwrap_or("")
}

/// What the tracks are made from: the half car's road settings, the phase
/// between the sides, the right track's seed and the bump's sides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackSettings {
    pub profile: RoadProfile,
    /// Sine: A [m], λ [m] and φ_LR [rad] in [0, 2π).
    pub amplitude: f64,
    pub wavelength: f64,
    pub phase_left_right: f64,
    /// ISO 8608: the class's parameters, with the left track's seed.
    pub iso: IsoParameters,
    pub iso_seed_right: u64,
    pub bump: Bump,
    pub bump_sides: BumpSides,
    /// v [m/s]; 0 means the vehicle stands still
    pub speed: f64,
    /// L [m]
    pub wheelbase: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Tracks {
    /// The left track (the half car's road), None where it is flat.
    left: Option<Road>,
    /// The right track, None where it is flat.
    right: Option<Road>,
    /// d [m]: how far the right front tyre starts before the start of its
    /// profile (the sine's delay; 0 for the other profiles).
    right_delay: f64,
}

impl Tracks {
    /// The tracks `s` describes; a phase outside [0, 2π) is refused.
    pub fn new(s: &TrackSettings) -> Result<Self> {
        let phase = s.phase_left_right;
        if !(0.0..std::f64::consts::TAU).contains(&phase) {
            return Err(Error::PhaseLeftRight(phase));
        }
        let road = |profile| Road {
            speed: s.speed,
            wheelbase: s.wheelbase,
            profile,
        };
        let iso = |seed| Profile::Iso8608(Iso8608::new(&IsoParameters { seed, ..s.iso }, s.wheelbase, s.speed));
        let (left, right, right_delay) = match s.profile {
            RoadProfile::Sine => {
                let sine = road(Profile::Sine(Sine::new(s.amplitude, s.wavelength, s.wheelbase)));
                (
                    Some(sine.clone()),
                    Some(sine),
                    s.wavelength * phase / std::f64::consts::TAU,
                )
            }
            RoadProfile::Iso8608 => (Some(road(iso(s.iso.seed))), Some(road(iso(s.iso_seed_right))), 0.0),
            RoadProfile::Bump => {
                let bump = road(Profile::Bump(s.bump));
                match s.bump_sides {
                    BumpSides::Both => (Some(bump.clone()), Some(bump), 0.0),
                    BumpSides::Left => (Some(bump), None, 0.0),
                    BumpSides::Right => (None, Some(bump), 0.0),
                }
            }
        };
        Ok(Self {
            left,
            right,
            right_delay,
        })
    }

    /// The left track's road (the half car's), None where it is flat.
    pub fn left(&self) -> Option<&Road> {
        self.left.as_ref()
    }

    /// The right track's road, None where it is flat.
    pub fn right(&self) -> Option<&Road> {
        self.right.as_ref()
    }

    /// d [m]: the right track's delay along the road.
    pub fn right_delay(&self) -> f64 {
        self.right_delay
    }

    /// The two sides as (road, delay, corner of the front tyre).
    fn sides(&self) -> [(Option<&Road>, f64, usize); 2] {
        [(self.left.as_ref(), 0.0, 0), (self.right.as_ref(), self.right_delay, 1)]
    }

    /// The four tyres `t` [s] after the start, each on its piece, in corner
    /// order. The left track is the half car's `Road::both` bit for bit.
    #[inline]
    pub fn points(&self, t: f64, pieces: Pieces4) -> [RoadPoint; 4] {
        let side = |road: Option<&Road>, delay: f64, front: usize| match road {
            Some(r) => r.at_distance(r.speed * t - delay, [pieces[front], pieces[front + 2]]),
            None => [RoadPoint::default(); 2],
        };
        let [front_left, rear_left] = side(self.left.as_ref(), 0.0, 0);
        let [front_right, rear_right] = side(self.right.as_ref(), self.right_delay, 1);
        [front_left, front_right, rear_left, rear_right]
    }

    /// The arrivals still ahead at the start, in time order (corner order at
    /// equal times), and how many there are; none at standstill.
    pub fn events(&self) -> ([RoadEvent4; MAX_EVENTS4], usize) {
        let mut events = [RoadEvent4 {
            time: f64::INFINITY,
            tyre: 0,
            what: "",
        }; MAX_EVENTS4];
        let mut count = 0;
        for (road, delay, front) in self.sides() {
            if let Some(road) = road {
                let (side, n) = road.events_delayed(delay);
                for &RoadEvent { time, tyre, what } in &side[..n] {
                    events[count] = RoadEvent4 {
                        time,
                        tyre: front + 2 * tyre,
                        what,
                    };
                    count += 1;
                }
            }
        }
        events[..count].sort_by(|a, b| a.time.total_cmp(&b.time).then(a.tyre.cmp(&b.tyre)));
        (events, count)
    }

    /// The pieces at the start: a breakpoint at or behind a tyre's start is
    /// passed (the left front tyre starts on the sine and the random road).
    pub fn initial_pieces(&self) -> Pieces4 {
        self.pieces_at(0.0)
    }

    /// The pieces by distance at `t` (for tests and tools: a simulation
    /// decides them per segment, from the events).
    pub fn pieces_at(&self, t: f64) -> Pieces4 {
        let mut pieces = [0; 4];
        for (road, delay, front) in self.sides() {
            if let Some(road) = road {
                [pieces[front], pieces[front + 2]] = road.pieces_delayed(t, delay);
            }
        }
        pieces
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::road::bump::BumpShape;
    use crate::model::road::iso8608::class_roughness;

    fn settings(profile: RoadProfile) -> TrackSettings {
        TrackSettings {
            profile,
            amplitude: 0.035,
            wavelength: 2.0,
            phase_left_right: 0.0,
            iso: IsoParameters {
                roughness: class_roughness(3).unwrap(),
                waviness: 2.0,
                n_min: 0.011,
                n_max: 2.83,
                seed: 1,
            },
            iso_seed_right: 2,
            bump: Bump {
                height: 0.1,
                length: 0.5,
                position: 5.0,
                shape: BumpShape::HalfSine,
            },
            bump_sides: BumpSides::Both,
            speed: 20.0 / 3.6,
            wheelbase: 2.25,
        }
    }

    #[test]
    fn the_sides_and_names_are_in_corner_order() {
        for value in 1..=3 {
            assert_eq!(BumpSides::from_value(value).map(BumpSides::value), Some(value));
        }
        assert_eq!(BumpSides::from_value(4), None);
        let names: Vec<&str> = (0..5).map(tyre_name).collect();
        assert_eq!(names, ["frontLeft", "frontRight", "rearLeft", "rearRight", ""]);
        let tracks = Tracks::new(&settings(RoadProfile::Sine)).unwrap();
        assert_eq!(tracks.events().0[0].tyre_name(), "rearLeft");
    }
}
