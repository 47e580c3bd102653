//! The continuous inputs of the FMUs and how they vary inside a step.
//!
//! Each input is a straight line anchored where it was last set: value at
//! the anchor time plus a slope. The slope of a position (road height,
//! chassis z and θ) is its derivative if one was set with
//! fmi2SetRealInputDerivatives, else the matching velocity input; any other
//! input's slope is its derivative if set, else 0. Setting a value moves the
//! anchor and clears the derivative.

use super::control::clamp_command;
use super::dual::Real;
use super::full_car::Drive4;
use super::half_car::{Drive, RoadInput};
use super::road::RoadPoint;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Input {
    RoadFrontZ,
    RoadRearZ,
    RoadFrontV,
    RoadRearV,
    CommandFront,
    CommandRear,
    ChassisZ,
    ChassisTheta,
    ChassisV,
    ChassisOmega,
    PackForce,
    PackMoment,
    // The full car's (model/full_car.rs), in corner order: road heights and rates, coil
    // commands, attachment-point positions and velocities (the pack alone), pad loads (the
    // body alone).
    RoadFrontLeftZ,
    RoadFrontRightZ,
    RoadRearLeftZ,
    RoadRearRightZ,
    RoadFrontLeftV,
    RoadFrontRightV,
    RoadRearLeftV,
    RoadRearRightV,
    CommandFrontLeft,
    CommandFrontRight,
    CommandRearLeft,
    CommandRearRight,
    AttachmentFrontLeftZ,
    AttachmentFrontRightZ,
    AttachmentRearLeftZ,
    AttachmentRearRightZ,
    AttachmentFrontLeftV,
    AttachmentFrontRightV,
    AttachmentRearLeftV,
    AttachmentRearRightV,
    LoadFrontLeft,
    LoadFrontRight,
    LoadRearLeft,
    LoadRearRight,
}

pub const N_INPUTS: usize = 36;

impl Input {
    pub const ALL: [Input; N_INPUTS] = [
        Input::RoadFrontZ,
        Input::RoadRearZ,
        Input::RoadFrontV,
        Input::RoadRearV,
        Input::CommandFront,
        Input::CommandRear,
        Input::ChassisZ,
        Input::ChassisTheta,
        Input::ChassisV,
        Input::ChassisOmega,
        Input::PackForce,
        Input::PackMoment,
        Input::RoadFrontLeftZ,
        Input::RoadFrontRightZ,
        Input::RoadRearLeftZ,
        Input::RoadRearRightZ,
        Input::RoadFrontLeftV,
        Input::RoadFrontRightV,
        Input::RoadRearLeftV,
        Input::RoadRearRightV,
        Input::CommandFrontLeft,
        Input::CommandFrontRight,
        Input::CommandRearLeft,
        Input::CommandRearRight,
        Input::AttachmentFrontLeftZ,
        Input::AttachmentFrontRightZ,
        Input::AttachmentRearLeftZ,
        Input::AttachmentRearRightZ,
        Input::AttachmentFrontLeftV,
        Input::AttachmentFrontRightV,
        Input::AttachmentRearLeftV,
        Input::AttachmentRearRightV,
        Input::LoadFrontLeft,
        Input::LoadFrontRight,
        Input::LoadRearLeft,
        Input::LoadRearRight,
    ];

    pub fn index(self) -> usize {
        self as usize
    }

