//! SI units used by the variables, with their base-unit exponents and the
//! display units offered to users (`<UnitDefinitions>`).

/// Exponents of the SI base units, in the order of FMI's `<BaseUnit>`
/// attributes: kg, m, s, A, K, mol, cd, rad.
pub type BaseUnit = [i8; 8];

pub struct DisplayUnit {
    pub name: &'static str,
    /// value_in_display_unit = factor · value_in_unit
    pub factor: f64,
}

pub struct Unit {
    pub name: &'static str,
    pub base: BaseUnit,
    pub display: &'static [DisplayUnit],
}

const fn base(kg: i8, m: i8, s: i8, a: i8, rad: i8) -> BaseUnit {
    [kg, m, s, a, 0, 0, 0, rad]
}

const DEG: DisplayUnit = DisplayUnit {
    name: "deg",
    factor: 180.0 / std::f64::consts::PI,
};

pub const UNITS: &[Unit] = &[
    Unit {
        name: "m",
        base: base(0, 1, 0, 0, 0),
        display: &[DisplayUnit {
            name: "mm",
            factor: 1000.0,
        }],
    },
    Unit {
        name: "m/s",
        base: base(0, 1, -1, 0, 0),
        display: &[
            DisplayUnit {
                name: "km/h",
                factor: 3.6,
            },
            DisplayUnit {
                name: "mm/s",
                factor: 1000.0,
            },
        ],
    },
    Unit {
        name: "m/s2",
        base: base(0, 1, -2, 0, 0),
        display: &[],
    },
    Unit {
        name: "rad",
        base: base(0, 0, 0, 0, 1),
        display: &[DEG],
    },
    Unit {
        name: "rad/s",
        base: base(0, 0, -1, 0, 1),
        display: &[],
    },
    Unit {
        name: "A",
        base: base(0, 0, 0, 1, 0),
        display: &[],
    },
    Unit {
        name: "N",
        base: base(1, 1, -2, 0, 0),
        display: &[],
    },
    Unit {
        name: "W",
        base: base(1, 2, -3, 0, 0),
        display: &[],
    },
    Unit {
        name: "J",
        base: base(1, 2, -2, 0, 0),
        display: &[],
    },
    Unit {
        name: "kg",
        base: base(1, 0, 0, 0, 0),
        display: &[],
    },
    Unit {
        name: "kg.m2",
        base: base(1, 2, 0, 0, 0),
        display: &[],
    },
    Unit {
        name: "N/m",
        base: base(1, 0, -2, 0, 0),
        display: &[],
    },
    Unit {
        name: "N.s/m",
        base: base(1, 0, -1, 0, 0),
        display: &[],
    },
    Unit {
        name: "Hz",
        base: base(0, 0, -1, 0, 0),
        display: &[],
    },
    Unit {
        name: "1",
        base: base(0, 0, 0, 0, 0),
        display: &[],
    },
    Unit {
        name: "1/s",
        base: base(0, 0, -1, 0, 0),
        display: &[],
    },
    Unit {
        name: "s",
        base: base(0, 0, 1, 0, 0),
        display: &[DisplayUnit {
            name: "ms",
            factor: 1000.0,
        }],
    },
    Unit {
        name: "N.m",
        base: base(1, 2, -2, 0, 0),
        display: &[],
    },
    Unit {
        name: "N2",
        base: base(2, 2, -4, 0, 0),
        display: &[],
    },
    // control.sigma1: rho_hat' [1/(kg.s)] = sigma1 * S [m/s] * U [m/s2] / rho_hat [1/kg]
    Unit {
        name: "s2/(kg2.m2)",
        base: base(-2, -2, 2, 0, 0),
        display: &[],
    },
    Unit {
        name: "rad/s2",
        base: base(0, 0, -2, 0, 1),
        display: &[],
    },
    Unit {
        name: "A/s",
        base: base(0, 0, -1, 1, 0),
        display: &[],
    },
    // The controller's estimates and their rates: rho_hat ~ 1/m_b, g_hat.phi in m/s2.
    Unit {
        name: "1/kg",
        base: base(-1, 0, 0, 0, 0),
        display: &[],
    },
    Unit {
        name: "1/(kg.s)",
        base: base(-1, 0, -1, 0, 0),
        display: &[],
    },
    Unit {
        name: "1/s2",
        base: base(0, 0, -2, 0, 0),
        display: &[],
    },
    Unit {
        name: "1/s3",
        base: base(0, 0, -3, 0, 0),
        display: &[],
    },
    Unit {
        name: "m/(s.rad)",
        base: base(0, 1, -1, 0, -1),
        display: &[],
    },
    Unit {
        name: "m/(s2.rad)",
        base: base(0, 1, -2, 0, -1),
        display: &[],
    },
    Unit {
        name: "m/(s3.rad)",
        base: base(0, 1, -3, 0, -1),
        display: &[],
    },
    // The ISO 8608 road: G_d(n0) (tables in 1e-6 m3 = cm3) and spatial frequencies [cycles/m].
    Unit {
        name: "m3",
        base: base(0, 3, 0, 0, 0),
        display: &[DisplayUnit {
            name: "cm3",
            factor: 1e6,
        }],
    },
    Unit {
        name: "1/m",
        base: base(0, -1, 0, 0, 0),
        display: &[],
    },
];

pub fn unit(name: &str) -> Option<&'static Unit> {
    UNITS.iter().find(|u| u.name == name)
}
