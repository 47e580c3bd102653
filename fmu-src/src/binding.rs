//! Where the variable table meets the model: which field each value
//! reference reads or writes. The match statements are exhaustive over
//! parameters and outputs, and a test checks them against the table, so a
//! variable cannot be declared without being wired (or the other way round).

use crate::model::control::ControlMode;
use crate::model::inputs::Input;
use crate::model::linear::LinearModel;
use crate::model::parameters::RoadProfile;
use crate::model::road::bump::BumpShape;
use crate::model::segment::Depth;
use crate::model::{HalfCar, ModelParameters, Mount, Outputs, ParameterSet};
use model_description::{ModelInterface, Var};

/// The Real parameter behind `var`, if it is one.
pub fn real_parameter(p: &mut ModelParameters, var: Var) -> Option<&mut f64> {
    let v = &mut p.vehicle;
    let g = &mut p.gains;
    Some(match var {
        Var::ControlLambda => &mut g.lambda,
        Var::ControlK => &mut g.k,
        Var::ControlGamma => &mut g.gamma,
        Var::ControlBoundaryLayer => &mut g.boundary_layer,
        Var::ControlSigma1 => &mut g.sigma1,
        Var::ControlSigma2 => &mut g.sigma2,
        Var::ControlInitialMassRatio => &mut g.initial_mass_ratio,
        Var::ControlEpsilonH => &mut g.epsilon_h,
        Var::ControlCoilTimeConstant => &mut g.coil_time_constant,
        Var::Speed => &mut p.speed,
        Var::Current => &mut p.current,
        Var::RoadAmplitude => &mut p.road_amplitude,
        Var::RoadWavelength => &mut p.road_wavelength,
        Var::RoadIsoGd0 => &mut p.iso_gd0,
        Var::RoadIsoWaviness => &mut p.iso_waviness,
        Var::RoadIsoNMin => &mut p.iso_n_min,
        Var::RoadIsoNMax => &mut p.iso_n_max,
        Var::RoadBumpHeight => &mut p.bump_height,
        Var::RoadBumpLength => &mut p.bump_length,
        Var::RoadBumpPosition => &mut p.bump_position,
        Var::SolverTolerance => &mut p.tolerance,
        Var::VehicleMs => &mut v.m_s,
        Var::VehicleMu1 => &mut v.m_u1,
        Var::VehicleMu2 => &mut v.m_u2,
        Var::VehicleMb => &mut v.m_b,
        Var::VehicleIs => &mut v.i_s,
        Var::VehicleIb => &mut v.i_b,
        Var::VehicleLf => &mut v.l_f,
        Var::VehicleLr => &mut v.l_r,
        Var::VehicleRf => &mut v.r_f,
        Var::VehicleRr => &mut v.r_r,
        Var::VehicleR1 => &mut v.r_1,
        Var::VehicleR2 => &mut v.r_2,
        Var::VehicleKs1 => &mut v.k_s1,
        Var::VehicleKs2 => &mut v.k_s2,
        Var::VehicleCs1 => &mut v.c_s1,
        Var::VehicleCs2 => &mut v.c_s2,
        Var::VehicleKt1 => &mut v.k_t1,
        Var::VehicleKt2 => &mut v.k_t2,
        Var::VehicleCt1 => &mut v.c_t1,
        Var::VehicleCt2 => &mut v.c_t2,
        _ => return None,
    })
}

fn mount_value(m: Mount) -> i32 {
    match m {
        Mount::Bolted => 1,
        Mount::Mre => 2,
    }
}

/// The Integer or Enumeration parameter behind `var`, if it is one.
pub fn integer_parameter(p: &ModelParameters, var: Var) -> Option<i32> {
    match var {
        Var::Mount => Some(mount_value(p.mount)),
        Var::MreParameterSet => Some(p.parameter_set.value()),
        Var::MreNPad => Some(p.n_pad),
        Var::RoadSource => Some(if p.external_road { 2 } else { 1 }),
        Var::ControlMode => Some(p.control.value()),
        Var::RoadProfile => Some(p.road_profile.value()),
        Var::RoadIsoClass => Some(p.iso_class),
        Var::RoadIsoSeed => Some(p.iso_seed),
        Var::RoadBumpShape => Some(p.bump_shape.value()),
        _ => None,
    }
}

