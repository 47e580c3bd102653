//! The full car's equations of motion (docs/full-car.md): four wheels, a chassis that heaves,
//! pitches and rolls, and the battery on four MRE pads (10 DOF) or bolted (7 DOF), in one state
//! layout; and the two co-simulation parts, the pack driven by its four attachment points and
//! the body loaded by the four pad forces.
//!
//! Sign convention (ISO 8855): x forward, y to the left, z up, from each body's CG; pitch θ
//! nose-down positive, roll φ left side up positive, so a point at (x, y) on a body moves
//! z − x·θ + y·φ. A positive element force pushes the upper body up and the lower body down.
//! Corners and pads are in the order front-left, front-right, rear-left, rear-right.

mod parameters;

pub use parameters::{CornerParameters, FullCarParameters, DEFAULT_I_BX, DEFAULT_I_SX, DEFAULT_TRACK, DEFAULT_Y_P};

use super::control::{self, ControlLaw, ControlMode, ControllerGains, CurrentRule};
use super::dual::Real;
use super::half_car::{HalfCar, Mount, Subsystem};
use super::mre::MreCoefficients;
use super::road::RoadPoint;
use super::tyre::TyreContact;

/// The corners' names in corner order, as the variables spell them.
pub const CORNERS: [&str; 4] = ["frontLeft", "frontRight", "rearLeft", "rearRight"];

/// State vector: positions, velocities, the energy dissipated in the pads, and the
/// controller's states (ρ̂, ĝ, the four coil currents). The bolted car leaves the battery
/// slots at zero; the pack alone leaves the wheel and chassis slots at zero (the motion of its
/// attachment points is an input); the body alone leaves the battery slots at zero.
pub const N_STATES: usize = super::half_car::N_STATES;
pub type State4<T = f64> = [T; N_STATES];
const _: () = assert!(N_STATES == 30, "the full car's layout fills the shared state vector");

/// Position indices; the velocity of position i is at `i + N_DOF`.
pub const Z_U: [usize; 4] = [0, 1, 2, 3];
pub const Z_S: usize = 4;
pub const THETA_S: usize = 5;
pub const PHI_S: usize = 6;
pub const Z_B: usize = 7;
pub const THETA_B: usize = 8;
pub const PHI_B: usize = 9;
pub const N_DOF: usize = 10;
pub const ENERGY: usize = 20;
pub const RHO_HAT: usize = 21;
pub const G_HAT: usize = 22;
pub const COIL: [usize; 4] = [26, 27, 28, 29];
/// The controller's states in state order: ρ̂, ĝ₁…ĝ₄, the four coils in corner order.
pub const CONTROLLER_STATES: [usize; 9] = [
    RHO_HAT,
    G_HAT,
    G_HAT + 1,
    G_HAT + 2,
    G_HAT + 3,
    COIL[0],
    COIL[1],
    COIL[2],
    COIL[3],
];
/// The states a passive run integrates (the controller's stay constant).
pub const N_PASSIVE_STATES: usize = 21;

/// Everything from outside that drives the equations at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Drive4<T = f64> {
    /// The road under each tyre.
    pub road: [RoadPoint<T>; 4],
    /// Vertical position [m] and velocity [m/s] of each pad's chassis attachment point, world
    /// frame, from static equilibrium (the pack alone).
    pub attachments: [[T; 2]; 4],
    /// Force [N] of each pad on the chassis at its attachment point, upward (the body alone).
    pub load: [T; 4],
    /// Coil current commands [A], already clamped (control mode external).
    pub commands: [T; 4],
}

impl<T: Real> Drive4<T> {
    pub fn road(road: [RoadPoint<T>; 4]) -> Self {
        Self {
            road,
            ..Default::default()
        }
    }
}

/// Every element's deflection, rate and force at one instant, in corner order.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Elements4<T = f64> {
    /// Road minus wheel [m] and its rate [m/s]; dynamic force on the wheel [N] (floored at
    /// minus the static load when the contact is unilateral).
    pub tyre_deflection: [T; 4],
    pub tyre_rate: [T; 4],
    pub tyre_force: [T; 4],
    /// Static load plus the linear (unfloored) dynamic force [N]: the event indicators.
    pub contact_indicator: [T; 4],
    /// Wheel minus chassis attachment [m]; force on the chassis [N].
    pub suspension_deflection: [T; 4],
    pub suspension_rate: [T; 4],
    pub suspension_force: [T; 4],
    /// Chassis attachment minus battery attachment [m]; force on the battery [N]. Zero when
    /// bolted (its bolt reactions are in `Response4`) and for the body alone.
    pub pad_deflection: [T; 4],
    pub pad_rate: [T; 4],
    pub pad_force: [T; 4],
}

