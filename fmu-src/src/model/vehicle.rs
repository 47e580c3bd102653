//! Vehicle data: Table 2 of the paper plus the inertias it does not give
//! (docs/parameters.md). All SI.

use crate::error::{Error, Result};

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
        if self.r_1 + self.r_2 <= 0.0 {
            return Err(Error::Invalid("vehicle.r_1 + vehicle.r_2 must be > 0".to_string()));
        }
        Ok(())
    }
}