/// Writes an Integer or Enumeration parameter; the value has been checked
/// against the table (range, enumeration items) before.
pub fn set_integer_parameter(p: &mut ModelParameters, var: Var, value: i32) -> Result<(), String> {
    match var {
        Var::Mount => {
            p.mount = match value {
                1 => Mount::Bolted,
                2 => Mount::Mre,
                _ => return Err(format!("mount = {value} is not 1 (bolted) or 2 (mre)")),
            }
        }
        Var::MreParameterSet => {
            p.parameter_set =
                ParameterSet::from_value(value).ok_or_else(|| format!("mre.parameterSet = {value} is not 1, 2 or 3"))?
        }
        Var::MreNPad => p.n_pad = value,
        Var::RoadSource => p.external_road = value == 2,
        Var::ControlMode => {
            p.control =
                ControlMode::from_value(value).ok_or_else(|| format!("control.mode = {value} is not 1, 2 or 3"))?
        }
        Var::RoadProfile => {
            p.road_profile = RoadProfile::from_value(value)
                .ok_or_else(|| format!("road.profile = {value} is not 1 (sine), 2 (iso8608) or 3 (bump)"))?
        }
        Var::RoadIsoClass => p.iso_class = value,
        Var::RoadIsoSeed => p.iso_seed = value,
        Var::RoadBumpShape => {
            p.bump_shape = BumpShape::from_value(value)
                .ok_or_else(|| format!("road.bump.shape = {value} is not 1 (halfSine) or 2 (cosine)"))?
        }
        _ => return Err(format!("{var:?} is not an Integer parameter")),
    }
    Ok(())
}

/// The output behind `var`, if it is one.
#[inline]
pub fn output(o: &Outputs, var: Var) -> Option<f64> {
    output_reader(var).map(|read| read(o))
}

/// How to read `var` from the outputs, if it is one: resolved once per
/// variable when an instance is made, so that a read is one indirect call.
pub fn output_reader(var: Var) -> Option<fn(&Outputs) -> f64> {
    Some(match var {
        Var::BatteryZ => |o| o.battery[0],
        Var::BatteryV => |o| o.battery[1],
        Var::BatteryA => |o| o.battery[2],
        Var::BatteryTheta => |o| o.battery[3],
        Var::BatteryOmega => |o| o.battery[4],
        Var::BatteryAlpha => |o| o.battery[5],
        Var::ChassisZ => |o| o.chassis[0],
        Var::ChassisV => |o| o.chassis[1],
        Var::ChassisA => |o| o.chassis[2],
        Var::ChassisTheta => |o| o.chassis[3],
        Var::ChassisOmega => |o| o.chassis[4],
        Var::ChassisAlpha => |o| o.chassis[5],
        Var::WheelFrontZ => |o| o.wheel[0],
        Var::WheelRearZ => |o| o.wheel[1],
        Var::WheelFrontV => |o| o.wheel[2],
        Var::WheelRearV => |o| o.wheel[3],
        Var::WheelFrontA => |o| o.wheel[4],
        Var::WheelRearA => |o| o.wheel[5],
        Var::RoadFrontHeight => |o| o.road[0],
        Var::RoadRearHeight => |o| o.road[1],
        Var::RoadFrontHeightRate => |o| o.road_rate[0],
        Var::RoadRearHeightRate => |o| o.road_rate[1],
        Var::MountFrontDeflection => |o| o.mount_deflection[0],
        Var::MountRearDeflection => |o| o.mount_deflection[1],
        Var::MountFrontDeflectionRate => |o| o.mount_deflection_rate[0],
        Var::MountRearDeflectionRate => |o| o.mount_deflection_rate[1],
        Var::MountFrontForce => |o| o.mount_force[0],
        Var::MountRearForce => |o| o.mount_force[1],
        Var::MountFrontCurrent => |o| o.mount_current[0],
        Var::MountRearCurrent => |o| o.mount_current[1],
        Var::MountPower => |o| o.mount_power,
        Var::MountEnergy => |o| o.mount_energy,
        Var::ControlSurface => |o| o.control[0],
        Var::ControlForceDemand => |o| o.control[1],
        Var::ControlFrontCurrentCommand => |o| o.current_command[0],
        Var::ControlRearCurrentCommand => |o| o.current_command[1],
        Var::PackForce => |o| o.pack[0],
        Var::PackMoment => |o| o.pack[1],
        Var::ControlRhoHat => |o| o.controller[0],
        Var::ControlGHat1 => |o| o.controller[1],
        Var::ControlGHat2 => |o| o.controller[2],
        Var::ControlGHat3 => |o| o.controller[3],
        Var::ControlGHat4 => |o| o.controller[4],
        Var::ControlFrontCoilCurrent => |o| o.controller[5],
        Var::ControlRearCoilCurrent => |o| o.controller[6],
        Var::DerControlRhoHat => |o| o.controller_rates[0],
        Var::DerControlGHat1 => |o| o.controller_rates[1],
        Var::DerControlGHat2 => |o| o.controller_rates[2],
        Var::DerControlGHat3 => |o| o.controller_rates[3],
        Var::DerControlGHat4 => |o| o.controller_rates[4],
        Var::DerControlFrontCoilCurrent => |o| o.controller_rates[5],
        Var::DerControlRearCoilCurrent => |o| o.controller_rates[6],
        _ => return None,
    })
}

