//! What only Model Exchange does: the host's solver sets time and state,
//! reads the right-hand side, and handles the time events (see
//! model/model_exchange.rs for the events themselves).

use super::{error, Failure, Instance, Mode, Outcome};
use crate::model::half_car::N_STATES;
use crate::model::segment::Depth;
use crate::model::Simulation;

/// What an event-mode update tells the host.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventUpdate {
    pub discrete_states_need_update: bool,
    pub terminate_simulation: bool,
    pub nominals_of_continuous_states_changed: bool,
    pub values_of_continuous_states_changed: bool,
    pub next_event_time: Option<f64>,
}

impl Instance {
    /// The simulation the host moves (it exists once initialisation has ended).
    fn running_simulation(&mut self) -> Outcome<&mut Simulation> {
        self.simulation
            .as_mut()
            .ok_or_else(|| Failure::Fatal("no simulation in this state".to_string()))
    }

    /// `what` (an array of the host) has `n` elements: it must have one per state.
    #[inline]
    pub fn check_state_count(&self, n: usize, what: &str) -> Outcome {
        if n != self.states.len() {
            return self.wrong_state_count(n, what);
        }
        Ok(())
    }

    #[cold]
    fn wrong_state_count(&self, n: usize, what: &str) -> Outcome {
        error(format!(
            "{what} has {n} elements, but {} has {} continuous states",
            self.model.identifier,
            self.states.len()
        ))
    }

    pub fn enter_event_mode(&mut self) -> Outcome {
        self.mode = Mode::EventMode;
        Ok(())
    }

    pub fn enter_continuous_time_mode(&mut self) -> Outcome {
        self.mode = Mode::ContinuousTimeMode;
        Ok(())
    }

    /// The end of an accepted step of the host's solver: the validity monitors watch
    /// it. Returns whether an episode started: its count changes at the event the host
    /// is asked to enter (an Integer output is discrete).
    pub fn completed_integrator_step(&mut self) -> Outcome<bool> {
        let started = self.running_simulation()?.observe_validity();
        self.log_validity();
        Ok(started)
    }

    /// Event mode: handles what is due now and names the next time event.
    pub fn new_discrete_states(&mut self) -> Outcome<EventUpdate> {
        let log_events = self.log_events();
        let sim = self.running_simulation()?;
        // Event mode: the monitors watch this instant too, and what they saw is shown.
        sim.observe_validity();
        sim.validity_mut().commit();
        let handled = sim.update_discrete_states();
        let (t, next) = (sim.time(), sim.next_event_time());
        let events: Vec<_> = if log_events {
            handled
                .clone()
                .filter_map(|i| sim.road_event(i))
                .map(|e| (sim.car().tyre_name(e.tyre), e.what))
                .collect()
        } else {
            vec![]
        };
        self.log_validity();
        if !handled.is_empty() {
            self.depth = Depth::Nothing;
            for (tyre, what) in events {
                self.logger
                    .event(&format!("the {tyre} wheel {what} at t = {t} s (time event)"));
            }
        }
        Ok(EventUpdate {
            discrete_states_need_update: false,
            terminate_simulation: false,
            nominals_of_continuous_states_changed: false,
            values_of_continuous_states_changed: false,
            next_event_time: next,
        })
    }

    pub fn set_time(&mut self, t: f64) -> Outcome {
        let start = self.start_time;
        if !t.is_finite() {
            return error(format!("time = {t} s is not finite"));
        }
        if t < start - 1e-9 * start.abs().max(1.0) {
            return error(format!("time = {t} s is before the start time {start} s"));
        }
        if let Some(stop) = self.stop_time {
            // FMI 2.0 (2.1.6) and FMI 3.0 have the FMU return an error when the
            // host computes past the stop time; Model Exchange accepts it
            // deliberately: the model is defined there (the roads go on), and an
            // integrator given no stop time (Reference-FMUs' fmusim with CVODE)
            // steps beyond the end and interpolates back, as variable-step hosts
            // do. Co-Simulation keeps refusing steps past it (co_simulation.rs).
            if t > stop && !self.told_past_stop {
                self.told_past_stop = true;
                self.logger.event(&format!(
                    "time = {t} s is past the stop time {stop} s; evaluated there (Model Exchange)"
                ));
            }
        }
        self.running_simulation()?.set_time(t);
        self.depth = Depth::Nothing;
        Ok(())
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) -> Outcome {
        self.check_state_count(x.len(), "x")?;
        // Borrowed field by field: the state map is not copied per call.
        let sim = self
            .simulation
            .as_mut()
            .ok_or_else(|| Failure::Fatal("no simulation in this state".to_string()))?;
        if !self.states.scatter(x, sim.state_mut()) {
            return self.not_finite_state(x);
        }
        self.depth = Depth::Nothing;
        Ok(())
    }