    /// The velocity input that extrapolates this position, if it is one.
    fn velocity(self) -> Option<Input> {
        match self {
            Input::RoadFrontZ => Some(Input::RoadFrontV),
            Input::RoadRearZ => Some(Input::RoadRearV),
            Input::ChassisZ => Some(Input::ChassisV),
            Input::ChassisTheta => Some(Input::ChassisOmega),
            Input::RoadFrontLeftZ => Some(Input::RoadFrontLeftV),
            Input::RoadFrontRightZ => Some(Input::RoadFrontRightV),
            Input::RoadRearLeftZ => Some(Input::RoadRearLeftV),
            Input::RoadRearRightZ => Some(Input::RoadRearRightV),
            Input::AttachmentFrontLeftZ => Some(Input::AttachmentFrontLeftV),
            Input::AttachmentFrontRightZ => Some(Input::AttachmentFrontRightV),
            Input::AttachmentRearLeftZ => Some(Input::AttachmentRearLeftV),
            Input::AttachmentRearRightZ => Some(Input::AttachmentRearRightV),
            _ => None,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inputs {
    value: [f64; N_INPUTS],
    /// When each value was set [s].
    anchor: [f64; N_INPUTS],
    /// The derivative set for each input; NaN when none is set.
    derivative: [f64; N_INPUTS],
}

impl Default for Inputs {
    fn default() -> Self {
        Self::new(0.0)
    }
}

impl Inputs {
    pub fn new(t: f64) -> Self {
        Self {
            value: [0.0; N_INPUTS],
            anchor: [t; N_INPUTS],
            derivative: [f64::NAN; N_INPUTS],
        }
    }

    /// The value as set (what fmi2GetReal returns for an input).
    pub fn value(&self, input: Input) -> f64 {
        self.value[input.index()]
    }

    pub fn set(&mut self, input: Input, value: f64, t: f64) {
        let i = input.index();
        self.value[i] = value;
        self.anchor[i] = t;
        self.derivative[i] = f64::NAN;
    }

    pub fn set_derivative(&mut self, input: Input, derivative: f64) {
        self.derivative[input.index()] = derivative;
    }

    /// ∂(position at `t`)/∂(its velocity input): the time since the
    /// position was set, while the velocity extrapolates it (no derivative set).
    pub fn velocity_lever(&self, position: Input, t: f64) -> f64 {
        let i = position.index();
        if position.velocity().is_some() && self.derivative[i].is_nan() {
            t - self.anchor[i]
        } else {
            0.0
        }
    }

    /// The input at time `t` on its line, with the values set replaced by
    /// `value(input)` (the values themselves, or dual numbers carrying a
    /// direction of differentiation).
    #[inline]
    fn line<T: Real>(&self, input: Input, t: f64, value: &impl Fn(Input) -> T) -> T {
        let i = input.index();
        let d = self.derivative[i];
        let slope = if !d.is_nan() {
            T::constant(d)
        } else {
            input.velocity().map_or(T::constant(0.0), value)
        };
        value(input) + slope * (t - self.anchor[i])
    }

    /// The input at time `t`, on its line.
    pub fn at(&self, input: Input, t: f64) -> f64 {
        self.line(input, t, &|i: Input| self.value[i.index()])
    }

    /// The drive these inputs give at time `t`. Commands are clamped here.
    pub fn drive(&self, t: f64) -> Drive {
        self.drive_with(t, |i: Input| self.value[i.index()])
    }

    /// The drive with the inputs' values given by `value` (see [`Inputs::line`]).
    pub fn drive_with<T: Real>(&self, t: f64, value: impl Fn(Input) -> T) -> Drive<T> {
        let x = |input| self.line(input, t, &value);
        let road = RoadInput {
            front: RoadPoint {
                z: x(Input::RoadFrontZ),
                v: x(Input::RoadFrontV),
            },
            rear: RoadPoint {
                z: x(Input::RoadRearZ),
                v: x(Input::RoadRearV),
            },
        };
        Drive {
            road,
            chassis: [
                x(Input::ChassisZ),
                x(Input::ChassisTheta),
                x(Input::ChassisV),
                x(Input::ChassisOmega),
            ],
            load: [x(Input::PackForce), x(Input::PackMoment)],
            commands: [
                clamp_command(x(Input::CommandFront)),
                clamp_command(x(Input::CommandRear)),
            ],
        }
    }

    /// The full car's drive these inputs give at time `t`. Commands are clamped here.
    pub fn drive4(&self, t: f64) -> Drive4 {
        self.drive4_with(t, |i: Input| self.value[i.index()])
    }

    /// The full car's drive with the inputs' values given by `value` (see [`Inputs::line`]).
    pub fn drive4_with<T: Real>(&self, t: f64, value: impl Fn(Input) -> T) -> Drive4<T> {
        use Input::*;
        let x = |input| self.line(input, t, &value);
        let point = |z, v| RoadPoint { z: x(z), v: x(v) };
        Drive4 {
            road: [
                point(RoadFrontLeftZ, RoadFrontLeftV),
                point(RoadFrontRightZ, RoadFrontRightV),
                point(RoadRearLeftZ, RoadRearLeftV),
                point(RoadRearRightZ, RoadRearRightV),
            ],
            attachments: [
                [x(AttachmentFrontLeftZ), x(AttachmentFrontLeftV)],
                [x(AttachmentFrontRightZ), x(AttachmentFrontRightV)],
                [x(AttachmentRearLeftZ), x(AttachmentRearLeftV)],
                [x(AttachmentRearRightZ), x(AttachmentRearRightV)],
            ],
            load: [x(LoadFrontLeft), x(LoadFrontRight), x(LoadRearLeft), x(LoadRearRight)],
            commands: [CommandFrontLeft, CommandFrontRight, CommandRearLeft, CommandRearRight]
                .map(|c| clamp_command(x(c))),
        }
    }

    /// The same lines, all anchored at `t` (inputs set before the
    /// experiment started hold from its start time).
    pub fn reanchored(&self, t: f64) -> Self {
        Self {
            anchor: [t; N_INPUTS],
            ..*self
        }
    }

    /// The same, in place (Model Exchange's inputs hold from every fmi2SetTime on).
    pub fn reanchor(&mut self, t: f64) {
        self.anchor = [t; N_INPUTS];
    }

    /// The inputs with `input` moved by `delta` at time `t` (for directional derivatives).
    pub fn perturbed(&self, input: Input, delta: f64, t: f64) -> Self {
        let mut p = *self;
        let i = input.index();
        p.value[i] = self.at(input, t) + delta;
        p.anchor[i] = t;
        p
    }

    /// As numbers, for FMU states: values, anchors, derivatives.
    pub fn save(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(&self.value);
        out.extend_from_slice(&self.anchor);
        out.extend_from_slice(&self.derivative);
    }

    pub fn restore(values: &mut impl Iterator<Item = f64>) -> Option<Self> {
        let mut s = Self::default();
        for x in s.value.iter_mut().chain(s.anchor.iter_mut()) {
            *x = values.next().filter(|v| v.is_finite())?;
        }
        for x in s.derivative.iter_mut() {
            // NaN marks "not set"; infinities are invalid.
            *x = values.next().filter(|v| !v.is_infinite())?;
        }
        Some(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_position_follows_its_velocity_until_a_derivative_is_set() {
        let mut inputs = Inputs::new(0.0);
        inputs.set(Input::ChassisZ, 0.01, 1.0);
        inputs.set(Input::ChassisV, 0.2, 1.0);
        assert!((inputs.at(Input::ChassisZ, 1.5) - 0.11).abs() < 1e-15);
        assert_eq!(inputs.at(Input::ChassisV, 1.5), 0.2);
        inputs.set_derivative(Input::ChassisZ, -0.1);
        inputs.set_derivative(Input::ChassisV, 3.0);
        assert!((inputs.at(Input::ChassisZ, 1.5) - (-0.04)).abs() < 1e-15);
        assert!((inputs.at(Input::ChassisV, 1.5) - 1.7).abs() < 1e-15);
        // Setting the value again clears its derivative.
        inputs.set(Input::ChassisZ, 0.0, 1.5);
        assert!((inputs.at(Input::ChassisZ, 2.0) - 0.1).abs() < 1e-15);
        assert_eq!(inputs.at(Input::PackForce, 7.0), 0.0);
    }

    #[test]
    fn commands_are_clamped_in_the_drive() {
        let mut inputs = Inputs::new(0.0);
        inputs.set(Input::CommandFront, 5.0, 0.0);
        inputs.set(Input::CommandRear, -1.0, 0.0);
        assert_eq!(inputs.drive(0.0).commands, [2.0, 0.0]);
    }
}
