//! The variable tables of the three FMUs, built at compile time from the
//! declarations (src/declarations.rs: one entry per variable). A table's order is its
//! value-reference order: `table[vr]` describes value reference `vr`, and
//! the XML lists the variables in the same order, so the ModelStructure
//! index of a variable is `vr + 1`. Value references are unique across all
//! types, so a reference passed to the getter of the wrong type is detected.
//! A [`Var`] names a quantity of the model; the same quantity can be an
//! output of one FMU and an input of another (the chassis motion).

use crate::error::ValueError;
use crate::full_car_dependencies::*;
use crate::interface::ModelKind;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    /// Set by the importer between steps (continuous).
    Input,
    /// Computed from the parameters (the linear modes).
    CalculatedParameter,
    Output,
    /// Inside the model, readable but not an output (the controller's states).
    Local,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Tunable,
    /// Changes only at events (the Integer outputs).
    Discrete,
    Continuous,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Calculated,
}

/// An FMI 2.0 `<SimpleType>` enumeration. Items are (name, value, description).
#[derive(Debug)]
pub struct Enumeration {
    pub name: &'static str,
    pub description: &'static str,
    pub items: &'static [(&'static str, i32, &'static str)],
}

impl Enumeration {
    pub fn contains(&self, value: i32) -> bool {
        self.items.iter().any(|(_, v, _)| *v == value)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Enumeration(&'static str),
}

impl VarType {
    /// The FMI getter/setter family that serves this type.
    pub fn accessor(&self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer | VarType::Enumeration(_) => "Integer",
        }
    }
}

pub const MOUNT_TYPE: Enumeration = Enumeration {
    name: "MountType",
    description: "How the battery pack is attached to the chassis",
    items: &[
        ("bolted", 1, "Bolted rigidly to the chassis (WOMRBD, 4 DOF)"),
        ("mre", 2, "On magnetorheological-elastomer dampers (MRBD, 6 DOF)"),
    ],
};

pub const PARAMETER_SET_TYPE: Enumeration = Enumeration {
    name: "MreParameterSet",
    description: "Which MRE parameters of the paper's Table 1 are used",
    items: &[
        ("optimized", 1, crate::mre_optimized::DESCRIPTION),
        (
            "yu2016",
            2,
            "Table 1 'Yu et al. (2016)' 1A/2A, read in test-rig units and converted to SI",
        ),
        (
            "paper_units",
            3,
            "Table 1 'Optimized' taken literally as SI; reproduces the paper's vehicle figures, not physical",
        ),
    ],
};

pub const ROAD_SOURCE_TYPE: Enumeration = Enumeration {
    name: "RoadSource",
    description: "What drives the tyres",
    items: &[
        (
            "internal",
            1,
            "The road of road.profile (sine, ISO 8608 random road or bump) at speed",
        ),
        ("external", 2, "The inputs road.front.z/v and road.rear.z/v"),
    ],
};

pub const CONTROL_MODE_TYPE: Enumeration = Enumeration {
    name: "ControlMode",
    description: "Where the coil currents of the MRE mounts come from",
    items: &[
        ("passive", 1, "The parameter current, the same on both mounts"),
        (
            "semiActive",
            2,
            "The adaptive sliding-mode controller with the clipped on-off law (documentation/controller.html)",
        ),
        (
            "external",
            3,
            "The inputs mount.front.currentCommand and mount.rear.currentCommand, clamped to [0, 2] A",
        ),
    ],
};

pub const ADAPTATION_TYPE: Enumeration = Enumeration {
    name: "Adaptation",
    description: "The adaptation law of the semi-active controller's estimates (documentation/controller.html)",
    items: &[
        (
            "paper",
            1,
            "The paper's gradient law: its estimates drift without bound on a long drive",
        ),
        (
            "leakage",
            2,
            "The paper's law with sigma-modification (leakage control.leakage): bounded estimates",
        ),
    ],
};

pub const ROAD_PROFILE_TYPE: Enumeration = Enumeration {
    name: "RoadProfile",
    description: "The internal road's profile (documentation/road.html)",
    items: &[
        (
            "sine",
            1,
            "z = road.amplitude sin(2 pi x / road.wavelength), the paper's road",
        ),
        (
            "iso8608",
            2,
            "A random road of ISO 8608: class road.iso.class, waviness, band, seed",
        ),
        (
            "bump",
            3,
            "A single bump (or pothole) on a flat road: road.bump.height, length, position, shape",
        ),
    ],
};

pub const ISO_CLASS_TYPE: Enumeration = Enumeration {
    name: "Iso8608Class",
    description: "ISO 8608 road class: G_d(n0) at n0 = 0.1 cycles/m, the geometric mean of the class",
    items: &[
        ("A", 1, "G_d(n0) = 16e-6 m3 (very good)"),
        ("B", 2, "G_d(n0) = 64e-6 m3 (good)"),
        ("C", 3, "G_d(n0) = 256e-6 m3 (average)"),
        ("D", 4, "G_d(n0) = 1024e-6 m3 (poor)"),
        ("E", 5, "G_d(n0) = 4096e-6 m3 (very poor)"),
        ("F", 6, "G_d(n0) = 16384e-6 m3"),
        ("G", 7, "G_d(n0) = 65536e-6 m3"),
        ("H", 8, "G_d(n0) = 262144e-6 m3"),
        ("custom", 9, "G_d(n0) = road.iso.Gd0"),
    ],
};

pub const BUMP_SIDES_TYPE: Enumeration = Enumeration {
    name: "BumpSides",
    description: "The tracks of the full car the bump lies on",
    items: &[
        ("both", 1, "Under the left and the right tyres"),
        ("left", 2, "Under the left tyres only; the right track is flat"),
        ("right", 3, "Under the right tyres only; the left track is flat"),
    ],
};

pub const BUMP_SHAPE_TYPE: Enumeration = Enumeration {
    name: "BumpShape",
    description: "Profile of the bump over its length l (s from its start)",
    items: &[
        ("halfSine", 1, "z = h sin(pi s / l): the slope jumps at both ends"),
        (
            "cosine",
            2,
            "z = h (1 - cos(2 pi s / l)) / 2: smooth slope, the curvature jumps at both ends",
        ),
    ],
};

pub const TYRE_CONTACT_TYPE: Enumeration = Enumeration {
    name: "TyreContact",
    description: "How the tyres touch the road (documentation/model.html)",
    items: &[
        (
            "linear",
            1,
            "The paper's: the tyre force k_t (z_r - z_u) + c_t (dz_r - dz_u) at any sign, so the tyre never leaves the road",
        ),
        (
            "unilateral",
            2,
            "The tyre only pushes: total force max(0, static load + dynamic force); the wheel can leave the road",
        ),
    ],
};

pub const ENUMERATIONS: &[&Enumeration] = &[
    &MOUNT_TYPE,
    &PARAMETER_SET_TYPE,
    &ROAD_SOURCE_TYPE,
    &CONTROL_MODE_TYPE,
    &ADAPTATION_TYPE,
    &ROAD_PROFILE_TYPE,
    &ISO_CLASS_TYPE,
    &BUMP_SHAPE_TYPE,
    &BUMP_SIDES_TYPE,
    &TYRE_CONTACT_TYPE,
];

impl Var {
    /// The positions that can be inputs extrapolated by a velocity input.
    pub const ALL_POSITIONS: [Var; 12] = [
        Var::RoadFrontZ,
        Var::RoadRearZ,
        Var::ChassisZ,
        Var::ChassisTheta,
        Var::RoadFrontLeftZ,
        Var::RoadFrontRightZ,
        Var::RoadRearLeftZ,
        Var::RoadRearRightZ,
        Var::AttachmentFrontLeftZ,
        Var::AttachmentFrontRightZ,
        Var::AttachmentRearLeftZ,
        Var::AttachmentRearRightZ,
    ];

