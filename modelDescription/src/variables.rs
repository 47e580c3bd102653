//! The variable table. Its order is the value-reference order: `VARIABLES[vr]`
//! describes value reference `vr`, and the XML lists the variables in the
//! same order, so the ModelStructure index of a variable is `vr + 1`.
//! Value references are unique across all types, so a reference passed to
//! the getter of the wrong type is detected.

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    /// Computed from the parameters (the linear modes).
    CalculatedParameter,
    Output,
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
        ("yu2016", 2, "Table 1 'Yu et al. (2016)' 1A/2A, read in test-rig units and converted to SI"),
        ("paper_units", 3, "Table 1 'Optimized' taken literally as SI; reproduces the paper's vehicle figures, not physical"),
    ],
};

pub const ENUMERATIONS: &[&Enumeration] = &[&MOUNT_TYPE, &PARAMETER_SET_TYPE];

/// Identifies a variable; its discriminant is the value reference.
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
    RoadFrontZ,
    RoadRearZ,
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
}

impl Var {
    pub fn vr(self) -> u32 {
        self as u32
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
}

impl Variable {
    pub fn vr(&self) -> u32 {
        self.var.vr()
    }

    pub fn is_parameter(&self) -> bool {
        self.causality == Causality::Parameter
    }

    /// Whether `x` is a value this variable may hold: finite, within
    /// [min, max], and an item of its enumeration. The error names the
    /// variable, the value and the allowed range with units.
    pub fn check_value(&self, x: f64) -> Result<(), String> {
        let unit = self.unit.map_or(String::new(), |u| format!(" {u}"));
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
            return Err(format!("{} = {x}{unit} is outside its range [{}, {}]{unit}", self.name, bound(self.min), bound(self.max)));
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
    }
}

/// A fixed enumeration parameter.
const fn choice(var: Var, name: &'static str, e: &'static Enumeration, start: i32, description: &'static str) -> Variable {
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
    }
}

const FREQUENCY: &str = "Undamped natural frequency of the linearised model (sinh linearised at 0), ascending; 0 for entries 5-6 when bolted";
const DAMPING: &str = "Damping ratio -Re(s)/|s| of the damped eigenvalue matched (by MAC) to the mode of the same index; 0 for entries 5-6 when bolted";

const MM: Option<&str> = Some("mm");
const DEG: Option<&str> = Some("deg");