/// How deep the outputs must be computed to read `var` (model/segment.rs):
/// nothing for an output that is a state (read with Simulation::state_output).
pub fn output_depth(var: Var) -> Depth {
    match var {
        Var::BatteryZ
        | Var::BatteryV
        | Var::BatteryTheta
        | Var::BatteryOmega
        | Var::ChassisZ
        | Var::ChassisV
        | Var::ChassisTheta
        | Var::ChassisOmega
        | Var::WheelFrontZ
        | Var::WheelRearZ
        | Var::WheelFrontV
        | Var::WheelRearV
        | Var::MountEnergy
        | Var::ControlRhoHat
        | Var::ControlGHat1
        | Var::ControlGHat2
        | Var::ControlGHat3
        | Var::ControlGHat4
        | Var::ControlFrontCoilCurrent
        | Var::ControlRearCoilCurrent => Depth::Nothing,
        Var::DerControlRhoHat
        | Var::DerControlGHat1
        | Var::DerControlGHat2
        | Var::DerControlGHat3
        | Var::DerControlGHat4
        | Var::DerControlFrontCoilCurrent
        | Var::DerControlRearCoilCurrent => Depth::Rates,
        _ => Depth::Forces,
    }
}

/// The model's state slot behind a continuous-state quantity.
pub const fn state_index(var: Var) -> Option<usize> {
    use crate::model::half_car::{COIL, ENERGY, G_HAT, N_DOF, RHO_HAT, THETA_B, THETA_S, Z_B, Z_S, Z_U1, Z_U2};
    Some(match var {
        Var::WheelFrontZ => Z_U1,
        Var::WheelRearZ => Z_U2,
        Var::ChassisZ => Z_S,
        Var::ChassisTheta => THETA_S,
        Var::BatteryZ => Z_B,
        Var::BatteryTheta => THETA_B,
        Var::WheelFrontV => Z_U1 + N_DOF,
        Var::WheelRearV => Z_U2 + N_DOF,
        Var::ChassisV => Z_S + N_DOF,
        Var::ChassisOmega => THETA_S + N_DOF,
        Var::BatteryV => Z_B + N_DOF,
        Var::BatteryOmega => THETA_B + N_DOF,
        Var::MountEnergy => ENERGY,
        Var::ControlRhoHat => RHO_HAT,
        Var::ControlGHat1 => G_HAT,
        Var::ControlGHat2 => G_HAT + 1,
        Var::ControlGHat3 => G_HAT + 2,
        Var::ControlGHat4 => G_HAT + 3,
        Var::ControlFrontCoilCurrent => COIL[0],
        Var::ControlRearCoilCurrent => COIL[1],
        _ => return None,
    })
}

