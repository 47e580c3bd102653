//! A single obstacle on a flat road (docs/road.md#bump): a bump of height h
//! (a pothole when h < 0) and length ℓ whose start lies `position` metres
//! after the front tyre's start. Its two ends are kinks of the profile
//! (half-sine: the slope jumps; cosine: the curvature jumps): the
//! simulation stops at each tyre's arrival at them (model/road/mod.rs).

use super::Spatial;
use crate::model::math;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BumpShape {
    /// z = h·sin(π s/ℓ): slope h·π/ℓ at the ends.
    HalfSine,
    /// z = h·(1 − cos(2π s/ℓ))/2: slope 0 at the ends.
    Cosine,
}

impl BumpShape {
    pub fn from_value(value: i32) -> Option<Self> {
        match value {
            1 => Some(Self::HalfSine),
            2 => Some(Self::Cosine),
            _ => None,
        }
    }

    pub fn value(self) -> i32 {
        match self {
            Self::HalfSine => 1,
            Self::Cosine => 2,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bump {
    /// h [m]
    pub height: f64,
    /// ℓ [m]
    pub length: f64,
    /// Where the bump starts, from the front tyre's start [m].
    pub position: f64,
    pub shape: BumpShape,
}

impl Bump {
    /// Where the profile has kinks [m]: the bump's start and end.
    pub fn breakpoints(&self) -> [f64; 2] {
        [self.position, self.position + self.length]
    }

    /// On piece `piece` (0 before the bump, 1 on it, 2 after) at distance `x`
    /// [m]: the bump's formula is used on the whole of its piece, so the
    /// last stages before an end see its left limit.
    #[inline]
    pub fn at(&self, x: f64, piece: u8) -> Spatial {
        if piece != 1 {
            return Spatial::default();
        }
        let s = x - self.position;
        let pi_l = std::f64::consts::PI / self.length;
        match self.shape {
            BumpShape::HalfSine => {
                let (sin, cos) = math::sin_cos(pi_l * s);
                Spatial {
                    z: self.height * sin,
                    slope: self.height * pi_l * cos,
                }
            }
            BumpShape::Cosine => {
                let (sin, cos) = math::sin_cos(2.0 * pi_l * s);
                Spatial {
                    z: 0.5 * self.height * (1.0 - cos),
                    slope: self.height * pi_l * sin,
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn height_and_length_are_as_set_and_the_ends_are_flat() {
        for shape in [BumpShape::HalfSine, BumpShape::Cosine] {
            let bump = Bump {
                height: 0.1,
                length: 0.5,
                position: 3.0,
                shape,
            };
            let [a, b] = bump.breakpoints();
            assert_eq!((a, b), (3.0, 3.5));
            assert!((bump.at(3.25, 1).z - 0.1).abs() < 1e-16, "{shape:?}");
            assert!(bump.at(a, 1).z.abs() < 1e-16 && bump.at(b, 1).z.abs() < 1e-16);
            assert_eq!(bump.at(3.25, 0), Spatial::default());
            assert_eq!(bump.at(3.25, 2), Spatial::default());
            let h = 1e-7;
            let numeric = (bump.at(3.1 + h, 1).z - bump.at(3.1 - h, 1).z) / (2.0 * h);
            assert!((numeric - bump.at(3.1, 1).slope).abs() < 1e-7);
        }
        let pothole = Bump {
            height: -0.05,
            length: 0.4,
            position: 1.0,
            shape: BumpShape::HalfSine,
        };
        assert!((pothole.at(1.2, 1).z + 0.05).abs() < 1e-16);
    }
}