pub const VARIABLES: &[Variable] = &[
    param(Var::Speed, "speed", "m/s", Some("km/h"), 20.0 / 3.6, 0.0, None,
        "Vehicle speed over the road; 0 means the vehicle stands still"),
    Variable {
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
        description: "Coil current of both MRE mounts; tunable: a new value takes effect at the next fmi2DoStep",
    },
    choice(Var::Mount, "mount", &MOUNT_TYPE, 2, "Battery attachment: bolted (4 DOF) or on MRE dampers (6 DOF)"),
    choice(Var::MreParameterSet, "mre.parameterSet", &PARAMETER_SET_TYPE, 1,
        "MRE parameter set of Table 1 and the units it is read in"),
    Variable {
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
    },
    param(Var::RoadAmplitude, "road.amplitude", "m", MM, 0.035, 0.0, None,
        "Amplitude A of the sinusoidal road z_r(x) = A sin(2 pi x / wavelength)"),
    param(Var::RoadWavelength, "road.wavelength", "m", None, 2.0, 1e-6, None,
        "Wavelength of the sinusoidal road"),
    Variable {
        var: Var::SolverTolerance,
        name: "solver.tolerance",
        var_type: VarType::Real,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        start: Some(1e-10),
        min: Some(1e-14),
        max: Some(1e-3),
        unit: None,
        display_unit: None,
        description: "Relative error tolerance of the internal adaptive Dormand-Prince 5(4) integrator",
    },
    vehicle(Var::VehicleMs, "vehicle.m_s", "kg", 850.0, "Chassis (sprung) mass"),
    vehicle(Var::VehicleMu1, "vehicle.m_u1", "kg", 30.0, "Front wheel (unsprung) mass"),
    vehicle(Var::VehicleMu2, "vehicle.m_u2", "kg", 30.0, "Rear wheel (unsprung) mass"),
    vehicle(Var::VehicleMb, "vehicle.m_b", "kg", 200.0, "Battery pack mass"),
    vehicle(Var::VehicleIs, "vehicle.I_s", "kg.m2", 850.0 * 1.13 * 1.12,
        "Chassis pitch inertia; default m_s*l_f*l_r (not given in the paper)"),
    vehicle(Var::VehicleIb, "vehicle.I_b", "kg.m2", 200.0 * (1.5 * 1.5 + 0.2 * 0.2) / 12.0,
        "Battery pitch inertia; default a 1.5 m x 0.2 m box (not given in the paper)"),
    vehicle(Var::VehicleLf, "vehicle.l_f", "m", 1.13, "Distance from the chassis CG forward to the front wheel"),
    vehicle(Var::VehicleLr, "vehicle.l_r", "m", 1.12, "Distance from the chassis CG back to the rear wheel"),
    vehicle(Var::VehicleRf, "vehicle.r_f", "m", 0.887, "Distance from the chassis CG back to the front mount"),
    vehicle(Var::VehicleRr, "vehicle.r_r", "m", 1.392, "Distance from the chassis CG back to the rear mount"),
    vehicle(Var::VehicleR1, "vehicle.r_1", "m", 0.265, "Distance from the battery CG forward to its front attachment"),
    vehicle(Var::VehicleR2, "vehicle.r_2", "m", 0.265, "Distance from the battery CG back to its rear attachment"),
    vehicle(Var::VehicleKs1, "vehicle.k_s1", "N/m", 16_000.0, "Front suspension stiffness"),
    vehicle(Var::VehicleKs2, "vehicle.k_s2", "N/m", 16_000.0, "Rear suspension stiffness"),
    vehicle(Var::VehicleCs1, "vehicle.c_s1", "N.s/m", 2_500.0, "Front suspension damping"),
    vehicle(Var::VehicleCs2, "vehicle.c_s2", "N.s/m", 1_500.0, "Rear suspension damping"),
    vehicle(Var::VehicleKt1, "vehicle.k_t1", "N/m", 90_000.0, "Front tyre stiffness"),
    vehicle(Var::VehicleKt2, "vehicle.k_t2", "N/m", 160_000.0, "Rear tyre stiffness"),
    vehicle(Var::VehicleCt1, "vehicle.c_t1", "N.s/m", 180.0, "Front tyre damping"),
    vehicle(Var::VehicleCt2, "vehicle.c_t2", "N.s/m", 130.0, "Rear tyre damping"),
    output(Var::BatteryZ, "battery.z", "m", MM, "Battery CG vertical displacement from static equilibrium, up positive"),
    output(Var::BatteryV, "battery.v", "m/s", Some("mm/s"), "Battery CG vertical velocity, up positive"),
    output(Var::BatteryA, "battery.a", "m/s2", None, "Battery CG vertical acceleration (from the equations of motion)"),
    output(Var::BatteryTheta, "battery.theta", "rad", DEG, "Battery pitch angle, nose-down positive"),
    output(Var::BatteryOmega, "battery.omega", "rad/s", None, "Battery pitch rate, nose-down positive"),
    output(Var::ChassisZ, "chassis.z", "m", MM, "Chassis CG vertical displacement, up positive"),
    output(Var::ChassisV, "chassis.v", "m/s", Some("mm/s"), "Chassis CG vertical velocity, up positive"),
    output(Var::ChassisA, "chassis.a", "m/s2", None, "Chassis CG vertical acceleration (from the equations of motion)"),
    output(Var::ChassisTheta, "chassis.theta", "rad", DEG, "Chassis pitch angle, nose-down positive"),
    output(Var::WheelFrontZ, "wheel.front.z", "m", MM, "Front wheel vertical displacement, up positive"),
    output(Var::WheelRearZ, "wheel.rear.z", "m", MM, "Rear wheel vertical displacement, up positive"),
    output(Var::RoadFrontZ, "road.front.z", "m", MM, "Road height under the front tyre"),
    output(Var::RoadRearZ, "road.rear.z", "m", MM, "Road height under the rear tyre (0 until it reaches the sine)"),
    output(Var::MountFrontDeflection, "mount.front.deflection", "m", MM,
        "Front mount deflection: chassis attachment minus battery attachment (0 when bolted)"),
    output(Var::MountRearDeflection, "mount.rear.deflection", "m", MM,
        "Rear mount deflection: chassis attachment minus battery attachment (0 when bolted)"),
    output(Var::MountFrontDeflectionRate, "mount.front.deflectionRate", "m/s", Some("mm/s"),
        "Time derivative of the front mount deflection"),
    output(Var::MountRearDeflectionRate, "mount.rear.deflectionRate", "m/s", Some("mm/s"),
        "Time derivative of the rear mount deflection"),
    output(Var::MountFrontForce, "mount.front.force", "N",
        None, "Front mount force on the battery, upward positive (the bolt reaction when bolted)"),
    output(Var::MountRearForce, "mount.rear.force", "N",
        None, "Rear mount force on the battery, upward positive (the bolt reaction when bolted)"),
    output(Var::MountFrontCurrent, "mount.front.current", "A", None, "Coil current of the front mount (0 when bolted)"),
    output(Var::MountRearCurrent, "mount.rear.current", "A", None, "Coil current of the rear mount (0 when bolted)"),
    output(Var::MountPower, "mount.power", "W", None,
        "Power dissipated by the mounts: n_pad * sum c0 * deflectionRate^2"),
    output(Var::MountEnergy, "mount.energy", "J", None, "Energy dissipated by the mounts since the start"),
    mode(Var::ModesFrequency1, "modes.frequency[1]", "Hz", FREQUENCY),
    mode(Var::ModesFrequency2, "modes.frequency[2]", "Hz", FREQUENCY),
    mode(Var::ModesFrequency3, "modes.frequency[3]", "Hz", FREQUENCY),
    mode(Var::ModesFrequency4, "modes.frequency[4]", "Hz", FREQUENCY),
    mode(Var::ModesFrequency5, "modes.frequency[5]", "Hz", FREQUENCY),
    mode(Var::ModesFrequency6, "modes.frequency[6]", "Hz", FREQUENCY),
    mode(Var::ModesDampingRatio1, "modes.dampingRatio[1]", "1", DAMPING),
    mode(Var::ModesDampingRatio2, "modes.dampingRatio[2]", "1", DAMPING),
    mode(Var::ModesDampingRatio3, "modes.dampingRatio[3]", "1", DAMPING),
    mode(Var::ModesDampingRatio4, "modes.dampingRatio[4]", "1", DAMPING),
    mode(Var::ModesDampingRatio5, "modes.dampingRatio[5]", "1", DAMPING),
    mode(Var::ModesDampingRatio6, "modes.dampingRatio[6]", "1", DAMPING),
];

/// The variable with value reference `vr`, if there is one.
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

    #[test]
    fn table_position_is_value_reference() {
        for (i, v) in VARIABLES.iter().enumerate() {
            assert_eq!(v.vr() as usize, i, "{} is out of place", v.name);
        }
        assert_eq!(VARIABLES.len(), Var::ModesDampingRatio6 as usize + 1);
    }

    #[test]
    fn names_are_unique_and_described() {
        let mut seen = HashSet::new();
        for v in VARIABLES {
            assert!(seen.insert(v.name), "duplicate name {}", v.name);
            assert!(!v.description.is_empty(), "{} has no description", v.name);
        }
    }

    #[test]
    fn parameters_have_starts_within_bounds_and_units_exist() {
        for v in VARIABLES {
            if v.is_parameter() {
                let s = v.start.unwrap_or(f64::NAN);
                assert!(s.is_finite(), "{} needs a start", v.name);
                assert!(v.min.is_none_or(|m| s >= m) && v.max.is_none_or(|m| s <= m), "{}", v.name);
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
