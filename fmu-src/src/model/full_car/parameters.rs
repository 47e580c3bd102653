//! The full car's data (docs/full-car.md): per-wheel values, tracks, roll inertias and the pads'
//! lateral position, the mapping from the half car's axle values, the geometry's points and the
//! static loads per corner.

use crate::error::{Error, Result};
use crate::model::vehicle::{VehicleParameters, GRAVITY};

/// Front and rear track t_f, t_r [m]: a typical compact-to-mid-size car.
pub const DEFAULT_TRACK: f64 = 1.55;
/// Chassis roll inertia I_sx [kg·m²]: m_s·(w² + h²)/12 of an 850 kg box 1.8 m wide, 0.6 m tall.
pub const DEFAULT_I_SX: f64 = 850.0 * (1.8 * 1.8 + 0.6 * 0.6) / 12.0;
/// Battery roll inertia I_bx [kg·m²]: m_b·(w² + h²)/12 of a 200 kg pack 1.2 m wide, 0.2 m tall.
pub const DEFAULT_I_BX: f64 = 200.0 * (1.2 * 1.2 + 0.2 * 0.2) / 12.0;
/// Lateral distance y_p of each pad from the centre plane [m]: the corners of the 1.2 m wide
/// pack, 0.1 m in from its sides.
pub const DEFAULT_Y_P: f64 = 0.5;

/// One wheel's own values (both wheels of an axle have the same).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CornerParameters {
    /// Wheel (unsprung) mass [kg]
    pub m_u: f64,
    /// Suspension stiffness [N/m] and damping [N·s/m]
    pub k_s: f64,
    pub c_s: f64,
    /// Tyre stiffness [N/m] and damping [N·s/m]
    pub k_t: f64,
    pub c_t: f64,
}

/// All zero by `Default`: the page's defaults are `from_half_car` of the half car's defaults.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FullCarParameters {
    /// Chassis mass [kg], pitch and roll inertias [kg·m²]
    pub m_s: f64,
    pub i_s: f64,
    pub i_sx: f64,
    /// Battery mass [kg], pitch and roll inertias [kg·m²]
    pub m_b: f64,
    pub i_b: f64,
    pub i_bx: f64,
    /// Chassis CG to the front / rear axle [m]
    pub l_f: f64,
    pub l_r: f64,
    /// Front / rear track [m]
    pub t_f: f64,
    pub t_r: f64,
    /// Chassis CG back to the front / rear pads [m] (both behind the CG)
    pub r_f: f64,
    pub r_r: f64,
    /// Battery CG to its front / rear pads [m]
    pub r_1: f64,
    pub r_2: f64,
    /// Each pad's lateral distance from the centre plane [m]
    pub y_p: f64,
    /// Each front and each rear wheel's values
    pub front: CornerParameters,
    pub rear: CornerParameters,
    /// Suspension travel [m] (a validity limit only)
    pub suspension_travel: f64,
}

impl FullCarParameters {
    /// The page's mapping ("The half car as a special case"): each corner has half of the half
    /// car's axle values, the bodies and lever arms are the same, and the parameters the half
    /// car does not have take their defaults.
    pub fn from_half_car(v: &VehicleParameters) -> Self {
        let corner = |m_u: f64, k_s: f64, c_s: f64, k_t: f64, c_t: f64| CornerParameters {
            m_u: m_u / 2.0,
            k_s: k_s / 2.0,
            c_s: c_s / 2.0,
            k_t: k_t / 2.0,
            c_t: c_t / 2.0,
        };
        Self {
            m_s: v.m_s,
            i_s: v.i_s,
            i_sx: DEFAULT_I_SX,
            m_b: v.m_b,
            i_b: v.i_b,
            i_bx: DEFAULT_I_BX,
            l_f: v.l_f,
            l_r: v.l_r,
            t_f: DEFAULT_TRACK,
            t_r: DEFAULT_TRACK,
            r_f: v.r_f,
            r_r: v.r_r,
            r_1: v.r_1,
            r_2: v.r_2,
            y_p: DEFAULT_Y_P,
            front: corner(v.m_u1, v.k_s1, v.c_s1, v.k_t1, v.c_t1),
            rear: corner(v.m_u2, v.k_s2, v.c_s2, v.k_t2, v.c_t2),
            suspension_travel: v.suspension_travel,
        }
    }

