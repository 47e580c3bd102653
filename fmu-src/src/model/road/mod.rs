//! The road under the two tyres (docs/road.md). A profile is a function of
//! the distance x along the road, flat before x = 0; the front tyre is at
//! x = v·t, the rear one at x = v·t − L, so the rear sees exactly what the
//! front saw L/v earlier. Road velocities are the exact time derivatives
//! v·dz/dx.
//!
//! Each profile is smooth between breakpoints (x = 0 for the sine and the
//! ISO 8608 road, the two ends of a bump), where its slope or curvature
//! jumps. Which piece each tyre is on is decided for a whole stretch of
//! time by the caller (the integrator stops at every arrival at a
//! breakpoint; Model Exchange reports each as a time event), never by
//! comparing floats inside the equations: the stages before a kink must
//! see its left limit.
//!
//! The full car has one such road under each side (tracks.rs), the right
//! one possibly starting a distance behind the left.

pub mod bump;
pub mod iso8608;
pub mod sine;
mod splitmix;
pub mod table;
pub mod tracks;
mod trig;

use bump::Bump;
use iso8608::Iso8608;
use sine::Sine;

/// Height [m] and slope dz/dx [1] at one distance.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Spatial {
    pub z: f64,
    pub slope: f64,
}

/// Road height [m] and its time derivative [m/s] under one tyre.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RoadPoint<T = f64> {
    pub z: T,
    pub v: T,
}

