//! A running simulation: the half-car, its state and time, the inputs, and
//! the integrator. `advance` is what one fmi2DoStep does; the host's solver
//! moves time and state in Model Exchange (model_exchange.rs).

use super::car::{AnyDrive, Car};
use super::control::ControllerGains;
use super::half_car::{State, Subsystem, N_HALF_STATES, N_PASSIVE_STATES, N_STATES};
use super::inputs::{Input, Inputs};
use super::integrator::{Dopri5, IntegratorError, Ode, Statistics, Tolerance, MAX_STEPS as MAX_STEPS_PER_CALL};
use super::mre::ParameterSet;
use super::outputs::Outputs;
use super::parameters::ModelParameters;
use super::road::tracks::{Pieces4, RoadEvent4, MAX_EVENTS4};
use super::segment::Segment;
use super::tyre::TyreContact;
use super::validity::{Limits, Monitors};
use crate::error::Error;

/// Who moves time and state: the FMU's own integrator, or the host's solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stepping {
    CoSimulation,
    ModelExchange,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    pub(super) car: Car,
    parameter_set: ParameterSet,
    current: f64,
    /// The time at which the front tyre reaches the road (the start time).
    t_start: f64,
    /// The communication point: time and state the FMU reports.
    pub(super) t: f64,
    pub(super) y: State,
    /// Where the integrator is: at or past `t`, which lies inside its last
    /// step and is interpolated from it. Steps follow the error control,
    /// not the communication points.
    pub(super) t_solver: f64,
    pub(super) y_solver: State,
    /// Never step past this (the stop time): the model is not asked about
    /// a future the experiment does not have.
    horizon: f64,
    solver: Dopri5<N_STATES>,
    tolerance: Tolerance,
    pub(super) inputs: Inputs,
    /// The tyres' arrivals at the road's breakpoints (kinks), after the
    /// start, in time order; `n_events` of them (none with an external road
    /// or without one), and the pieces the tyres start on.
    events: [RoadEvent4; MAX_EVENTS4],
    pub(super) n_events: usize,
    initial_pieces: Pieces4,
    /// Whether any input drives the equations: then the integrator stops
    /// at every communication point, where the inputs change.
    uses_inputs: bool,
    external_road: bool,
    pub(super) stepping: Stepping,
    /// Model Exchange: how many of the events have been handled. Until an
    /// event is, its tyre stays on the piece before it up to and including
    /// the event's time (the left limit of the kink).
    pub(super) events_handled: usize,
    /// The validity monitors: they watch each accepted instant (model/validity.rs).
    pub(super) validity: Monitors,
}

impl Simulation {
    /// A Co-Simulation at rest at time `t_start`.
    pub fn new(parameters: &ModelParameters, t_start: f64) -> Result<Self, Error> {
        Self::with_stepping(parameters, t_start, Stepping::CoSimulation)
    }