    /// The velocity input that extrapolates this position input inside a
    /// Co-Simulation step (see fmu-src/src/model/inputs.rs).
    pub fn extrapolated_by(self) -> Option<Var> {
        match self {
            Var::RoadFrontZ => Some(Var::RoadFrontV),
            Var::RoadRearZ => Some(Var::RoadRearV),
            Var::ChassisZ => Some(Var::ChassisV),
            Var::ChassisTheta => Some(Var::ChassisOmega),
            Var::RoadFrontLeftZ => Some(Var::RoadFrontLeftV),
            Var::RoadFrontRightZ => Some(Var::RoadFrontRightV),
            Var::RoadRearLeftZ => Some(Var::RoadRearLeftV),
            Var::RoadRearRightZ => Some(Var::RoadRearRightV),
            Var::AttachmentFrontLeftZ => Some(Var::AttachmentFrontLeftV),
            Var::AttachmentFrontRightZ => Some(Var::AttachmentFrontRightV),
            Var::AttachmentRearLeftZ => Some(Var::AttachmentRearLeftV),
            Var::AttachmentRearRightZ => Some(Var::AttachmentRearRightV),
            _ => None,
        }
    }
}

#[derive(Debug, Clone, Copy)]
pub struct Variable {
    pub var: Var,
    pub name: &'static str,
    pub var_type: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub start: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    pub description: &'static str,
    /// The continuous states and inputs this value depends on algebraically,
    /// the union over mounts, control modes, road sources and both
    /// interfaces. A quantity counts only in an FMU where it is a state or
    /// an input; where it is neither, the dependency does not exist there.
    pub depends_on: &'static [Var],
    /// What it depends on besides, in an FMU whose battery can be bolted
    /// (`mount` = bolted): the battery's motion then follows the chassis.
    pub depends_when_bolted: &'static [Var],
    /// Set for a state derivative: the continuous state it is the time
    /// derivative of (FMI 2.0 `derivative`, FMI 3.0 `derivative`).
    pub derivative: Option<Var>,
    /// Scale of a continuous state (`nominal`, fmi2GetNominalsOfContinuousStates).
    pub nominal: Option<f64>,
}

impl Variable {
    /// The same row for the quantity `var` (the declarations' last step).
    pub const fn of(self, var: Var) -> Self {
        Self { var, ..self }
    }

