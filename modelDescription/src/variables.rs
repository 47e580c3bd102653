//! The variable tables of the three FMUs. A table's order is its
//! value-reference order: `table[vr]` describes value reference `vr`, and
//! the XML lists the variables in the same order, so the ModelStructure
//! index of a variable is `vr + 1`. Value references are unique across all
//! types, so a reference passed to the getter of the wrong type is detected.
//! A [`Var`] names a quantity of the model; the same quantity can be an
//! output of one FMU and an input of another (the chassis motion).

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

pub const ENUMERATIONS: &[&Enumeration] = &[
    &MOUNT_TYPE,
    &PARAMETER_SET_TYPE,
    &ROAD_SOURCE_TYPE,
    &CONTROL_MODE_TYPE,
    &ROAD_PROFILE_TYPE,
    &ISO_CLASS_TYPE,
    &BUMP_SHAPE_TYPE,
];

/// Identifies a quantity of the model. The MRBDHalfCar table lists them in
/// this order (so for it the discriminant is the value reference); the
/// other FMUs list subsets in their own order.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Var {
    Speed,
    Current,
    Mount,
    MreParameterSet,
    MreNPad,
    RoadAmplitude,
    RoadWavelength,
    SolverTolerance,
    VehicleMs,
    VehicleMu1,
    VehicleMu2,
    VehicleMb,
    VehicleIs,
    VehicleIb,
    VehicleLf,
    VehicleLr,
    VehicleRf,
    VehicleRr,
    VehicleR1,
    VehicleR2,
    VehicleKs1,
    VehicleKs2,
    VehicleCs1,
    VehicleCs2,
    VehicleKt1,
    VehicleKt2,
    VehicleCt1,
    VehicleCt2,
    BatteryZ,
    BatteryV,
    BatteryA,
    BatteryTheta,
    BatteryOmega,
    ChassisZ,
    ChassisV,
    ChassisA,
    ChassisTheta,
    WheelFrontZ,
    WheelRearZ,
    RoadFrontHeight,
    RoadRearHeight,
    MountFrontDeflection,
    MountRearDeflection,
    MountFrontDeflectionRate,
    MountRearDeflectionRate,
    MountFrontForce,
    MountRearForce,
    MountFrontCurrent,
    MountRearCurrent,
    MountPower,
    MountEnergy,
    ModesFrequency1,
    ModesFrequency2,
    ModesFrequency3,
    ModesFrequency4,
    ModesFrequency5,
    ModesFrequency6,
    ModesDampingRatio1,
    ModesDampingRatio2,
    ModesDampingRatio3,
    ModesDampingRatio4,
    ModesDampingRatio5,
    ModesDampingRatio6,
    RoadSource,
    ControlMode,
    ControlLambda,
    ControlK,
    ControlGamma,
    ControlBoundaryLayer,
    ControlSigma1,
    ControlSigma2,
    ControlInitialMassRatio,
    ControlEpsilonH,
    ControlCoilTimeConstant,
    RoadFrontZ,
    RoadRearZ,
    RoadFrontV,
    RoadRearV,
    MountFrontCurrentCommand,
    MountRearCurrentCommand,
    ChassisOmega,
    ControlSurface,
    ControlForceDemand,
    ControlFrontCurrentCommand,
    ControlRearCurrentCommand,
    // Added with Model Exchange: the rest of the continuous states and their derivatives.
    WheelFrontV,
    WheelRearV,
    WheelFrontA,
    WheelRearA,
    ChassisAlpha,
    BatteryAlpha,
    ControlRhoHat,
    ControlGHat1,
    ControlGHat2,
    ControlGHat3,
    ControlGHat4,
    ControlFrontCoilCurrent,
    ControlRearCoilCurrent,
    DerControlRhoHat,
    DerControlGHat1,
    DerControlGHat2,
    DerControlGHat3,
    DerControlGHat4,
    DerControlFrontCoilCurrent,
    DerControlRearCoilCurrent,
    // Added with the road profiles (docs/road.md).
    RoadProfile,
    RoadIsoClass,
    RoadIsoGd0,
    RoadIsoWaviness,
    RoadIsoNMin,
    RoadIsoNMax,
    RoadIsoSeed,
    RoadBumpHeight,
    RoadBumpLength,
    RoadBumpPosition,
    RoadBumpShape,
    RoadFrontHeightRate,
    RoadRearHeightRate,
    // Only in MRBDPack (outputs) and HalfCarBody (inputs).
    PackForce,
    PackMoment,
}

impl Var {
    /// The positions that can be inputs extrapolated by a velocity input.
    pub const ALL_POSITIONS: [Var; 4] = [Var::RoadFrontZ, Var::RoadRearZ, Var::ChassisZ, Var::ChassisTheta];

    /// The velocity input that extrapolates this position input inside a
    /// Co-Simulation step (see fmu-src/src/model/inputs.rs).
    pub fn extrapolated_by(self) -> Option<Var> {
        match self {
            Var::RoadFrontZ => Some(Var::RoadFrontV),
            Var::RoadRearZ => Some(Var::RoadRearV),
            Var::ChassisZ => Some(Var::ChassisV),
            Var::ChassisTheta => Some(Var::ChassisOmega),
            _ => None,
        }
    }
}