    /// Wheel j's values, in corner order (front-left, front-right, rear-left, rear-right).
    pub fn corners(&self) -> [CornerParameters; 4] {
        [self.front, self.front, self.rear, self.rear]
    }

    /// (x_j, y_j) of each wheel's suspension on the chassis, in corner order.
    pub fn wheel_points(&self) -> [[f64; 2]; 4] {
        let (f, r) = (self.t_f / 2.0, self.t_r / 2.0);
        [[self.l_f, f], [self.l_f, -f], [-self.l_r, r], [-self.l_r, -r]]
    }

    /// (X_p, Y_p) of each pad's point on the chassis, in corner order.
    pub fn chassis_pad_points(&self) -> [[f64; 2]; 4] {
        let y = self.y_p;
        [[-self.r_f, y], [-self.r_f, -y], [-self.r_r, y], [-self.r_r, -y]]
    }

    /// (ξ_p, Y_p) of each pad's point on the battery, in corner order: the pads stand vertically.
    pub fn battery_pad_points(&self) -> [[f64; 2]; 4] {
        let y = self.y_p;
        [[self.r_1, y], [self.r_1, -y], [-self.r_2, y], [-self.r_2, -y]]
    }

    /// Where the bolted battery's CG sits on the chassis: x_b = −(r_f + r_r)/2 [m], y = 0.
    pub fn bolted_battery_x(&self) -> f64 {
        -(self.r_f + self.r_r) / 2.0
    }

    /// The static loads [N] of the front and the rear pair of pads together (the half car's
    /// mount loads): the battery's weight in the ratio of its lever arms, or half each when
    /// bolted midway between the pads.
    pub fn static_pair_loads(&self, bolted: bool) -> [f64; 2] {
        let weight = self.m_b * GRAVITY;
        if bolted {
            [weight / 2.0; 2]
        } else {
            let span = self.r_1 + self.r_2;
            [weight * self.r_2 / span, weight * self.r_1 / span]
        }
    }

    /// The static load [N] on each tyre, in corner order (docs/full-car.md, "Static loads"):
    /// left and right equal, each corner half of its axle's share.
    pub fn static_tyre_loads(&self, bolted: bool) -> [f64; 4] {
        let [m1, m2] = self.static_pair_loads(bolted);
        let sprung = (self.m_s + self.m_b) * GRAVITY;
        let front = 0.5 * ((sprung * self.l_r - m1 * self.r_f - m2 * self.r_r) / (self.l_f + self.l_r))
            + self.front.m_u * GRAVITY;
        let rear = 0.5 * sprung + self.front.m_u * GRAVITY + self.rear.m_u * GRAVITY - front;
        [front, front, rear, rear]
    }

    /// Rejects data that makes a mass matrix singular, the bolt sharing undefined or the model
    /// meaningless.
    pub fn check(&self) -> Result<()> {
        let positive = [
            ("vehicle.m_s", self.m_s),
            ("vehicle.I_s", self.i_s),
            ("vehicle.I_sx", self.i_sx),
            ("vehicle.m_b", self.m_b),
            ("vehicle.I_b", self.i_b),
            ("vehicle.I_bx", self.i_bx),
            ("vehicle.front.m_u", self.front.m_u),
            ("vehicle.rear.m_u", self.rear.m_u),
            ("vehicle.t_f", self.t_f),
            ("vehicle.t_r", self.t_r),
            // The bolts share the roll moment over ±y_p.
            ("vehicle.y_p", self.y_p),
            ("vehicle.suspensionTravel", self.suspension_travel),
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