    #[cold]
    fn not_finite_state(&self, x: &[f64]) -> Outcome {
        let (k, name) = self.first_not_finite(x);
        error(format!(
            "x[{k}] ({name}) = {} is not finite; the states are unchanged",
            x.get(k).copied().unwrap_or(f64::NAN)
        ))
    }

    /// The position of the first non-finite value of a state-sized array,
    /// and the state it belongs to.
    fn first_not_finite(&self, x: &[f64]) -> (usize, &'static str) {
        let k = x.iter().position(|v| !v.is_finite()).unwrap_or(0);
        (k, self.model.states().nth(k).map_or("?", |(s, _)| s.name))
    }

    /// The internal state now (at rest before initialisation has ended).
    fn internal_state(&self) -> Outcome<[f64; N_STATES]> {
        Ok(match &self.simulation {
            Some(sim) => *sim.state(),
            None => *self.fresh_simulation()?.state(),
        })
    }

    pub fn get_continuous_states(&self, x: &mut [f64]) -> Outcome {
        self.check_state_count(x.len(), "x")?;
        // Finite: only finite states are ever set.
        self.states.gather(&self.internal_state()?, x);
        Ok(())
    }

    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> Outcome {
        self.check_state_count(dx.len(), "derivatives")?;
        match &self.simulation {
            Some(sim) => sim.derivatives(&mut self.derivative),
            None => {
                let mut dy = [0.0; N_STATES];
                self.derivatives_at_rest(&mut dy)?;
                self.derivative = dy;
            }
        }
        if !self.states.gather(&self.derivative, dx) {
            return Err(self.not_finite_derivative(dx));
        }
        Ok(())
    }

    /// Before initialisation has ended: the system at rest with the
    /// parameters as set so far (out of line: a whole simulation is built).
    #[inline(never)]
    fn derivatives_at_rest(&self, dy: &mut [f64; N_STATES]) -> Outcome {
        self.fresh_simulation()?.derivatives(dy);
        Ok(())
    }

    /// A solver's trial state far outside the model's range (sinh overflows):
    /// Discard asks it for a smaller step; the instance stays usable.
    #[cold]
    fn not_finite_derivative(&self, dx: &[f64]) -> Failure {
        let (_, name) = self.first_not_finite(dx);
        Failure::Discard(format!("the derivative of {name} is not finite at this state"))
    }

    pub fn get_nominals_of_continuous_states(&self, x: &mut [f64]) -> Outcome {
        self.check_state_count(x.len(), "x_nominal")?;
        x.copy_from_slice(self.states.nominals());
        Ok(())
    }

    /// How many event indicators the model has (numberOfEventIndicators): one per
    /// tyre, where it has tyres.
    pub fn event_indicator_count(&self) -> usize {
        self.model.event_indicator_count()
    }

    /// `n` (the size of the host's array) is the number of event indicators.
    pub fn check_event_indicators(&self, n: usize) -> Outcome {
        let count = self.event_indicator_count();
        if n != count {
            return error(format!(
                "{} has {count} event indicators, but {n} were asked for",
                self.model.identifier
            ));
        }
        Ok(())
    }

    /// The event indicators now (the tyres' contact indicators, front then rear; at rest
    /// before initialisation has ended). `z` has event_indicator_count() elements.
    pub fn get_event_indicators(&self, z: &mut [f64]) -> Outcome {
        if z.is_empty() {
            return Ok(());
        }
        let g = match &self.simulation {
            Some(sim) => sim.contact_indicators(),
            None => self.fresh_simulation()?.contact_indicators(),
        };
        for (out, value) in z.iter_mut().zip(g) {
            *out = value;
        }
        Ok(())
    }
}
