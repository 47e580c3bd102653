//! The simulation as Model Exchange sees it: the host's solver sets time
//! and state, asks for the right-hand side, and handles the time events.
//!
//! Events: the kinks of the equations in time are the tyres' arrivals at
//! the road's breakpoints (model/road/mod.rs): the rear tyre's entry onto
//! the sine or the random road at start + L/v (its road velocity jumps), or
//! each tyre at each end of a bump. Each is reported as a time event; until
//! the host has handled it, the tyre stays on the piece before it up to and
//! including that instant, so a solver that stops there integrates a smooth
//! system on each side. The front tyre's entry is the start time itself.
//!
//! State events: each tyre's contact indicator (static load plus the linear dynamic force,
//! Simulation::contact_indicators) is an event indicator. With `tyre.contact` = unilateral
//! the tyre force has a kink where it crosses zero, and the host's solver stops there; the
//! force itself is continuous, so event mode changes nothing. With linear the crossing is
//! only a lift-off the model ignores. The rho_hat floor and the clamp of external commands
//! are continuous.

use super::half_car::State;
use super::simulation::Simulation;

/// A time event at `t_event` counts as reached at `t` within this fraction of
/// max(1, |t_event|): hosts arrive there through their own floating point.
const EVENT_TIME_TOLERANCE: f64 = 1e-9;

impl Simulation {
    /// The host's time. Inputs hold the values set last: a host's solver
    /// evaluates its own inputs at the times it chooses.
    pub fn set_time(&mut self, t: f64) {
        self.t = t;
        // The Co-Simulation integrator's own time stays with the host's, so an
        // FMU state taken now reads back consistently.
        self.t_solver = t;
        self.inputs.reanchor(t);
    }

    /// The state as the host's solver sets it (internal layout). The
    /// integrator's copy is not kept in step (Model Exchange has no use for
    /// it); an FMU state records the host's state in its place.
    pub fn state_mut(&mut self) -> &mut State {
        &mut self.y
    }

    /// The right-hand side at the present time and state.
    pub fn derivatives(&self, dy: &mut State) {
        use super::integrator::Ode;
        self.segment(self.t).rhs(self.t, &self.y, dy);
    }

    /// The next time event, while one is ahead: a tyre's arrival at a kink.
    pub fn next_event_time(&self) -> Option<f64> {
        (self.events_handled < self.n_events).then(|| self.event_time(self.events_handled))
    }

    /// Event mode at the present time: handles the road events that are due
    /// (several when they coincide). Returns how many (the states stay
    /// continuous), from the first one handled.
    pub fn update_discrete_states(&mut self) -> std::ops::Range<usize> {
        let first = self.events_handled;
        while let Some(te) = self.next_event_time() {
            if self.t < te - EVENT_TIME_TOLERANCE * te.abs().max(1.0) {
                break;
            }
            self.events_handled += 1;
        }
        first..self.events_handled
    }

    /// Road event `i` (absolute time).
    pub fn road_event(&self, i: usize) -> Option<super::road::tracks::RoadEvent4> {
        self.road_events().nth(i)
    }
}
