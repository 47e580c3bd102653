//! What the equations see over one stretch of time: each tyre on one piece
//! of the road's profile throughout (model/road/mod.rs), and the inputs as
//! straight lines. The integrator steps a segment (Co-Simulation); a host's solver
//! evaluates one between two events (Model Exchange); outputs are computed
//! from one.

use super::car::{AnyDrive, Car};
use super::dual::Real;
use super::full_car::{self, Drive4, FullCar, Response4};
use super::half_car::{
    Drive, HalfCar, Mount, Response, RoadInput, State, Subsystem, ENERGY, N_DOF, N_STATES, THETA_S, Z_S, Z_U1, Z_U2,
};
use super::inputs::{Input, Inputs};
use super::integrator::Ode;
use super::outputs::Outputs;
use super::road::tracks::{Pieces4, Tracks};
use super::validity::Watched;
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
    pub car: &'a Car,
    pub t_start: f64,
    /// The piece of the road's profile each tyre is on (the half car's in the first two).
    pub pieces: Pieces4,
    /// The inputs, when the model uses any.
    pub inputs: Option<&'a Inputs>,
    pub external_road: bool,
    /// The time and drive of the last right-hand side: an integrator step ends with one
    /// at its new point, which the validity monitors then reuse (model/validity.rs).
    pub last_drive: Cell<Option<(f64, AnyDrive)>>,
}

impl Segment<'_> {
    /// The drive at `t`: the one the last right-hand side used if it was at `t`.
    pub fn drive_at(&self, t: f64) -> AnyDrive {
        match self.last_drive.get() {
            Some((at, drive)) if at == t => drive,
            _ => self.drive(t),
        }
    }

    pub fn drive(&self, t: f64) -> AnyDrive {
        self.drive_with(t, self.input_values())
    }

    /// The inputs' values as set (0 where the model uses none).
    fn input_values(&self) -> impl Fn(Input) -> f64 + '_ {
        |i| self.inputs.map_or(0.0, |inputs| inputs.value(i))
    }

    /// The drive at time `t` with the inputs' values given by `value` (dual
    /// numbers for derivatives with respect to the inputs).
    pub fn drive_with<T: Real>(&self, t: f64, value: impl Fn(Input) -> T) -> AnyDrive<T> {
        match self.car {
            Car::Half(car) => AnyDrive::Half(self.half_drive(car, t, value)),
            Car::Full { tracks, .. } => AnyDrive::Full(self.full_drive(tracks, t, value)),
        }
    }

    fn half_drive<T: Real>(&self, car: &HalfCar, t: f64, value: impl Fn(Input) -> T) -> Drive<T> {
        let mut drive = self.inputs.map_or_else(Drive::default, |i| i.drive_with(t, value));
        if !self.external_road {
            let [front, rear] = car.road.both(t - self.t_start, [self.pieces[0], self.pieces[1]]);
            drive.road = RoadInput {
                front: front.lift(),
                rear: rear.lift(),
            };
        }
        drive
    }

    fn full_drive<T: Real>(&self, tracks: &Tracks, t: f64, value: impl Fn(Input) -> T) -> Drive4<T> {
        let mut drive = self.inputs.map_or_else(Drive4::default, |i| i.drive4_with(t, value));
        if !self.external_road {
            drive.road = tracks.points(t - self.t_start, self.pieces).map(|p| p.lift());
        }
        drive
    }

    /// What the validity monitors watch at state `y` under `drive`.
    pub fn watched(&self, y: &State, drive: &AnyDrive) -> Watched {
        match (self.car, drive) {
            (Car::Half(car), AnyDrive::Half(d)) => Watched::from_half(&car.deflections(y, d)),
            (Car::Full { car, .. }, AnyDrive::Full(d)) => Watched::from_full(&car.deflections(y, d)),
            _ => Watched::default(),
        }
    }

    /// Each tyre's contact indicator [N] at time `t` and state `y`; the slots past the car's
    /// tyres are +∞ (never a change).
    pub fn contact_indicators(&self, t: f64, y: &State) -> [f64; 4] {
        match (self.car, self.drive(t)) {
            (Car::Half(car), AnyDrive::Half(d)) => {
                let [f, r] = car.contact_indicators(y, &d.road);
                [f, r, f64::INFINITY, f64::INFINITY]
            }
            (Car::Full { car, .. }, AnyDrive::Full(d)) => car.contact_indicators(y, &d.road),
            _ => [f64::INFINITY; 4],
        }
    }

    /// Everything the FMU reports at time `t` and state `y`.
    pub fn outputs(&self, t: f64, y: &State) -> Outputs {
        self.outputs_driven(y, &self.drive(t))
    }

    /// Everything the FMU reports at state `y` under `drive`.
    pub fn outputs_driven<T: Real>(&self, y: &State<T>, drive: &AnyDrive<T>) -> Outputs<T> {
        let mut out = Outputs::default();
        self.compute(y, drive, Depth::Rates, &mut out);
        out
    }

    /// The outputs at time `t` and state `y` as deep as `depth` into `out`
    /// (the fields of a shallower depth are valid, the others not).
    pub fn outputs_to(&self, t: f64, y: &State, depth: Depth, out: &mut Outputs) {
        if depth == Depth::Nothing {
            return;
        }
        self.compute(y, &self.drive(t), depth, out);
    }

    fn compute<T: Real>(&self, y: &State<T>, drive: &AnyDrive<T>, depth: Depth, out: &mut Outputs<T>) {
        let mut dy = [T::default(); N_STATES];
        match (self.car, drive) {
            (Car::Half(car), AnyDrive::Half(d)) => {
                let r = car.respond(y, d);
                if depth == Depth::Rates {
                    car.rates(y, &r, &mut dy);
                }
                assemble_half(car, y, d, &r, &dy, out);
            }
            (Car::Full { car, .. }, AnyDrive::Full(d)) => {
                let r = car.respond(y, d);
                if depth == Depth::Rates {
                    car.rates(y, &r, &mut dy);
                }
                assemble_full(car, y, d, &r, &dy, out);
            }
            _ => {}
        }
    }
}