    /// The same row with unit `unit` (a name of src/units.rs).
    const fn unit(self, unit: &'static str) -> Self {
        Self {
            unit: Some(unit),
            ..self
        }
    }

    /// The same row shown in `display_unit` by tools that support it.
    const fn display(self, display_unit: &'static str) -> Self {
        Self {
            display_unit: Some(display_unit),
            ..self
        }
    }

    const fn start(self, start: f64) -> Self {
        Self {
            start: Some(start),
            ..self
        }
    }

    const fn min(self, min: f64) -> Self {
        Self { min: Some(min), ..self }
    }

    const fn max(self, max: f64) -> Self {
        Self { max: Some(max), ..self }
    }

    /// The same parameter, settable between steps.
    const fn tunable(self) -> Self {
        Self {
            variability: Variability::Tunable,
            ..self
        }
    }

    /// The same row, depending on `knowns` (states and inputs).
    const fn depending_on(self, knowns: &'static [Var]) -> Self {
        Self {
            depends_on: knowns,
            ..self
        }
    }

    /// The same row, depending on `knowns` besides when the battery is bolted.
    const fn and_when_bolted(self, knowns: &'static [Var]) -> Self {
        Self {
            depends_when_bolted: knowns,
            ..self
        }
    }

    /// The same row as the time derivative of `state`.
    const fn derivative_of(self, state: Var) -> Self {
        Self {
            derivative: Some(state),
            ..self
        }
    }

    /// The same row as a continuous state of scale `nominal`.
    const fn state(self, nominal: f64) -> Self {
        Self {
            nominal: Some(nominal),
            ..self
        }
    }

