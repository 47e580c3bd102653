//! Everything a user can set before a run and the checks that span more than
//! one value. The defaults (the paper's and docs/parameters.md's) are the variable
//! table's start values: `ModelParameters::default()` comes from the table.

use crate::error::{Error, Result};

use super::car::Car;
use super::control::{ControlMode, ControllerGains, CurrentRule};
use super::full_car::{FullCar, FullCarParameters};
use super::half_car::{HalfCar, Mount, Subsystem};
use super::mre::{ParameterSet, I_MAX};
use super::road::bump::{Bump, BumpShape};
use super::road::iso8608::{self, Iso8608, IsoParameters};
use super::road::sine::Sine;
use super::road::tracks::{BumpSides, TrackSettings, Tracks};
use super::road::{Profile, Road};
use super::tyre::TyreContact;
use super::vehicle::VehicleParameters;

/// Which profile the internal road has (docs/road.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RoadProfile {
    Sine,
    Iso8608,
    Bump,
}

impl RoadProfile {
    pub fn from_value(value: i32) -> Option<Self> {
        match value {
            1 => Some(Self::Sine),
            2 => Some(Self::Iso8608),
            3 => Some(Self::Bump),
            _ => None,
        }
    }

    pub fn value(self) -> i32 {
        match self {
            Self::Sine => 1,
            Self::Iso8608 => 2,
            Self::Bump => 3,
        }
    }
}

/// Which car: the half car (MRBDHalfCar, MRBDPack, HalfCarBody) or the full car
/// (MRBDFullCar).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CarLayout {
    Half,
    Full,
}

/// The pads' points on the battery (ξ, η) from its CG [m], as MRBDPack4 is given them (its
/// `pad.*.x`, `pad.*.y`); the full car's own are its geometry's.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PadPoints {
    pub front_left_x: f64,
    pub front_left_y: f64,
    pub front_right_x: f64,
    pub front_right_y: f64,
    pub rear_left_x: f64,
    pub rear_left_y: f64,
    pub rear_right_x: f64,
    pub rear_right_y: f64,
}

impl PadPoints {
    /// In corner order.
    pub fn points(&self) -> [[f64; 2]; 4] {
        [
            [self.front_left_x, self.front_left_y],
            [self.front_right_x, self.front_right_y],
            [self.rear_left_x, self.rear_left_y],
            [self.rear_right_x, self.rear_right_y],
        ]
    }
}

/// `road.iso.class` of a road whose G_d(n0) is `road.iso.Gd0`.
pub const ISO_CLASS_CUSTOM: i32 = 9;

#[derive(Debug, Clone, PartialEq)]
pub struct ModelParameters {
    /// Vehicle speed [m/s]
    pub speed: f64,
    /// Coil current of both mounts [A], in [0, I_MAX]
    pub current: f64,
    pub mount: Mount,
    pub parameter_set: ParameterSet,
    /// MRE pads per mount
    pub n_pad: i32,
    /// Factor on the pads' identified range for the validity monitors (model/validity.rs)
    pub mre_range_factor: f64,
    /// Road amplitude [m] and wavelength [m]
    pub road_amplitude: f64,
    pub road_wavelength: f64,
    pub road_profile: RoadProfile,
    /// ISO 8608 road: class 1 (A) … 8 (H), or ISO_CLASS_CUSTOM for
    /// `iso_gd0` [m³]; waviness [1], band [cycles/m], seed.
    pub iso_class: i32,
    pub iso_gd0: f64,
    pub iso_waviness: f64,
    pub iso_n_min: f64,
    pub iso_n_max: f64,
    pub iso_seed: i32,
    /// Bump: height, length and position of its start [m], shape.
    pub bump_height: f64,
    pub bump_length: f64,
    pub bump_position: f64,
    pub bump_shape: BumpShape,
    /// Relative tolerance of the integrator
    pub tolerance: f64,
    pub vehicle: VehicleParameters,
    /// The internal sine, or the road inputs.
    pub external_road: bool,
    pub control: ControlMode,
    pub gains: ControllerGains,
    /// Which FMU: the whole half-car, the body or the pack.
    pub subsystem: Subsystem,
    /// Whether the tyres can leave the road.
    pub tyre_contact: TyreContact,
    /// The half car or the full car.
    pub layout: CarLayout,
    /// The full car's own data (per-wheel values, tracks, roll inertias, the pads' lateral
    /// position); the bodies' masses, pitch inertias and lever arms are `vehicle`'s.
    pub full: FullCarParameters,
    /// The full car's roads: the right track's phase behind the left [rad], the right
    /// track's ISO 8608 seed, the tracks the bump lies on.
    pub phase_left_right: f64,
    pub iso_seed_right: i32,
    pub bump_sides: BumpSides,
    /// MRBDPack4's pad points on the battery.
    pub pads: PadPoints,
}

