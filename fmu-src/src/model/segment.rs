//! What the equations see over one stretch of time: each tyre on one piece
//! of the road's profile throughout (model/road/mod.rs), and the inputs as
//! straight lines. The integrator steps a segment (Co-Simulation); a host's solver
//! evaluates one between two events (Model Exchange); outputs are computed
//! from one.

use super::dual::Real;
use super::half_car::{
    Drive, HalfCar, Mount, Response, RoadInput, State, Subsystem, ENERGY, N_DOF, N_STATES, THETA_S, Z_S, Z_U1, Z_U2,
};
use super::inputs::{Input, Inputs};
use super::integrator::Ode;
use super::outputs::Outputs;
use super::road::Pieces;
use std::cell::Cell;

/// How much of the outputs a read needs: nothing (an output that is a
/// state, read from the state itself: Simulation::state_output), the forces
/// (road, elements, accelerations: one evaluation of the equations), or
/// also the controller's rates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Depth {
    Nothing,
    Forces,
    Rates,
}

pub struct Segment<'a> {
    pub car: &'a HalfCar,
    pub t_start: f64,
    /// The piece of the road's profile each tyre is on.
    pub pieces: Pieces,
    /// The inputs, when the model uses any.
    pub inputs: Option<&'a Inputs>,
    pub external_road: bool,
    /// The time and drive of the last right-hand side: an integrator step ends with one
    /// at its new point, which the validity monitors then reuse (model/validity.rs).
    pub last_drive: Cell<Option<(f64, Drive)>>,
}

impl Segment<'_> {
    /// The drive at `t`: the one the last right-hand side used if it was at `t`.
    pub fn drive_at(&self, t: f64) -> Drive {
        match self.last_drive.get() {
            Some((at, drive)) if at == t => drive,
            _ => self.drive(t),
        }
    }

    pub fn drive(&self, t: f64) -> Drive {
        let mut drive = self.inputs.map_or_else(Drive::default, |i| i.drive(t));
        if !self.external_road {
            let [front, rear] = self.car.road.both(t - self.t_start, self.pieces);
            drive.road = RoadInput { front, rear };
        }
        drive
    }

    /// The drive at time `t` with the inputs' values given by `value` (dual
    /// numbers for derivatives with respect to the inputs).
    pub fn drive_with<T: Real>(&self, t: f64, value: impl Fn(Input) -> T) -> Drive<T> {
        let mut drive = self.inputs.map_or_else(Drive::default, |i| i.drive_with(t, value));
        if !self.external_road {
            let [front, rear] = self.car.road.both(t - self.t_start, self.pieces);
            drive.road = RoadInput {
                front: front.lift(),
                rear: rear.lift(),
            };
        }
        drive
    }

    /// Everything the FMU reports at time `t` and state `y`.
    pub fn outputs(&self, t: f64, y: &State) -> Outputs {
        self.outputs_driven(y, &self.drive(t))
    }

    /// Everything the FMU reports at state `y` under `drive`.
    pub fn outputs_driven<T: Real>(&self, y: &State<T>, drive: &Drive<T>) -> Outputs<T> {
        let r = self.car.respond(y, drive);
        let mut dy = [T::default(); N_STATES];
        self.car.rates(y, &r, &mut dy);
        let mut out = Outputs::default();
        self.assemble(y, drive, &r, &dy, &mut out);
        out
    }

    /// The outputs at time `t` and state `y` as deep as `depth` into `out`
    /// (the fields of a shallower depth are valid, the others not).
    pub fn outputs_to(&self, t: f64, y: &State, depth: Depth, out: &mut Outputs) {
        if depth == Depth::Nothing {
            return;
        }
        let drive = self.drive(t);
        let r = self.car.respond(y, &drive);
        let mut dy = [0.0; N_STATES];
        if depth == Depth::Rates {
            self.car.rates(y, &r, &mut dy);
        }
        self.assemble(y, &drive, &r, &dy, out);
    }

    /// Field by field into `out`: an Outputs returned by value was copied
    /// (twice) on the way into the instance's cache.
    fn assemble<T: Real>(&self, y: &State<T>, drive: &Drive<T>, r: &Response<T>, dy: &State<T>, out: &mut Outputs<T>) {
        let car = self.car;
        let [zb, vb, thb, wb] = car.battery_motion(y);
        let a = &r.acceleration;
        let x_b = car.vehicle.bolted_battery_x();
        let a_b = match car.mount {
            Mount::Mre => a[super::half_car::Z_B],
            Mount::Bolted => a[Z_S] - a[THETA_S] * x_b,
        };
        let alpha_b = match car.mount {
            Mount::Mre => a[super::half_car::THETA_B],
            Mount::Bolted => a[THETA_S],
        };
        let mre = car.mount == Mount::Mre;
        let n = N_DOF;
        out.chassis = match car.subsystem {
            Subsystem::Pack => {
                let [z, th, v, w] = drive.chassis;
                [z, v, T::default(), th, w, T::default()]
            }
            _ => [y[Z_S], y[Z_S + n], a[Z_S], y[THETA_S], y[THETA_S + n], a[THETA_S]],
        };
        out.battery = [zb, vb, a_b, thb, wb, alpha_b];
        out.wheel = [y[Z_U1], y[Z_U2], y[Z_U1 + n], y[Z_U2 + n], a[Z_U1], a[Z_U2]];
        out.road = [drive.road.front.z, drive.road.rear.z];
        out.road_rate = [drive.road.front.v, drive.road.rear.v];
        out.contact_indicator = r.elements.contact_indicator;
        out.mount_deflection = r.elements.mount_deflection;
        out.mount_deflection_rate = r.elements.mount_rate;
        out.mount_force = r.battery_force;
        out.mount_current = if mre { r.currents } else { [T::default(); 2] };
        out.mount_power = r.mount_power;
        out.mount_energy = y[ENERGY];
        out.control = [r.control.surface, r.control.force_demand];
        out.current_command = if mre { r.commands } else { [T::default(); 2] };
        out.pack = r.pack_load;
        for (k, &i) in super::half_car::CONTROLLER_STATES.iter().enumerate() {
            out.controller[k] = y[i];
            out.controller_rates[k] = dy[i];
        }
    }
}

impl Ode<N_STATES> for Segment<'_> {
    fn rhs(&self, t: f64, y: &State, dy: &mut State) {
        let drive = self.drive(t);
        self.last_drive.set(Some((t, drive)));
        self.car.derivative_driven(y, &drive, dy);
    }

    fn dimension(&self) -> usize {
        self.car.active_states()
    }
}