/// The model input behind an input quantity.
pub fn input(var: Var) -> Option<Input> {
    Some(match var {
        Var::RoadFrontZ => Input::RoadFrontZ,
        Var::RoadRearZ => Input::RoadRearZ,
        Var::RoadFrontV => Input::RoadFrontV,
        Var::RoadRearV => Input::RoadRearV,
        Var::MountFrontCurrentCommand => Input::CommandFront,
        Var::MountRearCurrentCommand => Input::CommandRear,
        Var::ChassisZ => Input::ChassisZ,
        Var::ChassisTheta => Input::ChassisTheta,
        Var::ChassisV => Input::ChassisV,
        Var::ChassisOmega => Input::ChassisOmega,
        Var::PackForce => Input::PackForce,
        Var::PackMoment => Input::PackMoment,
        _ => return None,
    })
}

/// Frequencies [Hz] and damping ratios of up to six modes, zero-padded
/// (the bolted model has four).
pub type ModeTable = [[f64; 6]; 2];

pub fn mode_table(car: &HalfCar) -> Result<ModeTable, String> {
    let modes = LinearModel::new(car)
        .modes()
        .ok_or("the mass matrix is not positive definite")?;
    let mut table = [[0.0; 6]; 2];
    for (i, m) in modes.iter().take(6).enumerate() {
        table[0][i] = m.frequency;
        table[1][i] = m.damping_ratio;
    }
    Ok(table)
}

/// The calculated parameter behind `var`, if it is one.
pub fn calculated(modes: &ModeTable, var: Var) -> Option<f64> {
    let (row, index) = match var {
        Var::ModesFrequency1 => (0, 0),
        Var::ModesFrequency2 => (0, 1),
        Var::ModesFrequency3 => (0, 2),
        Var::ModesFrequency4 => (0, 3),
        Var::ModesFrequency5 => (0, 4),
        Var::ModesFrequency6 => (0, 5),
        Var::ModesDampingRatio1 => (1, 0),
        Var::ModesDampingRatio2 => (1, 1),
        Var::ModesDampingRatio3 => (1, 2),
        Var::ModesDampingRatio4 => (1, 3),
        Var::ModesDampingRatio5 => (1, 4),
        Var::ModesDampingRatio6 => (1, 5),
        _ => return None,
    };
    Some(modes[row][index])
}

pub fn subsystem(model: &ModelInterface) -> crate::model::half_car::Subsystem {
    use crate::model::half_car::Subsystem;
    match model.kind {
        model_description::ModelKind::HalfCar => Subsystem::Full,
        model_description::ModelKind::Pack => Subsystem::Pack,
        model_description::ModelKind::Body => Subsystem::Body,
    }
}

