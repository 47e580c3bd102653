//! The tyre's contact with the road (docs/model.md, "Tyres"): linear, the paper's, where the
//! tyre also pulls the wheel down when it would leave the road, or unilateral, where it only
//! pushes. The equations are written about static equilibrium, so "only pushes" means that the
//! dynamic tyre force never falls below minus the static load.

use super::dual::Real;

/// `tyre.contact`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TyreContact {
    /// The dynamic force k_t·(z_r − z_u) + c_t·(ż_r − ż_u) at any sign (the paper's).
    Linear,
    /// The total force static load + dynamic force, floored at 0: the wheel can leave the road.
    Unilateral,
}

impl TyreContact {
    pub fn from_value(value: i32) -> Option<Self> {
        match value {
            1 => Some(Self::Linear),
            2 => Some(Self::Unilateral),
            _ => None,
        }
    }

    pub fn value(self) -> i32 {
        match self {
            Self::Linear => 1,
            Self::Unilateral => 2,
        }
    }

    /// The dynamic force the tyre applies to the wheel, given the linear one and the static
    /// load. Unilateral, it is floored at −static_load: decided on the value, so that a tyre
    /// on the road gives exactly the linear force (bit for bit) and a dual number's
    /// derivative is that of the branch taken (0 off the road).
    #[inline]
    pub fn dynamic_force<T: Real>(self, linear: T, static_load: f64) -> T {
        match self {
            Self::Linear => linear,
            Self::Unilateral => linear.max_constant(-static_load),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::dual::Dual;

    #[test]
    fn unilateral_floors_the_total_force_at_zero_and_keeps_the_linear_force_on_the_road() {
        let s = 4426.5;
        for f in [-1e4, -s - 1e-9, -s, -s + 1e-9, 0.1, 3e3] {
            assert_eq!(TyreContact::Linear.dynamic_force(f, s), f);
            let u = TyreContact::Unilateral.dynamic_force(f, s);
            assert_eq!(u, if f >= -s { f } else { -s }, "{f}");
            assert!(s + u >= 0.0);
        }
        // Off the road the force does not depend on the motion.
        let off = TyreContact::Unilateral.dynamic_force(Dual::new(-2.0 * s, 7.0), s);
        assert_eq!((off.re(), off.eps), (-s, 0.0));
        let on = TyreContact::Unilateral.dynamic_force(Dual::new(-0.5 * s, 7.0), s);
        assert_eq!((on.re(), on.eps), (-0.5 * s, 7.0));
        for v in [1, 2] {
            assert_eq!(TyreContact::from_value(v).map(TyreContact::value), Some(v));
        }
        assert_eq!(TyreContact::from_value(3), None);
    }
}