    pub fn is_parameter(&self) -> bool {
        self.causality == Causality::Parameter
    }

    /// Whether `x` is a value this variable may hold: finite, within
    /// [min, max], and an item of its enumeration. The error names the
    /// variable, the value and the allowed range with units.
    pub fn check_value(&self, x: f64) -> Result<(), ValueError> {
        // The message is formatted only when it is shown: a valid value costs no allocation.
        let name = self.name;
        if !x.is_finite() {
            return Err(ValueError::NotFinite { name, value: x });
        }
        if let Some(e) = self.enumeration() {
            if x.fract() != 0.0 || !e.contains(x as i32) {
                let items: Vec<String> = e.items.iter().map(|(n, i, _)| format!("{i} ({n})")).collect();
                return Err(ValueError::NotAnItem {
                    name,
                    value: x,
                    items: items.join(", "),
                });
            }
        }
        if self.min.is_some_and(|m| x < m) || self.max.is_some_and(|m| x > m) {
            return Err(ValueError::OutOfRange {
                name,
                value: x,
                min: self.min,
                max: self.max,
                unit: self.unit,
            });
        }
        Ok(())
    }

    /// The enumeration behind an Enumeration-typed variable.
    pub fn enumeration(&self) -> Option<&'static Enumeration> {
        match self.var_type {
            VarType::Enumeration(name) => ENUMERATIONS.iter().copied().find(|e| e.name == name),
            _ => None,
        }
    }
}

// The row builders the declarations use (src/declarations.rs): a constructor
// per kind of variable, then keyed settings, so that every number in a row
// says what it is.

/// A row before it is given its quantity: every field but `var`.
const fn row(name: &'static str, var_type: VarType, causality: Causality, description: &'static str) -> Variable {
    Variable {
        var: Var::Speed,
        name,
        var_type,
        causality,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        start: None,
        min: None,
        max: None,
        unit: None,
        display_unit: None,
        description,
        depends_on: &[],
        depends_when_bolted: &[],
        derivative: None,
        nominal: None,
    }
}

/// A fixed Real parameter; `.unit`, `.start`, `.min`, `.max`, `.tunable` complete it.
const fn param(name: &'static str, description: &'static str) -> Variable {
    row(name, VarType::Real, Causality::Parameter, description)
}

/// A fixed Integer parameter.
const fn integer(name: &'static str, description: &'static str) -> Variable {
    row(name, VarType::Integer, Causality::Parameter, description)
}

/// A fixed vehicle parameter (Table 2 of the paper, SI, non-negative).
const fn vehicle(name: &'static str, unit: &'static str, start: f64, description: &'static str) -> Variable {
    param(name, description).unit(unit).start(start).min(0.0)
}

/// A fixed enumeration parameter.
const fn choice(name: &'static str, e: &'static Enumeration, start: i32, description: &'static str) -> Variable {
    row(name, VarType::Enumeration(e.name), Causality::Parameter, description).start(start as f64)
}

/// A continuous Real output, calculated by the model.
const fn output(
    name: &'static str,
    unit: &'static str,
    display_unit: Option<&'static str>,
    description: &'static str,
) -> Variable {
    Variable {
        variability: Variability::Continuous,
        initial: Some(Initial::Calculated),
        unit: Some(unit),
        display_unit,
        ..row(name, VarType::Real, Causality::Output, description)
    }
}

/// An Integer output that changes only at events (Model Exchange) or inside a step
/// (Co-Simulation): a count kept by the model (the validity monitors).
const fn counter(name: &'static str, description: &'static str) -> Variable {
    Variable {
        variability: Variability::Discrete,
        initial: Some(Initial::Calculated),
        ..row(name, VarType::Integer, Causality::Output, description)
    }
}

/// A continuous local variable: a controller state or a state derivative.
const fn local(name: &'static str, unit: &'static str, description: &'static str) -> Variable {
    Variable {
        causality: Causality::Local,
        ..output(name, unit, None, description)
    }
}