    /// A simulation at rest at time `t_start`, stepped by `stepping`.
    pub fn with_stepping(parameters: &ModelParameters, t_start: f64, stepping: Stepping) -> Result<Self, Error> {
        parameters.check()?;
        let mut car = parameters.car()?;
        // Every declared state of a Model Exchange FMU evolves.
        car.set_bolted_battery_states(stepping == Stepping::ModelExchange);
        let external_road = parameters.external_road && parameters.subsystem == Subsystem::Full;
        let has_road = !external_road && parameters.subsystem != Subsystem::Pack;
        let (events, n_events) = car.road_events(has_road);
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
            tolerance: Tolerance {
                relative: parameters.tolerance,
                absolute: parameters.tolerance * 1e-3,
            },
            inputs: Inputs::new(t_start),
            events,
            n_events,
            initial_pieces: car.initial_pieces(),
            uses_inputs: parameters.external_road
                || parameters.control == super::control::ControlMode::External
                || parameters.subsystem != Subsystem::Full,
            external_road,
            car,
            stepping,
            events_handled: 0,
            validity: Monitors::new(Limits::of(parameters)),
        })
    }

    /// Everything that evolves, as numbers; with the parameters this is the
    /// whole simulation (the half-car is rebuilt from them).
    pub fn save(&self, out: &mut Vec<f64>) {
        out.extend([self.current, self.t_start, self.t, self.t_solver, self.horizon]);
        out.extend_from_slice(&self.y);
        // Model Exchange: the host's state is the integrator's (model_exchange.rs).
        out.extend_from_slice(if self.stepping == Stepping::ModelExchange {
            &self.y
        } else {
            &self.y_solver
        });
        self.inputs.save(out);
        self.solver.save(out);
        out.push(self.events_handled as f64);
        self.validity.save(out);
    }

    /// The inverse of [`Simulation::save`], for the same parameters.
    pub fn restore(
        parameters: &ModelParameters,
        stepping: Stepping,
        values: &mut impl Iterator<Item = f64>,
    ) -> Result<Self, Error> {
        let mut sim = Self::with_stepping(parameters, 0.0, stepping)?;
        let mut next = || values.next().ok_or(Error::SimulationTruncated);
        let current = next()?;
        if !(0.0..=super::mre::I_MAX).contains(&current) {
            return Err(Error::CurrentOutOfRange {
                current,
                max: super::mre::I_MAX,
            });
        }
        sim.set_current(current);
        sim.t_start = next()?;
        sim.t = next()?;
        sim.t_solver = next()?;
        sim.horizon = next()?;
        for y in sim.y.iter_mut().chain(sim.y_solver.iter_mut()) {
            *y = next()?;
        }
        let finite = [sim.t_start, sim.t, sim.t_solver]
            .iter()
            .chain(&sim.y)
            .chain(&sim.y_solver)
            .all(|v| v.is_finite());
        if !finite || sim.horizon.is_nan() {
            return Err(Error::NotFinite);
        }
        if !(sim.t <= sim.t_solver && sim.t_solver <= sim.horizon.max(sim.t)) {
            return Err(Error::InconsistentTime);
        }
        sim.inputs = Inputs::restore(values).ok_or(Error::SimulationTruncated)?;
        sim.solver = Dopri5::restore(values).ok_or(Error::SimulationTruncated)?;
        sim.events_handled = match values.next() {
            Some(n) if n.fract() == 0.0 && (0.0..=sim.n_events as f64).contains(&n) => n as usize,
            _ => return Err(Error::SimulationTruncated),
        };
        sim.validity = Monitors::restore(Limits::of(parameters), values).ok_or(Error::SimulationTruncated)?;
        Ok(sim)
    }

    /// When the front tyre reached the road: the experiment's start time.
    pub fn start_time(&self) -> f64 {
        self.t_start
    }

    pub fn time(&self) -> f64 {
        self.t
    }

    pub fn state(&self) -> &State {
        &self.y
    }

    /// Both copies of the state an FMU state holds: the communication point's and
    /// the integrator's.
    pub fn saved_states(&self) -> [&State; 2] {
        [&self.y, &self.y_solver]
    }

    /// The output that is internal state `i`: the state itself, except the
    /// bolted battery's motion in Co-Simulation, which follows the chassis
    /// at x_b (HalfCar::battery_motion). No equations are evaluated.
    #[inline]
    pub fn state_output(&self, i: usize) -> f64 {
        self.car.state_output(&self.y, i)
    }

    pub fn car(&self) -> &Car {
        &self.car
    }

    pub fn statistics(&self) -> Statistics {
        self.solver.stats
    }

    /// Sets the coil current of both mounts [A]; it acts from now on.
    pub fn set_current(&mut self, current: f64) {
        if current != self.current {
            self.current = current;
            self.car.set_current(current, self.parameter_set.at_current(current));
            self.restart_at_communication_point();
        }
    }

    /// New controller gains; they act from now on.
    pub fn set_gains(&mut self, gains: ControllerGains) {
        if gains != *self.car.gains() {
            self.car.set_gains(gains);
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

    /// The validity monitors: their counts and the episodes not yet logged.
    pub fn validity(&self) -> &Monitors {
        &self.validity
    }

    pub fn validity_mut(&mut self) -> &mut Monitors {
        &mut self.validity
    }

    /// Model Exchange: watches the host's present time and state. Returns whether an
    /// episode started (its count waits for the next event: Integer outputs are discrete).
    pub fn observe_validity(&mut self) -> bool {
        let segment = self.segment(self.t);
        let watched = segment.watched(&self.y, &segment.drive(self.t));
        self.validity.observe(self.t, &watched)
    }

    /// The rear tyre's arrival at x = 0, as absolute time (none when the
    /// road is external or not part of the model, or at standstill).
    pub fn rear_entry_time(&self) -> Option<f64> {
        if self.external_road || self.car.subsystem() == Subsystem::Pack {
            return None;
        }
        self.car.rear_entry_delay().map(|dt| self.t_start + dt)
    }

    /// The tyres' arrivals at the road's kinks, as absolute times.
    pub fn road_events(&self) -> impl Iterator<Item = RoadEvent4> + '_ {
        self.events[..self.n_events].iter().map(|e| RoadEvent4 {
            time: self.t_start + e.time,
            ..*e
        })
    }

    /// Absolute time of event `i`.
    pub(super) fn event_time(&self, i: usize) -> f64 {
        self.t_start + self.events[i].time
    }

    /// The pieces of the road the tyres are on for the segment that starts
    /// at `from`. Co-Simulation decides by time (its integrator stops at
    /// every event); Model Exchange by the events handled, so that the
    /// host's solver sees the piece before an event up to its time and the
    /// next one after it.
    pub(super) fn pieces(&self, from: f64) -> Pieces4 {
        let mut pieces = self.initial_pieces;
        for i in 0..self.n_events {
            let passed = match self.stepping {
                Stepping::CoSimulation => from >= self.event_time(i),
                Stepping::ModelExchange => i < self.events_handled || from > self.event_time(i),
            };
            if passed {
                pieces[self.events[i].tyre] += 1;
            }
        }
        pieces
    }

    pub(super) fn segment(&self, from: f64) -> Segment<'_> {
        Segment {
            car: &self.car,
            t_start: self.t_start,
            pieces: self.pieces(from),
            inputs: self.uses_inputs.then_some(&self.inputs),
            external_road: self.external_road,
            last_drive: Default::default(),
        }
    }

    /// Moves the communication point to `t_end`. The integrator takes the
    /// steps its error control chooses, stopping exactly at every road
    /// event (a tyre at a kink of the profile) and at the horizon, and the state at `t_end`
    /// is interpolated inside the step that covers it. On error the state
    /// and time are those of the last successful call.
    pub fn advance(&mut self, t_end: f64) -> Result<(), IntegratorError> {
        let validity = self.validity;
        let result = self.integrate_to(t_end);
        if result.is_err() {
            // What the monitors saw in the steps undone is undone with them.
            self.validity = validity;
            // The integrator may have stepped on: start again from the kept point.
            self.t_solver = self.t;
            self.y_solver = self.y;
            self.solver.forget();
        }
        result
    }

    fn integrate_to(&mut self, t_end: f64) -> Result<(), IntegratorError> {
        // The horizon may sit a few ulps before t_end (importers' rounding).
        // Inputs change at communication points: never step past one.
        let horizon = if self.uses_inputs {
            t_end
        } else {
            self.horizon.max(t_end)
        };
        let mut steps = 0u64;
        // Where a unilateral tyre's contact changed inside the last step: the step is taken
        // again up to there, so that no step straddles the kink of the tyre force.
        let mut contact_limit: Option<f64> = None;
        // The integrator's time and state move in place: most calls of a
        // 1 ms communication grid take no step at all (advance resets them on error).
        while self.t_solver < t_end {
            let t = self.t_solver;
            steps += 1;
            if steps > MAX_STEPS_PER_CALL {
                return Err(IntegratorError::TooManySteps { t });
            }
            let kink = (0..self.n_events).map(|i| self.event_time(i)).find(|&te| t < te);
            let limit = kink.map_or(horizon, |te| te.min(horizon));
            let limit = contact_limit.take().map_or(limit, |root| root.min(limit));
            // Field by field: self.segment() would borrow the solver as well.
            let segment = Segment {
                car: &self.car,
                t_start: self.t_start,
                pieces: self.pieces(t),
                inputs: self.uses_inputs.then_some(&self.inputs),
                external_road: self.external_road,
                last_drive: Default::default(),
            };
            let (t0, y0) = (self.t_solver, self.y_solver);
            self.solver
                .step(&segment, &mut self.t_solver, &mut self.y_solver, limit, &self.tolerance)?;
            if self.car.contact() == TyreContact::Unilateral {
                let step = Step {
                    t0,
                    y0: &y0,
                    t1: self.t_solver,
                    y1: &self.y_solver,
                };
                if let Some(root) = contact_change(&segment, &self.solver, &step) {
                    self.t_solver = t0;
                    self.y_solver = y0;
                    // The cached derivative is the rejected step's end, and the step counts as rejected.
                    self.solver.invalidate();
                    let stats = &mut self.solver.stats;
                    stats.accepted_steps = stats.accepted_steps.saturating_sub(1);
                    stats.rejected_steps = stats.rejected_steps.saturating_add(1);
                    contact_limit = Some(root);
                    continue;
                }
            }
            // Co-Simulation shows an episode at once: its counts may change inside a step.
            // The step's last right-hand side was at its new point: its drive is reused.
            let watched = segment.watched(&self.y_solver, &segment.drive_at(self.t_solver));
            if self.validity.observe(self.t_solver, &watched) {
                self.validity.commit();
            }
            if kink == Some(self.t_solver) {
                // A road velocity (or its slope) jumps here: the cached derivative is stale.
                self.solver.invalidate();
            }
        }
        if self.t_solver == t_end {
            self.y = self.y_solver;
        } else if !self.interpolate_communication_point(t_end) {
            // t_end lies inside the last step taken, or this is a bug.
            return Err(IntegratorError::NoInterpolant { t: t_end });
        }
        self.t = t_end;
        Ok(())
    }

    /// The tyres' contact indicators at the present time and state (Model Exchange's event
    /// indicators).
    pub fn contact_indicators(&self) -> [f64; 4] {
        self.segment(self.t).contact_indicators(self.t, &self.y)
    }

    /// The state at `t_end` from the last step's interpolant; a passive run
    /// interpolates only the states that move (its controller's are constant).
    fn interpolate_communication_point(&mut self, t_end: f64) -> bool {
        use super::full_car::N_PASSIVE_STATES as N_PASSIVE_STATES_4;
        match self.car.active_states() {
            N_PASSIVE_STATES => self.solver.interpolate_into::<N_PASSIVE_STATES>(t_end, &mut self.y),
            N_HALF_STATES => self.solver.interpolate_into::<N_HALF_STATES>(t_end, &mut self.y),
            N_PASSIVE_STATES_4 => self.solver.interpolate_into::<N_PASSIVE_STATES_4>(t_end, &mut self.y),
            _ => self.solver.interpolate_into::<N_STATES>(t_end, &mut self.y),
        }
    }

    /// The right-hand side the integrator evaluates, road and inputs
    /// included, at time `t` and state `y` (for the cost floor in benches).
    pub fn derivative_at(&self, t: f64, y: &State, dy: &mut State) {
        self.segment(t).rhs(t, y, dy);
    }

    /// Drive at the present time, as the next segment sees it.
    pub fn drive(&self) -> AnyDrive {
        self.segment(self.t).drive(self.t)
    }

    /// The half car's road input at the present time, as the next segment sees it (the
    /// default for the full car).
    pub fn road_input(&self) -> super::half_car::RoadInput {
        match self.drive() {
            AnyDrive::Half(d) => d.road,
            AnyDrive::Full(_) => Default::default(),
        }
    }

    /// The half car's response at the present time (None for the full car).
    pub fn response(&self) -> Option<super::half_car::Response> {
        match (&self.car, self.drive()) {
            (Car::Half(c), AnyDrive::Half(d)) => Some(c.respond(&self.y, &d)),
            _ => None,
        }
    }

    pub fn outputs(&self) -> Outputs {
        self.segment(self.t).outputs(self.t, &self.y)
    }

    /// The outputs at the present time as deep as `depth`, into `out`.
    pub fn outputs_to(&self, depth: super::segment::Depth, out: &mut Outputs) {
        self.segment(self.t).outputs_to(self.t, &self.y, depth, out);
    }
}