impl ModelParameters {
    /// A set whose values are placeholders, for the table to fill: the defaults,
    /// `ModelParameters::default()`, are the start values of the variable table
    /// (src/binding.rs), declared once with each variable.
    pub(crate) fn blank() -> Self {
        Self {
            speed: 0.0,
            current: 0.0,
            mount: Mount::Mre,
            parameter_set: ParameterSet::Optimized,
            n_pad: 0,
            mre_range_factor: 0.0,
            road_amplitude: 0.0,
            road_wavelength: 0.0,
            road_profile: RoadProfile::Sine,
            iso_class: 0,
            iso_gd0: 0.0,
            iso_waviness: 0.0,
            iso_n_min: 0.0,
            iso_n_max: 0.0,
            iso_seed: 0,
            bump_height: 0.0,
            bump_length: 0.0,
            bump_position: 0.0,
            bump_shape: BumpShape::HalfSine,
            tolerance: 0.0,
            vehicle: VehicleParameters::default(),
            external_road: false,
            control: ControlMode::Passive,
            gains: ControllerGains::default(),
            subsystem: Subsystem::Full,
            tyre_contact: TyreContact::Linear,
            layout: CarLayout::Half,
            full: FullCarParameters::default(),
            phase_left_right: 0.0,
            iso_seed_right: 0,
            bump_sides: BumpSides::Both,
            pads: PadPoints::default(),
        }
    }

    /// Checks the whole set; single values are range-checked when set.
    pub fn check(&self) -> Result<()> {
        self.vehicle.check()?;
        if self.layout == CarLayout::Full {
            self.full_car_parameters().check()?;
            if self.iso_seed_right < 0 {
                return Err(Error::Invalid(format!(
                    "road.iso.seedRight = {} must be >= 0",
                    self.iso_seed_right
                )));
            }
            if !(0.0..std::f64::consts::TAU).contains(&self.phase_left_right) {
                return Err(Error::PhaseLeftRight(self.phase_left_right));
            }
        }
        if !(self.speed >= 0.0 && self.speed.is_finite()) {
            return Err(Error::Invalid(format!("speed must be >= 0 m/s (got {})", self.speed)));
        }
        if !(0.0..=I_MAX).contains(&self.current) {
            return Err(Error::Invalid(format!(
                "current must be in [0, {I_MAX}] A (got {})",
                self.current
            )));
        }
        if self.n_pad < 1 {
            return Err(Error::Invalid(format!("mre.nPad must be >= 1 (got {})", self.n_pad)));
        }
        if !(self.road_wavelength > 0.0 && self.road_wavelength.is_finite()) {
            return Err(Error::Invalid(format!(
                "road.wavelength must be > 0 m (got {})",
                self.road_wavelength
            )));
        }
        self.check_road()?;
        if !(self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(Error::Invalid(format!(
                "solver.tolerance must be in (0, 1) (got {})",
                self.tolerance
            )));
        }
        let g = &self.gains;
        if !(g.boundary_layer > 0.0 && g.epsilon_h > 0.0 && g.coil_time_constant > 0.0 && g.initial_mass_ratio > 0.0) {
            return Err(Error::Invalid(
                "control.boundaryLayer, control.epsilonH, control.coilTimeConstant and \
                 control.initialMassRatio must be > 0"
                    .to_string(),
            ));
        }
        Ok(())
    }