impl RoadPoint {
    /// The same point as constants of another scalar type (the road depends
    /// on time only: its derivative along states and inputs is zero).
    pub fn lift<T: super::dual::Real>(self) -> RoadPoint<T> {
        RoadPoint {
            z: T::constant(self.z),
            v: T::constant(self.v),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum Profile {
    Sine(Sine),
    Iso8608(Iso8608),
    Bump(Bump),
}

/// Which piece of the profile each tyre (front, rear) is on: the number of
/// breakpoints it has passed (0 = still on the flat approach).
pub type Pieces = [u8; 2];

/// At most two breakpoints per tyre.
pub const MAX_EVENTS: usize = 4;

/// A tyre's arrival at a breakpoint, `time` after the start [s].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RoadEvent {
    pub time: f64,
    /// 0 front, 1 rear
    pub tyre: usize,
    /// What happens, for the log ("reached the road").
    pub what: &'static str,
}

impl RoadEvent {
    /// "front" or "rear".
    pub fn tyre_name(&self) -> &'static str {
        if self.tyre == 0 {
            "front"
        } else {
            "rear"
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Road {
    /// v [m/s]; 0 means the vehicle stands still
    pub speed: f64,
    /// L [m]
    pub wheelbase: f64,
    pub profile: Profile,
}

impl Road {
    /// How far behind the start of the profile each tyre is at t = 0 [m],
    /// the front tyre `delay` behind it.
    fn lags(&self, delay: f64) -> [f64; 2] {
        [delay, delay + self.wheelbase]
    }

    /// What reaching each breakpoint of the profile means, in order.
    fn breakpoints(&self) -> &'static [&'static str] {
        match self.profile {
            Profile::Sine(_) | Profile::Iso8608(_) => &["reached the road"],
            Profile::Bump(_) => &["reached the bump", "left the bump"],
        }
    }

    fn breakpoint_distances(&self) -> [f64; 2] {
        match &self.profile {
            Profile::Bump(b) => b.breakpoints(),
            _ => [0.0, f64::INFINITY],
        }
    }

    /// The pieces at the start: a breakpoint at or behind a tyre's start is
    /// passed (the front tyre starts on the sine and the random road).
    pub fn initial_pieces(&self) -> Pieces {
        self.pieces_at(0.0)
    }

    /// The arrivals still ahead at the start, in time order (front first at
    /// equal times), and how many there are; none at standstill.
    pub fn events(&self) -> ([RoadEvent; MAX_EVENTS], usize) {
        self.events_delayed(0.0)
    }

    /// The arrivals, the front tyre starting `delay` [m] before the start
    /// of the profile (the full car's right track, model/road/tracks.rs).
    pub fn events_delayed(&self, delay: f64) -> ([RoadEvent; MAX_EVENTS], usize) {
        let mut events = [RoadEvent {
            time: f64::INFINITY,
            tyre: 0,
            what: "",
        }; MAX_EVENTS];
        let mut count = 0;
        if self.speed > 0.0 {
            let d = self.breakpoint_distances();
            for (tyre, lag) in self.lags(delay).into_iter().enumerate() {
                for (i, &what) in self.breakpoints().iter().enumerate() {
                    if d[i] + lag > 0.0 {
                        events[count] = RoadEvent {
                            time: (d[i] + lag) / self.speed,
                            tyre,
                            what,
                        };
                        count += 1;
                    }
                }
            }
        }
        events[..count].sort_by(|a, b| a.time.total_cmp(&b.time).then(a.tyre.cmp(&b.tyre)));
        (events, count)
    }

    /// Both tyres `t` [s] after the start, each on its piece.
    #[inline]
    pub fn both(&self, t: f64, pieces: Pieces) -> [RoadPoint; 2] {
        self.at_distance(self.speed * t, pieces)
    }

    /// Both tyres, each on its piece, with the front tyre at distance `x`
    /// [m] along the profile (the rear at x − L). While the front tyre is on
    /// the flat approach (piece 0), so is the rear.
    #[inline]
    pub fn at_distance(&self, x: f64, pieces: Pieces) -> [RoadPoint; 2] {
        let [front, rear] = match &self.profile {
            Profile::Sine(s) if pieces[0] > 0 => s.both(x, pieces[1] > 0),
            Profile::Iso8608(r) if pieces[0] > 0 => r.both(x, pieces[1] > 0),
            Profile::Sine(_) | Profile::Iso8608(_) => [Spatial::default(); 2],
            Profile::Bump(b) => [b.at(x, pieces[0]), b.at(x - self.wheelbase, pieces[1])],
        };
        [front, rear].map(|p| RoadPoint {
            z: p.z,
            v: p.slope * self.speed,
        })
    }

    /// The pieces by distance at `t` (for tests and tools: the simulation
    /// decides them per segment instead).
    pub fn pieces_at(&self, t: f64) -> Pieces {
        self.pieces_delayed(t, 0.0)
    }

    /// The pieces by distance at `t`, the front tyre starting `delay` [m]
    /// before the start of the profile.
    pub fn pieces_delayed(&self, t: f64, delay: f64) -> Pieces {
        let d = self.breakpoint_distances();
        let n = self.breakpoints().len();
        let x = self.speed * t;
        self.lags(delay)
            .map(|lag| d[..n].iter().filter(|&&b| b + lag <= x).count() as u8)
    }

    /// Under the front tyre at time `t` [s] after the start.
    pub fn front(&self, t: f64) -> RoadPoint {
        self.both(t, self.pieces_at(t))[0]
    }

    /// Under the rear tyre: on the flat approach unless `rear_on_road`.
    pub fn rear(&self, t: f64, rear_on_road: bool) -> RoadPoint {
        if rear_on_road {
            let [front, rear] = self.pieces_at(t);
            self.both(t, [front, rear.max(1)])[1]
        } else {
            RoadPoint::default()
        }
    }

    /// t = L/v [s], when the rear tyre reaches x = 0; none at standstill.
    pub fn rear_entry_time(&self) -> Option<f64> {
        (self.speed > 0.0).then(|| self.wheelbase / self.speed)
    }
}

#[cfg(test)]
mod tests {
    use super::bump::BumpShape;
    use super::*;

    fn sine(speed: f64) -> Road {
        Road {
            speed,
            wheelbase: 2.25,
            profile: Profile::Sine(Sine::new(0.035, 2.0, 2.25)),
        }
    }

    #[test]
    fn velocity_is_the_time_derivative_and_rear_is_delayed() {
        let road = sine(20.0 / 3.6);
        let (t, h) = (0.731, 1e-6);
        let numeric = (road.front(t + h).z - road.front(t - h).z) / (2.0 * h);
        // Measured: 9.0e-12 m/s (of 0.3 m/s).
        assert!((numeric - road.front(t).v).abs() < 1e-10);
        let delay = road.wheelbase / road.speed;
        assert_eq!(road.rear_entry_time(), Some(delay));
        let (f, r) = (road.front(t), road.rear(t + delay, true));
        assert!((f.z - r.z).abs() < 1e-15 && (f.v - r.v).abs() < 1e-12);
        assert_eq!(road.rear(t, false), RoadPoint::default());
        assert_eq!(road.both(t, [1, 0])[1], RoadPoint::default());
    }

    #[test]
    fn standstill_has_no_road_motion_and_no_events() {
        let road = sine(0.0);
        assert_eq!(road.front(3.0), RoadPoint { z: 0.0, v: 0.0 });
        assert_eq!(road.rear_entry_time(), None);
        assert_eq!(road.events().1, 0);
    }

    #[test]
    fn each_tyre_meets_each_breakpoint_once_in_time_order() {
        let v = 5.0;
        let road = sine(v);
        let (events, n) = road.events();
        assert_eq!((n, events[0].time, events[0].tyre), (1, 2.25 / v, 1));
        assert_eq!(road.initial_pieces(), [1, 0]);
        let bump = Bump {
            height: 0.1,
            length: 3.0,
            position: 1.0,
            shape: BumpShape::HalfSine,
        };
        let road = Road {
            speed: v,
            wheelbase: 2.25,
            profile: Profile::Bump(bump),
        };
        let (events, n) = road.events();
        let times: Vec<(f64, usize)> = events[..n].iter().map(|e| (e.time * v, e.tyre)).collect();
        assert_eq!(times, [(1.0, 0), (3.25, 1), (4.0, 0), (6.25, 1)]);
        assert_eq!(road.initial_pieces(), [0, 0]);
        // A bump at the very start: the front tyre starts on it.
        let road = Road {
            profile: Profile::Bump(Bump { position: 0.0, ..bump }),
            ..road
        };
        assert_eq!((road.initial_pieces(), road.events().1), ([1, 0], 3));
        assert_eq!(road.pieces_at(0.3), [1, 0]);
        assert_eq!(road.pieces_at(0.9), [2, 1]);
    }
}
