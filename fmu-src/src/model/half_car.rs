//! The equations of motion (docs/model.md, docs/bolted.md): the 6-DOF MRBD model and the
//! 4-DOF bolted (WOMRBD) model, sharing one state layout.
//!
//! Sign convention: z up, pitch θ nose-down positive, x forward from each
//! body's CG, so a point at x on a body moves z − x·θ. A positive element
//! force pushes the upper body up and the lower body down.

use super::control::{self, ControlLaw, ControlMode, ControllerGains, CurrentRule};
use super::dual::Real;
use super::mre::MreCoefficients;
use super::road::{Road, RoadPoint};
use super::tyre::TyreContact;
use super::vehicle::VehicleParameters;

/// State vector: positions, velocities, the dissipated mount energy, and
/// the controller's states (ρ̂, ĝ, the two coil currents). The bolted model
/// leaves the battery slots (z_b, θ_b) at zero; the pack alone leaves the
/// wheel and chassis slots at zero (its chassis motion is an input). The vector has
/// the full car's length (model/full_car.rs), so that one simulation carries either
/// car; the half car uses its first `N_HALF_STATES` slots.
pub const N_STATES: usize = 30;
pub const N_HALF_STATES: usize = 20;
pub type State<T = f64> = [T; N_STATES];

/// Position indices; the velocity of position i is at `i + N_DOF`.
pub const Z_U1: usize = 0;
pub const Z_U2: usize = 1;
pub const Z_S: usize = 2;
pub const THETA_S: usize = 3;
pub const Z_B: usize = 4;
pub const THETA_B: usize = 5;
pub const N_DOF: usize = 6;
pub const ENERGY: usize = 12;
pub const RHO_HAT: usize = 13;
pub const G_HAT: usize = 14;
pub const COIL: [usize; 2] = [18, 19];
/// The controller's states in state order: ρ̂, ĝ₁…ĝ₄, the front and the rear coil.
pub const CONTROLLER_STATES: [usize; 7] = [RHO_HAT, G_HAT, G_HAT + 1, G_HAT + 2, G_HAT + 3, COIL[0], COIL[1]];
/// The states a passive run integrates (the controller's stay constant).
pub const N_PASSIVE_STATES: usize = 13;

/// Which part of the car is simulated (the half car's or the full car's, model/full_car.rs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Subsystem {
    /// Wheels, chassis and battery (MRBDHalfCar, MRBDFullCar).
    Full,
    /// Wheels and chassis, loaded by the pack (HalfCarBody: its force and moment; FullCarBody:
    /// the four pad forces).
    Body,
    /// The battery on its mounts, the chassis motion prescribed (MRBDPack: the chassis CG's;
    /// MRBDPack4: its four attachment points').
    Pack,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mount {
    /// Battery bolted to the chassis (WOMRBD, 4 DOF).
    Bolted,
    /// Battery on the MRE dampers (MRBD, 6 DOF).
    Mre,
}

/// Road input at both tyres.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RoadInput<T = f64> {
    pub front: RoadPoint<T>,
    pub rear: RoadPoint<T>,
}

/// Everything from outside that drives the equations at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Drive<T = f64> {
    pub road: RoadInput<T>,
    /// Chassis CG [z, θ, ż, θ̇] (the pack alone).
    pub chassis: [T; 4],
    /// Force [N] and nose-down moment [N·m] of the pack on the chassis (the body alone).
    pub load: [T; 2],
    /// Coil current commands [A], already clamped (control mode external).
    pub commands: [T; 2],
}

impl<T: Real> Drive<T> {
    pub fn road(road: RoadInput<T>) -> Self {
        Self {
            road,
            ..Default::default()
        }
    }
}

