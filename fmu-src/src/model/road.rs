//! The sinusoidal road of docs/road.md: z_r(x) = A·sin(2πx/λ) for x ≥ 0 and
//! a flat approach before it. The front wheel is at x = v·t, the rear wheel
//! at x = v·t − L; road velocities are the exact time derivatives.

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineRoad {
    /// A [m]
    pub amplitude: f64,
    /// λ [m]
    pub wavelength: f64,
    /// v [m/s]; 0 means the vehicle stands still
    pub speed: f64,
    /// L [m]
    pub wheelbase: f64,
}

/// Road height [m] and its time derivative [m/s] under one tyre.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RoadPoint<T = f64> {
    pub z: T,
    pub v: T,
}

impl RoadPoint {
    /// The same point as constants of another scalar type.
    pub fn lift<T: super::dual::Real>(self) -> RoadPoint<T> {
        RoadPoint { z: T::constant(self.z), v: T::constant(self.v) }
    }
}

impl SineRoad {
    fn wavenumber(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.wavelength
    }

    /// The profile at phase `s`, `c` = sin, cos of k·x, for wavenumber `k`.
    #[inline]
    fn point(&self, k: f64, s: f64, c: f64) -> RoadPoint {
        RoadPoint { z: self.amplitude * s, v: self.amplitude * k * self.speed * c }
    }

    /// Under the front tyre at time `t` [s] after the start. It reaches the
    /// sine at t = 0.
    pub fn front(&self, t: f64) -> RoadPoint {
        let k = self.wavenumber();
        let (s, c) = (k * self.speed * t).sin_cos();
        self.point(k, s, c)
    }

    /// The rear tyre's phase lag k·L as (sin, cos), for [`SineRoad::both`].
    pub fn rear_lag(&self) -> (f64, f64) {
        (self.wavenumber() * self.wheelbase).sin_cos()
    }

    /// Both tyres at once; the rear (when on the sine, `rear_lag` given)
    /// from the front's phase by the angle difference formula: one sin_cos
    /// per right-hand side instead of two.
    #[inline]
    pub fn both(&self, t: f64, rear_lag: Option<(f64, f64)>) -> [RoadPoint; 2] {
        let k = self.wavenumber();
        let (s, c) = (k * self.speed * t).sin_cos();
        let front = self.point(k, s, c);
        match rear_lag {
            Some((sl, cl)) => [front, self.point(k, s * cl - c * sl, c * cl + s * sl)],
            None => [front, RoadPoint::default()],
        }
    }

    /// Under the rear tyre. Whether it is on the sine is decided by the
    /// caller for the whole integration segment, not by comparing floats at
    /// the entry instant: the entry is a kink, and the stages at the end of
    /// the segment before it must still see the flat approach.
    pub fn rear(&self, t: f64, rear_on_road: bool) -> RoadPoint {
        if rear_on_road {
            let k = self.wavenumber();
            let (s, c) = (k * (self.speed * t - self.wheelbase)).sin_cos();
            self.point(k, s, c)
        } else {
            RoadPoint::default()
        }
    }

    /// t = L/v [s], when the rear tyre reaches the sine; none at standstill.
    pub fn rear_entry_time(&self) -> Option<f64> {
        (self.speed > 0.0).then(|| self.wheelbase / self.speed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn velocity_is_the_time_derivative_and_rear_is_delayed() {
        let road = SineRoad { amplitude: 0.035, wavelength: 2.0, speed: 20.0 / 3.6, wheelbase: 2.25 };
        let (t, h) = (0.731, 1e-6);
        let numeric = (road.front(t + h).z - road.front(t - h).z) / (2.0 * h);
        // Measured: 9.0e-12 m/s (of 0.3 m/s).
        assert!((numeric - road.front(t).v).abs() < 1e-10);
        let delay = road.wheelbase / road.speed;
        assert_eq!(road.rear_entry_time(), Some(delay));
        let (f, r) = (road.front(t), road.rear(t + delay, true));
        assert!((f.z - r.z).abs() < 1e-15 && (f.v - r.v).abs() < 1e-12);
        assert_eq!(road.rear(t, false), RoadPoint::default());
        let [bf, br] = road.both(t, Some(road.rear_lag()));
        assert!((bf.z - f.z).abs() < 1e-16 && (br.z - road.rear(t, true).z).abs() < 1e-15);
        assert!((br.v - road.rear(t, true).v).abs() < 1e-13);
        assert_eq!(road.both(t, None)[1], RoadPoint::default());
    }

    #[test]
    fn standstill_has_no_road_motion_and_no_entry() {
        let road = SineRoad { amplitude: 0.035, wavelength: 2.0, speed: 0.0, wheelbase: 2.25 };
        assert_eq!(road.front(3.0), RoadPoint { z: 0.0, v: 0.0 });
        assert_eq!(road.rear_entry_time(), None);
    }
}