/// A linear-analysis result, recomputed when a parameter (or `current`) changes.
const fn mode(name: &'static str, unit: &'static str, description: &'static str) -> Variable {
    Variable {
        variability: Variability::Tunable,
        initial: Some(Initial::Calculated),
        unit: Some(unit),
        ..row(name, VarType::Real, Causality::CalculatedParameter, description)
    }
}

/// A parameter the model calculates from the fixed parameters (the static tyre loads).
const fn derived(name: &'static str, unit: &'static str, description: &'static str) -> Variable {
    Variable {
        variability: Variability::Fixed,
        initial: Some(Initial::Calculated),
        unit: Some(unit),
        ..row(name, VarType::Real, Causality::CalculatedParameter, description)
    }
}

/// A continuous Real input (start 0: the system at rest).
const fn input(
    name: &'static str,
    unit: &'static str,
    display_unit: Option<&'static str>,
    description: &'static str,
) -> Variable {
    Variable {
        variability: Variability::Continuous,
        initial: None,
        start: Some(0.0),
        unit: Some(unit),
        display_unit,
        ..row(name, VarType::Real, Causality::Input, description)
    }
}

const FREQUENCY: &str = "Undamped natural frequency of the linearised model (sinh linearised at 0), ascending; 0 for entries 5-6 when bolted";
const DAMPING: &str = "Damping ratio -Re(s)/|s| of the damped eigenvalue matched (by MAC) to the mode of the same index; 0 for entries 5-6 when bolted";

const MM: Option<&str> = Some("mm");
const DEG: Option<&str> = Some("deg");

// What values depend on (see `Variable::depends_on`): lists of states and
// inputs, the union over modes. A test in fmu-src evaluates the model at
// random states and inputs in every mode, perturbs each known and checks that
// exactly these change (fmu-src/tests/dependencies.rs).
const STATE_SCALE: f64 = 1e-3; // mm, mrad, mm/s, mJ, mA: the CS integrator's absolute scale
/// `parts` one after the other, as one list of `N` (the lists below are built from shared parts).
const fn joined<const N: usize>(parts: &[&[Var]]) -> [Var; N] {
    let mut out = [Var::Speed; N];
    let (mut n, mut p) = (0, 0);
    while p < parts.len() {
        let mut i = 0;
        while i < parts[p].len() {
            out[n] = parts[p][i];
            n += 1;
            i += 1;
        }
        p += 1;
    }
    assert!(n == N, "joined: the parts do not add up to N");
    out
}

/// How many quantities `parts` hold together.
const fn total(parts: &[&[Var]]) -> usize {
    let (mut n, mut p) = (0, 0);
    while p < parts.len() {
        n += parts[p].len();
        p += 1;
    }
    n
}

/// A dependency list made of shared parts, in their order.
macro_rules! joined {
    ($($part:expr),+ $(,)?) => {
        &joined::<{ total(&[$($part),+]) }>(&[$($part),+])
    };
}

/// The mechanical states: positions, then velocities (wheels, chassis, battery).
const MOTION: &[Var] = &[
    Var::WheelFrontZ,
    Var::WheelRearZ,
    Var::ChassisZ,
    Var::ChassisTheta,
    Var::BatteryZ,
    Var::BatteryTheta,
    Var::WheelFrontV,
    Var::WheelRearV,
    Var::ChassisV,
    Var::ChassisOmega,
    Var::BatteryV,
    Var::BatteryOmega,
];
/// What a mount's deflection and rate see: the chassis and the battery motion.
const MOUNT_MOTION: &[Var] = &[
    Var::ChassisZ,
    Var::ChassisTheta,
    Var::ChassisV,
    Var::ChassisOmega,
    Var::BatteryZ,
    Var::BatteryTheta,
    Var::BatteryV,
    Var::BatteryOmega,
];
const FRONT_COIL: &[Var] = &[Var::ControlFrontCoilCurrent];
const REAR_COIL: &[Var] = &[Var::ControlRearCoilCurrent];
const COILS: &[Var] = &[Var::ControlFrontCoilCurrent, Var::ControlRearCoilCurrent];
/// The controller's estimates rho_hat and g_hat.
const ESTIMATES: &[Var] = &[
    Var::ControlRhoHat,
    Var::ControlGHat1,
    Var::ControlGHat2,
    Var::ControlGHat3,
    Var::ControlGHat4,
];