/// Every element's deflection, rate and force at one instant.
/// Index 0 is front, 1 is rear.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Elements<T = f64> {
    /// Road minus wheel [m] and its rate [m/s]; dynamic force on the wheel [N]
    /// (floored at minus the static load when the contact is unilateral).
    pub tyre_deflection: [T; 2],
    pub tyre_rate: [T; 2],
    pub tyre_force: [T; 2],
    /// Static load plus the linear (unfloored) dynamic force [N]: negative where a
    /// unilateral tyre is off the road; the event indicators of Model Exchange.
    pub contact_indicator: [T; 2],
    /// Wheel minus chassis attachment [m]; force on the chassis [N].
    pub suspension_deflection: [T; 2],
    pub suspension_rate: [T; 2],
    pub suspension_force: [T; 2],
    /// Chassis attachment minus battery attachment [m]; force on the battery
    /// [N]. Zero for the bolted model (its bolt reactions are in `Response`).
    pub mount_deflection: [T; 2],
    pub mount_rate: [T; 2],
    pub mount_force: [T; 2],
}

/// Accelerations of the six positions and the forces behind them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Response<T = f64> {
    pub acceleration: [T; N_DOF],
    pub elements: Elements<T>,
    /// Force on the battery at each attachment, upward: the MRE mount force,
    /// or the bolt reaction when bolted.
    pub battery_force: [T; 2],
    /// Power dissipated by the mounts [W].
    pub mount_power: T,
    /// Force [N] and nose-down moment [N·m] of the pack on the chassis.
    pub pack_load: [T; 2],
    /// Coil currents [A] and what they are commanded to.
    pub currents: [T; 2],
    pub commands: [T; 2],
    pub control: ControlLaw<T>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct HalfCar {
    pub vehicle: VehicleParameters,
    pub mount: Mount,
    /// Pads per mount.
    pub n_pad: f64,
    /// Coefficients of the front and rear mount at their present currents.
    pub mre: [MreCoefficients; 2],
    /// The coil current of both mounts when passive [A].
    pub current: f64,
    pub road: Road,
    pub subsystem: Subsystem,
    pub control: ControlMode,
    pub gains: ControllerGains,
    /// MRE coefficients as a function of current, when the currents are states.
    pub rule: CurrentRule,
    /// Whether the bolted battery keeps states of its own (Model Exchange,
    /// where every declared state must evolve): they integrate the chassis's
    /// motion at x_b. Co-Simulation derives the bolted battery's motion from
    /// the chassis instead and leaves these slots at rest.
    pub bolted_battery_states: bool,
    /// How the tyres touch the road, and their static loads [N] (front, rear).
    pub contact: TyreContact,
    pub static_load: [f64; 2],
}

impl HalfCar {
    /// The battery's vertical position, velocity, pitch and pitch rate.
    /// When bolted (in Co-Simulation), they follow the chassis at x_b.
    pub fn battery_motion<T: Real>(&self, y: &State<T>) -> [T; 4] {
        if self.battery_follows_chassis() {
            let x_b = self.vehicle.bolted_battery_x();
            let (zs, ths, vs, ws) = (y[Z_S], y[THETA_S], y[Z_S + N_DOF], y[THETA_S + N_DOF]);
            [zs - ths * x_b, vs - ws * x_b, ths, ws]
        } else {
            [y[Z_B], y[Z_B + N_DOF], y[THETA_B], y[THETA_B + N_DOF]]
        }
    }

    /// Whether the battery's motion is derived from the chassis (bolted, in
    /// Co-Simulation) rather than held in its own states.
    pub fn battery_follows_chassis(&self) -> bool {
        self.mount == Mount::Bolted && !self.bolted_battery_states
    }

    /// The initial state: at rest, with the controller's initial estimates
    /// and the coils at I_max (docs/controller.md).
    pub fn initial_state(&self) -> State {
        let mut y = [0.0; N_STATES];
        y[RHO_HAT] = 1.0 / (self.gains.initial_mass_ratio * self.vehicle.m_b);
        for i in COIL {
            y[i] = super::mre::I_MAX;
        }
        y
    }