/// One accepted step of the integrator, from (t0, y0) to (t1, y1).
struct Step<'a> {
    t0: f64,
    y0: &'a State,
    t1: f64,
    y1: &'a State,
}

/// Where the first contact change (a contact indicator's sign change) lies inside `step`,
/// found on the step's interpolant by the Illinois method: the end of the final bracket on
/// the new side, so that a step taken again to there ends with the contact changed. None
/// when no indicator changes sign, or when the change is at the step's start (the end of
/// the step taken again to it) or at its end.
fn contact_change(segment: &Segment<'_>, solver: &Dopri5<N_STATES>, step: &Step<'_>) -> Option<f64> {
    let indicators = |t: f64, y: &State| segment.contact_indicators(t, y);
    let mechanical = segment.car.mechanical_states();
    let (g0, g1) = (indicators(step.t0, step.y0), indicators(step.t1, step.y1));
    let scale = step.t1.abs().max(1.0);
    let mut first: Option<f64> = None;
    for i in 0..segment.car.tyres() {
        if (g0[i] > 0.0) == (g1[i] > 0.0) {
            continue;
        }
        let at = |t: f64| {
            let mut y = *step.y1;
            if mechanical == 2 * super::half_car::N_DOF {
                solver.interpolate_into::<{ 2 * super::half_car::N_DOF }>(t, &mut y);
            } else {
                solver.interpolate_into::<{ 2 * super::full_car::N_DOF }>(t, &mut y);
            }
            indicators(t, &y)[i]
        };
        let (mut a, mut fa, mut b, mut fb) = (step.t0, g0[i], step.t1, g1[i]);
        let mut kept = 0i8;
        for _ in 0..200 {
            if b - a <= 1e-13 * scale {
                break;
            }
            let secant = b - fb * (b - a) / (fb - fa);
            let c = if secant > a && secant < b {
                secant
            } else {
                0.5 * (a + b)
            };
            let fc = at(c);
            if (fc > 0.0) == (fb > 0.0) {
                (b, fb) = (c, fc);
                if kept == -1 {
                    fa *= 0.5;
                }
                kept = -1;
            } else {
                (a, fa) = (c, fc);
                if kept == 1 {
                    fb *= 0.5;
                }
                kept = 1;
            }
        }
        first = Some(first.map_or(b, |f: f64| f.min(b)));
    }
    // Within 1e-10 s of either end, the step already ends (or starts) at the change.
    let resolution = 1e-10 * scale;
    first.filter(|&root| root - step.t0 > resolution && step.t1 - root > resolution)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::parameters::RoadProfile;

    #[test]
    fn unilateral_steps_end_on_the_contact_changes() {
        // Both wheels hop over a 0.2 m bump at 80 km/h (docs/model.md, "Tyres").
        let p = ModelParameters {
            road_profile: RoadProfile::Bump,
            bump_height: 0.2,
            bump_length: 0.5,
            bump_position: 2.0,
            speed: 80.0 / 3.6,
            tyre_contact: TyreContact::Unilateral,
            ..Default::default()
        };
        let mut sim = Simulation::new(&p, 0.0).unwrap();
        // Communication points far closer than the steps (0.1 µs): every step end is seen.
        let mut ends: Vec<(f64, [f64; 4])> = vec![];
        for k in 1..=3_000_000 {
            sim.advance(f64::from(k) * 1e-7).unwrap();
            let t = sim.t_solver;
            if ends.last().is_none_or(|e| e.0 != t) {
                ends.push((t, sim.segment(t).contact_indicators(t, &sim.y_solver)));
            }
        }
        let mut changes = 0;
        for w in ends.windows(2) {
            for i in 0..2 {
                if (w[0].1[i] > 0.0) != (w[1].1[i] > 0.0) {
                    changes += 1;
                    // A step ends on the crossing (measured: 2e-5 to 3.6e-4 N; without the
                    // location the nearest step end is 4.5 N away or more, of ~1e4 N).
                    let nearest = w[0].1[i].abs().min(w[1].1[i].abs());
                    assert!(nearest < 4e-3, "tyre {i} at t = {} s: {nearest} N", w[1].0);
                }
            }
        }
        // Each wheel off and on again.
        assert!(changes >= 4, "{changes}");
    }
}
