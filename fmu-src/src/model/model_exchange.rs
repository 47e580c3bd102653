//! The simulation as Model Exchange sees it: the host's solver sets time
//! and state, asks for the right-hand side, and handles the time events.
//!
//! Events: the one kink of the equations in time is the rear tyre's entry
//! onto the sine at start + L/v (its road velocity jumps). It is reported as
//! a time event; until the host has handled it, the rear road is flat up to
//! and including that instant, so a solver that stops there integrates a
//! smooth system on each side. The front tyre's entry is the start time
//! itself. There are no state events (numberOfEventIndicators = 0): the
//! rho_hat floor and the clamp of external commands are continuous.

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

    /// The state as the host's solver sets it (internal layout).
    pub fn state_mut(&mut self) -> &mut State {
        &mut self.y
    }

    /// The host set the whole state: the integrator's copy follows.
    pub fn states_set(&mut self) {
        self.y_solver = self.y;
    }

    /// The right-hand side at the present time and state.
    pub fn derivatives(&self, dy: &mut State) {
        use super::integrator::Ode;
        self.segment(self.t).rhs(self.t, &self.y, dy);
    }

    /// The next time event, while one is ahead: the rear tyre's entry.
    pub fn next_event_time(&self) -> Option<f64> {
        self.rear_entry_time().filter(|_| !self.rear_entered)
    }

    /// Event mode at the present time: handles the rear tyre's entry if it
    /// is due. Returns whether it was (the states stay continuous).
    pub fn update_discrete_states(&mut self) -> bool {
        match self.next_event_time() {
            Some(te) if self.t >= te - EVENT_TIME_TOLERANCE * te.abs().max(1.0) => {
                self.rear_entered = true;
                true
            }
            _ => false,
        }
    }
}