    /// How many leading states the integrator must carry.
    pub fn active_states(&self) -> usize {
        if self.control.has_coil_states() {
            N_HALF_STATES
        } else {
            N_PASSIVE_STATES
        }
    }

    /// The coil currents and the mount coefficients they give.
    pub fn coils<T: Real>(&self, y: &State<T>) -> ([T; 2], [MreCoefficients<T>; 2]) {
        if self.control.has_coil_states() {
            let currents = COIL.map(|i| y[i]);
            (currents, currents.map(|c| self.rule.at(c)))
        } else {
            ([T::constant(self.current); 2], self.mre.map(|m| m.lift()))
        }
    }

    /// Chassis CG [z, θ, ż, θ̇]: from the state, or prescribed for the pack alone.
    fn chassis_motion<T: Real>(&self, y: &State<T>, drive: &Drive<T>) -> [T; 4] {
        match self.subsystem {
            Subsystem::Pack => drive.chassis,
            _ => [y[Z_S], y[THETA_S], y[Z_S + N_DOF], y[THETA_S + N_DOF]],
        }
    }

    pub fn elements(&self, y: &State, road: &RoadInput) -> Elements {
        self.elements_with(y, &Drive::road(*road), &self.coils(y).1)
    }

    /// The elements' deflections and rates at state `y` under the whole drive (the pack's
    /// chassis motion included), without their forces: what the validity monitors watch,
    /// after every step.
    pub fn deflections(&self, y: &State, drive: &Drive) -> Elements {
        self.kinematics(y, drive)
    }

    /// Every element's deflection and rate (the geometry of docs/model.md), forces left at zero.
    fn kinematics<T: Real>(&self, y: &State<T>, drive: &Drive<T>) -> Elements<T> {
        let p = &self.vehicle;
        let v = |i: usize| y[i + N_DOF];
        let mut e = Elements::default();
        let roads = [drive.road.front, drive.road.rear];
        let wheels = [Z_U1, Z_U2];
        // Chassis attachments of the suspensions: front at +l_f, rear at −l_r.
        let x_susp = [p.l_f, -p.l_r];
        for i in 0..2 {
            e.tyre_deflection[i] = roads[i].z - y[wheels[i]];
            e.tyre_rate[i] = roads[i].v - v(wheels[i]);
            e.suspension_deflection[i] = y[wheels[i]] - (y[Z_S] - y[THETA_S] * x_susp[i]);
            e.suspension_rate[i] = v(wheels[i]) - (v(Z_S) - v(THETA_S) * x_susp[i]);
        }
        if self.mount == Mount::Mre && self.subsystem != Subsystem::Body {
            // Mounts on the chassis at −r_f and −r_r; on the battery at +r_1 and −r_2.
            let [zs, ths, vs, ws] = self.chassis_motion(y, drive);
            let x_chassis = [-p.r_f, -p.r_r];
            let x_battery = [p.r_1, -p.r_2];
            for i in 0..2 {
                e.mount_deflection[i] = (zs - ths * x_chassis[i]) - (y[Z_B] - y[THETA_B] * x_battery[i]);
                e.mount_rate[i] = (vs - ws * x_chassis[i]) - (v(Z_B) - v(THETA_B) * x_battery[i]);
            }
        }
        e
    }

    fn elements_with<T: Real>(&self, y: &State<T>, drive: &Drive<T>, mre: &[MreCoefficients<T>; 2]) -> Elements<T> {
        let p = &self.vehicle;
        let mut e = self.kinematics(y, drive);
        let (k_t, c_t) = ([p.k_t1, p.k_t2], [p.c_t1, p.c_t2]);
        let (k_s, c_s) = ([p.k_s1, p.k_s2], [p.c_s1, p.c_s2]);
        for i in 0..2 {
            let linear = e.tyre_deflection[i] * k_t[i] + e.tyre_rate[i] * c_t[i];
            e.contact_indicator[i] = linear + self.static_load[i];
            e.tyre_force[i] = self.contact.dynamic_force(linear, self.static_load[i]);
            e.suspension_force[i] = e.suspension_deflection[i] * k_s[i] + e.suspension_rate[i] * c_s[i];
        }
        if self.mount == Mount::Mre && self.subsystem != Subsystem::Body {
            for (i, m) in mre.iter().enumerate() {
                e.mount_force[i] = m.force(e.mount_deflection[i], e.mount_rate[i]) * self.n_pad;
            }
        }
        e
    }

