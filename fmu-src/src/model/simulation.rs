//! A running simulation: the half-car, its state and time, and the
//! integrator. `advance` is what one fmi2DoStep does.

use super::control::ControllerGains;
use super::half_car::{Drive, HalfCar, Mount, Response, RoadInput, State, Subsystem, ENERGY, N_DOF, N_STATES, THETA_S, Z_S, Z_U1, Z_U2};
use super::inputs::{Input, Inputs};
use super::integrator::{Dopri5, IntegratorError, Ode, Statistics, Tolerance, MAX_STEPS as MAX_STEPS_PER_CALL};
use super::mre::ParameterSet;
use super::parameters::ModelParameters;

/// The system the integrator sees over one segment: the rear tyre is
/// either on the flat approach or on the sine for the whole segment, and
/// the inputs (if any are used) are straight lines.
struct Segment<'a> {
    car: &'a HalfCar,
    t_start: f64,
    /// The rear tyre's phase lag (sin, cos) when it is on the sine.
    rear_lag: Option<(f64, f64)>,
    /// The inputs, when the model uses any.
    inputs: Option<&'a Inputs>,
    external_road: bool,
}

impl Segment<'_> {
    fn drive(&self, t: f64) -> Drive {
        let mut drive = self.inputs.map_or_else(Drive::default, |i| i.drive(t));
        if !self.external_road {
            let [front, rear] = self.car.road.both(t - self.t_start, self.rear_lag);
            drive.road = RoadInput { front, rear };
        }
        drive
    }
}

impl Ode<N_STATES> for Segment<'_> {
    fn rhs(&self, t: f64, y: &State, dy: &mut State) {
        self.car.derivative_driven(y, &self.drive(t), dy);
    }

    fn dimension(&self) -> usize {
        self.car.active_states()
    }
}

/// Everything the FMU reports at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Outputs {
    /// Battery CG: displacement [m], velocity [m/s], acceleration [m/s²],
    /// pitch [rad], pitch rate [rad/s].
    pub battery: [f64; 5],
    /// Chassis CG: displacement [m], velocity [m/s], acceleration [m/s²],
    /// pitch [rad], pitch rate [rad/s].
    pub chassis: [f64; 5],
    /// Front and rear wheel displacement [m].
    pub wheel: [f64; 2],
    /// Road height under the front and rear tyre [m].
    pub road: [f64; 2],
    pub mount_deflection: [f64; 2],
    pub mount_deflection_rate: [f64; 2],
    /// Force on the battery, upward [N] (bolt reactions when bolted).
    pub mount_force: [f64; 2],
    pub mount_current: [f64; 2],
    pub mount_power: f64,
    pub mount_energy: f64,
    /// Sliding surface [m/s] and demanded total mount force [N].
    pub control: [f64; 2],
    /// Commanded coil currents [A].
    pub current_command: [f64; 2],
    /// Force [N] and nose-down moment [N·m] of the pack on the chassis.
    pub pack: [f64; 2],
}