#[derive(Debug)]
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
    pub fn check_value(&self, x: f64) -> Result<(), String> {
        // The unit is formatted only for a message: a valid value costs no allocation.
        let unit = || self.unit.map_or(String::new(), |u| format!(" {u}"));
        if !x.is_finite() {
            return Err(format!("{} = {x} is not a finite number", self.name));
        }
        if let Some(e) = self.enumeration() {
            if x.fract() != 0.0 || !e.contains(x as i32) {
                let items: Vec<String> = e.items.iter().map(|(n, i, _)| format!("{i} ({n})")).collect();
                return Err(format!("{} = {x} is not one of {}", self.name, items.join(", ")));
            }
        }
        if self.min.is_some_and(|m| x < m) || self.max.is_some_and(|m| x > m) {
            let bound = |b: Option<f64>| b.map_or("..".to_string(), |b| b.to_string());
            let unit = unit();
            return Err(format!(
                "{} = {x}{unit} is outside its range [{}, {}]{unit}",
                self.name,
                bound(self.min),
                bound(self.max)
            ));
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

/// A fixed Real parameter with a unit (one table row, hence the arguments).
#[allow(clippy::too_many_arguments)]
const fn param(
    var: Var,
    name: &'static str,
    unit: &'static str,
    display_unit: Option<&'static str>,
    start: f64,
    min: f64,
    max: Option<f64>,
    description: &'static str,
) -> Variable {
    Variable {
        var,
        name,
        var_type: VarType::Real,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        start: Some(start),
        min: Some(min),
        max,
        unit: Some(unit),
        display_unit,
        description,
        depends_on: &[],
        depends_when_bolted: &[],
        derivative: None,
        nominal: None,
    }
}

/// A fixed vehicle parameter (Table 2 of the paper, SI, non-negative).
const fn vehicle(var: Var, name: &'static str, unit: &'static str, start: f64, description: &'static str) -> Variable {
    param(var, name, unit, None, start, 0.0, None, description)
}

/// A continuous Real output, calculated by the model.
const fn output(
    var: Var,
    name: &'static str,
    unit: &'static str,
    display_unit: Option<&'static str>,
    description: &'static str,
) -> Variable {
    Variable {
        var,
        name,
        var_type: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        initial: Some(Initial::Calculated),
        start: None,
        min: None,
        max: None,
        unit: Some(unit),
        display_unit,
        description,
        depends_on: &[],
        depends_when_bolted: &[],
        derivative: None,
        nominal: None,
    }
}

/// A fixed enumeration parameter.
const fn choice(
    var: Var,
    name: &'static str,
    e: &'static Enumeration,
    start: i32,
    description: &'static str,
) -> Variable {
    Variable {
        var,
        name,
        var_type: VarType::Enumeration(e.name),
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        start: Some(start as f64),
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

/// A linear-analysis result, recomputed when a parameter (or `current`) changes.
const fn mode(var: Var, name: &'static str, unit: &'static str, description: &'static str) -> Variable {
    Variable {
        var,
        name,
        var_type: VarType::Real,
        causality: Causality::CalculatedParameter,
        variability: Variability::Tunable,
        initial: Some(Initial::Calculated),
        start: None,
        min: None,
        max: None,
        unit: Some(unit),
        display_unit: None,
        description,
        depends_on: &[],
        depends_when_bolted: &[],
        derivative: None,
        nominal: None,
    }
}

const FREQUENCY: &str = "Undamped natural frequency of the linearised model (sinh linearised at 0), ascending; 0 for entries 5-6 when bolted";
const DAMPING: &str = "Damping ratio -Re(s)/|s| of the damped eigenvalue matched (by MAC) to the mode of the same index; 0 for entries 5-6 when bolted";

const MM: Option<&str> = Some("mm");
const DEG: Option<&str> = Some("deg");

/// A continuous Real input (start 0: the system at rest).
const fn input(
    var: Var,
    name: &'static str,
    unit: &'static str,
    display_unit: Option<&'static str>,
    description: &'static str,
) -> Variable {
    Variable {
        var,
        name,
        var_type: VarType::Real,
        causality: Causality::Input,
        variability: Variability::Continuous,
        initial: None,
        start: Some(0.0),
        min: None,
        max: None,
        unit: Some(unit),
        display_unit,
        description,
        depends_on: &[],
        depends_when_bolted: &[],
        derivative: None,
        nominal: None,
    }
}

/// A tunable controller gain (docs/controller.md gives the defaults).
const fn gain(
    var: Var,
    name: &'static str,
    unit: Option<&'static str>,
    start: f64,
    min: f64,
    description: &'static str,
) -> Variable {
    Variable {
        var,
        name,
        var_type: VarType::Real,
        causality: Causality::Parameter,
        variability: Variability::Tunable,
        initial: Some(Initial::Exact),
        start: Some(start),
        min: Some(min),
        max: None,
        unit,
        display_unit: None,
        description,
        depends_on: &[],
        depends_when_bolted: &[],
        derivative: None,
        nominal: None,
    }
}

// What values depend on (see `Variable::depends_on`): lists of states and
// inputs, the union over modes. A test in fmu-src evaluates the model at
// random states and inputs in every mode, perturbs each known and checks that
// exactly these change (fmu-src/tests/dependencies.rs).
const STATE_SCALE: f64 = 1e-3; // mm, mrad, mm/s, mJ, mA: the CS integrator's absolute scale
/// Every mechanical state and both coils: what an acceleration or a mount force can depend on.
const MECHANICS: &[Var] = &[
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
    Var::ControlFrontCoilCurrent,
    Var::ControlRearCoilCurrent,
];
/// The chassis's accelerations: suspensions, mounts, and the pack's load where it is an input.
const CHASSIS_HEAVE_LOADS: &[Var] = &[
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
    Var::ControlFrontCoilCurrent,
    Var::ControlRearCoilCurrent,
    Var::PackForce,
];
const CHASSIS_PITCH_LOADS: &[Var] = &[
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
    Var::ControlFrontCoilCurrent,
    Var::ControlRearCoilCurrent,
    Var::PackMoment,
];
/// The mount forces with the MRE mounts: both attachments and both coils.
const MOUNT_FORCES: &[Var] = &[
    Var::ChassisZ,
    Var::ChassisTheta,
    Var::ChassisV,
    Var::ChassisOmega,
    Var::BatteryZ,
    Var::BatteryTheta,
    Var::BatteryV,
    Var::BatteryOmega,
    Var::ControlFrontCoilCurrent,
    Var::ControlRearCoilCurrent,
];
/// A mount's force: its attachments and coil, or (bolted) the bolt reaction of the chassis motion.
const FRONT_MOUNT_LOAD: &[Var] = &[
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
    Var::ControlFrontCoilCurrent,
];
const REAR_MOUNT_LOAD: &[Var] = &[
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
    Var::ControlRearCoilCurrent,
];
const MOUNT_DEFLECTIONS: &[Var] = &[Var::ChassisZ, Var::ChassisTheta, Var::BatteryZ, Var::BatteryTheta];
const MOUNT_RATES: &[Var] = &[Var::ChassisV, Var::ChassisOmega, Var::BatteryV, Var::BatteryOmega];
const MOUNT_POWER_DEPENDS: &[Var] = &[
    Var::ChassisV,
    Var::ChassisOmega,
    Var::BatteryV,
    Var::BatteryOmega,
    Var::ControlFrontCoilCurrent,
    Var::ControlRearCoilCurrent,
];
/// The chassis motion, which the battery's follows when bolted.
const CHASSIS_MOTION: &[Var] = &[Var::ChassisZ, Var::ChassisTheta, Var::ChassisV, Var::ChassisOmega];
/// The sliding surface S = v_b + lambda z_b.
const SURFACE: &[Var] = &[Var::BatteryZ, Var::BatteryV];
/// F_c = -U/rho_hat: the battery's motion and the estimates.
const FORCE_DEMAND: &[Var] = &[
    Var::BatteryZ,
    Var::BatteryTheta,
    Var::BatteryV,
    Var::BatteryOmega,
    Var::ControlRhoHat,
    Var::ControlGHat1,
    Var::ControlGHat2,
    Var::ControlGHat3,
    Var::ControlGHat4,
];
/// The current commands: on-off of F_c and the mount force (MRE), or the command input.
/// Bolted, the commands are reported as 0.
const FRONT_COMMAND: &[Var] = &[
    Var::ChassisZ,
    Var::ChassisTheta,
    Var::ChassisV,
    Var::ChassisOmega,
    Var::BatteryZ,
    Var::BatteryTheta,
    Var::BatteryV,
    Var::BatteryOmega,
    Var::ControlFrontCoilCurrent,
    Var::ControlRhoHat,
    Var::ControlGHat1,
    Var::ControlGHat2,
    Var::ControlGHat3,
    Var::ControlGHat4,
    Var::MountFrontCurrentCommand,
];
const REAR_COMMAND: &[Var] = &[
    Var::ChassisZ,
    Var::ChassisTheta,
    Var::ChassisV,
    Var::ChassisOmega,
    Var::BatteryZ,
    Var::BatteryTheta,
    Var::BatteryV,
    Var::BatteryOmega,
    Var::ControlRearCoilCurrent,
    Var::ControlRhoHat,
    Var::ControlGHat1,
    Var::ControlGHat2,
    Var::ControlGHat3,
    Var::ControlGHat4,
    Var::MountRearCurrentCommand,
];
/// The coil lags I' = (I_cmd - I)/tau: the command, which bolted follows the
/// bolt reactions (and so the wheels), and the coil itself.
const FRONT_COIL_RATE: &[Var] = &[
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
    Var::ControlFrontCoilCurrent,
    Var::ControlRhoHat,
    Var::ControlGHat1,
    Var::ControlGHat2,
    Var::ControlGHat3,
    Var::ControlGHat4,
    Var::MountFrontCurrentCommand,
];
const REAR_COIL_RATE: &[Var] = &[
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
    Var::ControlRearCoilCurrent,
    Var::ControlRhoHat,
    Var::ControlGHat1,
    Var::ControlGHat2,
    Var::ControlGHat3,
    Var::ControlGHat4,
    Var::MountRearCurrentCommand,
];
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

// One row per quantity; the tables below pick rows.
pub const SPEED: Variable = param(
    Var::Speed,
    "speed",
    "m/s",
    Some("km/h"),
    20.0 / 3.6,
    0.0,
    None,
    "Vehicle speed over the road; 0 means the vehicle stands still",
);
pub const CURRENT: Variable = Variable {
        var: Var::Current,
        name: "current",
        var_type: VarType::Real,
        causality: Causality::Parameter,
        variability: Variability::Tunable,
        initial: Some(Initial::Exact),
        start: Some(2.0),
        min: Some(0.0),
        max: Some(2.0),
        unit: Some("A"),
        display_unit: None,
        description: "Coil current of both MRE mounts when control.mode = passive; tunable: a new value acts at once on the mount forces",
        depends_on: &[],
        depends_when_bolted: &[],
        derivative: None,
        nominal: None,
    };
pub const MOUNT: Variable = choice(
    Var::Mount,
    "mount",
    &MOUNT_TYPE,
    2,
    "Battery attachment: bolted (4 DOF) or on MRE dampers (6 DOF)",
);
pub const MRE_PARAMETER_SET: Variable = choice(
    Var::MreParameterSet,
    "mre.parameterSet",
    &PARAMETER_SET_TYPE,
    1,
    "MRE parameter set of Table 1 and the units it is read in",
);
pub const MRE_N_PAD: Variable = Variable {
    var: Var::MreNPad,
    name: "mre.nPad",
    var_type: VarType::Integer,
    causality: Causality::Parameter,
    variability: Variability::Fixed,
    initial: Some(Initial::Exact),
    start: Some(2.0),
    min: Some(1.0),
    max: None,
    unit: None,
    display_unit: None,
    description: "MRE pads per mount (the paper's four corner dampers lumped left and right)",
    depends_on: &[],
    depends_when_bolted: &[],
    derivative: None,
    nominal: None,
};
pub const ROAD_AMPLITUDE: Variable = param(
    Var::RoadAmplitude,
    "road.amplitude",
    "m",
    MM,
    0.035,
    0.0,
    None,
    "Amplitude A of the sinusoidal road z_r(x) = A sin(2 pi x / wavelength) (road.profile = sine)",
);
pub const ROAD_WAVELENGTH: Variable = param(
    Var::RoadWavelength,
    "road.wavelength",
    "m",
    None,
    2.0,
    1e-6,
    None,
    "Wavelength of the sinusoidal road (road.profile = sine)",
);
pub const ROAD_PROFILE: Variable = choice(
    Var::RoadProfile,
    "road.profile",
    &ROAD_PROFILE_TYPE,
    1,
    "Profile of the internal road: the sine, an ISO 8608 random road or a bump; each starts flat at the tyre's start",
);
pub const ROAD_ISO_CLASS: Variable = choice(
    Var::RoadIsoClass,
    "road.iso.class",
    &ISO_CLASS_TYPE,
    3,
    "ISO 8608 class A-H of the random road (road.profile = iso8608), or custom for road.iso.Gd0",
);
pub const ROAD_ISO_GD0: Variable = param(
    Var::RoadIsoGd0,
    "road.iso.Gd0",
    "m3",
    Some("cm3"),
    256e-6,
    0.0,
    None,
    "G_d(n0), displacement PSD at n0 = 0.1 cycles/m, when road.iso.class = custom",
);
pub const ROAD_ISO_WAVINESS: Variable = param(
    Var::RoadIsoWaviness,
    "road.iso.waviness",
    "1",
    None,
    2.0,
    0.0,
    Some(5.0),
    "Waviness w of G_d(n) = G_d(n0) (n/n0)^-w (ISO 8608: 2)",
);
pub const ROAD_ISO_N_MIN: Variable = param(
    Var::RoadIsoNMin,
    "road.iso.nMin",
    "1/m",
    None,
    0.011,
    1e-4,
    Some(100.0),
    "Lowest spatial frequency of the random road [cycles/m] (ISO 8608's tables: 0.011)",
);
pub const ROAD_ISO_N_MAX: Variable = param(
    Var::RoadIsoNMax,
    "road.iso.nMax",
    "1/m",
    None,
    2.83,
    1e-4,
    Some(100.0),
    "Highest spatial frequency of the random road [cycles/m] (ISO 8608's tables: 2.83); at most 2^20 nMin",
);
pub const ROAD_ISO_SEED: Variable = Variable {
    var: Var::RoadIsoSeed,
    name: "road.iso.seed",
    var_type: VarType::Integer,
    causality: Causality::Parameter,
    variability: Variability::Fixed,
    initial: Some(Initial::Exact),
    start: Some(1.0),
    min: Some(0.0),
    max: Some(2_147_483_647.0),
    unit: None,
    display_unit: None,
    description: "Seed of the random phases (SplitMix64): the same seed and band give the same road on every platform",
    depends_on: &[],
    depends_when_bolted: &[],
    derivative: None,
    nominal: None,
};
pub const ROAD_BUMP_HEIGHT: Variable = param(
    Var::RoadBumpHeight,
    "road.bump.height",
    "m",
    MM,
    0.1,
    -1.0,
    Some(1.0),
    "Height h of the bump (road.profile = bump); negative for a pothole",
);
pub const ROAD_BUMP_LENGTH: Variable = param(
    Var::RoadBumpLength,
    "road.bump.length",
    "m",
    None,
    0.5,
    1e-3,
    None,
    "Length l of the bump along the road",
);
pub const ROAD_BUMP_POSITION: Variable = param(
    Var::RoadBumpPosition,
    "road.bump.position",
    "m",
    None,
    5.0,
    0.0,
    None,
    "Distance from the front tyre's start to the start of the bump",
);
pub const ROAD_BUMP_SHAPE: Variable = choice(
    Var::RoadBumpShape,
    "road.bump.shape",
    &BUMP_SHAPE_TYPE,
    1,
    "Profile of the bump: half-sine or cosine (1 - cos)/2",
);
pub const SOLVER_TOLERANCE: Variable = Variable {
    var: Var::SolverTolerance,
    name: "solver.tolerance",
    var_type: VarType::Real,
    causality: Causality::Parameter,
    variability: Variability::Fixed,
    initial: Some(Initial::Exact),
    start: Some(1e-8),
    min: Some(1e-14),
    max: Some(1e-3),
    unit: None,
    display_unit: None,
    description: "Relative error tolerance of the internal adaptive Dormand-Prince 5(4) integrator",
    depends_on: &[],
    depends_when_bolted: &[],
    derivative: None,
    nominal: None,
};
pub const VEHICLE_MS: Variable = vehicle(Var::VehicleMs, "vehicle.m_s", "kg", 850.0, "Chassis (sprung) mass");
pub const VEHICLE_MU1: Variable = vehicle(
    Var::VehicleMu1,
    "vehicle.m_u1",
    "kg",
    30.0,
    "Front wheel (unsprung) mass",
);
pub const VEHICLE_MU2: Variable = vehicle(
    Var::VehicleMu2,
    "vehicle.m_u2",
    "kg",
    30.0,
    "Rear wheel (unsprung) mass",
);
pub const VEHICLE_MB: Variable = vehicle(Var::VehicleMb, "vehicle.m_b", "kg", 200.0, "Battery pack mass");
pub const VEHICLE_IS: Variable = vehicle(
    Var::VehicleIs,
    "vehicle.I_s",
    "kg.m2",
    850.0 * 1.13 * 1.12,
    "Chassis pitch inertia; default m_s*l_f*l_r (not given in the paper)",
);
pub const VEHICLE_IB: Variable = vehicle(
    Var::VehicleIb,
    "vehicle.I_b",
    "kg.m2",
    200.0 * (1.5 * 1.5 + 0.2 * 0.2) / 12.0,
    "Battery pitch inertia; default a 1.5 m x 0.2 m box (not given in the paper)",
);
pub const VEHICLE_LF: Variable = vehicle(
    Var::VehicleLf,
    "vehicle.l_f",
    "m",
    1.13,
    "Distance from the chassis CG forward to the front wheel",
);
pub const VEHICLE_LR: Variable = vehicle(
    Var::VehicleLr,
    "vehicle.l_r",
    "m",
    1.12,
    "Distance from the chassis CG back to the rear wheel",
);
pub const VEHICLE_RF: Variable = vehicle(
    Var::VehicleRf,
    "vehicle.r_f",
    "m",
    0.887,
    "Distance from the chassis CG back to the front mount",
);
pub const VEHICLE_RR: Variable = vehicle(
    Var::VehicleRr,
    "vehicle.r_r",
    "m",
    1.392,
    "Distance from the chassis CG back to the rear mount",
);
pub const VEHICLE_R1: Variable = vehicle(
    Var::VehicleR1,
    "vehicle.r_1",
    "m",
    0.265,
    "Distance from the battery CG forward to its front attachment",
);
pub const VEHICLE_R2: Variable = vehicle(
    Var::VehicleR2,
    "vehicle.r_2",
    "m",
    0.265,
    "Distance from the battery CG back to its rear attachment",
);
pub const VEHICLE_KS1: Variable = vehicle(
    Var::VehicleKs1,
    "vehicle.k_s1",
    "N/m",
    16_000.0,
    "Front suspension stiffness",
);
pub const VEHICLE_KS2: Variable = vehicle(
    Var::VehicleKs2,
    "vehicle.k_s2",
    "N/m",
    16_000.0,
    "Rear suspension stiffness",
);
pub const VEHICLE_CS1: Variable = vehicle(
    Var::VehicleCs1,
    "vehicle.c_s1",
    "N.s/m",
    2_500.0,
    "Front suspension damping",
);
pub const VEHICLE_CS2: Variable = vehicle(
    Var::VehicleCs2,
    "vehicle.c_s2",
    "N.s/m",
    1_500.0,
    "Rear suspension damping",
);
pub const VEHICLE_KT1: Variable = vehicle(Var::VehicleKt1, "vehicle.k_t1", "N/m", 90_000.0, "Front tyre stiffness");
pub const VEHICLE_KT2: Variable = vehicle(Var::VehicleKt2, "vehicle.k_t2", "N/m", 160_000.0, "Rear tyre stiffness");
pub const VEHICLE_CT1: Variable = vehicle(Var::VehicleCt1, "vehicle.c_t1", "N.s/m", 180.0, "Front tyre damping");
pub const VEHICLE_CT2: Variable = vehicle(Var::VehicleCt2, "vehicle.c_t2", "N.s/m", 130.0, "Rear tyre damping");
pub const BATTERY_Z: Variable = output(
    Var::BatteryZ,
    "battery.z",
    "m",
    MM,
    "Battery CG vertical displacement from static equilibrium, up positive",
)
.depending_on(&[Var::BatteryZ])
.and_when_bolted(&[Var::ChassisZ, Var::ChassisTheta])
.state(STATE_SCALE);
pub const BATTERY_V: Variable = output(
    Var::BatteryV,
    "battery.v",
    "m/s",
    Some("mm/s"),
    "Battery CG vertical velocity, up positive",
)
.depending_on(&[Var::BatteryV])
.and_when_bolted(&[Var::ChassisV, Var::ChassisOmega])
.derivative_of(Var::BatteryZ)
.state(STATE_SCALE);
pub const BATTERY_A: Variable = output(
    Var::BatteryA,
    "battery.a",
    "m/s2",
    None,
    "Battery CG vertical acceleration (from the equations of motion)",
)
.depending_on(MECHANICS)
.derivative_of(Var::BatteryV);
pub const BATTERY_THETA: Variable = output(
    Var::BatteryTheta,
    "battery.theta",
    "rad",
    DEG,
    "Battery pitch angle, nose-down positive",
)
.depending_on(&[Var::BatteryTheta])
.and_when_bolted(&[Var::ChassisTheta])
.state(STATE_SCALE);
pub const BATTERY_OMEGA: Variable = output(
    Var::BatteryOmega,
    "battery.omega",
    "rad/s",
    None,
    "Battery pitch rate, nose-down positive",
)
.depending_on(&[Var::BatteryOmega])
.and_when_bolted(&[Var::ChassisOmega])
.derivative_of(Var::BatteryTheta)
.state(STATE_SCALE);
pub const CHASSIS_Z: Variable = output(
    Var::ChassisZ,
    "chassis.z",
    "m",
    MM,
    "Chassis CG vertical displacement, up positive",
)
.depending_on(&[Var::ChassisZ])
.state(STATE_SCALE);
pub const CHASSIS_V: Variable = output(
    Var::ChassisV,
    "chassis.v",
    "m/s",
    Some("mm/s"),
    "Chassis CG vertical velocity, up positive",
)
.depending_on(&[Var::ChassisV])
.derivative_of(Var::ChassisZ)
.state(STATE_SCALE);
pub const CHASSIS_A: Variable = output(
    Var::ChassisA,
    "chassis.a",
    "m/s2",
    None,
    "Chassis CG vertical acceleration (from the equations of motion)",
)
.depending_on(CHASSIS_HEAVE_LOADS)
.derivative_of(Var::ChassisV);
pub const CHASSIS_THETA: Variable = output(
    Var::ChassisTheta,
    "chassis.theta",
    "rad",
    DEG,
    "Chassis pitch angle, nose-down positive",
)
.depending_on(&[Var::ChassisTheta])
.state(STATE_SCALE);
pub const WHEEL_FRONT_Z: Variable = output(
    Var::WheelFrontZ,
    "wheel.front.z",
    "m",
    MM,
    "Front wheel vertical displacement, up positive",
)
.depending_on(&[Var::WheelFrontZ])
.state(STATE_SCALE);
pub const WHEEL_REAR_Z: Variable = output(
    Var::WheelRearZ,
    "wheel.rear.z",
    "m",
    MM,
    "Rear wheel vertical displacement, up positive",
)
.depending_on(&[Var::WheelRearZ])
.state(STATE_SCALE);
pub const MOUNT_FRONT_DEFLECTION: Variable = output(
    Var::MountFrontDeflection,
    "mount.front.deflection",
    "m",
    MM,
    "Front mount deflection: chassis attachment minus battery attachment (0 when bolted)",
)
.depending_on(MOUNT_DEFLECTIONS);
pub const MOUNT_REAR_DEFLECTION: Variable = output(
    Var::MountRearDeflection,
    "mount.rear.deflection",
    "m",
    MM,
    "Rear mount deflection: chassis attachment minus battery attachment (0 when bolted)",
)
.depending_on(MOUNT_DEFLECTIONS);
pub const MOUNT_FRONT_DEFLECTION_RATE: Variable = output(
    Var::MountFrontDeflectionRate,
    "mount.front.deflectionRate",
    "m/s",
    Some("mm/s"),
    "Time derivative of the front mount deflection",
)
.depending_on(MOUNT_RATES);
pub const MOUNT_REAR_DEFLECTION_RATE: Variable = output(
    Var::MountRearDeflectionRate,
    "mount.rear.deflectionRate",
    "m/s",
    Some("mm/s"),
    "Time derivative of the rear mount deflection",
)
.depending_on(MOUNT_RATES);
pub const MOUNT_FRONT_FORCE: Variable = output(
    Var::MountFrontForce,
    "mount.front.force",
    "N",
    None,
    "Front mount force on the battery, upward positive (the bolt reaction when bolted)",
)
.depending_on(FRONT_MOUNT_LOAD);
pub const MOUNT_REAR_FORCE: Variable = output(
    Var::MountRearForce,
    "mount.rear.force",
    "N",
    None,
    "Rear mount force on the battery, upward positive (the bolt reaction when bolted)",
)
.depending_on(REAR_MOUNT_LOAD);
pub const MOUNT_FRONT_CURRENT: Variable = output(
    Var::MountFrontCurrent,
    "mount.front.current",
    "A",
    None,
    "Coil current of the front mount (0 when bolted)",
)
.depending_on(&[Var::ControlFrontCoilCurrent]);
pub const MOUNT_REAR_CURRENT: Variable = output(
    Var::MountRearCurrent,
    "mount.rear.current",
    "A",
    None,
    "Coil current of the rear mount (0 when bolted)",
)
.depending_on(&[Var::ControlRearCoilCurrent]);
pub const MOUNT_POWER: Variable = output(
    Var::MountPower,
    "mount.power",
    "W",
    None,
    "Power dissipated by the mounts: n_pad * sum c0 * deflectionRate^2",
)
.depending_on(MOUNT_POWER_DEPENDS)
.derivative_of(Var::MountEnergy);
pub const MOUNT_ENERGY: Variable = output(
    Var::MountEnergy,
    "mount.energy",
    "J",
    None,
    "Energy dissipated by the mounts since the start",
)
.depending_on(&[Var::MountEnergy])
.state(STATE_SCALE);
pub const MODES_FREQUENCY_1: Variable = mode(Var::ModesFrequency1, "modes.frequency[1]", "Hz", FREQUENCY);
pub const MODES_FREQUENCY_2: Variable = mode(Var::ModesFrequency2, "modes.frequency[2]", "Hz", FREQUENCY);
pub const MODES_FREQUENCY_3: Variable = mode(Var::ModesFrequency3, "modes.frequency[3]", "Hz", FREQUENCY);
pub const MODES_FREQUENCY_4: Variable = mode(Var::ModesFrequency4, "modes.frequency[4]", "Hz", FREQUENCY);
pub const MODES_FREQUENCY_5: Variable = mode(Var::ModesFrequency5, "modes.frequency[5]", "Hz", FREQUENCY);
pub const MODES_FREQUENCY_6: Variable = mode(Var::ModesFrequency6, "modes.frequency[6]", "Hz", FREQUENCY);
pub const MODES_DAMPING_RATIO_1: Variable = mode(Var::ModesDampingRatio1, "modes.dampingRatio[1]", "1", DAMPING);
pub const MODES_DAMPING_RATIO_2: Variable = mode(Var::ModesDampingRatio2, "modes.dampingRatio[2]", "1", DAMPING);
pub const MODES_DAMPING_RATIO_3: Variable = mode(Var::ModesDampingRatio3, "modes.dampingRatio[3]", "1", DAMPING);
pub const MODES_DAMPING_RATIO_4: Variable = mode(Var::ModesDampingRatio4, "modes.dampingRatio[4]", "1", DAMPING);
pub const MODES_DAMPING_RATIO_5: Variable = mode(Var::ModesDampingRatio5, "modes.dampingRatio[5]", "1", DAMPING);
pub const MODES_DAMPING_RATIO_6: Variable = mode(Var::ModesDampingRatio6, "modes.dampingRatio[6]", "1", DAMPING);

pub const ROAD_FRONT_HEIGHT: Variable = output(
    Var::RoadFrontHeight,
    "road.front.height",
    "m",
    MM,
    "Road height under the front tyre as the model uses it (the profile, or the extrapolated input)",
)
.depending_on(&[Var::RoadFrontZ]);
pub const ROAD_REAR_HEIGHT: Variable = output(
    Var::RoadRearHeight,
    "road.rear.height",
    "m",
    MM,
    "Road height under the rear tyre as the model uses it (0 until the rear tyre reaches the road)",
)
.depending_on(&[Var::RoadRearZ]);
pub const ROAD_FRONT_HEIGHT_RATE: Variable = output(
    Var::RoadFrontHeightRate,
    "road.front.heightRate",
    "m/s",
    Some("mm/s"),
    "Time derivative of road.front.height: the road velocity in the front tyre's damping force",
)
.depending_on(&[Var::RoadFrontV]);
pub const ROAD_REAR_HEIGHT_RATE: Variable = output(
    Var::RoadRearHeightRate,
    "road.rear.heightRate",
    "m/s",
    Some("mm/s"),
    "Time derivative of road.rear.height: the road velocity in the rear tyre's damping force",
)
.depending_on(&[Var::RoadRearV]);
pub const ROAD_SOURCE: Variable = choice(
    Var::RoadSource,
    "road.source",
    &ROAD_SOURCE_TYPE,
    1,
    "What drives the tyres: the internal sine or the road.* inputs",
);
pub const CONTROL_MODE: Variable = choice(
    Var::ControlMode,
    "control.mode",
    &CONTROL_MODE_TYPE,
    1,
    "Source of the coil currents: the parameter current, the semi-active controller, or the inputs",
);
pub const CONTROL_LAMBDA: Variable = gain(
    Var::ControlLambda,
    "control.lambda",
    Some("1/s"),
    10.0,
    0.0,
    "Sliding surface slope lambda_ss: S = battery.v + lambda_ss * battery.z",
);
pub const CONTROL_K: Variable = gain(
    Var::ControlK,
    "control.k",
    Some("1/s"),
    10.0,
    0.0,
    "Surface feedback gain k of U",
);
pub const CONTROL_GAMMA: Variable = gain(
    Var::ControlGamma,
    "control.Gamma",
    Some("m/s2"),
    1.0,
    0.0,
    "Switching gain Gamma of the tanh(S/boundaryLayer) term of U",
);
pub const CONTROL_BOUNDARY_LAYER: Variable = gain(
    Var::ControlBoundaryLayer,
    "control.boundaryLayer",
    Some("m/s"),
    0.01,
    1e-9,
    "Boundary layer phi_bl of the switching term",
);
pub const CONTROL_SIGMA1: Variable = gain(
    Var::ControlSigma1,
    "control.sigma1",
    Some("s2/(kg2.m2)"),
    1e-7,
    0.0,
    "Adaptation rate of rho_hat (rho_hat' = -sigma1*S*U/rho_hat, SI units)",
);
pub const CONTROL_SIGMA2: Variable = gain(
    Var::ControlSigma2,
    "control.sigma2",
    None,
    1.0,
    0.0,
    "Adaptation rate of g_hat (g_hat' = sigma2*S*phi, SI units)",
);
pub const CONTROL_INITIAL_MASS_RATIO: Variable = gain(
    Var::ControlInitialMassRatio,
    "control.initialMassRatio",
    Some("1"),
    1.2,
    1e-3,
    "rho_hat(0) = 1/(initialMassRatio * m_b); rho_hat is kept >= 0.2/m_b",
);
pub const CONTROL_EPSILON_H: Variable = gain(
    Var::ControlEpsilonH,
    "control.epsilonH",
    Some("N2"),
    1e3,
    1e-12,
    "Smoothing of the on-off law: H(u) = (1 + tanh(u/epsilonH))/2",
);
pub const CONTROL_COIL_TIME_CONSTANT: Variable = gain(
    Var::ControlCoilTimeConstant,
    "control.coilTimeConstant",
    Some("s"),
    0.01,
    1e-5,
    "Coil lag tau_coil: tau_coil * I' = I_cmd - I (semiActive and external modes)",
);
pub const ROAD_FRONT_Z: Variable = input(Var::RoadFrontZ, "road.front.z", "m", MM,
    "Road height under the front tyre when road.source = external; extrapolated in a step with road.front.v or its derivative");
pub const ROAD_REAR_Z: Variable = input(Var::RoadRearZ, "road.rear.z", "m", MM,
    "Road height under the rear tyre when road.source = external; extrapolated in a step with road.rear.v or its derivative");
pub const ROAD_FRONT_V: Variable = input(
    Var::RoadFrontV,
    "road.front.v",
    "m/s",
    Some("mm/s"),
    "Vertical velocity of the road under the front tyre when road.source = external",
);
pub const ROAD_REAR_V: Variable = input(
    Var::RoadRearV,
    "road.rear.v",
    "m/s",
    Some("mm/s"),
    "Vertical velocity of the road under the rear tyre when road.source = external",
);
pub const MOUNT_FRONT_CURRENT_COMMAND: Variable = input(
    Var::MountFrontCurrentCommand,
    "mount.front.currentCommand",
    "A",
    None,
    "Commanded coil current of the front mount when control.mode = external; clamped to [0, 2] A",
);
pub const MOUNT_REAR_CURRENT_COMMAND: Variable = input(
    Var::MountRearCurrentCommand,
    "mount.rear.currentCommand",
    "A",
    None,
    "Commanded coil current of the rear mount when control.mode = external; clamped to [0, 2] A",
);
pub const CHASSIS_OMEGA: Variable = output(
    Var::ChassisOmega,
    "chassis.omega",
    "rad/s",
    None,
    "Chassis pitch rate, nose-down positive",
)
.depending_on(&[Var::ChassisOmega])
.derivative_of(Var::ChassisTheta)
.state(STATE_SCALE);
pub const CONTROL_SURFACE: Variable = output(
    Var::ControlSurface,
    "control.surface",
    "m/s",
    None,
    "Sliding surface S = battery.v + lambda_ss * battery.z",
)
.depending_on(SURFACE)
.and_when_bolted(CHASSIS_MOTION);
pub const CONTROL_FORCE_DEMAND: Variable = output(
    Var::ControlForceDemand,
    "control.forceDemand",
    "N",
    None,
    "Total mount force on the battery the controller asks for, F_c = -U/rho_hat (0 unless semiActive)",
)
.depending_on(FORCE_DEMAND)
.and_when_bolted(CHASSIS_MOTION);
pub const CONTROL_FRONT_CURRENT_COMMAND: Variable = output(Var::ControlFrontCurrentCommand, "control.front.currentCommand", "A", None,
    "Current commanded to the front coil: I_max*H((F_c/2 - F_1)*F_1) when semiActive, the clamped input when external, current when passive")
    .depending_on(FRONT_COMMAND);
pub const CONTROL_REAR_CURRENT_COMMAND: Variable = output(
    Var::ControlRearCurrentCommand,
    "control.rear.currentCommand",
    "A",
    None,
    "Current commanded to the rear coil (as control.front.currentCommand)",
)
.depending_on(REAR_COMMAND);

// The chassis motion as the MRBDPack sees it: inputs.
pub const CHASSIS_Z_INPUT: Variable = input(
    Var::ChassisZ,
    "chassis.z",
    "m",
    MM,
    "Chassis CG vertical displacement, up positive; extrapolated in a step with chassis.v or its derivative",
);
pub const CHASSIS_THETA_INPUT: Variable = input(
    Var::ChassisTheta,
    "chassis.theta",
    "rad",
    DEG,
    "Chassis pitch angle, nose-down positive; extrapolated in a step with chassis.omega or its derivative",
);
pub const CHASSIS_V_INPUT: Variable = input(
    Var::ChassisV,
    "chassis.v",
    "m/s",
    Some("mm/s"),
    "Chassis CG vertical velocity, up positive",
);
pub const CHASSIS_OMEGA_INPUT: Variable = input(
    Var::ChassisOmega,
    "chassis.omega",
    "rad/s",
    None,
    "Chassis pitch rate, nose-down positive",
);
pub const PACK_FORCE: Variable = output(
    Var::PackForce,
    "pack.force",
    "N",
    None,
    "Force of the pack on the chassis, upward positive: -(mount.front.force + mount.rear.force)",
)
.depending_on(MOUNT_FORCES);
pub const PACK_MOMENT: Variable = output(
    Var::PackMoment,
    "pack.moment",
    "N.m",
    None,
    "Moment of the pack on the chassis about its CG, nose-down positive: -r_f*F_1 - r_r*F_2",
)
.depending_on(MOUNT_FORCES);
pub const PACK_FORCE_INPUT: Variable = input(
    Var::PackForce,
    "pack.force",
    "N",
    None,
    "Force of the battery pack on the chassis, upward positive (MRBDPack's pack.force)",
);
pub const PACK_MOMENT_INPUT: Variable = input(
    Var::PackMoment,
    "pack.moment",
    "N.m",
    None,
    "Moment of the battery pack on the chassis about its CG, nose-down positive (MRBDPack's pack.moment)",
);

// The states and derivatives added with Model Exchange. The controller's are
// local: they matter to a host's solver, not as signals.
pub const WHEEL_FRONT_V: Variable = output(
    Var::WheelFrontV,
    "wheel.front.v",
    "m/s",
    Some("mm/s"),
    "Front wheel vertical velocity, up positive",
)
.depending_on(&[Var::WheelFrontV])
.derivative_of(Var::WheelFrontZ)
.state(STATE_SCALE);
pub const WHEEL_REAR_V: Variable = output(
    Var::WheelRearV,
    "wheel.rear.v",
    "m/s",
    Some("mm/s"),
    "Rear wheel vertical velocity, up positive",
)
.depending_on(&[Var::WheelRearV])
.derivative_of(Var::WheelRearZ)
.state(STATE_SCALE);
pub const WHEEL_FRONT_A: Variable = output(
    Var::WheelFrontA,
    "wheel.front.a",
    "m/s2",
    None,
    "Front wheel vertical acceleration (from the equations of motion; jumps where the road's slope does)",
)
.depending_on(FRONT_WHEEL_ACCELERATION)
.derivative_of(Var::WheelFrontV);
pub const WHEEL_REAR_A: Variable = output(
    Var::WheelRearA,
    "wheel.rear.a",
    "m/s2",
    None,
    "Rear wheel vertical acceleration (from the equations of motion; jumps when the rear tyre reaches the sine)",
)
.depending_on(REAR_WHEEL_ACCELERATION)
.derivative_of(Var::WheelRearV);
pub const CHASSIS_ALPHA: Variable = output(
    Var::ChassisAlpha,
    "chassis.alpha",
    "rad/s2",
    None,
    "Chassis pitch acceleration, nose-down positive (from the equations of motion)",
)
.depending_on(CHASSIS_PITCH_LOADS)
.derivative_of(Var::ChassisOmega);
pub const BATTERY_ALPHA: Variable = output(
    Var::BatteryAlpha,
    "battery.alpha",
    "rad/s2",
    None,
    "Battery pitch acceleration, nose-down positive (from the equations of motion)",
)
.depending_on(MECHANICS)
.derivative_of(Var::BatteryOmega);

/// A continuous local variable: a controller state or a state derivative.
const fn local(var: Var, name: &'static str, unit: &'static str, description: &'static str) -> Variable {
    Variable {
        causality: Causality::Local,
        ..output(var, name, unit, None, description)
    }
}

pub const CONTROL_RHO_HAT: Variable = local(Var::ControlRhoHat, "control.rhoHat", "1/kg",
    "Controller estimate rho_hat of 1/m_b; starts at 1/(initialMassRatio*m_b), kept >= 0.2/m_b; frozen unless semiActive")
    .depending_on(&[Var::ControlRhoHat])
    .state(STATE_SCALE);
pub const CONTROL_G_HAT_1: Variable = local(
    Var::ControlGHat1,
    "control.gHat[1]",
    "1/s",
    "Controller estimate g_hat, weight of battery.v in U; starts at 0; frozen unless semiActive",
)
.depending_on(&[Var::ControlGHat1])
.state(STATE_SCALE);
pub const CONTROL_G_HAT_2: Variable = local(
    Var::ControlGHat2,
    "control.gHat[2]",
    "m/(s.rad)",
    "Controller estimate g_hat, weight of battery.omega in U; starts at 0; frozen unless semiActive",
)
.depending_on(&[Var::ControlGHat2])
.state(STATE_SCALE);
pub const CONTROL_G_HAT_3: Variable = local(
    Var::ControlGHat3,
    "control.gHat[3]",
    "1/s2",
    "Controller estimate g_hat, weight of battery.z in U; starts at 0; frozen unless semiActive",
)
.depending_on(&[Var::ControlGHat3])
.state(STATE_SCALE);
pub const CONTROL_G_HAT_4: Variable = local(
    Var::ControlGHat4,
    "control.gHat[4]",
    "m/(s2.rad)",
    "Controller estimate g_hat, weight of battery.theta in U; starts at 0; frozen unless semiActive",
)
.depending_on(&[Var::ControlGHat4])
.state(STATE_SCALE);
pub const CONTROL_FRONT_COIL_CURRENT: Variable = local(
    Var::ControlFrontCoilCurrent,
    "control.front.coilCurrent",
    "A",
    "State of the front coil's lag tau_coil*I' = I_cmd - I (semiActive, external); starts at 2 A, frozen when passive",
)
.depending_on(&[Var::ControlFrontCoilCurrent])
.state(STATE_SCALE);
pub const CONTROL_REAR_COIL_CURRENT: Variable = local(
    Var::ControlRearCoilCurrent,
    "control.rear.coilCurrent",
    "A",
    "State of the rear coil's lag tau_coil*I' = I_cmd - I (semiActive, external); starts at 2 A, frozen when passive",
)
.depending_on(&[Var::ControlRearCoilCurrent])
.state(STATE_SCALE);
pub const DER_CONTROL_RHO_HAT: Variable = local(
    Var::DerControlRhoHat,
    "der(control.rhoHat)",
    "1/(kg.s)",
    "rho_hat' = -sigma1*S*U/rho_hat (0 at the floor when it would go lower, and unless semiActive)",
)
.depending_on(FORCE_DEMAND)
.derivative_of(Var::ControlRhoHat)
.and_when_bolted(CHASSIS_MOTION);
pub const DER_CONTROL_G_HAT_1: Variable = local(
    Var::DerControlGHat1,
    "der(control.gHat[1])",
    "1/s2",
    "g_hat_1' = sigma2*S*battery.v (0 unless semiActive)",
)
.depending_on(G_HAT_RATE_V)
.derivative_of(Var::ControlGHat1)
.and_when_bolted(CHASSIS_MOTION);
pub const DER_CONTROL_G_HAT_2: Variable = local(
    Var::DerControlGHat2,
    "der(control.gHat[2])",
    "m/(s2.rad)",
    "g_hat_2' = sigma2*S*battery.omega (0 unless semiActive)",
)
.depending_on(G_HAT_RATE_OMEGA)
.derivative_of(Var::ControlGHat2)
.and_when_bolted(CHASSIS_MOTION);
pub const DER_CONTROL_G_HAT_3: Variable = local(
    Var::DerControlGHat3,
    "der(control.gHat[3])",
    "1/s3",
    "g_hat_3' = sigma2*S*battery.z (0 unless semiActive)",
)
.depending_on(G_HAT_RATE_V)
.derivative_of(Var::ControlGHat3)
.and_when_bolted(CHASSIS_MOTION);
pub const DER_CONTROL_G_HAT_4: Variable = local(
    Var::DerControlGHat4,
    "der(control.gHat[4])",
    "m/(s3.rad)",
    "g_hat_4' = sigma2*S*battery.theta (0 unless semiActive)",
)
.depending_on(G_HAT_RATE_THETA)
.derivative_of(Var::ControlGHat4)
.and_when_bolted(CHASSIS_MOTION);
pub const DER_CONTROL_FRONT_COIL_CURRENT: Variable = local(
    Var::DerControlFrontCoilCurrent,
    "der(control.front.coilCurrent)",
    "A/s",
    "(control.front.currentCommand - control.front.coilCurrent)/tau_coil (0 when passive)",
)
.depending_on(FRONT_COIL_RATE)
.derivative_of(Var::ControlFrontCoilCurrent);
pub const DER_CONTROL_REAR_COIL_CURRENT: Variable = local(
    Var::DerControlRearCoilCurrent,
    "der(control.rear.coilCurrent)",
    "A/s",
    "(control.rear.currentCommand - control.rear.coilCurrent)/tau_coil (0 when passive)",
)
.depending_on(REAR_COIL_RATE)
.derivative_of(Var::ControlRearCoilCurrent);

pub const PACK_VARIABLES: &[Variable] = &[
    CURRENT,
    MRE_PARAMETER_SET,
    MRE_N_PAD,
    SOLVER_TOLERANCE,
    VEHICLE_MB,
    VEHICLE_IB,
    VEHICLE_RF,
    VEHICLE_RR,
    VEHICLE_R1,
    VEHICLE_R2,
    CONTROL_MODE,
    CONTROL_LAMBDA,
    CONTROL_K,
    CONTROL_GAMMA,
    CONTROL_BOUNDARY_LAYER,
    CONTROL_SIGMA1,
    CONTROL_SIGMA2,
    CONTROL_INITIAL_MASS_RATIO,
    CONTROL_EPSILON_H,
    CONTROL_COIL_TIME_CONSTANT,
    CHASSIS_Z_INPUT,
    CHASSIS_THETA_INPUT,
    CHASSIS_V_INPUT,
    CHASSIS_OMEGA_INPUT,
    MOUNT_FRONT_CURRENT_COMMAND,
    MOUNT_REAR_CURRENT_COMMAND,
    PACK_FORCE,
    PACK_MOMENT,
    BATTERY_Z,
    BATTERY_V,
    BATTERY_A,
    BATTERY_THETA,
    BATTERY_OMEGA,
    MOUNT_FRONT_DEFLECTION,
    MOUNT_REAR_DEFLECTION,
    MOUNT_FRONT_DEFLECTION_RATE,
    MOUNT_REAR_DEFLECTION_RATE,
    MOUNT_FRONT_FORCE,
    MOUNT_REAR_FORCE,
    MOUNT_FRONT_CURRENT,
    MOUNT_REAR_CURRENT,
    MOUNT_POWER,
    MOUNT_ENERGY,
    CONTROL_SURFACE,
    CONTROL_FORCE_DEMAND,
    CONTROL_FRONT_CURRENT_COMMAND,
    CONTROL_REAR_CURRENT_COMMAND,
    BATTERY_ALPHA,
    CONTROL_RHO_HAT,
    CONTROL_G_HAT_1,
    CONTROL_G_HAT_2,
    CONTROL_G_HAT_3,
    CONTROL_G_HAT_4,
    CONTROL_FRONT_COIL_CURRENT,
    CONTROL_REAR_COIL_CURRENT,
    DER_CONTROL_RHO_HAT,
    DER_CONTROL_G_HAT_1,
    DER_CONTROL_G_HAT_2,
    DER_CONTROL_G_HAT_3,
    DER_CONTROL_G_HAT_4,
    DER_CONTROL_FRONT_COIL_CURRENT,
    DER_CONTROL_REAR_COIL_CURRENT,
];

pub const BODY_VARIABLES: &[Variable] = &[
    SPEED,
    ROAD_AMPLITUDE,
    ROAD_WAVELENGTH,
    SOLVER_TOLERANCE,
    VEHICLE_MS,
    VEHICLE_MU1,
    VEHICLE_MU2,
    VEHICLE_IS,
    VEHICLE_LF,
    VEHICLE_LR,
    VEHICLE_KS1,
    VEHICLE_KS2,
    VEHICLE_CS1,
    VEHICLE_CS2,
    VEHICLE_KT1,
    VEHICLE_KT2,
    VEHICLE_CT1,
    VEHICLE_CT2,
    PACK_FORCE_INPUT,
    PACK_MOMENT_INPUT,
    CHASSIS_Z,
    CHASSIS_THETA,
    CHASSIS_V,
    CHASSIS_OMEGA,
    CHASSIS_A,
    WHEEL_FRONT_Z,
    WHEEL_REAR_Z,
    ROAD_FRONT_HEIGHT,
    ROAD_REAR_HEIGHT,
    WHEEL_FRONT_V,
    WHEEL_REAR_V,
    WHEEL_FRONT_A,
    WHEEL_REAR_A,
    CHASSIS_ALPHA,
    ROAD_PROFILE,
    ROAD_ISO_CLASS,
    ROAD_ISO_GD0,
    ROAD_ISO_WAVINESS,
    ROAD_ISO_N_MIN,
    ROAD_ISO_N_MAX,
    ROAD_ISO_SEED,
    ROAD_BUMP_HEIGHT,
    ROAD_BUMP_LENGTH,
    ROAD_BUMP_POSITION,
    ROAD_BUMP_SHAPE,
    ROAD_FRONT_HEIGHT_RATE,
    ROAD_REAR_HEIGHT_RATE,
];

/// The MRBDHalfCar table under its historical name.
pub const VARIABLES: &[Variable] = HALF_CAR_VARIABLES;

pub const HALF_CAR_VARIABLES: &[Variable] = &[
    SPEED,
    CURRENT,
    MOUNT,
    MRE_PARAMETER_SET,
    MRE_N_PAD,
    ROAD_AMPLITUDE,
    ROAD_WAVELENGTH,
    SOLVER_TOLERANCE,
    VEHICLE_MS,
    VEHICLE_MU1,
    VEHICLE_MU2,
    VEHICLE_MB,
    VEHICLE_IS,
    VEHICLE_IB,
    VEHICLE_LF,
    VEHICLE_LR,
    VEHICLE_RF,
    VEHICLE_RR,
    VEHICLE_R1,
    VEHICLE_R2,
    VEHICLE_KS1,
    VEHICLE_KS2,
    VEHICLE_CS1,
    VEHICLE_CS2,
    VEHICLE_KT1,
    VEHICLE_KT2,
    VEHICLE_CT1,
    VEHICLE_CT2,
    BATTERY_Z,
    BATTERY_V,
    BATTERY_A,
    BATTERY_THETA,
    BATTERY_OMEGA,
    CHASSIS_Z,
    CHASSIS_V,
    CHASSIS_A,
    CHASSIS_THETA,
    WHEEL_FRONT_Z,
    WHEEL_REAR_Z,
    ROAD_FRONT_HEIGHT,
    ROAD_REAR_HEIGHT,
    MOUNT_FRONT_DEFLECTION,
    MOUNT_REAR_DEFLECTION,
    MOUNT_FRONT_DEFLECTION_RATE,
    MOUNT_REAR_DEFLECTION_RATE,
    MOUNT_FRONT_FORCE,
    MOUNT_REAR_FORCE,
    MOUNT_FRONT_CURRENT,
    MOUNT_REAR_CURRENT,
    MOUNT_POWER,
    MOUNT_ENERGY,
    MODES_FREQUENCY_1,
    MODES_FREQUENCY_2,
    MODES_FREQUENCY_3,
    MODES_FREQUENCY_4,
    MODES_FREQUENCY_5,
    MODES_FREQUENCY_6,
    MODES_DAMPING_RATIO_1,
    MODES_DAMPING_RATIO_2,
    MODES_DAMPING_RATIO_3,
    MODES_DAMPING_RATIO_4,
    MODES_DAMPING_RATIO_5,
    MODES_DAMPING_RATIO_6,
    ROAD_SOURCE,
    CONTROL_MODE,
    CONTROL_LAMBDA,
    CONTROL_K,
    CONTROL_GAMMA,
    CONTROL_BOUNDARY_LAYER,
    CONTROL_SIGMA1,
    CONTROL_SIGMA2,
    CONTROL_INITIAL_MASS_RATIO,
    CONTROL_EPSILON_H,
    CONTROL_COIL_TIME_CONSTANT,
    ROAD_FRONT_Z,
    ROAD_REAR_Z,
    ROAD_FRONT_V,
    ROAD_REAR_V,
    MOUNT_FRONT_CURRENT_COMMAND,
    MOUNT_REAR_CURRENT_COMMAND,
    CHASSIS_OMEGA,
    CONTROL_SURFACE,
    CONTROL_FORCE_DEMAND,
    CONTROL_FRONT_CURRENT_COMMAND,
    CONTROL_REAR_CURRENT_COMMAND,
    WHEEL_FRONT_V,
    WHEEL_REAR_V,
    WHEEL_FRONT_A,
    WHEEL_REAR_A,
    CHASSIS_ALPHA,
    BATTERY_ALPHA,
    CONTROL_RHO_HAT,
    CONTROL_G_HAT_1,
    CONTROL_G_HAT_2,
    CONTROL_G_HAT_3,
    CONTROL_G_HAT_4,
    CONTROL_FRONT_COIL_CURRENT,
    CONTROL_REAR_COIL_CURRENT,
    DER_CONTROL_RHO_HAT,
    DER_CONTROL_G_HAT_1,
    DER_CONTROL_G_HAT_2,
    DER_CONTROL_G_HAT_3,
    DER_CONTROL_G_HAT_4,
    DER_CONTROL_FRONT_COIL_CURRENT,
    DER_CONTROL_REAR_COIL_CURRENT,
    ROAD_PROFILE,
    ROAD_ISO_CLASS,
    ROAD_ISO_GD0,
    ROAD_ISO_WAVINESS,
    ROAD_ISO_N_MIN,
    ROAD_ISO_N_MAX,
    ROAD_ISO_SEED,
    ROAD_BUMP_HEIGHT,
    ROAD_BUMP_LENGTH,
    ROAD_BUMP_POSITION,
    ROAD_BUMP_SHAPE,
    ROAD_FRONT_HEIGHT_RATE,
    ROAD_REAR_HEIGHT_RATE,
];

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

    const TABLES: [&[Variable]; 3] = [HALF_CAR_VARIABLES, PACK_VARIABLES, BODY_VARIABLES];

    #[test]
    fn the_half_car_lists_quantities_in_declaration_order() {
        // Value references of MRBDHalfCar stay those of earlier releases.
        for (i, v) in HALF_CAR_VARIABLES.iter().enumerate() {
            assert_eq!(v.var as usize, i, "{} is out of place", v.name);
        }
        assert_eq!(HALF_CAR_VARIABLES.len(), Var::PackForce as usize);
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