/// Accelerations of the ten positions and the forces behind them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Response4<T = f64> {
    pub acceleration: [T; N_DOF],
    pub elements: Elements4<T>,
    /// Force on the battery at each pad, upward: the pad force, or the bolt reaction when bolted.
    pub battery_force: [T; 4],
    /// Power dissipated by the pads [W].
    pub pad_power: T,
    /// Force [N] of each pad on the chassis at its attachment point, upward: −F_p, or the body's
    /// input.
    pub pack_load: [T; 4],
    /// Coil currents [A] and what they are commanded to.
    pub currents: [T; 4],
    pub commands: [T; 4],
    pub control: ControlLaw<T>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct FullCar {
    pub vehicle: FullCarParameters,
    /// Bolted or on the pads; the pack alone is always on its pads, the body alone has none.
    pub mount: Mount,
    /// Pads in parallel at each corner.
    pub n_pad: f64,
    /// Coefficients of each corner's pads at their present currents (passive).
    pub mre: [MreCoefficients; 4],
    /// The coil current of every pad when passive [A].
    pub current: f64,
    pub subsystem: Subsystem,
    pub control: ControlMode,
    pub gains: ControllerGains,
    /// MRE coefficients as a function of current, when the currents are states.
    pub rule: CurrentRule,
    /// Whether the bolted battery keeps states of its own (Model Exchange): they integrate the
    /// chassis's motion at x_b. Otherwise its motion is derived from the chassis and these slots
    /// stay at rest.
    pub bolted_battery_states: bool,
    /// How the tyres touch the road, and their static loads [N] in corner order.
    pub contact: TyreContact,
    pub static_load: [f64; 4],
    /// (ξ_p, η_p) of each pad on the battery, from its CG [m]: the geometry's
    /// (`FullCarParameters::battery_pad_points`) unless the pack alone is given its own. The
    /// bolted pack's bolts are at the geometry's points.
    pub battery_pads: [[f64; 2]; 4],
}

impl FullCar {
    /// The full car of the page's mapping from a half car ("The half car as a special case"):
    /// per-corner halves of the axle values, one pad per corner for two per mount, the same
    /// bodies, controller and coefficients; the front coefficients on both front pads. The
    /// static loads are the full car's own.
    pub fn from_half_car(half: &HalfCar) -> Self {
        let vehicle = FullCarParameters::from_half_car(&half.vehicle);
        let [front, rear] = half.mre;
        Self {
            vehicle,
            mount: half.mount,
            n_pad: half.n_pad / 2.0,
            mre: [front, front, rear, rear],
            current: half.current,
            subsystem: half.subsystem,
            control: half.control,
            gains: half.gains,
            rule: half.rule,
            bolted_battery_states: half.bolted_battery_states,
            contact: half.contact,
            static_load: vehicle.static_tyre_loads(half.mount == Mount::Bolted),
            battery_pads: vehicle.battery_pad_points(),
        }
    }

    /// Whether the battery is bolted to the chassis (the whole car only).
    fn bolted(&self) -> bool {
        self.subsystem == Subsystem::Full && self.mount == Mount::Bolted
    }

    /// Whether the pads carry the battery (the whole car on its pads, or the pack alone).
    fn on_pads(&self) -> bool {
        match self.subsystem {
            Subsystem::Full => self.mount == Mount::Mre,
            Subsystem::Pack => true,
            Subsystem::Body => false,
        }
    }

    /// Whether the battery's motion is derived from the chassis (bolted, in Co-Simulation)
    /// rather than held in its own states.
    pub fn battery_follows_chassis(&self) -> bool {
        self.bolted() && !self.bolted_battery_states
    }

    /// The battery's [z, θ, φ, ż, θ̇, φ̇]: its states, or the chassis's motion at (x_b, 0).
    pub fn battery_pose<T: Real>(&self, y: &State4<T>) -> [T; 6] {
        if self.battery_follows_chassis() {
            let x_b = self.vehicle.bolted_battery_x();
            let v = |i: usize| y[i + N_DOF];
            [
                y[Z_S] - y[THETA_S] * x_b,
                y[THETA_S],
                y[PHI_S],
                v(Z_S) - v(THETA_S) * x_b,
                v(THETA_S),
                v(PHI_S),
            ]
        } else {
            [Z_B, THETA_B, PHI_B, Z_B + N_DOF, THETA_B + N_DOF, PHI_B + N_DOF].map(|i| y[i])
        }
    }