impl Outputs {
    /// Field by field `f(self, other)`: finite differences of all outputs at once.
    fn zip(&self, o: &Outputs, f: impl Fn(f64, f64) -> f64) -> Outputs {
        fn each<const K: usize>(a: [f64; K], b: [f64; K], f: &impl Fn(f64, f64) -> f64) -> [f64; K] {
            std::array::from_fn(|i| f(a[i], b[i]))
        }
        Outputs {
            battery: each(self.battery, o.battery, &f),
            chassis: each(self.chassis, o.chassis, &f),
            wheel: each(self.wheel, o.wheel, &f),
            road: each(self.road, o.road, &f),
            mount_deflection: each(self.mount_deflection, o.mount_deflection, &f),
            mount_deflection_rate: each(self.mount_deflection_rate, o.mount_deflection_rate, &f),
            mount_force: each(self.mount_force, o.mount_force, &f),
            mount_current: each(self.mount_current, o.mount_current, &f),
            mount_power: f(self.mount_power, o.mount_power),
            mount_energy: f(self.mount_energy, o.mount_energy),
            control: each(self.control, o.control, &f),
            current_command: each(self.current_command, o.current_command, &f),
            pack: each(self.pack, o.pack, &f),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    car: HalfCar,
    parameter_set: ParameterSet,
    current: f64,
    /// The time at which the front tyre reaches the sine (the start time).
    t_start: f64,
    /// The communication point: time and state the FMU reports.
    t: f64,
    y: State,
    /// Where the integrator is: at or past `t`, which lies inside its last
    /// step and is interpolated from it. Steps follow the error control,
    /// not the communication points.
    t_solver: f64,
    y_solver: State,
    /// Never step past this (the stop time): the model is not asked about
    /// a future the experiment does not have.
    horizon: f64,
    solver: Dopri5<N_STATES>,
    tolerance: Tolerance,
    inputs: Inputs,
    /// The rear tyre's phase lag behind the front (sin, cos of k·L), fixed
    /// by the parameters; computed once, not per segment.
    rear_lag: (f64, f64),
    /// Whether any input drives the equations: then the integrator stops
    /// at every communication point, where the inputs change.
    uses_inputs: bool,
    external_road: bool,
}

impl Simulation {
    /// A simulation at rest at time `t_start`.
    pub fn new(parameters: &ModelParameters, t_start: f64) -> Result<Self, String> {
        parameters.check()?;
        let car = parameters.half_car();
        Ok(Self {
            parameter_set: parameters.parameter_set,
            current: parameters.current,
            t_start,
            t: t_start,
            y: car.initial_state(),
            t_solver: t_start,
            y_solver: car.initial_state(),
            horizon: f64::INFINITY,
            solver: Dopri5::default(),
            // Absolute tolerance on the scale of 1 mm, 1 mrad, 1 mm/s and 1 mJ.
            tolerance: Tolerance { relative: parameters.tolerance, absolute: parameters.tolerance * 1e-3 },
            inputs: Inputs::new(t_start),
            rear_lag: car.road.rear_lag(),
            uses_inputs: parameters.external_road
                || parameters.control == super::control::ControlMode::External
                || parameters.subsystem != Subsystem::Full,
            external_road: parameters.external_road && parameters.subsystem == Subsystem::Full,
            car,
        })
    }

    /// Everything that evolves, as numbers; with the parameters this is the
    /// whole simulation (the half-car is rebuilt from them).
    pub fn save(&self, out: &mut Vec<f64>) {
        out.extend([self.current, self.t_start, self.t, self.t_solver, self.horizon]);
        out.extend_from_slice(&self.y);
        out.extend_from_slice(&self.y_solver);
        self.inputs.save(out);
        self.solver.save(out);
    }

    /// The inverse of [`Simulation::save`], for the same parameters.
    pub fn restore(parameters: &ModelParameters, values: &mut impl Iterator<Item = f64>) -> Result<Self, String> {
        let mut sim = Self::new(parameters, 0.0)?;
        let truncated = || "the saved simulation is truncated or invalid".to_string();
        let mut next = || values.next().ok_or_else(truncated);
        let current = next()?;
        if !(0.0..=super::mre::I_MAX).contains(&current) {
            return Err(format!("the saved current {current} A is outside [0, {}] A", super::mre::I_MAX));
        }
        sim.set_current(current);
        sim.t_start = next()?;
        sim.t = next()?;
        sim.t_solver = next()?;
        sim.horizon = next()?;
        for y in sim.y.iter_mut().chain(sim.y_solver.iter_mut()) {
            *y = next()?;
        }
        let finite = [sim.t_start, sim.t, sim.t_solver].iter().chain(&sim.y).chain(&sim.y_solver).all(|v| v.is_finite());
        if !finite || sim.horizon.is_nan() {
            return Err("the saved time or state is not finite".to_string());
        }
        if !(sim.t <= sim.t_solver && sim.t_solver <= sim.horizon.max(sim.t)) {
            return Err("the saved integrator time is inconsistent with the communication time".to_string());
        }
        sim.inputs = Inputs::restore(values).ok_or_else(truncated)?;
        sim.solver = Dopri5::restore(values).ok_or_else(truncated)?;
        Ok(sim)
    }

    /// When the front tyre reached the sine: the experiment's start time.
    pub fn start_time(&self) -> f64 {
        self.t_start
    }

    pub fn time(&self) -> f64 {
        self.t
    }

    pub fn state(&self) -> &State {
        &self.y
    }

    pub fn car(&self) -> &HalfCar {
        &self.car
    }

    pub fn statistics(&self) -> Statistics {
        self.solver.stats
    }

    /// Sets the coil current of both mounts [A]; it acts from now on.
    pub fn set_current(&mut self, current: f64) {
        if current != self.current {
            self.current = current;
            let c = self.parameter_set.at_current(current);
            self.car.mre = [c, c];
            self.car.current = current;
            self.restart_at_communication_point();
        }
    }

    /// New controller gains; they act from now on.
    pub fn set_gains(&mut self, gains: ControllerGains) {
        if gains != self.car.gains {
            self.car.gains = gains;
            self.restart_at_communication_point();
        }
    }

    pub fn inputs(&self) -> &Inputs {
        &self.inputs
    }

    /// Inputs set before the simulation existed; they hold from now on.
    pub fn set_inputs(&mut self, inputs: &Inputs) {
        self.inputs = inputs.reanchored(self.t);
        self.restart_at_communication_point();
    }

    /// An input's new value at the present time.
    pub fn set_input(&mut self, input: Input, value: f64) {
        self.inputs.set(input, value, self.t);
        self.restart_at_communication_point();
    }

    /// The first time derivative of an input over the next steps.
    pub fn set_input_derivative(&mut self, input: Input, derivative: f64) {
        self.inputs.set_derivative(input, derivative);
        self.restart_at_communication_point();
    }

    /// The system changed at the communication point: integrate on from
    /// there, not from where the integrator had got to.
    fn restart_at_communication_point(&mut self) {
        self.t_solver = self.t;
        self.y_solver = self.y;
        self.solver.invalidate();
    }

    /// The integrator will not step past `stop` (the experiment's stop time).
    pub fn set_horizon(&mut self, stop: f64) {
        self.horizon = stop;
    }

    /// The rear tyre's entry onto the sine, as absolute time (none when
    /// the road is external or not part of the model).
    pub fn rear_entry_time(&self) -> Option<f64> {
        if self.external_road || self.car.subsystem == Subsystem::Pack {
            return None;
        }
        self.car.road.rear_entry_time().map(|dt| self.t_start + dt)
    }

    fn segment(&self, from: f64) -> Segment<'_> {
        let rear_on_road = self.rear_entry_time().is_some_and(|te| from >= te);
        Segment {
            car: &self.car,
            t_start: self.t_start,
            rear_lag: rear_on_road.then_some(self.rear_lag),
            inputs: self.uses_inputs.then_some(&self.inputs),
            external_road: self.external_road,
        }
    }

    /// Moves the communication point to `t_end`. The integrator takes the
    /// steps its error control chooses, stopping exactly at the rear tyre's
    /// entry (the road's kink) and at the horizon, and the state at `t_end`
    /// is interpolated inside the step that covers it. On error the state
    /// and time are those of the last successful call.
    pub fn advance(&mut self, t_end: f64) -> Result<(), IntegratorError> {
        let result = self.integrate_to(t_end);
        if result.is_err() {
            // The integrator may have stepped on: start again from the kept point.
            self.t_solver = self.t;
            self.y_solver = self.y;
            self.solver.forget();
        }
        result
    }

    fn integrate_to(&mut self, t_end: f64) -> Result<(), IntegratorError> {
        let (mut t, mut y) = (self.t_solver, self.y_solver);
        let entry = self.rear_entry_time();
        // The horizon may sit a few ulps before t_end (importers' rounding).
        // Inputs change at communication points: never step past one.
        let horizon = if self.uses_inputs { t_end } else { self.horizon.max(t_end) };
        let mut steps = 0u64;
        while t < t_end {
            steps += 1;
            if steps > MAX_STEPS_PER_CALL {
                return Err(IntegratorError::TooManySteps { t });
            }
            let kink = entry.filter(|&te| t < te);
            let limit = kink.map_or(horizon, |te| te.min(horizon));
            // Field by field: self.segment() would borrow the solver as well.
            let segment = Segment {
                car: &self.car,
                t_start: self.t_start,
                rear_lag: entry.is_some_and(|te| t >= te).then_some(self.rear_lag),
                inputs: self.uses_inputs.then_some(&self.inputs),
                external_road: self.external_road,
            };
            self.solver.step(&segment, &mut t, &mut y, limit, &self.tolerance)?;
            if kink == Some(t) {
                // The rear road velocity jumps here: the cached derivative is stale.
                self.solver.invalidate();
            }
        }
        self.y = if t == t_end {
            y
        } else {
            // t_end lies inside the last step taken.
            self.solver.interpolate(t_end).ok_or(IntegratorError::NoInterpolant { t: t_end })?
        };
        self.t = t_end;
        self.t_solver = t;
        self.y_solver = y;
        Ok(())
    }

    /// The right-hand side the integrator evaluates, road and inputs
    /// included, at time `t` and state `y` (for the cost floor in benches).
    pub fn derivative_at(&self, t: f64, y: &State, dy: &mut State) {
        self.segment(t).rhs(t, y, dy);
    }

    /// Drive at the present time, as the next segment sees it.
    fn drive(&self) -> Drive {
        self.segment(self.t).drive(self.t)
    }

    /// Road input at the present time, as the next segment sees it.
    pub fn road_input(&self) -> RoadInput {
        self.drive().road
    }

    pub fn response(&self) -> Response {
        self.car.respond(&self.y, &self.drive())
    }

    pub fn outputs(&self) -> Outputs {
        self.outputs_at(self.t, &self.y, &self.segment(self.t))
    }

    fn outputs_at(&self, t: f64, y: &State, segment: &Segment<'_>) -> Outputs {
        let drive = segment.drive(t);
        let r = self.car.respond(y, &drive);
        let [zb, vb, thb, wb] = self.car.battery_motion(y);
        let a = &r.acceleration;
        let x_b = self.car.vehicle.bolted_battery_x();
        let a_b = match self.car.mount {
            Mount::Mre => a[super::half_car::Z_B],
            Mount::Bolted => a[Z_S] - x_b * a[THETA_S],
        };
        let mre = self.car.mount == Mount::Mre;
        let n = N_DOF;
        let chassis = match self.car.subsystem {
            Subsystem::Pack => {
                let [z, th, v, w] = drive.chassis;
                [z, v, 0.0, th, w]
            }
            _ => [y[Z_S], y[Z_S + n], a[Z_S], y[THETA_S], y[THETA_S + n]],
        };
        Outputs {
            battery: [zb, vb, a_b, thb, wb],
            chassis,
            wheel: [y[Z_U1], y[Z_U2]],
            road: [drive.road.front.z, drive.road.rear.z],
            mount_deflection: r.elements.mount_deflection,
            mount_deflection_rate: r.elements.mount_rate,
            mount_force: r.battery_force,
            mount_current: if mre { r.currents } else { [0.0; 2] },
            mount_power: r.mount_power,
            mount_energy: y[ENERGY],
            control: [r.control.surface, r.control.force_demand],
            current_command: if mre { r.commands } else { [0.0; 2] },
            pack: r.pack_load,
        }
    }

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
            self.outputs_at(self.t + sign * EPS, &y, &segment)
        };
        moved(1.0).zip(&moved(-1.0), |a, b| (a - b) / (2.0 * EPS))
    }

    /// Exact derivatives of all outputs with respect to one input at the
    /// present time (chain rule through the mount deflections and forces),
    /// for the inputs of MRBDPack, the FMU that provides them; none else.
    pub fn input_sensitivities(&self, input: Input) -> Option<Outputs> {
        (self.car.subsystem == Subsystem::Pack).then(|| self.pack_sensitivities(input)).flatten()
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

    /// ∂outputs/∂input of MRBDPack, exactly. Each mount's deflection moves
    /// with the chassis attachment point: ∂δ_i/∂z = 1, ∂δ_i/∂θ = r_i (the
    /// mount at x = −r_i), and the same for the rates with v and ω.
    fn pack_sensitivities(&self, input: Input) -> Option<Outputs> {
        let p = &self.car.vehicle;
        let lever = [p.r_f, p.r_r];
        // A velocity input also moves its position while it extrapolates it.
        let (lz, lth) = (self.inputs.velocity_lever(Input::ChassisZ, self.t), self.inputs.velocity_lever(Input::ChassisTheta, self.t));
        let (position, rate): ([f64; 2], [f64; 2]) = match input {
            Input::ChassisZ => ([1.0; 2], [0.0; 2]),
            Input::ChassisTheta => (lever, [0.0; 2]),
            Input::ChassisV => ([lz; 2], [1.0; 2]),
            Input::ChassisOmega => (lever.map(|r| lth * r), lever),
            Input::CommandFront | Input::CommandRear => return Some(self.command_sensitivities(input)),
            _ => return None,
        };
        let drive = self.drive();
        let r = self.car.respond(&self.y, &drive);
        let (_, mre) = self.car.coils(&self.y);
        let n = self.car.n_pad;
        let mut d = Outputs::default();
        for i in 0..2 {
            let (delta, delta_dot) = (r.elements.mount_deflection[i], r.elements.mount_rate[i]);
            let m = &mre[i];
            let stiffness = n * (m.k0 + m.alpha * m.beta * (m.beta * delta).cosh());
            d.mount_deflection[i] = position[i];
            d.mount_deflection_rate[i] = rate[i];
            d.mount_force[i] = stiffness * position[i] + n * m.c0 * rate[i];
            d.mount_power += 2.0 * n * m.c0 * delta_dot * rate[i];
        }
        let [df1, df2] = d.mount_force;
        d.battery[2] = (df1 + df2) / p.m_b;
        d.pack = [-df1 - df2, -p.r_f * df1 - p.r_r * df2];
        if self.car.control == super::control::ControlMode::SemiActive {
            // I_cmd = I_max·H(u), u = (F_c/2 − F_i)·F_i; F_c depends on the battery's state only.
            let (fc, eps) = (r.control.force_demand, self.car.gains.epsilon_h);
            for i in 0..2 {
                let f = r.battery_force[i];
                let u = (0.5 * fc - f) * f;
                let sech2 = 1.0 - (u / eps).tanh().powi(2);
                d.current_command[i] = super::mre::I_MAX * 0.5 * sech2 / eps * (0.5 * fc - 2.0 * f) * d.mount_force[i];
            }
        }
        Some(d)
    }

    /// ∂outputs/∂(current command): only the clamped command output moves
    /// (the coil current lags it, so the forces do not depend on it directly).
    fn command_sensitivities(&self, input: Input) -> Outputs {
        let mut d = Outputs::default();
        if self.car.control == super::control::ControlMode::External {
            let i = usize::from(input == Input::CommandRear);
            let x = self.inputs.at(input, self.t);
            d.current_command[i] = if (0.0..super::mre::I_MAX).contains(&x) { 1.0 } else { 0.0 };
        }
        d
    }
}