/// Parameters at the table's start values: the FMU's defaults come from
/// the table, not from the model's `Default`.
pub fn parameters_from_table(model: &ModelInterface) -> Result<ModelParameters, String> {
    let mut p = ModelParameters {
        subsystem: subsystem(model),
        ..Default::default()
    };
    for v in model.variables.iter().filter(|v| v.is_parameter()) {
        let start = v.start.ok_or_else(|| format!("{} has no start value", v.name))?;
        if let Some(slot) = real_parameter(&mut p, v.var) {
            *slot = start;
        } else {
            set_integer_parameter(&mut p, v.var, start as i32)?;
        }
    }
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use model_description::{Causality, VarType, MODELS, VARIABLES};

    #[test]
    fn every_variable_is_wired_to_exactly_one_field_of_its_type() {
        let mut p = ModelParameters::default();
        let o = Outputs::default();
        let modes = [[0.0; 6]; 2];
        for model in MODELS {
            for v in model.variables {
                let real = real_parameter(&mut p, v.var).is_some();
                let int = integer_parameter(&p, v.var).is_some();
                let out = output(&o, v.var).is_some();
                let calc = calculated(&modes, v.var).is_some();
                let inp = input(v.var).is_some();
                let expected = match (v.causality, v.var_type) {
                    (Causality::Parameter, VarType::Real) => [true, false, false, false],
                    (Causality::Parameter, _) => [false, true, false, false],
                    (Causality::Output | Causality::Local, VarType::Real) => [false, false, true, false],
                    (Causality::CalculatedParameter, VarType::Real) => [false, false, false, true],
                    (Causality::Input, VarType::Real) => {
                        assert!(inp, "{} is not wired to a model input", v.name);
                        [false, false, out, false]
                    }
                    _ => panic!(
                        "{}: only Real inputs, outputs and calculated parameters are wired",
                        v.name
                    ),
                };
                assert_eq!([real, int, out, calc], expected, "{}: {}", model.identifier, v.name);
            }
        }
    }

    #[test]
    fn every_state_is_wired_to_its_own_slot_and_derivatives_to_theirs() {
        for model in MODELS {
            let mut slots: Vec<usize> = model.states().map(|(s, _)| state_index(s.var).unwrap()).collect();
            let n = slots.len();
            slots.sort();
            slots.dedup();
            assert_eq!(slots.len(), n, "{}: two states share a slot", model.identifier);
        }
        // The internal layout puts each velocity N_DOF after its position.
        use crate::model::half_car::N_DOF;
        for (position, velocity) in [
            (Var::ChassisZ, Var::ChassisV),
            (Var::BatteryTheta, Var::BatteryOmega),
            (Var::WheelRearZ, Var::WheelRearV),
        ] {
            assert_eq!(state_index(position).unwrap() + N_DOF, state_index(velocity).unwrap());
        }
    }

    #[test]
    fn a_read_at_its_depth_equals_the_full_computation() {
        use crate::model::{Simulation, Stepping};
        for model in MODELS {
            for mount in [Mount::Mre, Mount::Bolted] {
                let p = ModelParameters {
                    mount,
                    control: crate::model::control::ControlMode::SemiActive,
                    subsystem: subsystem(model),
                    ..Default::default()
                };
                let mut sim = Simulation::with_stepping(&p, 0.0, Stepping::CoSimulation).unwrap();
                sim.advance(0.7).unwrap();
                let full = sim.outputs();
                for depth in [Depth::Nothing, Depth::Forces, Depth::Rates] {
                    let mut shallow = Outputs::default();
                    sim.outputs_to(depth, &mut shallow);
                    for v in model
                        .variables
                        .iter()
                        .filter(|v| matches!(v.causality, Causality::Output | Causality::Local))
                    {
                        let a = match output_depth(v.var) {
                            // A state output is read from the state, at every depth.
                            Depth::Nothing => sim.state_output(state_index(v.var).unwrap()),
                            d if d <= depth => output(&shallow, v.var).unwrap(),
                            _ => continue,
                        };
                        let b = output(&full, v.var).unwrap();
                        assert_eq!(
                            a.to_bits(),
                            b.to_bits(),
                            "{}: {} at {depth:?}",
                            model.identifier,
                            v.name
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn position_inputs_are_extrapolated_by_the_velocity_the_table_names() {
        use crate::model::inputs::Inputs;
        for position in Var::ALL_POSITIONS {
            let velocity = position.extrapolated_by().unwrap();
            let mut inputs = Inputs::new(0.0);
            inputs.set(input(velocity).unwrap(), 2.0, 0.0);
            assert_eq!(
                inputs.at(input(position).unwrap(), 0.5),
                1.0,
                "{position:?} is not extrapolated by {velocity:?}"
            );
        }
    }

    #[test]
    fn table_start_values_are_the_model_defaults() {
        // The model's defaults come from the paper and docs/parameters.md; the table
        // must declare the same numbers.
        let from_table = parameters_from_table(&model_description::HALF_CAR).unwrap();
        let defaults = ModelParameters::default();
        assert_eq!(from_table.mount, defaults.mount);
        assert_eq!(from_table.parameter_set, defaults.parameter_set);
        assert_eq!(from_table.n_pad, defaults.n_pad);
        let (mut a, mut b) = (from_table.clone(), defaults.clone());
        for v in VARIABLES {
            if let (Some(x), Some(y)) = (
                real_parameter(&mut a, v.var).map(|r| *r),
                real_parameter(&mut b, v.var).map(|r| *r),
            ) {
                assert!((x - y).abs() <= 1e-15 * y.abs(), "{}: table {x}, model {y}", v.name);
            }
        }
    }
}