/// Every mechanical state and both coils: what an acceleration or a mount force can depend on.
const MECHANICS: &[Var] = joined!(MOTION, COILS);
/// The chassis's accelerations: suspensions, mounts, and the pack's load where it is an input.
const CHASSIS_HEAVE_LOADS: &[Var] = joined!(MECHANICS, &[Var::PackForce]);
const CHASSIS_PITCH_LOADS: &[Var] = joined!(MECHANICS, &[Var::PackMoment]);
/// The mount forces with the MRE mounts: both attachments and both coils.
const MOUNT_FORCES: &[Var] = joined!(MOUNT_MOTION, COILS);
/// A mount's force: its attachments and coil, or (bolted) the bolt reaction of the chassis motion.
const FRONT_MOUNT_LOAD: &[Var] = joined!(MOTION, FRONT_COIL);
const REAR_MOUNT_LOAD: &[Var] = joined!(MOTION, REAR_COIL);
const MOUNT_DEFLECTIONS: &[Var] = &[Var::ChassisZ, Var::ChassisTheta, Var::BatteryZ, Var::BatteryTheta];
const MOUNT_RATES: &[Var] = &[Var::ChassisV, Var::ChassisOmega, Var::BatteryV, Var::BatteryOmega];
const MOUNT_POWER_DEPENDS: &[Var] = joined!(MOUNT_RATES, COILS);
/// The chassis motion, which the battery's follows when bolted.
const CHASSIS_MOTION: &[Var] = &[Var::ChassisZ, Var::ChassisTheta, Var::ChassisV, Var::ChassisOmega];
/// The sliding surface S = v_b + lambda z_b.
const SURFACE: &[Var] = &[Var::BatteryZ, Var::BatteryV];
/// F_c = -U/rho_hat: the battery's motion and the estimates.
const FORCE_DEMAND: &[Var] = joined!(
    &[Var::BatteryZ, Var::BatteryTheta, Var::BatteryV, Var::BatteryOmega],
    ESTIMATES
);
/// The current commands: on-off of F_c and the mount force (MRE), or the command input.
/// Bolted, the commands are reported as 0.
const FRONT_COMMAND: &[Var] = joined!(MOUNT_MOTION, FRONT_COIL, ESTIMATES, &[Var::MountFrontCurrentCommand]);
const REAR_COMMAND: &[Var] = joined!(MOUNT_MOTION, REAR_COIL, ESTIMATES, &[Var::MountRearCurrentCommand]);
/// The coil lags I' = (I_cmd - I)/tau: the command, which bolted follows the
/// bolt reactions (and so the wheels), and the coil itself.
const FRONT_COIL_RATE: &[Var] = joined!(MOTION, FRONT_COIL, ESTIMATES, &[Var::MountFrontCurrentCommand]);
const REAR_COIL_RATE: &[Var] = joined!(MOTION, REAR_COIL, ESTIMATES, &[Var::MountRearCurrentCommand]);
/// g_hat_k' = sigma2 S phi_k with phi = [v_b, omega_b, z_b, theta_b].
const G_HAT_RATE_V: &[Var] = &[Var::BatteryZ, Var::BatteryV];
const G_HAT_RATE_OMEGA: &[Var] = &[Var::BatteryZ, Var::BatteryV, Var::BatteryOmega];
const G_HAT_RATE_THETA: &[Var] = &[Var::BatteryZ, Var::BatteryV, Var::BatteryTheta];
const FRONT_WHEEL_ACCELERATION: &[Var] = &[
    Var::WheelFrontZ,
    Var::WheelFrontV,
    Var::ChassisZ,
    Var::ChassisTheta,
    Var::ChassisV,
    Var::ChassisOmega,
    Var::RoadFrontZ,
    Var::RoadFrontV,
];
/// A tyre's contact indicator: its wheel and the road under it.
const FRONT_TYRE: &[Var] = &[Var::WheelFrontZ, Var::WheelFrontV, Var::RoadFrontZ, Var::RoadFrontV];
const REAR_TYRE: &[Var] = &[Var::WheelRearZ, Var::WheelRearV, Var::RoadRearZ, Var::RoadRearV];
const REAR_WHEEL_ACCELERATION: &[Var] = &[
    Var::WheelRearZ,
    Var::WheelRearV,
    Var::ChassisZ,
    Var::ChassisTheta,
    Var::ChassisV,
    Var::ChassisOmega,
    Var::RoadRearZ,
    Var::RoadRearV,
];

