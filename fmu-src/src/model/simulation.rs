//! A running simulation: the half-car, its state and time, and the
//! integrator. `advance` is what one fmi2DoStep does.

use super::half_car::{HalfCar, Mount, Response, RoadInput, State, ENERGY, N_STATES, THETA_S, Z_S, Z_U1, Z_U2};
use super::integrator::{Dopri5, IntegratorError, Ode, Statistics, Tolerance, MAX_STEPS as MAX_STEPS_PER_CALL};
use super::mre::ParameterSet;
use super::parameters::ModelParameters;

/// The system the integrator sees over one segment of road: the rear tyre
/// is either on the flat approach or on the sine for the whole segment.
struct Segment<'a> {
    car: &'a HalfCar,
    t_start: f64,
    /// The rear tyre's phase lag (sin, cos) when it is on the sine.
    rear_lag: Option<(f64, f64)>,
}

impl Segment<'_> {
    fn road(&self, t: f64) -> RoadInput {
        let [front, rear] = self.car.road.both(t - self.t_start, self.rear_lag);
        RoadInput { front, rear }
    }
}

impl Ode<N_STATES> for Segment<'_> {
    fn rhs(&self, t: f64, y: &State, dy: &mut State) {
        self.car.derivative(y, &self.road(t), dy);
    }
}

/// Everything the FMU reports at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Outputs {
    /// Battery CG: displacement [m], velocity [m/s], acceleration [m/s²],
    /// pitch [rad], pitch rate [rad/s].
    pub battery: [f64; 5],
    /// Chassis CG: displacement [m], velocity [m/s], acceleration [m/s²], pitch [rad].
    pub chassis: [f64; 4],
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
}

impl Simulation {
    /// A simulation at rest at time `t_start`.
    pub fn new(parameters: &ModelParameters, t_start: f64) -> Result<Self, String> {
        parameters.check()?;
        Ok(Self {
            car: parameters.half_car(),
            parameter_set: parameters.parameter_set,
            current: parameters.current,
            t_start,
            t: t_start,
            y: [0.0; N_STATES],
            t_solver: t_start,
            y_solver: [0.0; N_STATES],
            horizon: f64::INFINITY,
            solver: Dopri5::default(),
            // Absolute tolerance on the scale of 1 mm, 1 mrad, 1 mm/s and 1 mJ.
            tolerance: Tolerance { relative: parameters.tolerance, absolute: parameters.tolerance * 1e-3 },
        })
    }

    /// Everything that evolves, as numbers; with the parameters this is the
    /// whole simulation (the half-car is rebuilt from them).
    pub fn save(&self, out: &mut Vec<f64>) {
        out.extend([self.current, self.t_start, self.t, self.t_solver, self.horizon]);
        out.extend_from_slice(&self.y);
        out.extend_from_slice(&self.y_solver);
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
            self.restart_at_communication_point();
        }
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

    /// The rear tyre's entry onto the sine, as absolute time.
    pub fn rear_entry_time(&self) -> Option<f64> {
        self.car.road.rear_entry_time().map(|dt| self.t_start + dt)
    }

    fn segment(&self, from: f64) -> Segment<'_> {
        let rear_on_road = self.rear_entry_time().is_some_and(|te| from >= te);
        Segment { car: &self.car, t_start: self.t_start, rear_lag: rear_on_road.then(|| self.car.road.rear_lag()) }
    }

    /// Moves the communication point to `t_end`. The integrator takes the
    /// steps its error control chooses, stopping exactly at the rear tyre's
    /// entry (the road's kink) and at the horizon, and the state at `t_end`
    /// is interpolated inside the step that covers it. On error the state
    /// and time are those of the last successful call.
    pub fn advance(&mut self, t_end: f64) -> Result<(), IntegratorError> {
        let (mut t, mut y, mut solver) = (self.t_solver, self.y_solver, self.solver.clone());
        let entry = self.rear_entry_time();
        let mut steps = 0u64;
        while t < t_end {
            steps += 1;
            if steps > MAX_STEPS_PER_CALL {
                return Err(IntegratorError::TooManySteps { t });
            }
            let kink = entry.filter(|&te| t < te);
            // The horizon may sit a few ulps before t_end (importers' rounding).
            let horizon = self.horizon.max(t_end);
            let limit = kink.map_or(horizon, |te| te.min(horizon));
            solver.step(&self.segment(t), &mut t, &mut y, limit, &self.tolerance)?;
            if kink == Some(t) {
                // The rear road velocity jumps here: the cached derivative is stale.
                solver.invalidate();
            }
        }
        self.y = if t == t_end {
            y
        } else {
            // t_end lies inside the last step taken.
            solver.interpolate(t_end).ok_or(IntegratorError::NoInterpolant { t: t_end })?
        };
        self.t = t_end;
        self.t_solver = t;
        self.y_solver = y;
        self.solver = solver;
        Ok(())
    }

    /// Road input at the present time, as the next segment sees it.
    pub fn road_input(&self) -> RoadInput {
        self.segment(self.t).road(self.t)
    }

    pub fn response(&self) -> Response {
        self.car.response(&self.y, &self.road_input())
    }

    pub fn outputs(&self) -> Outputs {
        let y = &self.y;
        let road = self.road_input();
        let r = self.car.response(y, &road);
        let [zb, vb, thb, wb] = self.car.battery_motion(y);
        let a = &r.acceleration;
        let x_b = self.car.vehicle.bolted_battery_x();
        let a_b = match self.car.mount {
            Mount::Mre => a[super::half_car::Z_B],
            Mount::Bolted => a[Z_S] - x_b * a[THETA_S],
        };
        let current = if self.car.mount == Mount::Mre { self.current } else { 0.0 };
        let n = super::half_car::N_DOF;
        Outputs {
            battery: [zb, vb, a_b, thb, wb],
            chassis: [y[Z_S], y[Z_S + n], a[Z_S], y[THETA_S]],
            wheel: [y[Z_U1], y[Z_U2]],
            road: [road.front.z, road.rear.z],
            mount_deflection: r.elements.mount_deflection,
            mount_deflection_rate: r.elements.mount_rate,
            mount_force: r.battery_force,
            mount_current: [current; 2],
            mount_power: r.mount_power,
            mount_energy: y[ENERGY],
        }
    }
}