    /// The parameters of the profile in use, together (each value's range is
    /// checked when it is set).
    fn check_road(&self) -> Result<()> {
        match self.road_profile {
            RoadProfile::Sine => Ok(()),
            RoadProfile::Iso8608 => {
                let (lo, hi) = (self.iso_n_min, self.iso_n_max);
                if !(lo > 0.0 && hi.is_finite() && hi > lo) {
                    return Err(Error::Invalid(format!(
                        "road.iso.nMin = {lo} 1/m and road.iso.nMax = {hi} 1/m: the band needs 0 < nMin < nMax"
                    )));
                }
                if hi / lo > iso8608::MAX_BAND_RATIO {
                    return Err(Error::Invalid(format!(
                        "road.iso.nMax / road.iso.nMin = {} is wider than 2^20 (20 octaves, {} lines)",
                        hi / lo,
                        iso8608::line_count(1.0, iso8608::MAX_BAND_RATIO)
                    )));
                }
                if self.iso_class != ISO_CLASS_CUSTOM && iso8608::class_roughness(self.iso_class).is_none() {
                    return Err(Error::Invalid(format!(
                        "road.iso.class = {} is not 1 (A) … 8 (H) or 9 (custom)",
                        self.iso_class
                    )));
                }
                if !(self.iso_gd0 >= 0.0 && self.iso_gd0.is_finite()) {
                    return Err(Error::Invalid(format!(
                        "road.iso.Gd0 = {} m3 must be >= 0",
                        self.iso_gd0
                    )));
                }
                if !self.iso_waviness.is_finite() || self.iso_seed < 0 {
                    return Err(Error::Invalid(format!(
                        "road.iso.waviness = {} must be finite and road.iso.seed = {} >= 0",
                        self.iso_waviness, self.iso_seed
                    )));
                }
                Ok(())
            }
            RoadProfile::Bump => {
                if !(self.bump_length > 0.0 && self.bump_length.is_finite()) {
                    return Err(Error::Invalid(format!(
                        "road.bump.length = {} m must be > 0",
                        self.bump_length
                    )));
                }
                if !(self.bump_position >= 0.0 && self.bump_position.is_finite()) {
                    return Err(Error::Invalid(format!(
                        "road.bump.position = {} m must be >= 0",
                        self.bump_position
                    )));
                }
                if !self.bump_height.is_finite() {
                    return Err(Error::Invalid(format!(
                        "road.bump.height = {} m is not finite",
                        self.bump_height
                    )));
                }
                Ok(())
            }
        }
    }

    /// G_d(n0) [m³] of the ISO 8608 road: the class's, or the one set.
    pub fn iso_gd0_in_use(&self) -> f64 {
        iso8608::class_roughness(self.iso_class).unwrap_or(self.iso_gd0)
    }

    /// The internal road these parameters describe.
    pub fn road(&self) -> Road {
        let wheelbase = self.vehicle.wheelbase();
        let profile = match self.road_profile {
            RoadProfile::Sine => Profile::Sine(Sine::new(self.road_amplitude, self.road_wavelength, wheelbase)),
            RoadProfile::Iso8608 => Profile::Iso8608(Iso8608::new(&self.iso_parameters(), wheelbase, self.speed)),
            RoadProfile::Bump => Profile::Bump(self.bump()),
        };
        Road {
            speed: self.speed,
            wheelbase,
            profile,
        }
    }