/// The half car's outputs, field by field into `out`: an Outputs returned by value was copied
/// (twice) on the way into the instance's cache.
fn assemble_half<T: Real>(
    car: &HalfCar,
    y: &State<T>,
    drive: &Drive<T>,
    r: &Response<T>,
    dy: &State<T>,
    out: &mut Outputs<T>,
) {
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

/// The full car's outputs (docs/full-car.md, "Outputs"): the half car's names where they mean
/// the same quantity, the corners' arrays where they split.
fn assemble_full<T: Real>(
    car: &FullCar,
    y: &State<T>,
    drive: &Drive4<T>,
    r: &Response4<T>,
    dy: &State<T>,
    out: &mut Outputs<T>,
) {
    use full_car::{COIL, G_HAT, N_DOF, PHI_B, PHI_S, RHO_HAT, THETA_B, THETA_S, Z_B, Z_S, Z_U};
    let [zb, thb, phb, vb, wb, pb] = car.battery_pose(y);
    let a = &r.acceleration;
    let n = N_DOF;
    let on_pads = match car.subsystem {
        Subsystem::Full => car.mount == Mount::Mre,
        Subsystem::Pack => true,
        Subsystem::Body => false,
    };
    out.chassis = [y[Z_S], y[Z_S + n], a[Z_S], y[THETA_S], y[THETA_S + n], a[THETA_S]];
    out.chassis_roll = [y[PHI_S], y[PHI_S + n], a[PHI_S]];
    out.battery = [zb, vb, a[Z_B], thb, wb, a[THETA_B]];
    out.battery_roll = [phb, pb, a[PHI_B]];
    for j in 0..4 {
        out.wheel4[j] = y[Z_U[j]];
        out.wheel4[4 + j] = y[Z_U[j] + n];
        out.wheel4[8 + j] = a[Z_U[j]];
        out.road4[j] = drive.road[j].z;
        out.road_rate4[j] = drive.road[j].v;
    }
    out.contact_indicator4 = r.elements.contact_indicator;
    out.pad_deflection = r.elements.pad_deflection;
    out.pad_deflection_rate = r.elements.pad_rate;
    out.pad_force = r.battery_force;
    out.pad_current = if on_pads { r.currents } else { [T::default(); 4] };
    out.pad_command = if on_pads { r.commands } else { [T::default(); 4] };
    out.mount_power = r.pad_power;
    out.mount_energy = y[super::full_car::ENERGY];
    out.control = [r.control.surface, r.control.force_demand];
    let attachments = match car.subsystem {
        Subsystem::Pack => drive.attachments,
        _ => car.attachment_motion(y),
    };
    for (j, [z, v]) in attachments.into_iter().enumerate() {
        out.attachment[j] = z;
        out.attachment[4 + j] = v;
    }
    out.pad_load = r.pack_load;
    for (k, i) in [RHO_HAT, G_HAT, G_HAT + 1, G_HAT + 2, G_HAT + 3]
        .into_iter()
        .enumerate()
    {
        out.controller[k] = y[i];
        out.controller_rates[k] = dy[i];
    }
    for (k, &i) in COIL.iter().enumerate() {
        out.coil[k] = y[i];
        out.coil_rates[k] = dy[i];
    }
}

impl Ode<N_STATES> for Segment<'_> {
    #[inline]
    fn rhs(&self, t: f64, y: &State, dy: &mut State) {
        let value = self.input_values();
        // Each car on its own path: the half car's equations inline as they did before the full car.
        match self.car {
            Car::Half(car) => {
                let drive = self.half_drive(car, t, value);
                self.last_drive.set(Some((t, AnyDrive::Half(drive))));
                car.derivative_driven(y, &drive, dy);
            }
            Car::Full { car, tracks } => {
                let drive = self.full_drive(tracks, t, value);
                self.last_drive.set(Some((t, AnyDrive::Full(drive))));
                car.derivative_driven(y, &drive, dy);
            }
        }
    }

    fn dimension(&self) -> usize {
        self.car.active_states()
    }
}
