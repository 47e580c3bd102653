//! Derivatives of the outputs: with respect to time along the solution
//! (fmi2GetRealOutputDerivatives), and with respect to the states and the
//! inputs (fmi2GetDirectionalDerivative), exactly, by one evaluation of the
//! equations in dual numbers (model/dual.rs).

use super::dual::Dual;
use super::half_car::{State, N_STATES};
use super::inputs::{Input, N_INPUTS};
use super::integrator::Ode;
use super::outputs::Outputs;
use super::simulation::Simulation;

impl Simulation {
    /// Time derivatives of all outputs at the present time, by a central
    /// difference along the solution (state moved by ±ε·ẏ, inputs along
    /// their lines): O(ε²) accurate, about 1e-9 relative with ε = 10 µs.
    pub fn output_derivatives(&self) -> Outputs {
        const EPS: f64 = 1e-5;
        let segment = self.segment(self.t);
        let mut dy = [0.0; N_STATES];
        segment.rhs(self.t, &self.y, &mut dy);
        let moved = |sign: f64| {
            let y: State = std::array::from_fn(|i| self.y[i] + sign * EPS * dy[i]);
            segment.outputs(self.t + sign * EPS, &y)
        };
        moved(1.0).zip(&moved(-1.0), |a, b| (a - b) / (2.0 * EPS))
    }

    /// J·v at the present time: the derivatives of every output (the state
    /// derivatives among them) along a direction in the states (internal
    /// layout) and the inputs, exact. A position input moves with its
    /// velocity input where that extrapolates it (inside a Co-Simulation step).
    pub fn directional(&self, state_direction: &State, input_direction: &[f64; N_INPUTS]) -> Outputs {
        let segment = self.segment(self.t);
        let y: State<Dual> = std::array::from_fn(|i| Dual::new(self.y[i], state_direction[i]));
        let drive = segment.drive_with(self.t, |input: Input| {
            Dual::new(self.inputs.value(input), input_direction[input.index()])
        });
        let outputs = segment.outputs_driven(&y, &drive);
        outputs.zip(&outputs, |d, _| d.eps)
    }

    /// Exact derivatives of all outputs with respect to one input at the
    /// present time.
    pub fn input_sensitivities(&self, input: Input) -> Outputs {
        let mut direction = [0.0; N_INPUTS];
        direction[input.index()] = 1.0;
        self.directional(&[0.0; N_STATES], &direction)
    }

    /// The same by a central difference with `step` in the input's unit:
    /// the independent check of [`Simulation::input_sensitivities`].
    pub fn sensitivities_by_difference(&self, input: Input, step: f64) -> Outputs {
        let moved = |delta: f64| {
            let mut sim = self.clone();
            sim.inputs = self.inputs.perturbed(input, delta, self.t);
            sim.outputs()
        };
        moved(step).zip(&moved(-step), |a, b| (a - b) / (2.0 * step))
    }
}