    /// The full car's data: its own, with the bodies and lever arms of `vehicle`.
    pub fn full_car_parameters(&self) -> FullCarParameters {
        let v = &self.vehicle;
        FullCarParameters {
            m_s: v.m_s,
            i_s: v.i_s,
            m_b: v.m_b,
            i_b: v.i_b,
            l_f: v.l_f,
            l_r: v.l_r,
            r_f: v.r_f,
            r_r: v.r_r,
            r_1: v.r_1,
            r_2: v.r_2,
            suspension_travel: v.suspension_travel,
            ..self.full
        }
    }

    /// The full car's two tracks (docs/full-car.md, "Roads").
    pub fn tracks(&self) -> Result<Tracks> {
        Tracks::new(&TrackSettings {
            profile: self.road_profile,
            amplitude: self.road_amplitude,
            wavelength: self.road_wavelength,
            phase_left_right: self.phase_left_right,
            iso: self.iso_parameters(),
            iso_seed_right: u64::try_from(self.iso_seed_right).unwrap_or(0),
            bump: self.bump(),
            bump_sides: self.bump_sides,
            speed: self.speed,
            wheelbase: self.vehicle.wheelbase(),
        })
    }

    fn iso_parameters(&self) -> IsoParameters {
        IsoParameters {
            roughness: self.iso_gd0_in_use(),
            waviness: self.iso_waviness,
            n_min: self.iso_n_min,
            n_max: self.iso_n_max,
            seed: u64::try_from(self.iso_seed).unwrap_or(0),
        }
    }

    fn bump(&self) -> Bump {
        Bump {
            height: self.bump_height,
            length: self.bump_length,
            position: self.bump_position,
            shape: self.bump_shape,
        }
    }

    /// The car these parameters describe, at `self.current`, with its road.
    pub fn car(&self) -> Result<Car> {
        Ok(match self.layout {
            CarLayout::Half => Car::Half(self.half_car()),
            CarLayout::Full => Car::Full {
                car: self.full_car(),
                tracks: self.tracks()?,
            },
        })
    }

    /// The full car these parameters describe, at `self.current` (its roads are `tracks`).
    pub fn full_car(&self) -> FullCar {
        let mre = self.parameter_set.at_current(self.current);
        let vehicle = self.full_car_parameters();
        FullCar {
            vehicle,
            mount: self.mount,
            n_pad: f64::from(self.n_pad),
            mre: [mre; 4],
            current: self.current,
            subsystem: self.subsystem,
            control: self.control,
            gains: self.gains,
            rule: CurrentRule::new(self.parameter_set),
            bolted_battery_states: false,
            contact: self.tyre_contact,
            static_load: vehicle.static_tyre_loads(self.mount == Mount::Bolted),
            // The pack alone is given its pads' points; the whole car has its geometry's.
            battery_pads: match self.subsystem {
                Subsystem::Pack => self.pads.points(),
                _ => vehicle.battery_pad_points(),
            },
        }
    }

    /// The mechanical system these parameters describe, at `self.current`.
    pub fn half_car(&self) -> HalfCar {
        let mre = self.parameter_set.at_current(self.current);
        HalfCar {
            vehicle: self.vehicle,
            mount: self.mount,
            n_pad: f64::from(self.n_pad),
            mre: [mre, mre],
            current: self.current,
            road: self.road(),
            subsystem: self.subsystem,
            control: self.control,
            gains: self.gains,
            rule: CurrentRule::new(self.parameter_set),
            bolted_battery_states: false,
            contact: self.tyre_contact,
            static_load: self.static_tyre_loads(),
        }
    }

    /// The static loads [N] on the front and rear tyre (docs/model.md, "Static loads").
    /// HalfCarBody has no battery parameters: the pack's at their defaults, which is
    /// what MRBDPack carries unless told otherwise.
    pub fn static_tyre_loads(&self) -> [f64; 2] {
        self.vehicle.static_tyre_loads(self.mount == Mount::Bolted)
    }
}