    /// Each tyre's contact indicator [N]: static load plus the linear (unfloored) dynamic
    /// force, as in the elements; it crosses zero where a unilateral tyre leaves the road or
    /// touches it again.
    pub fn contact_indicators(&self, y: &State, road: &RoadInput) -> [f64; 2] {
        let p = &self.vehicle;
        let (k_t, c_t) = ([p.k_t1, p.k_t2], [p.c_t1, p.c_t2]);
        let roads = [road.front, road.rear];
        let wheels = [Z_U1, Z_U2];
        std::array::from_fn(|i| {
            let linear = (roads[i].z - y[wheels[i]]) * k_t[i] + (roads[i].v - y[wheels[i] + N_DOF]) * c_t[i];
            linear + self.static_load[i]
        })
    }

    /// Accelerations from the equations of motion, driven by the road only.
    pub fn response(&self, y: &State, road: &RoadInput) -> Response {
        self.respond(y, &Drive::road(*road))
    }

    /// Accelerations from the equations of motion, and what the controller does.
    pub fn respond<T: Real>(&self, y: &State<T>, drive: &Drive<T>) -> Response<T> {
        let p = &self.vehicle;
        let (currents, mre) = self.coils(y);
        let e = self.elements_with(y, drive, &mre);
        let [fs1, fs2] = e.suspension_force;
        let [f1, f2] = e.mount_force;
        let mut a = [T::default(); N_DOF];
        a[Z_U1] = (e.tyre_force[0] - fs1) / p.m_u1;
        a[Z_U2] = (e.tyre_force[1] - fs2) / p.m_u2;
        let pack_load = match self.subsystem {
            Subsystem::Body => drive.load,
            _ => [-f1 - f2, -(f1 * p.r_f) - f2 * p.r_r],
        };
        let chassis_force = fs1 + fs2 + pack_load[0];
        let chassis_moment = -(fs1 * p.l_f) + fs2 * p.l_r + pack_load[1];
        let battery_force;
        let mut mount_power = T::default();
        match self.mount {
            _ if self.subsystem == Subsystem::Body => {
                a[Z_S] = chassis_force / p.m_s;
                a[THETA_S] = chassis_moment / p.i_s;
                battery_force = [T::default(); 2];
            }
            Mount::Mre => {
                a[Z_S] = chassis_force / p.m_s;
                a[THETA_S] = chassis_moment / p.i_s;
                a[Z_B] = (f1 + f2) / p.m_b;
                a[THETA_B] = (-(f1 * p.r_1) + f2 * p.r_2) / p.i_b;
                battery_force = [f1, f2];
                for (m, rate) in mre.iter().zip(e.mount_rate) {
                    mount_power = mount_power + m.c0 * self.n_pad * rate * rate;
                }
            }
            Mount::Bolted => {
                // Chassis and battery as one rigid body: solve the coupled 2×2 mass matrix.
                let x_b = p.bolted_battery_x();
                let m_zz = p.m_s + p.m_b;
                let m_zt = -p.m_b * x_b;
                let m_tt = p.i_s + p.i_b + p.m_b * x_b * x_b;
                let det = m_zz * m_tt - m_zt * m_zt;
                a[Z_S] = (chassis_force * m_tt - chassis_moment * m_zt) / det;
                a[THETA_S] = (chassis_moment * m_zz - chassis_force * m_zt) / det;
                // The bolt reactions are what the battery needs to follow the chassis.
                let a_b = a[Z_S] - a[THETA_S] * x_b;
                let alpha_b = a[THETA_S];
                a[Z_B] = a_b;
                a[THETA_B] = alpha_b;
                let (fz, m) = (a_b * p.m_b, alpha_b * p.i_b);
                // F1 + F2 = fz, −r1·F1 + r2·F2 = m
                let span = p.r_1 + p.r_2;
                battery_force = [(fz * p.r_2 - m) / span, (fz * p.r_1 + m) / span];
            }
        }
        if self.subsystem == Subsystem::Pack {
            // The chassis and wheels are not this model's: their slots stay at rest.
            for i in [Z_U1, Z_U2, Z_S, THETA_S] {
                a[i] = T::default();
            }
        }
        let (control, commands) = self.commands(y, drive, &battery_force);
        Response {
            acceleration: a,
            elements: e,
            battery_force,
            mount_power,
            pack_load,
            currents,
            commands,
            control,
        }
    }