    /// The battery's vertical position, velocity, pitch and pitch rate: what the controller sees.
    pub fn battery_motion<T: Real>(&self, y: &State4<T>) -> [T; 4] {
        let [z, theta, _, v, w, _] = self.battery_pose(y);
        [z, v, theta, w]
    }

    /// The initial state: at rest, with the controller's initial estimates and the coils at
    /// I_max (docs/controller.md).
    pub fn initial_state(&self) -> State4 {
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
            N_STATES
        } else {
            N_PASSIVE_STATES
        }
    }

    /// The coil currents and the pad coefficients they give.
    pub fn coils<T: Real>(&self, y: &State4<T>) -> ([T; 4], [MreCoefficients<T>; 4]) {
        if self.control.has_coil_states() {
            let currents = COIL.map(|i| y[i]);
            (currents, currents.map(|c| self.rule.at(c)))
        } else {
            ([T::constant(self.current); 4], self.mre.map(|m| m.lift()))
        }
    }

    /// Vertical position and velocity of each pad's chassis point, z_s − X_p·θ_s + Y_p·φ_s and
    /// its rate, from the chassis states: what the body alone gives the pack.
    pub fn attachment_motion<T: Real>(&self, y: &State4<T>) -> [[T; 2]; 4] {
        let v = |i: usize| y[i + N_DOF];
        self.vehicle.chassis_pad_points().map(|[x, yp]| {
            [
                y[Z_S] - y[THETA_S] * x + y[PHI_S] * yp,
                v(Z_S) - v(THETA_S) * x + v(PHI_S) * yp,
            ]
        })
    }

    /// The elements' deflections and rates at state `y` under the whole drive, without their
    /// forces: what the validity monitors watch.
    pub fn deflections(&self, y: &State4, drive: &Drive4) -> Elements4 {
        self.kinematics(y, drive)
    }

    /// Deflections and rates of every element; the forces are left at zero.
    fn kinematics<T: Real>(&self, y: &State4<T>, drive: &Drive4<T>) -> Elements4<T> {
        let v = |i: usize| y[i + N_DOF];
        let mut e = Elements4::default();
        for (j, [x, yj]) in self.vehicle.wheel_points().into_iter().enumerate() {
            let (wheel, road) = (Z_U[j], drive.road[j]);
            e.tyre_deflection[j] = road.z - y[wheel];
            e.tyre_rate[j] = road.v - v(wheel);
            e.suspension_deflection[j] = y[wheel] - (y[Z_S] - y[THETA_S] * x + y[PHI_S] * yj);
            e.suspension_rate[j] = v(wheel) - (v(Z_S) - v(THETA_S) * x + v(PHI_S) * yj);
        }
        if self.on_pads() {
            let chassis = match self.subsystem {
                Subsystem::Pack => drive.attachments,
                _ => self.attachment_motion(y),
            };
            let [zb, thb, phb, vb, wb, pb] = self.battery_pose(y);
            for (p, [xi, eta]) in self.battery_pads.into_iter().enumerate() {
                e.pad_deflection[p] = chassis[p][0] - (zb - thb * xi + phb * eta);
                e.pad_rate[p] = chassis[p][1] - (vb - wb * xi + pb * eta);
            }
        }
        e
    }

    fn elements_with<T: Real>(&self, y: &State4<T>, drive: &Drive4<T>, mre: &[MreCoefficients<T>; 4]) -> Elements4<T> {
        let mut e = self.kinematics(y, drive);
        for (j, c) in self.vehicle.corners().into_iter().enumerate() {
            let linear = e.tyre_deflection[j] * c.k_t + e.tyre_rate[j] * c.c_t;
            e.contact_indicator[j] = linear + self.static_load[j];
            e.tyre_force[j] = self.contact.dynamic_force(linear, self.static_load[j]);
            e.suspension_force[j] = e.suspension_deflection[j] * c.k_s + e.suspension_rate[j] * c.c_s;
        }
        if self.on_pads() {
            for (p, m) in mre.iter().enumerate() {
                e.pad_force[p] = m.force(e.pad_deflection[p], e.pad_rate[p]) * self.n_pad;
            }
        }
        e
    }

    /// Each tyre's contact indicator [N]: static load plus the linear (unfloored) dynamic force.
    pub fn contact_indicators(&self, y: &State4, road: &[RoadPoint; 4]) -> [f64; 4] {
        let corners = self.vehicle.corners();
        std::array::from_fn(|j| {
            let (wheel, c) = (Z_U[j], corners[j]);
            let linear = (road[j].z - y[wheel]) * c.k_t + (road[j].v - y[wheel + N_DOF]) * c.c_t;
            linear + self.static_load[j]
        })
    }

    /// Accelerations from the equations of motion, driven by the road only.
    pub fn response(&self, y: &State4, road: &[RoadPoint; 4]) -> Response4 {
        self.respond(y, &Drive4::road(*road))
    }

    /// Accelerations from the equations of motion, and what the controller does.
    pub fn respond<T: Real>(&self, y: &State4<T>, drive: &Drive4<T>) -> Response4<T> {
        let p = &self.vehicle;
        let (currents, mre) = self.coils(y);
        let e = self.elements_with(y, drive, &mre);
        let corners = p.corners();
        let mut a = [T::default(); N_DOF];
        for j in 0..4 {
            a[Z_U[j]] = (e.tyre_force[j] - e.suspension_force[j]) / corners[j].m_u;
        }
        let pack_load = match self.subsystem {
            Subsystem::Body => drive.load,
            _ => e.pad_force.map(|f| -f),
        };
        // Heave force, nose-down and roll moments on the chassis: the suspensions at (x_j, y_j)
        // and the pads at (X_p, Y_p), front pair plus rear pair.
        let [chassis_force, chassis_pitch, chassis_roll] = pair_sums(&e.suspension_force, &p.wheel_points());
        let [pad_force, pad_pitch, pad_roll] = pair_sums(&pack_load, &p.chassis_pad_points());
        let (force, pitch, roll) = (
            chassis_force + pad_force,
            chassis_pitch + pad_pitch,
            chassis_roll + pad_roll,
        );
        let mut battery_force = [T::default(); 4];
        let mut pad_power = T::default();
        if self.bolted() {
            // Chassis and battery as one rigid body: the 2×2 heave-pitch block of M_sb, and roll.
            let x_b = p.bolted_battery_x();
            let m_zz = p.m_s + p.m_b;
            let m_zt = -p.m_b * x_b;
            let m_tt = p.i_s + p.i_b + p.m_b * x_b * x_b;
            let det = m_zz * m_tt - m_zt * m_zt;
            a[Z_S] = (force * m_tt - pitch * m_zt) / det;
            a[THETA_S] = (pitch * m_zz - force * m_zt) / det;
            a[PHI_S] = roll / (p.i_sx + p.i_bx);
            a[Z_B] = a[Z_S] - a[THETA_S] * x_b;
            a[THETA_B] = a[THETA_S];
            a[PHI_B] = a[PHI_S];
            battery_force = bolt_reactions(p, a[Z_B] * p.m_b, a[THETA_B] * p.i_b, a[PHI_B] * p.i_bx);
        } else {
            a[Z_S] = force / p.m_s;
            a[THETA_S] = pitch / p.i_s;
            a[PHI_S] = roll / p.i_sx;
            if self.on_pads() {
                let f = e.pad_force;
                let [heave, nose_down, left_up] = pair_sums(&f, &self.battery_pads);
                a[Z_B] = heave / p.m_b;
                a[THETA_B] = nose_down / p.i_b;
                a[PHI_B] = left_up / p.i_bx;
                battery_force = f;
                for (m, rate) in mre.iter().zip(e.pad_rate) {
                    pad_power = pad_power + m.c0 * self.n_pad * rate * rate;
                }
            }
        }
        if self.subsystem == Subsystem::Pack {
            // The chassis and wheels are not this model's: their slots stay at rest.
            for i in [Z_U[0], Z_U[1], Z_U[2], Z_U[3], Z_S, THETA_S, PHI_S] {
                a[i] = T::default();
            }
        }
        let (control, commands) = self.commands(y, drive, &battery_force);
        Response4 {
            acceleration: a,
            elements: e,
            battery_force,
            pad_power,
            pack_load,
            currents,
            commands,
            control,
        }
    }

    /// The controller's law and the current commands of the four coils.
    fn commands<T: Real>(&self, y: &State4<T>, drive: &Drive4<T>, battery_force: &[T; 4]) -> (ControlLaw<T>, [T; 4]) {
        let battery = self.battery_motion(y);
        if self.control == ControlMode::Passive {
            // Only the surface, for the outputs; the RHS needs nothing here.
            let surface = battery[1] + battery[0] * self.gains.lambda;
            return (
                ControlLaw {
                    surface,
                    ..Default::default()
                },
                [T::constant(self.current); 4],
            );
        }
        let g_hat = [y[G_HAT], y[G_HAT + 1], y[G_HAT + 2], y[G_HAT + 3]];
        let mut law = control::control_law(&self.gains, battery, y[RHO_HAT], &g_hat, self.vehicle.m_b);
        if self.control == ControlMode::External {
            // The demand is reported only where it is used.
            law.force_demand = T::default();
            return (law, drive.commands);
        }
        // Each pad as the half car's mount made of two such pads, F_m = 2·F_p:
        // H((F_c/2 − 2F_p)·2F_p) = H((F_c − 4F_p)·F_p), the page's per-pad law.
        let commands = battery_force.map(|f| control::on_off_command(&self.gains, law.force_demand, f * 2.0));
        (law, commands)
    }

    /// The time derivative of the state, driven by the road only.
    pub fn derivative(&self, y: &State4, road: &[RoadPoint; 4], dy: &mut State4) {
        self.derivative_driven(y, &Drive4::road(*road), dy);
    }

    pub fn derivative_driven<T: Real>(&self, y: &State4<T>, drive: &Drive4<T>, dy: &mut State4<T>) {
        let r = self.respond(y, drive);
        self.rates(y, &r, dy);
    }

    /// The time derivative of the state from the response at that state.
    pub fn rates<T: Real>(&self, y: &State4<T>, r: &Response4<T>, dy: &mut State4<T>) {
        dy[..N_DOF].copy_from_slice(&y[N_DOF..2 * N_DOF]);
        dy[N_DOF..2 * N_DOF].copy_from_slice(&r.acceleration);
        const BATTERY: &[usize] = &[Z_B, THETA_B, PHI_B];
        let at_rest: &[usize] = match self.subsystem {
            // The battery slots stay at rest; its motion is derived from the chassis.
            Subsystem::Full if self.battery_follows_chassis() => BATTERY,
            Subsystem::Body => BATTERY,
            Subsystem::Pack => &[Z_U[0], Z_U[1], Z_U[2], Z_U[3], Z_S, THETA_S, PHI_S],
            Subsystem::Full => &[],
        };
        for &i in at_rest {
            dy[i] = T::default();
            dy[i + N_DOF] = T::default();
        }
        dy[ENERGY] = r.pad_power;
        dy[RHO_HAT..].fill(T::default());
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

/// The heave force Σ F, nose-down moment −Σ x·F and roll moment Σ y·F of four upward forces at
/// the points (x, y), in corner order, each summed as front pair plus rear pair (so that with
/// equal left and right forces each pair is exactly twice a corner, as a half-car element).
fn pair_sums<T: Real>(forces: &[T; 4], points: &[[f64; 2]; 4]) -> [T; 3] {
    let term = |k: usize| {
        let [x, y] = points[k];
        let f = forces[k];
        [f, -(f * x), f * y]
    };
    let [fl, fr, rl, rr] = [0, 1, 2, 3].map(term);
    std::array::from_fn(|i| (fl[i] + fr[i]) + (rl[i] + rr[i]))
}

/// The bolt reactions [N], upward on the battery in corner order, that give the battery the
/// force f_z, nose-down moment m_θ and roll moment m_φ: the minimum-norm sharing of
/// docs/full-car.md ("Bolted pack"). The front and rear pairs take the half car's
/// F_1 = (r_2·f_z − m_θ)/(r_1 + r_2) and F_2 = (r_1·f_z + m_θ)/(r_1 + r_2), each split equally,
/// plus ±m_φ/(4·y_p) (left +, right −).
pub fn bolt_reactions<T: Real>(p: &FullCarParameters, f_z: T, m_theta: T, m_phi: T) -> [T; 4] {
    let span = p.r_1 + p.r_2;
    let front = (f_z * p.r_2 - m_theta) / span;
    let rear = (f_z * p.r_1 + m_theta) / span;
    let roll = m_phi / (4.0 * p.y_p);
    [
        front * 0.5 + roll,
        front * 0.5 - roll,
        rear * 0.5 + roll,
        rear * 0.5 - roll,
    ]
}