/// A declared row with the value reference it has in each FMU
/// (indexed by [`ModelKind`]; `None` where the FMU does not have it).
#[derive(Debug, Clone, Copy)]
pub struct Declared {
    pub row: Variable,
    pub vr: [Option<u32>; crate::interface::N_MODELS],
}

/// The value references of one declaration, indexed by [`ModelKind`].
const fn value_references(list: &[(ModelKind, u32)]) -> [Option<u32>; crate::interface::N_MODELS] {
    let mut vr = [None; crate::interface::N_MODELS];
    let mut i = 0;
    while i < list.len() {
        vr[list[i].0 as usize] = Some(list[i].1);
        i += 1;
    }
    vr
}

/// Writes, from the declarations, the [`Var`] enum (in declaration order) and
/// [`DECLARED`], every row with its value references.
macro_rules! declare_rows {
    (
        $( var $var:ident [$($model:ident $vr:literal),+] $($bind:ident $bind_args:tt)* = $row:expr; )*
        $( view $view:ident [$($view_model:ident $view_vr:literal),+] = $view_row:expr; )*
    ) => {
        /// Identifies a quantity of the model, in declaration order (src/declarations.rs).
        /// The same quantity can be an output of one FMU and an input of another (the
        /// chassis motion); each FMU gives it its own value reference.
        #[repr(u32)]
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum Var {
            $($var),*
        }

        /// Every declared row: one per quantity, and the other views of a quantity
        /// (the chassis motion as MRBDPack's inputs, the pack's load as HalfCarBody's).
        pub const DECLARED: &[Declared] = &[
            $( Declared {
                row: $row.of(Var::$var),
                vr: value_references(&[$((ModelKind::$model, $vr)),+]),
            }, )*
            $( Declared {
                row: $view_row.of(Var::$view),
                vr: value_references(&[$((ModelKind::$view_model, $view_vr)),+]),
            }, )*
        ];
    };
}
crate::with_declared_variables!(declare_rows);

/// How many declared rows `model` has.
const fn row_count(model: ModelKind) -> usize {
    let (mut n, mut i) = (0, 0);
    while i < DECLARED.len() {
        if DECLARED[i].vr[model as usize].is_some() {
            n += 1;
        }
        i += 1;
    }
    n
}

/// The table of `model` in value-reference order. Evaluated at compile time:
/// a value reference declared twice, out of range, or missing fails the build.
const fn table<const N: usize>(model: ModelKind) -> [Variable; N] {
    let mut rows = [param("", ""); N];
    let mut filled = [false; N];
    let mut i = 0;
    while i < DECLARED.len() {
        if let Some(vr) = DECLARED[i].vr[model as usize] {
            let vr = vr as usize;
            assert!(vr < N, "a value reference is beyond the table's end");
            assert!(!filled[vr], "two rows have the same value reference");
            rows[vr] = DECLARED[i].row;
            filled[vr] = true;
        }
        i += 1;
    }
    rows
}