    /// The controller's law and the current commands of both coils.
    fn commands<T: Real>(&self, y: &State<T>, drive: &Drive<T>, battery_force: &[T; 2]) -> (ControlLaw<T>, [T; 2]) {
        let battery = self.battery_motion(y);
        if self.control == ControlMode::Passive {
            // Only the surface, for the outputs; the RHS needs nothing here.
            let surface = battery[1] + battery[0] * self.gains.lambda;
            return (
                ControlLaw {
                    surface,
                    ..Default::default()
                },
                [T::constant(self.current); 2],
            );
        }
        let g_hat = [y[G_HAT], y[G_HAT + 1], y[G_HAT + 2], y[G_HAT + 3]];
        let mut law = control::control_law(&self.gains, battery, y[RHO_HAT], &g_hat, self.vehicle.m_b);
        if self.control == ControlMode::External {
            // The demand is reported only where it is used.
            law.force_demand = T::default();
            return (law, drive.commands);
        }
        let commands = battery_force.map(|f| control::on_off_command(&self.gains, law.force_demand, f));
        (law, commands)
    }

    /// The time derivative of the state.
    pub fn derivative(&self, y: &State, road: &RoadInput, dy: &mut State) {
        self.derivative_driven(y, &Drive::road(*road), dy);
    }

    pub fn derivative_driven<T: Real>(&self, y: &State<T>, drive: &Drive<T>, dy: &mut State<T>) {
        let r = self.respond(y, drive);
        self.rates(y, &r, dy);
    }

    /// The time derivative of the state from the response at that state.
    pub fn rates<T: Real>(&self, y: &State<T>, r: &Response<T>, dy: &mut State<T>) {
        dy[..N_DOF].copy_from_slice(&y[N_DOF..2 * N_DOF]);
        dy[N_DOF..2 * N_DOF].copy_from_slice(&r.acceleration);
        let at_rest: &[usize] = match self.subsystem {
            // The battery slots stay at rest; its motion is derived from the chassis.
            Subsystem::Full if self.battery_follows_chassis() => &[Z_B, THETA_B],
            Subsystem::Body => &[Z_B, THETA_B],
            Subsystem::Pack => &[Z_U1, Z_U2, Z_S, THETA_S],
            Subsystem::Full => &[],
        };
        for &i in at_rest {
            dy[i] = T::default();
            dy[i + N_DOF] = T::default();
        }
        dy[ENERGY] = r.mount_power;
        // The slots past the half car's are not its own: left as they are.
        dy[RHO_HAT..N_HALF_STATES].fill(T::default());
        if self.control == ControlMode::SemiActive {
            let (rho_dot, g_dot) = control::adaptation(&self.gains, &r.control, y[RHO_HAT], self.vehicle.m_b);
            dy[RHO_HAT] = rho_dot;
            dy[G_HAT..G_HAT + 4].copy_from_slice(&g_dot);
        }
        if self.control.has_coil_states() {
            for (k, &i) in COIL.iter().enumerate() {
                dy[i] = (r.commands[k] - y[i]) / self.gains.coil_time_constant;
            }
        }
    }
}
