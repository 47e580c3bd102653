//! Vehicle data: Table 2 of the paper plus the inertias it does not give
//! (docs/parameters.md). All SI.

use crate::error::{Error, Result};

/// Standard gravity g_n [m/s²] (ISO 80000-3), for the static loads only: the equations of
/// motion are written about static equilibrium and do not contain gravity.
pub const GRAVITY: f64 = 9.80665;

/// All zero by `Default`: the defaults are `ModelParameters::default().vehicle`,
/// the variable table's start values.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VehicleParameters {
    /// Chassis mass [kg]
    pub m_s: f64,
    /// Front and rear wheel masses [kg]
    pub m_u1: f64,
    pub m_u2: f64,
    /// Battery pack mass [kg]
    pub m_b: f64,
    /// Chassis and battery pitch inertias [kg·m²]
    pub i_s: f64,
    pub i_b: f64,
    /// Chassis CG to front / rear wheel [m]
    pub l_f: f64,
    pub l_r: f64,
    /// Chassis CG back to the front / rear mount [m] (both mounts behind the CG)
    pub r_f: f64,
    pub r_r: f64,
    /// Battery CG to its front / rear attachment [m]
    pub r_1: f64,
    pub r_2: f64,
    /// Suspension stiffness [N/m] and damping [N·s/m], front and rear
    pub k_s1: f64,
    pub k_s2: f64,
    pub c_s1: f64,
    pub c_s2: f64,
    /// Tyre stiffness [N/m] and damping [N·s/m], front and rear
    pub k_t1: f64,
    pub k_t2: f64,
    pub c_t1: f64,
    pub c_t2: f64,
    /// Suspension travel [m]: the |deflection| from static equilibrium beyond which a
    /// suspension would reach its bump or rebound stop (a validity limit only, model/validity.rs)
    pub suspension_travel: f64,
}

impl VehicleParameters {
    /// Wheelbase L = l_f + l_r [m].
    pub fn wheelbase(&self) -> f64 {
        self.l_f + self.l_r
    }

    /// Where the bolted battery's CG sits on the chassis: midway between the
    /// two mounts, x_b = −(r_f + r_r)/2 [m].
    pub fn bolted_battery_x(&self) -> f64 {
        -(self.r_f + self.r_r) / 2.0
    }

    /// The static loads [N] the two mounts carry, front and rear: the battery's weight
    /// shared in the ratio of its lever arms r_2 : r_1 (docs/model.md, "Static loads").
    /// The bolted battery sits midway between the mounts, so each carries half.
    pub fn static_mount_loads(&self, bolted: bool) -> [f64; 2] {
        let weight = self.m_b * GRAVITY;
        if bolted {
            [weight / 2.0; 2]
        } else {
            let span = self.r_1 + self.r_2;
            [weight * self.r_2 / span, weight * self.r_1 / span]
        }
    }

    /// The static loads [N] on the front and rear tyre (upward on the wheel): the chassis's
    /// weight at its CG and the mounts' static loads at −r_f and −r_r, shared by the
    /// suspensions in moment balance about the chassis CG, plus each wheel's own weight.
    /// Motions are measured from this equilibrium: a tyre's total force is its static
    /// load plus the model's dynamic tyre force.
    pub fn static_tyre_loads(&self, bolted: bool) -> [f64; 2] {
        let [m1, m2] = self.static_mount_loads(bolted);
        let sprung = (self.m_s + self.m_b) * GRAVITY;
        // Σ upward x·F = 0 on the chassis: S1·l_f − S2·l_r + F1·r_f + F2·r_r = 0, S1 + S2 = W.
        let front = (sprung * self.l_r - m1 * self.r_f - m2 * self.r_r) / self.wheelbase();
        let rear = sprung - front;
        [front + self.m_u1 * GRAVITY, rear + self.m_u2 * GRAVITY]
    }

    /// Rejects data that makes the mass matrix singular or the model meaningless.
    pub fn check(&self) -> Result<()> {
        let positive = [
            ("vehicle.m_s", self.m_s),
            ("vehicle.m_u1", self.m_u1),
            ("vehicle.m_u2", self.m_u2),
            ("vehicle.m_b", self.m_b),
            ("vehicle.I_s", self.i_s),
            ("vehicle.I_b", self.i_b),
        ];
        for (name, value) in positive {
            if !(value > 0.0 && value.is_finite()) {
                return Err(Error::Invalid(format!("{name} must be > 0 (got {value})")));
            }
        }
        if self.suspension_travel.is_nan() || self.suspension_travel <= 0.0 {
            return Err(Error::Invalid(format!(
                "vehicle.suspensionTravel must be > 0 (got {})",
                self.suspension_travel
            )));
        }
        if self.r_1 + self.r_2 <= 0.0 {
            return Err(Error::Invalid("vehicle.r_1 + vehicle.r_2 must be > 0".to_string()));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn static_loads_balance_the_weight_and_the_moment() {
        let v = crate::model::ModelParameters::default().vehicle;
        for bolted in [false, true] {
            let [t1, t2] = v.static_tyre_loads(bolted);
            let total = (v.m_s + v.m_b + v.m_u1 + v.m_u2) * GRAVITY;
            // Measured: exact to rounding (~1e-12 N).
            assert!((t1 + t2 - total).abs() < 1e-9, "{t1} + {t2} vs {total}");
            // Moment about the chassis CG of every vertical force (up positive, x forward).
            let [m1, m2] = v.static_mount_loads(bolted);
            let wheels = (t1 - v.m_u1 * GRAVITY) * v.l_f - (t2 - v.m_u2 * GRAVITY) * v.l_r;
            assert!((wheels + m1 * v.r_f + m2 * v.r_r).abs() < 1e-9);
        }
        // The defaults (docs/model.md): 4 426.5 N front, 6 458.9 N rear.
        let [t1, t2] = v.static_tyre_loads(false);
        assert!((t1 - 4426.5).abs() < 0.1 && (t2 - 6458.9).abs() < 0.1, "{t1} {t2}");
    }
}