pub const HALF_CAR_VARIABLES: &[Variable] = &table::<{ row_count(ModelKind::HalfCar) }>(ModelKind::HalfCar);
pub const PACK_VARIABLES: &[Variable] = &table::<{ row_count(ModelKind::Pack) }>(ModelKind::Pack);
pub const BODY_VARIABLES: &[Variable] = &table::<{ row_count(ModelKind::Body) }>(ModelKind::Body);
pub const FULL_CAR_VARIABLES: &[Variable] = &table::<{ row_count(ModelKind::FullCar) }>(ModelKind::FullCar);
pub const PACK4_VARIABLES: &[Variable] = &table::<{ row_count(ModelKind::Pack4) }>(ModelKind::Pack4);
pub const FULL_BODY_VARIABLES: &[Variable] = &table::<{ row_count(ModelKind::FullBody) }>(ModelKind::FullBody);

/// The MRBDHalfCar table under its historical name.
pub const VARIABLES: &[Variable] = HALF_CAR_VARIABLES;

/// The MRBDHalfCar variable with value reference `vr`, if there is one.
pub fn variable(vr: u32) -> Option<&'static Variable> {
    VARIABLES.get(vr as usize)
}

pub fn find_by_name(name: &str) -> Option<&'static Variable> {
    VARIABLES.iter().find(|v| v.name == name)
}
#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    const TABLES: [&[Variable]; 6] = [
        HALF_CAR_VARIABLES,
        PACK_VARIABLES,
        BODY_VARIABLES,
        FULL_CAR_VARIABLES,
        PACK4_VARIABLES,
        FULL_BODY_VARIABLES,
    ];

    #[test]
    fn released_value_references_never_change() {
        // Every variable of a released interface keeps its value reference and name
        // (released-value-references.txt: FMU, value reference, name); new variables
        // take new value references.
        let released = include_str!("../released-value-references.txt");
        let mut n = 0;
        for line in released.lines().filter(|l| !l.starts_with('#') && !l.is_empty()) {
            let fields: Vec<&str> = line.split_whitespace().collect();
            let [identifier, vr, name] = fields[..] else {
                panic!("malformed line {line:?}")
            };
            let model = crate::MODELS.iter().find(|m| m.identifier == identifier).unwrap();
            let vr: u32 = vr.parse().unwrap();
            assert_eq!(
                model.variable(vr).map(|v| v.name),
                Some(name),
                "{identifier} value reference {vr}"
            );
            n += 1;
        }
        assert!(n >= 227, "released-value-references.txt lost lines ({n})");
    }

    #[test]
    fn names_and_quantities_are_unique_and_described() {
        for table in TABLES {
            let (mut names, mut vars) = (HashSet::new(), HashSet::new());
            for v in table {
                assert!(names.insert(v.name), "duplicate name {}", v.name);
                assert!(vars.insert(v.var), "duplicate quantity {:?}", v.var);
                assert!(!v.description.is_empty(), "{} has no description", v.name);
            }
        }
    }

    #[test]
    fn parameters_have_starts_within_bounds_and_units_exist() {
        for v in TABLES.iter().flat_map(|t| t.iter()) {
            if v.is_parameter() {
                let s = v.start.unwrap_or(f64::NAN);
                assert!(s.is_finite(), "{} needs a start", v.name);
                assert!(
                    v.min.is_none_or(|m| s >= m) && v.max.is_none_or(|m| s <= m),
                    "{}",
                    v.name
                );
            }
            if let Some(u) = v.unit {
                let unit = crate::units::unit(u);
                assert!(unit.is_some(), "unit {u} of {} is undefined", v.name);
                if let (Some(d), Some(unit)) = (v.display_unit, unit) {
                    assert!(unit.display.iter().any(|x| x.name == d), "{}: {d}", v.name);
                }
            }
            if let Some(e) = v.enumeration() {
                assert!(e.contains(v.start.unwrap_or(0.0) as i32), "{}", v.name);
            } else {
                assert!(!matches!(v.var_type, VarType::Enumeration(_)), "{}", v.name);
            }
        }
    }
}
