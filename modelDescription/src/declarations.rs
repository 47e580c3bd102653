//! The one declaration of every variable of the three FMUs.
//!
//! An entry is the whole truth of a variable:
//!
//! ```text
//! var RoadIsoWaviness [HalfCar 108, Body 37] real(iso_waviness)
//!     = param("road.iso.waviness", "Waviness w of G_d(n) = G_d(n0) (n/n0)^-w (ISO 8608: 2)")
//!         .unit("1").start(2.0).min(0.0).max(5.0);
//! ```
//!
//! - `var RoadIsoWaviness`: the quantity ([`crate::Var`], in this order: for
//!   MRBDHalfCar the order is the value-reference order).
//! - `[HalfCar 108, Body 37]`: the FMUs that have it and its value reference in
//!   each. Value references never change: a new variable takes the next free one.
//! - `real(iso_waviness)`: where the FMU binary finds it (fmu-src/src/binding.rs):
//!   `real(path)` / `integer(field)` / `choice(field)` / `switch(field)` for a field
//!   of `ModelParameters`; `output(field[i])` (computed with the forces),
//!   `rate(field[i])` (with the rates), `state(field[i], SLOT)` (a continuous
//!   state, read from slot `SLOT` of the state vector) for a field of `Outputs`;
//!   `input(Input)` for a model input; `mode(row, index)` for a linear-analysis
//!   result; `derived(function)` for a parameter calculated from the others by
//!   `function` of fmu-src/src/binding.rs. A quantity can have several (the chassis motion is a state of the
//!   half-car and an input of the pack).
//! - `= param(...)...`: the row: name, description, unit, start, bounds,
//!   dependencies and the state it is the derivative of (src/variables.rs has the
//!   builders).
//!
//! `view` entries give a quantity another row in other FMUs (MRBDPack's chassis
//! inputs, HalfCarBody's pack load); they reuse the quantity's binding.
//!
//! The list is a macro so that both crates read the same entries: the table
//! (src/variables.rs) and the FMU binary's accessors (fmu-src/src/binding.rs) are
//! written from it by a callback macro each. The tables are checked at compile
//! time (value references unique and complete in each FMU),
//! and the accessors' matches are exhaustive over [`crate::Var`].

/// Calls `$callback! { entries }` with every declaration (see the module docs).
#[macro_export]
macro_rules! with_declared_variables {
    ($callback:ident) => {
        $callback! {
            var Speed [HalfCar 0, Body 0, FullCar 0, FullBody 0] real(speed)
                = param("speed", "Vehicle speed over the road; 0 means the vehicle stands still")
                    .unit("m/s").display("km/h").start(20.0 / 3.6).min(0.0);
            var Current [HalfCar 1, Pack 0, FullCar 1, Pack4 0] real(current)
                = param(
                    "current",
                    "Coil current of both MRE mounts when control.mode = passive; tunable: a new value acts at once on the mount forces",
                )
                    .unit("A").start(2.0).min(0.0).max(2.0).tunable();
            var Mount [HalfCar 2, FullCar 2] choice(mount)
                = choice("mount", &MOUNT_TYPE, 2, "Battery attachment: bolted (4 DOF) or on MRE dampers (6 DOF)");
            var MreParameterSet [HalfCar 3, Pack 1, FullCar 3, Pack4 1] choice(parameter_set)
                = choice(
                    "mre.parameterSet",
                    &PARAMETER_SET_TYPE,
                    1,
                    "MRE parameter set of Table 1 and the units it is read in",
                );
            var MreNPad [HalfCar 4, Pack 2] integer(n_pad)
                = integer("mre.nPad", "MRE pads per mount (the paper's four corner dampers lumped left and right)")
                    .start(2.0).min(1.0);
            var RoadAmplitude [HalfCar 5, Body 1, FullCar 5, FullBody 1] real(road_amplitude)
                = param(
                    "road.amplitude",
                    "Amplitude A of the sinusoidal road z_r(x) = A sin(2 pi x / wavelength) (road.profile = sine)",
                )
                    .unit("m").display("mm").start(0.035).min(0.0);
            var RoadWavelength [HalfCar 6, Body 2, FullCar 6, FullBody 2] real(road_wavelength)
                = param("road.wavelength", "Wavelength of the sinusoidal road (road.profile = sine)")
                    .unit("m").start(2.0).min(1e-6);
            var SolverTolerance [HalfCar 7, Pack 3, Body 3, FullCar 7, Pack4 3, FullBody 3] real(tolerance)
                = param(
                    "solver.tolerance",
                    "Relative error tolerance of the internal adaptive Dormand-Prince 5(4) integrator",
                )
                    .start(1e-8).min(1e-14).max(1e-3);
            var VehicleMs [HalfCar 8, Body 4, FullCar 8, FullBody 4] real(vehicle.m_s)
                = vehicle("vehicle.m_s", "kg", 850.0, "Chassis (sprung) mass");
            var VehicleMu1 [HalfCar 9, Body 5] real(vehicle.m_u1)
                = vehicle("vehicle.m_u1", "kg", 30.0, "Front wheel (unsprung) mass");
            var VehicleMu2 [HalfCar 10, Body 6] real(vehicle.m_u2)
                = vehicle("vehicle.m_u2", "kg", 30.0, "Rear wheel (unsprung) mass");
            var VehicleMb [HalfCar 11, Pack 4, FullCar 9, Pack4 4] real(vehicle.m_b)
                = vehicle("vehicle.m_b", "kg", 200.0, "Battery pack mass");
            var VehicleIs [HalfCar 12, Body 7, FullCar 10, FullBody 5] real(vehicle.i_s)
                = vehicle(
                    "vehicle.I_s",
                    "kg.m2",
                    850.0 * 1.13 * 1.12,
                    "Chassis pitch inertia; default m_s*l_f*l_r (not given in the paper)",
                );
            var VehicleIb [HalfCar 13, Pack 5, FullCar 11, Pack4 5] real(vehicle.i_b)
                = vehicle(
                    "vehicle.I_b",
                    "kg.m2",
                    200.0 * (1.5 * 1.5 + 0.2 * 0.2) / 12.0,
                    "Battery pitch inertia; default a 1.5 m x 0.2 m box (not given in the paper)",
                );
            var VehicleLf [HalfCar 14, Body 8, FullCar 12, FullBody 7] real(vehicle.l_f)
                = vehicle("vehicle.l_f", "m", 1.13, "Distance from the chassis CG forward to the front wheel");
            var VehicleLr [HalfCar 15, Body 9, FullCar 13, FullBody 8] real(vehicle.l_r)
                = vehicle("vehicle.l_r", "m", 1.12, "Distance from the chassis CG back to the rear wheel");
            var VehicleRf [HalfCar 16, Pack 6, FullCar 14, FullBody 11] real(vehicle.r_f)
                = vehicle("vehicle.r_f", "m", 0.887, "Distance from the chassis CG back to the front mount");
            var VehicleRr [HalfCar 17, Pack 7, FullCar 15, FullBody 12] real(vehicle.r_r)
                = vehicle("vehicle.r_r", "m", 1.392, "Distance from the chassis CG back to the rear mount");
            var VehicleR1 [HalfCar 18, Pack 8, FullCar 16] real(vehicle.r_1)
                = vehicle("vehicle.r_1", "m", 0.265, "Distance from the battery CG forward to its front attachment");
            var VehicleR2 [HalfCar 19, Pack 9, FullCar 17] real(vehicle.r_2)
                = vehicle("vehicle.r_2", "m", 0.265, "Distance from the battery CG back to its rear attachment");
            var VehicleKs1 [HalfCar 20, Body 10] real(vehicle.k_s1)
                = vehicle("vehicle.k_s1", "N/m", 16_000.0, "Front suspension stiffness");
            var VehicleKs2 [HalfCar 21, Body 11] real(vehicle.k_s2)
                = vehicle("vehicle.k_s2", "N/m", 16_000.0, "Rear suspension stiffness");
            var VehicleCs1 [HalfCar 22, Body 12] real(vehicle.c_s1)
                = vehicle("vehicle.c_s1", "N.s/m", 2_500.0, "Front suspension damping");
            var VehicleCs2 [HalfCar 23, Body 13] real(vehicle.c_s2)
                = vehicle("vehicle.c_s2", "N.s/m", 1_500.0, "Rear suspension damping");
            var VehicleKt1 [HalfCar 24, Body 14] real(vehicle.k_t1)
                = vehicle("vehicle.k_t1", "N/m", 90_000.0, "Front tyre stiffness");
            var VehicleKt2 [HalfCar 25, Body 15] real(vehicle.k_t2)
                = vehicle("vehicle.k_t2", "N/m", 160_000.0, "Rear tyre stiffness");
            var VehicleCt1 [HalfCar 26, Body 16] real(vehicle.c_t1)
                = vehicle("vehicle.c_t1", "N.s/m", 180.0, "Front tyre damping");
            var VehicleCt2 [HalfCar 27, Body 17] real(vehicle.c_t2)
                = vehicle("vehicle.c_t2", "N.s/m", 130.0, "Rear tyre damping");
            var BatteryZ [HalfCar 28, Pack 28] state(battery[0], Z_B)
                = output("battery.z", "m", MM, "Battery CG vertical displacement from static equilibrium, up positive")
                    .depending_on(&[Var::BatteryZ]).and_when_bolted(&[Var::ChassisZ, Var::ChassisTheta]).state(STATE_SCALE);
            var BatteryV [HalfCar 29, Pack 29] state(battery[1], Z_B + N_DOF)
                = output("battery.v", "m/s", Some("mm/s"), "Battery CG vertical velocity, up positive")
                    .depending_on(&[Var::BatteryV])
                    .and_when_bolted(&[Var::ChassisV, Var::ChassisOmega])
                    .derivative_of(Var::BatteryZ)
                    .state(STATE_SCALE);
            var BatteryA [HalfCar 30, Pack 30] output(battery[2])
                = output("battery.a", "m/s2", None, "Battery CG vertical acceleration (from the equations of motion)")
                    .depending_on(MECHANICS).derivative_of(Var::BatteryV);
            var BatteryTheta [HalfCar 31, Pack 31] state(battery[3], THETA_B)
                = output("battery.theta", "rad", DEG, "Battery pitch angle, nose-down positive")
                    .depending_on(&[Var::BatteryTheta]).and_when_bolted(&[Var::ChassisTheta]).state(STATE_SCALE);
            var BatteryOmega [HalfCar 32, Pack 32] state(battery[4], THETA_B + N_DOF)
                = output("battery.omega", "rad/s", None, "Battery pitch rate, nose-down positive")
                    .depending_on(&[Var::BatteryOmega])
                    .and_when_bolted(&[Var::ChassisOmega])
                    .derivative_of(Var::BatteryTheta)
                    .state(STATE_SCALE);
            var ChassisZ [HalfCar 33, Body 20] state(chassis[0], Z_S) input(ChassisZ)
                = output("chassis.z", "m", MM, "Chassis CG vertical displacement, up positive")
                    .depending_on(&[Var::ChassisZ]).state(STATE_SCALE);
            var ChassisV [HalfCar 34, Body 22] state(chassis[1], Z_S + N_DOF) input(ChassisV)
                = output("chassis.v", "m/s", Some("mm/s"), "Chassis CG vertical velocity, up positive")
                    .depending_on(&[Var::ChassisV]).derivative_of(Var::ChassisZ).state(STATE_SCALE);
            var ChassisA [HalfCar 35, Body 24] output(chassis[2])
                = output("chassis.a", "m/s2", None, "Chassis CG vertical acceleration (from the equations of motion)")
                    .depending_on(CHASSIS_HEAVE_LOADS).derivative_of(Var::ChassisV);
            var ChassisTheta [HalfCar 36, Body 21] state(chassis[3], THETA_S) input(ChassisTheta)
                = output("chassis.theta", "rad", DEG, "Chassis pitch angle, nose-down positive")
                    .depending_on(&[Var::ChassisTheta]).state(STATE_SCALE);
            var WheelFrontZ [HalfCar 37, Body 25] state(wheel[0], Z_U1)
                = output("wheel.front.z", "m", MM, "Front wheel vertical displacement, up positive")
                    .depending_on(&[Var::WheelFrontZ]).state(STATE_SCALE);
            var WheelRearZ [HalfCar 38, Body 26] state(wheel[1], Z_U2)
                = output("wheel.rear.z", "m", MM, "Rear wheel vertical displacement, up positive")
                    .depending_on(&[Var::WheelRearZ]).state(STATE_SCALE);
            var RoadFrontHeight [HalfCar 39, Body 27] output(road[0])
                = output(
                    "road.front.height",
                    "m",
                    MM,
                    "Road height under the front tyre as the model uses it (the profile, or the extrapolated input)",
                )
                    .depending_on(&[Var::RoadFrontZ]);
            var RoadRearHeight [HalfCar 40, Body 28] output(road[1])
                = output(
                    "road.rear.height",
                    "m",
                    MM,
                    "Road height under the rear tyre as the model uses it (0 until the rear tyre reaches the road)",
                )
                    .depending_on(&[Var::RoadRearZ]);
            var MountFrontDeflection [HalfCar 41, Pack 33] output(mount_deflection[0])
                = output(
                    "mount.front.deflection",
                    "m",
                    MM,
                    "Front mount deflection: chassis attachment minus battery attachment (0 when bolted)",
                )
                    .depending_on(MOUNT_DEFLECTIONS);
            var MountRearDeflection [HalfCar 42, Pack 34] output(mount_deflection[1])
                = output(
                    "mount.rear.deflection",
                    "m",
                    MM,
                    "Rear mount deflection: chassis attachment minus battery attachment (0 when bolted)",
                )
                    .depending_on(MOUNT_DEFLECTIONS);
            var MountFrontDeflectionRate [HalfCar 43, Pack 35] output(mount_deflection_rate[0])
                = output("mount.front.deflectionRate", "m/s", Some("mm/s"), "Time derivative of the front mount deflection")
                    .depending_on(MOUNT_RATES);
            var MountRearDeflectionRate [HalfCar 44, Pack 36] output(mount_deflection_rate[1])
                = output("mount.rear.deflectionRate", "m/s", Some("mm/s"), "Time derivative of the rear mount deflection")
                    .depending_on(MOUNT_RATES);
            var MountFrontForce [HalfCar 45, Pack 37] output(mount_force[0])
                = output(
                    "mount.front.force",
                    "N",
                    None,
                    "Front mount force on the battery, upward positive (the bolt reaction when bolted)",
                )
                    .depending_on(FRONT_MOUNT_LOAD);
            var MountRearForce [HalfCar 46, Pack 38] output(mount_force[1])
                = output(
                    "mount.rear.force",
                    "N",
                    None,
                    "Rear mount force on the battery, upward positive (the bolt reaction when bolted)",
                )
                    .depending_on(REAR_MOUNT_LOAD);
            var MountFrontCurrent [HalfCar 47, Pack 39] output(mount_current[0])
                = output("mount.front.current", "A", None, "Coil current of the front mount (0 when bolted)")
                    .depending_on(&[Var::ControlFrontCoilCurrent]);
            var MountRearCurrent [HalfCar 48, Pack 40] output(mount_current[1])
                = output("mount.rear.current", "A", None, "Coil current of the rear mount (0 when bolted)")
                    .depending_on(&[Var::ControlRearCoilCurrent]);
            var MountPower [HalfCar 49, Pack 41] output(mount_power)
                = output("mount.power", "W", None, "Power dissipated by the mounts: n_pad * sum c0 * deflectionRate^2")
                    .depending_on(MOUNT_POWER_DEPENDS).derivative_of(Var::MountEnergy);
            var MountEnergy [HalfCar 50, Pack 42] state(mount_energy, ENERGY)
                = output("mount.energy", "J", None, "Energy dissipated by the mounts since the start")
                    .min(0.0).depending_on(&[Var::MountEnergy]).state(STATE_SCALE);
            var ModesFrequency1 [HalfCar 51] mode(0, 0)
                = mode("modes.frequency[1]", "Hz", FREQUENCY);
            var ModesFrequency2 [HalfCar 52] mode(0, 1)
                = mode("modes.frequency[2]", "Hz", FREQUENCY);
            var ModesFrequency3 [HalfCar 53] mode(0, 2)
                = mode("modes.frequency[3]", "Hz", FREQUENCY);
            var ModesFrequency4 [HalfCar 54] mode(0, 3)
                = mode("modes.frequency[4]", "Hz", FREQUENCY);
            var ModesFrequency5 [HalfCar 55] mode(0, 4)
                = mode("modes.frequency[5]", "Hz", FREQUENCY);
            var ModesFrequency6 [HalfCar 56] mode(0, 5)
                = mode("modes.frequency[6]", "Hz", FREQUENCY);
            var ModesDampingRatio1 [HalfCar 57] mode(1, 0)
                = mode("modes.dampingRatio[1]", "1", DAMPING);
            var ModesDampingRatio2 [HalfCar 58] mode(1, 1)
                = mode("modes.dampingRatio[2]", "1", DAMPING);
            var ModesDampingRatio3 [HalfCar 59] mode(1, 2)
                = mode("modes.dampingRatio[3]", "1", DAMPING);
            var ModesDampingRatio4 [HalfCar 60] mode(1, 3)
                = mode("modes.dampingRatio[4]", "1", DAMPING);
            var ModesDampingRatio5 [HalfCar 61] mode(1, 4)
                = mode("modes.dampingRatio[5]", "1", DAMPING);
            var ModesDampingRatio6 [HalfCar 62] mode(1, 5)
                = mode("modes.dampingRatio[6]", "1", DAMPING);
            var RoadSource [HalfCar 63, FullCar 33] switch(external_road)
                = choice("road.source", &ROAD_SOURCE_TYPE, 1, "What drives the tyres: the internal sine or the road.* inputs");
            var ControlMode [HalfCar 64, Pack 10, FullCar 34, Pack4 15] choice(control)
                = choice(
                    "control.mode",
                    &CONTROL_MODE_TYPE,
                    1,
                    "Source of the coil currents: the parameter current, the semi-active controller, or the inputs",
                );
            var ControlLambda [HalfCar 65, Pack 11, FullCar 35, Pack4 16] real(gains.lambda)
                = param("control.lambda", "Sliding surface slope lambda_ss: S = battery.v + lambda_ss * battery.z")
                    .unit("1/s").start(10.0).min(0.0).tunable();
            var ControlK [HalfCar 66, Pack 12, FullCar 36, Pack4 17] real(gains.k)
                = param("control.k", "Surface feedback gain k of U")
                    .unit("1/s").start(10.0).min(0.0).tunable();
            var ControlGamma [HalfCar 67, Pack 13, FullCar 37, Pack4 18] real(gains.gamma)
                = param("control.Gamma", "Switching gain Gamma of the tanh(S/boundaryLayer) term of U")
                    .unit("m/s2").start(1.0).min(0.0).tunable();
            var ControlBoundaryLayer [HalfCar 68, Pack 14, FullCar 38, Pack4 19] real(gains.boundary_layer)
                = param("control.boundaryLayer", "Boundary layer phi_bl of the switching term")
                    .unit("m/s").start(0.01).min(1e-9).tunable();
            var ControlSigma1 [HalfCar 69, Pack 15, FullCar 39, Pack4 20] real(gains.sigma1)
                = param("control.sigma1", "Adaptation rate of rho_hat (rho_hat' = -sigma1*S*U/rho_hat, SI units)")
                    .unit("s2/(kg2.m2)").start(1e-7).min(0.0).tunable();
            var ControlSigma2 [HalfCar 70, Pack 16, FullCar 40, Pack4 21] real(gains.sigma2)
                = param("control.sigma2", "Adaptation rate of g_hat (g_hat' = sigma2*S*phi, SI units)")
                    .start(1.0).min(0.0).tunable();
            var ControlInitialMassRatio [HalfCar 71, Pack 17, FullCar 41, Pack4 22] real(gains.initial_mass_ratio)
                = param("control.initialMassRatio", "rho_hat(0) = 1/(initialMassRatio * m_b); rho_hat is kept >= 0.2/m_b")
                    .unit("1").start(1.2).min(1e-3).tunable();
            var ControlEpsilonH [HalfCar 72, Pack 18, FullCar 42, Pack4 23] real(gains.epsilon_h)
                = param("control.epsilonH", "Smoothing of the on-off law: H(u) = (1 + tanh(u/epsilonH))/2")
                    .unit("N2").start(1e3).min(1e-12).tunable();
            var ControlCoilTimeConstant [HalfCar 73, Pack 19, FullCar 43, Pack4 24] real(gains.coil_time_constant)
                = param(
                    "control.coilTimeConstant",
                    "Coil lag tau_coil: tau_coil * I' = I_cmd - I (semiActive and external modes)",
                )
                    .unit("s").start(0.01).min(1e-5).tunable();
            var ControlAdaptation [HalfCar 118, Pack 62, FullCar 44, Pack4 25] choice(gains.adaptation)
                = choice(
                    "control.adaptation",
                    &ADAPTATION_TYPE,
                    1,
                    "Adaptation law of rho_hat and g_hat in semiActive mode: the paper's (drifts on long drives) or with leakage",
                );
            var ControlLeakage [HalfCar 119, Pack 63, FullCar 45, Pack4 26] real(gains.leakage)
                = param(
                    "control.leakage",
                    "Leakage sigma_l of the robust adaptation: g_hat' -= sigma_l*g_hat, rho_hat' -= sigma_l*(rho_hat - rho_hat(0))",
                )
                    .unit("1/s").start(0.1).min(0.0).tunable();
            var RoadFrontZ [HalfCar 74] input(RoadFrontZ)
                = input(
                    "road.front.z",
                    "m",
                    MM,
                    "Road height under the front tyre when road.source = external; extrapolated in a step with road.front.v or its derivative",
                );
            var RoadRearZ [HalfCar 75] input(RoadRearZ)
                = input(
                    "road.rear.z",
                    "m",
                    MM,
                    "Road height under the rear tyre when road.source = external; extrapolated in a step with road.rear.v or its derivative",
                );
            var RoadFrontV [HalfCar 76] input(RoadFrontV)
                = input(
                    "road.front.v",
                    "m/s",
                    Some("mm/s"),
                    "Vertical velocity of the road under the front tyre when road.source = external",
                );
            var RoadRearV [HalfCar 77] input(RoadRearV)
                = input(
                    "road.rear.v",
                    "m/s",
                    Some("mm/s"),
                    "Vertical velocity of the road under the rear tyre when road.source = external",
                );
            var MountFrontCurrentCommand [HalfCar 78, Pack 24] input(CommandFront)
                = input(
                    "mount.front.currentCommand",
                    "A",
                    None,
                    "Commanded coil current of the front mount when control.mode = external; clamped to [0, 2] A",
                );
            var MountRearCurrentCommand [HalfCar 79, Pack 25] input(CommandRear)
                = input(
                    "mount.rear.currentCommand",
                    "A",
                    None,
                    "Commanded coil current of the rear mount when control.mode = external; clamped to [0, 2] A",
                );
            var ChassisOmega [HalfCar 80, Body 23] state(chassis[4], THETA_S + N_DOF) input(ChassisOmega)
                = output("chassis.omega", "rad/s", None, "Chassis pitch rate, nose-down positive")
                    .depending_on(&[Var::ChassisOmega]).derivative_of(Var::ChassisTheta).state(STATE_SCALE);
            var ControlSurface [HalfCar 81, Pack 43] output(control[0])
                = output("control.surface", "m/s", None, "Sliding surface S = battery.v + lambda_ss * battery.z")
                    .depending_on(SURFACE).and_when_bolted(CHASSIS_MOTION);
            var ControlForceDemand [HalfCar 82, Pack 44] output(control[1])
                = output(
                    "control.forceDemand",
                    "N",
                    None,
                    "Total mount force on the battery the controller asks for, F_c = -U/rho_hat (0 unless semiActive)",
                )
                    .depending_on(FORCE_DEMAND).and_when_bolted(CHASSIS_MOTION);
            var ControlFrontCurrentCommand [HalfCar 83, Pack 45] output(current_command[0])
                = output(
                    "control.front.currentCommand",
                    "A",
                    None,
                    "Current commanded to the front coil: I_max*H((F_c/2 - F_1)*F_1) when semiActive, the clamped input when external, current when passive",
                )
                    .depending_on(FRONT_COMMAND);
            var ControlRearCurrentCommand [HalfCar 84, Pack 46] output(current_command[1])
                = output(
                    "control.rear.currentCommand",
                    "A",
                    None,
                    "Current commanded to the rear coil (as control.front.currentCommand)",
                )
                    .depending_on(REAR_COMMAND);
            var WheelFrontV [HalfCar 85, Body 29] state(wheel[2], Z_U1 + N_DOF)
                = output("wheel.front.v", "m/s", Some("mm/s"), "Front wheel vertical velocity, up positive")
                    .depending_on(&[Var::WheelFrontV]).derivative_of(Var::WheelFrontZ).state(STATE_SCALE);
            var WheelRearV [HalfCar 86, Body 30] state(wheel[3], Z_U2 + N_DOF)
                = output("wheel.rear.v", "m/s", Some("mm/s"), "Rear wheel vertical velocity, up positive")
                    .depending_on(&[Var::WheelRearV]).derivative_of(Var::WheelRearZ).state(STATE_SCALE);
            var WheelFrontA [HalfCar 87, Body 31] output(wheel[4])
                = output(
                    "wheel.front.a",
                    "m/s2",
                    None,
                    "Front wheel vertical acceleration (from the equations of motion; jumps where the road's slope does)",
                )
                    .depending_on(FRONT_WHEEL_ACCELERATION).derivative_of(Var::WheelFrontV);
            var WheelRearA [HalfCar 88, Body 32] output(wheel[5])
                = output(
                    "wheel.rear.a",
                    "m/s2",
                    None,
                    "Rear wheel vertical acceleration (from the equations of motion; jumps when the rear tyre reaches the sine)",
                )
                    .depending_on(REAR_WHEEL_ACCELERATION).derivative_of(Var::WheelRearV);
            var ChassisAlpha [HalfCar 89, Body 33] output(chassis[5])
                = output(
                    "chassis.alpha",
                    "rad/s2",
                    None,
                    "Chassis pitch acceleration, nose-down positive (from the equations of motion)",
                )
                    .depending_on(CHASSIS_PITCH_LOADS).derivative_of(Var::ChassisOmega);
            var BatteryAlpha [HalfCar 90, Pack 47] output(battery[5])
                = output(
                    "battery.alpha",
                    "rad/s2",
                    None,
                    "Battery pitch acceleration, nose-down positive (from the equations of motion)",
                )
                    .depending_on(MECHANICS).derivative_of(Var::BatteryOmega);
            var ControlRhoHat [HalfCar 91, Pack 48] state(controller[0], RHO_HAT)
                = local(
                    "control.rhoHat",
                    "1/kg",
                    "Controller estimate rho_hat of 1/m_b; starts at 1/(initialMassRatio*m_b), kept >= 0.2/m_b; frozen unless semiActive",
                )
                    .min(0.0).depending_on(&[Var::ControlRhoHat]).state(STATE_SCALE);
            var ControlGHat1 [HalfCar 92, Pack 49] state(controller[1], G_HAT)
                = local(
                    "control.gHat[1]",
                    "1/s",
                    "Controller estimate g_hat, weight of battery.v in U; starts at 0; frozen unless semiActive",
                )
                    .depending_on(&[Var::ControlGHat1]).state(STATE_SCALE);
            var ControlGHat2 [HalfCar 93, Pack 50] state(controller[2], G_HAT + 1)
                = local(
                    "control.gHat[2]",
                    "m/(s.rad)",
                    "Controller estimate g_hat, weight of battery.omega in U; starts at 0; frozen unless semiActive",
                )
                    .depending_on(&[Var::ControlGHat2]).state(STATE_SCALE);
            var ControlGHat3 [HalfCar 94, Pack 51] state(controller[3], G_HAT + 2)
                = local(
                    "control.gHat[3]",
                    "1/s2",
                    "Controller estimate g_hat, weight of battery.z in U; starts at 0; frozen unless semiActive",
                )
                    .depending_on(&[Var::ControlGHat3]).state(STATE_SCALE);
            var ControlGHat4 [HalfCar 95, Pack 52] state(controller[4], G_HAT + 3)
                = local(
                    "control.gHat[4]",
                    "m/(s2.rad)",
                    "Controller estimate g_hat, weight of battery.theta in U; starts at 0; frozen unless semiActive",
                )
                    .depending_on(&[Var::ControlGHat4]).state(STATE_SCALE);
            var ControlFrontCoilCurrent [HalfCar 96, Pack 53] state(controller[5], COIL[0])
                = local(
                    "control.front.coilCurrent",
                    "A",
                    "State of the front coil's lag tau_coil*I' = I_cmd - I (semiActive, external); starts at 2 A, frozen when passive",
                )
                    .min(0.0).max(2.0).depending_on(&[Var::ControlFrontCoilCurrent]).state(STATE_SCALE);
            var ControlRearCoilCurrent [HalfCar 97, Pack 54] state(controller[6], COIL[1])
                = local(
                    "control.rear.coilCurrent",
                    "A",
                    "State of the rear coil's lag tau_coil*I' = I_cmd - I (semiActive, external); starts at 2 A, frozen when passive",
                )
                    .min(0.0).max(2.0).depending_on(&[Var::ControlRearCoilCurrent]).state(STATE_SCALE);
            var DerControlRhoHat [HalfCar 98, Pack 55] rate(controller_rates[0])
                = local(
                    "der(control.rhoHat)",
                    "1/(kg.s)",
                    "rho_hat' = -sigma1*S*U/rho_hat (0 at the floor when it would go lower, and unless semiActive)",
                )
                    .depending_on(FORCE_DEMAND).derivative_of(Var::ControlRhoHat).and_when_bolted(CHASSIS_MOTION);
            var DerControlGHat1 [HalfCar 99, Pack 56] rate(controller_rates[1])
                = local("der(control.gHat[1])", "1/s2", "g_hat_1' = sigma2*S*battery.v (0 unless semiActive)")
                    .depending_on(G_HAT_RATE_V).derivative_of(Var::ControlGHat1).and_when_bolted(CHASSIS_MOTION);
            var DerControlGHat2 [HalfCar 100, Pack 57] rate(controller_rates[2])
                = local("der(control.gHat[2])", "m/(s2.rad)", "g_hat_2' = sigma2*S*battery.omega (0 unless semiActive)")
                    .depending_on(G_HAT_RATE_OMEGA).derivative_of(Var::ControlGHat2).and_when_bolted(CHASSIS_MOTION);
            var DerControlGHat3 [HalfCar 101, Pack 58] rate(controller_rates[3])
                = local("der(control.gHat[3])", "1/s3", "g_hat_3' = sigma2*S*battery.z (0 unless semiActive)")
                    .depending_on(G_HAT_RATE_V).derivative_of(Var::ControlGHat3).and_when_bolted(CHASSIS_MOTION);
            var DerControlGHat4 [HalfCar 102, Pack 59] rate(controller_rates[4])
                = local("der(control.gHat[4])", "m/(s3.rad)", "g_hat_4' = sigma2*S*battery.theta (0 unless semiActive)")
                    .depending_on(G_HAT_RATE_THETA).derivative_of(Var::ControlGHat4).and_when_bolted(CHASSIS_MOTION);
            var DerControlFrontCoilCurrent [HalfCar 103, Pack 60] rate(controller_rates[5])
                = local(
                    "der(control.front.coilCurrent)",
                    "A/s",
                    "(control.front.currentCommand - control.front.coilCurrent)/tau_coil (0 when passive)",
                )
                    .depending_on(FRONT_COIL_RATE).derivative_of(Var::ControlFrontCoilCurrent);
            var DerControlRearCoilCurrent [HalfCar 104, Pack 61] rate(controller_rates[6])
                = local(
                    "der(control.rear.coilCurrent)",
                    "A/s",
                    "(control.rear.currentCommand - control.rear.coilCurrent)/tau_coil (0 when passive)",
                )
                    .depending_on(REAR_COIL_RATE).derivative_of(Var::ControlRearCoilCurrent);
            var RoadProfile [HalfCar 105, Body 34, FullCar 46, FullBody 24] choice(road_profile)
                = choice(
                    "road.profile",
                    &ROAD_PROFILE_TYPE,
                    1,
                    "Profile of the internal road: the sine, an ISO 8608 random road or a bump; each starts flat at the tyre's start",
                );
            var RoadIsoClass [HalfCar 106, Body 35, FullCar 47, FullBody 25] integer(iso_class)
                = choice(
                    "road.iso.class",
                    &ISO_CLASS_TYPE,
                    3,
                    "ISO 8608 class A-H of the random road (road.profile = iso8608), or custom for road.iso.Gd0",
                );
            var RoadIsoGd0 [HalfCar 107, Body 36, FullCar 48, FullBody 26] real(iso_gd0)
                = param("road.iso.Gd0", "G_d(n0), displacement PSD at n0 = 0.1 cycles/m, when road.iso.class = custom")
                    .unit("m3").display("cm3").start(256e-6).min(0.0);
            var RoadIsoWaviness [HalfCar 108, Body 37, FullCar 49, FullBody 27] real(iso_waviness)
                = param("road.iso.waviness", "Waviness w of G_d(n) = G_d(n0) (n/n0)^-w (ISO 8608: 2)")
                    .unit("1").start(2.0).min(0.0).max(5.0);
            var RoadIsoNMin [HalfCar 109, Body 38, FullCar 50, FullBody 28] real(iso_n_min)
                = param("road.iso.nMin", "Lowest spatial frequency of the random road [cycles/m] (ISO 8608's tables: 0.011)")
                    .unit("1/m").start(0.011).min(1e-4).max(100.0);
            var RoadIsoNMax [HalfCar 110, Body 39, FullCar 51, FullBody 29] real(iso_n_max)
                = param(
                    "road.iso.nMax",
                    "Highest spatial frequency of the random road [cycles/m] (ISO 8608's tables: 2.83); at most 2^20 nMin",
                )
                    .unit("1/m").start(2.83).min(1e-4).max(100.0);
            var RoadIsoSeed [HalfCar 111, Body 40, FullCar 52, FullBody 30] integer(iso_seed)
                = integer(
                    "road.iso.seed",
                    "Seed of the random phases (SplitMix64): the same seed and band give the same road on every platform",
                )
                    .start(1.0).min(0.0).max(2_147_483_647.0);
            var RoadBumpHeight [HalfCar 112, Body 41, FullCar 54, FullBody 32] real(bump_height)
                = param("road.bump.height", "Height h of the bump (road.profile = bump); negative for a pothole")
                    .unit("m").display("mm").start(0.1).min(-1.0).max(1.0);
            var RoadBumpLength [HalfCar 113, Body 42, FullCar 55, FullBody 33] real(bump_length)
                = param("road.bump.length", "Length l of the bump along the road")
                    .unit("m").start(0.5).min(1e-3);
            var RoadBumpPosition [HalfCar 114, Body 43, FullCar 56, FullBody 34] real(bump_position)
                = param("road.bump.position", "Distance from the front tyre's start to the start of the bump")
                    .unit("m").start(5.0).min(0.0);
            var RoadBumpShape [HalfCar 115, Body 44, FullCar 57, FullBody 35] choice(bump_shape)
                = choice("road.bump.shape", &BUMP_SHAPE_TYPE, 1, "Profile of the bump: half-sine or cosine (1 - cos)/2");
            var RoadFrontHeightRate [HalfCar 116, Body 45] output(road_rate[0])
                = output(
                    "road.front.heightRate",
                    "m/s",
                    Some("mm/s"),
                    "Time derivative of road.front.height: the road velocity in the front tyre's damping force",
                )
                    .depending_on(&[Var::RoadFrontV]);
            var RoadRearHeightRate [HalfCar 117, Body 46] output(road_rate[1])
                = output(
                    "road.rear.heightRate",
                    "m/s",
                    Some("mm/s"),
                    "Time derivative of road.rear.height: the road velocity in the rear tyre's damping force",
                )
                    .depending_on(&[Var::RoadRearV]);
            var TyreContact [HalfCar 120, Body 47, FullCar 60, FullBody 38] choice(tyre_contact)
                = choice(
                    "tyre.contact",
                    &TYRE_CONTACT_TYPE,
                    1,
                    "Tyre-road contact: linear (the paper's, never leaves the road) or unilateral (only pushes; the wheel can hop)",
                );
            var TyreFrontStaticLoad [HalfCar 121, Body 48] derived(front_static_load)
                = derived(
                    "tyre.front.staticLoad",
                    "N",
                    "Static load on the front tyre from the masses and lever arms (standard gravity); the tyre leaves the road where the dynamic force falls below minus this",
                );
            var TyreRearStaticLoad [HalfCar 122, Body 49] derived(rear_static_load)
                = derived(
                    "tyre.rear.staticLoad",
                    "N",
                    "Static load on the rear tyre from the masses and lever arms (standard gravity); the tyre leaves the road where the dynamic force falls below minus this",
                );
            var TyreFrontContact [HalfCar 123, Body 50] output(contact_indicator[0])
                = local(
                    "tyre.front.contactIndicator",
                    "N",
                    "tyre.front.staticLoad + k_t1 (z_r1 - z_u1) + c_t1 (dz_r1 - dz_u1), the unfloored total force: negative while a unilateral tyre is off the road (event indicator)",
                )
                    .depending_on(FRONT_TYRE);
            var TyreRearContact [HalfCar 124, Body 51] output(contact_indicator[1])
                = local(
                    "tyre.rear.contactIndicator",
                    "N",
                    "tyre.rear.staticLoad + k_t2 (z_r2 - z_u2) + c_t2 (dz_r2 - dz_u2), the unfloored total force: negative while a unilateral tyre is off the road (event indicator)",
                )
                    .depending_on(REAR_TYRE);
            var VehicleSuspensionTravel [HalfCar 125, Body 52, FullCar 61, FullBody 39] real(vehicle.suspension_travel)
                = param(
                    "vehicle.suspensionTravel",
                    "Suspension travel from static equilibrium, each way, beyond which validity.suspensionTravel counts an episode",
                )
                    .unit("m").display("mm").start(0.1).min(1e-3);
            var ValidityTyreLiftOff [HalfCar 126, Body 53] count(TyreLiftOff)
                = counter(
                    "validity.tyreLiftOff",
                    "Episodes since the start in which a tyre's total force (static load plus the linear tyre's force) reached zero, both tyres",
                );
            var ValiditySuspensionTravel [HalfCar 127, Body 54] count(SuspensionTravel)
                = counter(
                    "validity.suspensionTravel",
                    "Episodes since the start in which a suspension deflection exceeded vehicle.suspensionTravel, both suspensions",
                );
            var ValidityMreDeflection [HalfCar 128, Pack 64] count(MreDeflection)
                = counter(
                    "validity.mreDeflection",
                    "Episodes since the start in which an MRE mount's deflection left the range its parameter set was identified over",
                );
            var ValidityMreRate [HalfCar 129, Pack 65] count(MreRate)
                = counter(
                    "validity.mreRate",
                    "Episodes since the start in which an MRE mount's deflection rate left the range its parameter set was identified over",
                );
            var MreRangeFactor [HalfCar 130, Pack 66, FullCar 62, Pack4 27] real(mre_range_factor)
                = param(
                    "mre.rangeFactor",
                    "Factor on the pads' identified range (2 mm, 50.3 mm/s) beyond which validity.mreDeflection and validity.mreRate count; 1: the identified range itself",
                )
                    .unit("1").start(3.0).min(1.0);
            var PackForce [Pack 26] output(pack[0]) input(PackForce)
                = output(
                    "pack.force",
                    "N",
                    None,
                    "Force of the pack on the chassis, upward positive: -(mount.front.force + mount.rear.force)",
                )
                    .depending_on(MOUNT_FORCES);
            var PackMoment [Pack 27] output(pack[1]) input(PackMoment)
                = output(
                    "pack.moment",
                    "N.m",
                    None,
                    "Moment of the pack on the chassis about its CG, nose-down positive: -r_f*F_1 - r_r*F_2",
                )
                    .depending_on(MOUNT_FORCES);
            var FullMreNPad [FullCar 4, Pack4 2] integer(n_pad)
                = integer("mre.nPad", "MRE pads in parallel at each corner of the pack (MRBDHalfCar's pads per mount are two corners)")
                    .start(1.0).min(1.0);
            var VehicleFrontMu [FullCar 18, FullBody 14] real(full.front.m_u)
                = vehicle("vehicle.front.m_u", "kg", 15.0, "Front wheel (unsprung) mass, each wheel (half of MRBDHalfCar's axle value by default)");
            var VehicleRearMu [FullCar 19, FullBody 15] real(full.rear.m_u)
                = vehicle("vehicle.rear.m_u", "kg", 15.0, "Rear wheel (unsprung) mass, each wheel (half of MRBDHalfCar's axle value by default)");
            var VehicleFrontKs [FullCar 20, FullBody 16] real(full.front.k_s)
                = vehicle("vehicle.front.k_s", "N/m", 8_000.0, "Front suspension stiffness, each wheel (half of MRBDHalfCar's axle value by default)");
            var VehicleRearKs [FullCar 21, FullBody 17] real(full.rear.k_s)
                = vehicle("vehicle.rear.k_s", "N/m", 8_000.0, "Rear suspension stiffness, each wheel (half of MRBDHalfCar's axle value by default)");
            var VehicleFrontCs [FullCar 22, FullBody 18] real(full.front.c_s)
                = vehicle("vehicle.front.c_s", "N.s/m", 1_250.0, "Front suspension damping, each wheel (half of MRBDHalfCar's axle value by default)");
            var VehicleRearCs [FullCar 23, FullBody 19] real(full.rear.c_s)
                = vehicle("vehicle.rear.c_s", "N.s/m", 750.0, "Rear suspension damping, each wheel (half of MRBDHalfCar's axle value by default)");
            var VehicleFrontKt [FullCar 24, FullBody 20] real(full.front.k_t)
                = vehicle("vehicle.front.k_t", "N/m", 45_000.0, "Front tyre stiffness, each wheel (half of MRBDHalfCar's axle value by default)");
            var VehicleRearKt [FullCar 25, FullBody 21] real(full.rear.k_t)
                = vehicle("vehicle.rear.k_t", "N/m", 80_000.0, "Rear tyre stiffness, each wheel (half of MRBDHalfCar's axle value by default)");
            var VehicleFrontCt [FullCar 26, FullBody 22] real(full.front.c_t)
                = vehicle("vehicle.front.c_t", "N.s/m", 90.0, "Front tyre damping, each wheel (half of MRBDHalfCar's axle value by default)");
            var VehicleRearCt [FullCar 27, FullBody 23] real(full.rear.c_t)
                = vehicle("vehicle.rear.c_t", "N.s/m", 65.0, "Rear tyre damping, each wheel (half of MRBDHalfCar's axle value by default)");
            var VehicleTf [FullCar 28, FullBody 9] real(full.t_f)
                = vehicle("vehicle.t_f", "m", 1.55, "Front track: distance between the front wheels (a typical compact-to-mid-size car)");
            var VehicleTr [FullCar 29, FullBody 10] real(full.t_r)
                = vehicle("vehicle.t_r", "m", 1.55, "Rear track: distance between the rear wheels");
            var VehicleIsx [FullCar 30, FullBody 6] real(full.i_sx)
                = vehicle(
                    "vehicle.I_sx",
                    "kg.m2",
                    850.0 * (1.8 * 1.8 + 0.6 * 0.6) / 12.0,
                    "Chassis roll inertia; default a uniform 850 kg box 1.8 m wide and 0.6 m tall (not given in the paper)",
                );
            var VehicleIbx [FullCar 31, Pack4 6] real(full.i_bx)
                = vehicle(
                    "vehicle.I_bx",
                    "kg.m2",
                    200.0 * (1.2 * 1.2 + 0.2 * 0.2) / 12.0,
                    "Battery roll inertia; default a 200 kg box 1.2 m wide and 0.2 m tall (not given in the paper)",
                );
            var VehicleYp [FullCar 32, FullBody 13] real(full.y_p)
                = vehicle("vehicle.y_p", "m", 0.5, "Lateral distance of each pad from the centre plane (corners of a 1.2 m wide pack)");
            var RoadIsoSeedRight [FullCar 53, FullBody 31] integer(iso_seed_right)
                = integer("road.iso.seedRight", "Seed of the right track's random phases (road.iso.seed is the left track's)")
                    .start(2.0).min(0.0).max(2_147_483_647.0);
            var RoadBumpSides [FullCar 58, FullBody 36] choice(bump_sides)
                = choice("road.bump.sides", &BUMP_SIDES_TYPE, 1, "Tracks the bump lies on: both, the left or the right");
            var RoadPhaseLeftRight [FullCar 59, FullBody 37] real(phase_left_right)
                = param(
                    "road.phaseLeftRight",
                    "Phase of the right track's sine behind the left's, in [0, 2 pi) (road.profile = sine): the right track is the left one delayed by wavelength*phase/(2 pi)",
                )
                    .unit("rad").display("deg").start(0.0).min(0.0).max(std::f64::consts::TAU);
            var TyreFrontLeftStaticLoad [FullCar 63, FullBody 40] derived(corner_static_load_0)
                = derived(
                    "tyre.frontLeft.staticLoad",
                    "N",
                    "Static load on the front-left tyre from the masses and lever arms (standard gravity); the tyre leaves the road where the dynamic force falls below minus this",
                );
            var TyreFrontRightStaticLoad [FullCar 64, FullBody 41] derived(corner_static_load_1)
                = derived(
                    "tyre.frontRight.staticLoad",
                    "N",
                    "Static load on the front-right tyre from the masses and lever arms (standard gravity); the tyre leaves the road where the dynamic force falls below minus this",
                );
            var TyreRearLeftStaticLoad [FullCar 65, FullBody 42] derived(corner_static_load_2)
                = derived(
                    "tyre.rearLeft.staticLoad",
                    "N",
                    "Static load on the rear-left tyre from the masses and lever arms (standard gravity); the tyre leaves the road where the dynamic force falls below minus this",
                );
            var TyreRearRightStaticLoad [FullCar 66, FullBody 43] derived(corner_static_load_3)
                = derived(
                    "tyre.rearRight.staticLoad",
                    "N",
                    "Static load on the rear-right tyre from the masses and lever arms (standard gravity); the tyre leaves the road where the dynamic force falls below minus this",
                );
            var FullBatteryZ [FullCar 67, Pack4 40] state(battery[0], full::Z_B)
                = output("battery.z", "m", MM, "Battery CG vertical displacement from static equilibrium, up positive").depending_on(FULL_BATTERY_Z).state(STATE_SCALE);
            var FullBatteryV [FullCar 68, Pack4 41] state(battery[1], full::Z_B + full::N_DOF)
                = output("battery.v", "m/s", Some("mm/s"), "Battery CG vertical velocity, up positive").depending_on(FULL_BATTERY_V).derivative_of(Var::FullBatteryZ).state(STATE_SCALE);
            var FullBatteryA [FullCar 69, Pack4 42] output(battery[2])
                = output("battery.a", "m/s2", None, "Battery CG vertical acceleration (from the equations of motion)").depending_on(FULL_BATTERY_A).derivative_of(Var::FullBatteryV);
            var FullBatteryTheta [FullCar 70, Pack4 43] state(battery[3], full::THETA_B)
                = output("battery.theta", "rad", DEG, "Battery pitch angle, nose-down positive").depending_on(FULL_BATTERY_THETA).state(STATE_SCALE);
            var FullBatteryOmega [FullCar 71, Pack4 44] state(battery[4], full::THETA_B + full::N_DOF)
                = output("battery.omega", "rad/s", None, "Battery pitch rate, nose-down positive").depending_on(FULL_BATTERY_OMEGA).derivative_of(Var::FullBatteryTheta).state(STATE_SCALE);
            var FullBatteryAlpha [FullCar 72, Pack4 45] output(battery[5])
                = output("battery.alpha", "rad/s2", None, "Battery pitch acceleration, nose-down positive").depending_on(FULL_BATTERY_ALPHA).derivative_of(Var::FullBatteryOmega);
            var FullBatteryPhi [FullCar 73, Pack4 46] state(battery_roll[0], full::PHI_B)
                = output("battery.phi", "rad", DEG, "Battery roll angle, left side up positive").depending_on(FULL_BATTERY_PHI).state(STATE_SCALE);
            var FullBatteryRollRate [FullCar 74, Pack4 47] state(battery_roll[1], full::PHI_B + full::N_DOF)
                = output("battery.rollRate", "rad/s", None, "Battery roll rate, left side up positive").depending_on(FULL_BATTERY_ROLL_RATE).derivative_of(Var::FullBatteryPhi).state(STATE_SCALE);
            var FullBatteryRollAcceleration [FullCar 75, Pack4 48] output(battery_roll[2])
                = output("battery.rollAcceleration", "rad/s2", None, "Battery roll acceleration, left side up positive").depending_on(FULL_BATTERY_ROLL_ACCELERATION).derivative_of(Var::FullBatteryRollRate);
            var FullChassisZ [FullCar 76, FullBody 48] state(chassis[0], full::Z_S)
                = output("chassis.z", "m", MM, "Chassis CG vertical displacement from static equilibrium, up positive").depending_on(FULL_CHASSIS_Z).state(STATE_SCALE);
            var FullChassisV [FullCar 77, FullBody 49] state(chassis[1], full::Z_S + full::N_DOF)
                = output("chassis.v", "m/s", Some("mm/s"), "Chassis CG vertical velocity, up positive").depending_on(FULL_CHASSIS_V).derivative_of(Var::FullChassisZ).state(STATE_SCALE);
            var FullChassisA [FullCar 78] output(chassis[2])
                = output("chassis.a", "m/s2", None, "Chassis CG vertical acceleration (from the equations of motion)").depending_on(FULL_CHASSIS_A).derivative_of(Var::FullChassisV);
            var BodyChassisA [FullBody 50] output(chassis[2])
                = output("chassis.a", "m/s2", None, "Chassis CG vertical acceleration (from the equations of motion)").depending_on(FULL_BODY_CHASSIS_A).derivative_of(Var::FullChassisV);
            var FullChassisTheta [FullCar 79, FullBody 51] state(chassis[3], full::THETA_S)
                = output("chassis.theta", "rad", DEG, "Chassis pitch angle, nose-down positive").depending_on(FULL_CHASSIS_THETA).state(STATE_SCALE);
            var FullChassisOmega [FullCar 80, FullBody 52] state(chassis[4], full::THETA_S + full::N_DOF)
                = output("chassis.omega", "rad/s", None, "Chassis pitch rate, nose-down positive").depending_on(FULL_CHASSIS_OMEGA).derivative_of(Var::FullChassisTheta).state(STATE_SCALE);
            var FullChassisAlpha [FullCar 81] output(chassis[5])
                = output("chassis.alpha", "rad/s2", None, "Chassis pitch acceleration, nose-down positive").depending_on(FULL_CHASSIS_ALPHA).derivative_of(Var::FullChassisOmega);
            var BodyChassisAlpha [FullBody 53] output(chassis[5])
                = output("chassis.alpha", "rad/s2", None, "Chassis pitch acceleration, nose-down positive").depending_on(FULL_BODY_CHASSIS_ALPHA).derivative_of(Var::FullChassisOmega);
            var FullChassisPhi [FullCar 82, FullBody 54] state(chassis_roll[0], full::PHI_S)
                = output("chassis.phi", "rad", DEG, "Chassis roll angle, left side up positive").depending_on(FULL_CHASSIS_PHI).state(STATE_SCALE);
            var FullChassisRollRate [FullCar 83, FullBody 55] state(chassis_roll[1], full::PHI_S + full::N_DOF)
                = output("chassis.rollRate", "rad/s", None, "Chassis roll rate, left side up positive").depending_on(FULL_CHASSIS_ROLL_RATE).derivative_of(Var::FullChassisPhi).state(STATE_SCALE);
            var FullChassisRollAcceleration [FullCar 84] output(chassis_roll[2])
                = output("chassis.rollAcceleration", "rad/s2", None, "Chassis roll acceleration, left side up positive").depending_on(FULL_CHASSIS_ROLL_ACCELERATION).derivative_of(Var::FullChassisRollRate);
            var BodyChassisRollAcceleration [FullBody 56] output(chassis_roll[2])
                = output("chassis.rollAcceleration", "rad/s2", None, "Chassis roll acceleration, left side up positive").depending_on(FULL_BODY_CHASSIS_ROLL_ACCELERATION).derivative_of(Var::FullChassisRollRate);
            var WheelFrontLeftZ [FullCar 85, FullBody 57] state(wheel4[0], full::Z_U[0])
                = output("wheel.frontLeft.z", "m", MM, "Front-left wheel vertical displacement, up positive").depending_on(FULL_WHEEL_FRONT_LEFT_Z).state(STATE_SCALE);
            var WheelFrontRightZ [FullCar 86, FullBody 58] state(wheel4[1], full::Z_U[1])
                = output("wheel.frontRight.z", "m", MM, "Front-right wheel vertical displacement, up positive").depending_on(FULL_WHEEL_FRONT_RIGHT_Z).state(STATE_SCALE);
            var WheelRearLeftZ [FullCar 87, FullBody 59] state(wheel4[2], full::Z_U[2])
                = output("wheel.rearLeft.z", "m", MM, "Rear-left wheel vertical displacement, up positive").depending_on(FULL_WHEEL_REAR_LEFT_Z).state(STATE_SCALE);
            var WheelRearRightZ [FullCar 88, FullBody 60] state(wheel4[3], full::Z_U[3])
                = output("wheel.rearRight.z", "m", MM, "Rear-right wheel vertical displacement, up positive").depending_on(FULL_WHEEL_REAR_RIGHT_Z).state(STATE_SCALE);
            var WheelFrontLeftV [FullCar 89, FullBody 61] state(wheel4[4], full::Z_U[0] + full::N_DOF)
                = output("wheel.frontLeft.v", "m/s", Some("mm/s"), "Front-left wheel vertical velocity, up positive").depending_on(FULL_WHEEL_FRONT_LEFT_V).derivative_of(Var::WheelFrontLeftZ).state(STATE_SCALE);
            var WheelFrontRightV [FullCar 90, FullBody 62] state(wheel4[5], full::Z_U[1] + full::N_DOF)
                = output("wheel.frontRight.v", "m/s", Some("mm/s"), "Front-right wheel vertical velocity, up positive").depending_on(FULL_WHEEL_FRONT_RIGHT_V).derivative_of(Var::WheelFrontRightZ).state(STATE_SCALE);
            var WheelRearLeftV [FullCar 91, FullBody 63] state(wheel4[6], full::Z_U[2] + full::N_DOF)
                = output("wheel.rearLeft.v", "m/s", Some("mm/s"), "Rear-left wheel vertical velocity, up positive").depending_on(FULL_WHEEL_REAR_LEFT_V).derivative_of(Var::WheelRearLeftZ).state(STATE_SCALE);
            var WheelRearRightV [FullCar 92, FullBody 64] state(wheel4[7], full::Z_U[3] + full::N_DOF)
                = output("wheel.rearRight.v", "m/s", Some("mm/s"), "Rear-right wheel vertical velocity, up positive").depending_on(FULL_WHEEL_REAR_RIGHT_V).derivative_of(Var::WheelRearRightZ).state(STATE_SCALE);
            var WheelFrontLeftA [FullCar 93, FullBody 65] output(wheel4[8])
                = output("wheel.frontLeft.a", "m/s2", None, "Front-left wheel vertical acceleration").depending_on(FULL_WHEEL_FRONT_LEFT_A).derivative_of(Var::WheelFrontLeftV);
            var WheelFrontRightA [FullCar 94, FullBody 66] output(wheel4[9])
                = output("wheel.frontRight.a", "m/s2", None, "Front-right wheel vertical acceleration").depending_on(FULL_WHEEL_FRONT_RIGHT_A).derivative_of(Var::WheelFrontRightV);
            var WheelRearLeftA [FullCar 95, FullBody 67] output(wheel4[10])
                = output("wheel.rearLeft.a", "m/s2", None, "Rear-left wheel vertical acceleration").depending_on(FULL_WHEEL_REAR_LEFT_A).derivative_of(Var::WheelRearLeftV);
            var WheelRearRightA [FullCar 96, FullBody 68] output(wheel4[11])
                = output("wheel.rearRight.a", "m/s2", None, "Rear-right wheel vertical acceleration").depending_on(FULL_WHEEL_REAR_RIGHT_A).derivative_of(Var::WheelRearRightV);
            var RoadFrontLeftHeight [FullCar 97, FullBody 69] output(road4[0])
                = output("road.frontLeft.height", "m", MM, "Road height under the front-left tyre as the model uses it (the track, or the extrapolated input)").depending_on(FULL_ROAD_FRONT_LEFT_HEIGHT);
            var RoadFrontRightHeight [FullCar 98, FullBody 70] output(road4[1])
                = output("road.frontRight.height", "m", MM, "Road height under the front-right tyre as the model uses it (the track, or the extrapolated input)").depending_on(FULL_ROAD_FRONT_RIGHT_HEIGHT);
            var RoadRearLeftHeight [FullCar 99, FullBody 71] output(road4[2])
                = output("road.rearLeft.height", "m", MM, "Road height under the rear-left tyre as the model uses it (the track, or the extrapolated input)").depending_on(FULL_ROAD_REAR_LEFT_HEIGHT);
            var RoadRearRightHeight [FullCar 100, FullBody 72] output(road4[3])
                = output("road.rearRight.height", "m", MM, "Road height under the rear-right tyre as the model uses it (the track, or the extrapolated input)").depending_on(FULL_ROAD_REAR_RIGHT_HEIGHT);
            var RoadFrontLeftHeightRate [FullCar 101, FullBody 73] output(road_rate4[0])
                = output("road.frontLeft.heightRate", "m/s", Some("mm/s"), "Time derivative of road.frontLeft.height: the road velocity in the front-left tyre damping force").depending_on(FULL_ROAD_FRONT_LEFT_HEIGHT_RATE);
            var RoadFrontRightHeightRate [FullCar 102, FullBody 74] output(road_rate4[1])
                = output("road.frontRight.heightRate", "m/s", Some("mm/s"), "Time derivative of road.frontRight.height: the road velocity in the front-right tyre damping force").depending_on(FULL_ROAD_FRONT_RIGHT_HEIGHT_RATE);
            var RoadRearLeftHeightRate [FullCar 103, FullBody 75] output(road_rate4[2])
                = output("road.rearLeft.heightRate", "m/s", Some("mm/s"), "Time derivative of road.rearLeft.height: the road velocity in the rear-left tyre damping force").depending_on(FULL_ROAD_REAR_LEFT_HEIGHT_RATE);
            var RoadRearRightHeightRate [FullCar 104, FullBody 76] output(road_rate4[3])
                = output("road.rearRight.heightRate", "m/s", Some("mm/s"), "Time derivative of road.rearRight.height: the road velocity in the rear-right tyre damping force").depending_on(FULL_ROAD_REAR_RIGHT_HEIGHT_RATE);
            var TyreFrontLeftContact [FullCar 105, FullBody 77] output(contact_indicator4[0])
                = local("tyre.frontLeft.contactIndicator", "N", "tyre.frontLeft.staticLoad plus the front-left linear tyre force, unfloored: negative while a unilateral tyre is off the road (event indicator)").depending_on(FULL_TYRE_FRONT_LEFT_CONTACT);
            var TyreFrontRightContact [FullCar 106, FullBody 78] output(contact_indicator4[1])
                = local("tyre.frontRight.contactIndicator", "N", "tyre.frontRight.staticLoad plus the front-right linear tyre force, unfloored: negative while a unilateral tyre is off the road (event indicator)").depending_on(FULL_TYRE_FRONT_RIGHT_CONTACT);
            var TyreRearLeftContact [FullCar 107, FullBody 79] output(contact_indicator4[2])
                = local("tyre.rearLeft.contactIndicator", "N", "tyre.rearLeft.staticLoad plus the rear-left linear tyre force, unfloored: negative while a unilateral tyre is off the road (event indicator)").depending_on(FULL_TYRE_REAR_LEFT_CONTACT);
            var TyreRearRightContact [FullCar 108, FullBody 80] output(contact_indicator4[3])
                = local("tyre.rearRight.contactIndicator", "N", "tyre.rearRight.staticLoad plus the rear-right linear tyre force, unfloored: negative while a unilateral tyre is off the road (event indicator)").depending_on(FULL_TYRE_REAR_RIGHT_CONTACT);
            var MountFrontLeftDeflection [FullCar 109, Pack4 49] output(pad_deflection[0])
                = output("mount.frontLeft.deflection", "m", MM, "Front-left pad deflection: chassis attachment minus battery attachment (0 when bolted)").depending_on(FULL_MOUNT_FRONT_LEFT_DEFLECTION);
            var MountFrontRightDeflection [FullCar 110, Pack4 50] output(pad_deflection[1])
                = output("mount.frontRight.deflection", "m", MM, "Front-right pad deflection: chassis attachment minus battery attachment (0 when bolted)").depending_on(FULL_MOUNT_FRONT_RIGHT_DEFLECTION);
            var MountRearLeftDeflection [FullCar 111, Pack4 51] output(pad_deflection[2])
                = output("mount.rearLeft.deflection", "m", MM, "Rear-left pad deflection: chassis attachment minus battery attachment (0 when bolted)").depending_on(FULL_MOUNT_REAR_LEFT_DEFLECTION);
            var MountRearRightDeflection [FullCar 112, Pack4 52] output(pad_deflection[3])
                = output("mount.rearRight.deflection", "m", MM, "Rear-right pad deflection: chassis attachment minus battery attachment (0 when bolted)").depending_on(FULL_MOUNT_REAR_RIGHT_DEFLECTION);
            var MountFrontLeftDeflectionRate [FullCar 113, Pack4 53] output(pad_deflection_rate[0])
                = output("mount.frontLeft.deflectionRate", "m/s", Some("mm/s"), "Time derivative of the front-left pad deflection").depending_on(FULL_MOUNT_FRONT_LEFT_DEFLECTION_RATE);
            var MountFrontRightDeflectionRate [FullCar 114, Pack4 54] output(pad_deflection_rate[1])
                = output("mount.frontRight.deflectionRate", "m/s", Some("mm/s"), "Time derivative of the front-right pad deflection").depending_on(FULL_MOUNT_FRONT_RIGHT_DEFLECTION_RATE);
            var MountRearLeftDeflectionRate [FullCar 115, Pack4 55] output(pad_deflection_rate[2])
                = output("mount.rearLeft.deflectionRate", "m/s", Some("mm/s"), "Time derivative of the rear-left pad deflection").depending_on(FULL_MOUNT_REAR_LEFT_DEFLECTION_RATE);
            var MountRearRightDeflectionRate [FullCar 116, Pack4 56] output(pad_deflection_rate[3])
                = output("mount.rearRight.deflectionRate", "m/s", Some("mm/s"), "Time derivative of the rear-right pad deflection").depending_on(FULL_MOUNT_REAR_RIGHT_DEFLECTION_RATE);
            var MountFrontLeftForce [FullCar 117, Pack4 57] output(pad_force[0])
                = output("mount.frontLeft.force", "N", None, "Front-left pad force on the battery, upward positive (the bolt reaction when bolted)").depending_on(FULL_MOUNT_FRONT_LEFT_FORCE);
            var MountFrontRightForce [FullCar 118, Pack4 58] output(pad_force[1])
                = output("mount.frontRight.force", "N", None, "Front-right pad force on the battery, upward positive (the bolt reaction when bolted)").depending_on(FULL_MOUNT_FRONT_RIGHT_FORCE);
            var MountRearLeftForce [FullCar 119, Pack4 59] output(pad_force[2])
                = output("mount.rearLeft.force", "N", None, "Rear-left pad force on the battery, upward positive (the bolt reaction when bolted)").depending_on(FULL_MOUNT_REAR_LEFT_FORCE);
            var MountRearRightForce [FullCar 120, Pack4 60] output(pad_force[3])
                = output("mount.rearRight.force", "N", None, "Rear-right pad force on the battery, upward positive (the bolt reaction when bolted)").depending_on(FULL_MOUNT_REAR_RIGHT_FORCE);
            var MountFrontLeftCurrent [FullCar 121, Pack4 61] output(pad_current[0])
                = output("mount.frontLeft.current", "A", None, "Coil current of the front-left pad (0 when bolted)").depending_on(FULL_MOUNT_FRONT_LEFT_CURRENT);
            var MountFrontRightCurrent [FullCar 122, Pack4 62] output(pad_current[1])
                = output("mount.frontRight.current", "A", None, "Coil current of the front-right pad (0 when bolted)").depending_on(FULL_MOUNT_FRONT_RIGHT_CURRENT);
            var MountRearLeftCurrent [FullCar 123, Pack4 63] output(pad_current[2])
                = output("mount.rearLeft.current", "A", None, "Coil current of the rear-left pad (0 when bolted)").depending_on(FULL_MOUNT_REAR_LEFT_CURRENT);
            var MountRearRightCurrent [FullCar 124, Pack4 64] output(pad_current[3])
                = output("mount.rearRight.current", "A", None, "Coil current of the rear-right pad (0 when bolted)").depending_on(FULL_MOUNT_REAR_RIGHT_CURRENT);
            var FullMountPower [FullCar 125, Pack4 65] output(mount_power)
                = output("mount.power", "W", None, "Power dissipated by the pads: n_pad * sum c0 * deflectionRate^2").depending_on(FULL_MOUNT_POWER).derivative_of(Var::FullMountEnergy);
            var FullMountEnergy [FullCar 126, Pack4 66] state(mount_energy, full::ENERGY)
                = output("mount.energy", "J", None, "Energy dissipated by the pads since the start").min(0.0).depending_on(FULL_MOUNT_ENERGY).state(STATE_SCALE);
            var FullControlSurface [FullCar 127, Pack4 67] output(control[0])
                = output("control.surface", "m/s", None, "Sliding surface S = battery.v + lambda_ss * battery.z").depending_on(FULL_CONTROL_SURFACE);
            var FullControlForceDemand [FullCar 128, Pack4 68] output(control[1])
                = output("control.forceDemand", "N", None, "Total pad force on the battery the controller asks for, F_c = -U/rho_hat (0 unless semiActive)").depending_on(FULL_CONTROL_FORCE_DEMAND);
            var ControlFrontLeftCurrentCommand [FullCar 129, Pack4 69] output(pad_command[0])
                = output("control.frontLeft.currentCommand", "A", None, "Current command of the front-left coil: I_max H((F_c - 4 F_p) F_p) (semiActive), the input (external), current (passive); 0 when bolted").depending_on(FULL_CONTROL_FRONT_LEFT_CURRENT_COMMAND);
            var ControlFrontRightCurrentCommand [FullCar 130, Pack4 70] output(pad_command[1])
                = output("control.frontRight.currentCommand", "A", None, "Current command of the front-right coil: I_max H((F_c - 4 F_p) F_p) (semiActive), the input (external), current (passive); 0 when bolted").depending_on(FULL_CONTROL_FRONT_RIGHT_CURRENT_COMMAND);
            var ControlRearLeftCurrentCommand [FullCar 131, Pack4 71] output(pad_command[2])
                = output("control.rearLeft.currentCommand", "A", None, "Current command of the rear-left coil: I_max H((F_c - 4 F_p) F_p) (semiActive), the input (external), current (passive); 0 when bolted").depending_on(FULL_CONTROL_REAR_LEFT_CURRENT_COMMAND);
            var ControlRearRightCurrentCommand [FullCar 132, Pack4 72] output(pad_command[3])
                = output("control.rearRight.currentCommand", "A", None, "Current command of the rear-right coil: I_max H((F_c - 4 F_p) F_p) (semiActive), the input (external), current (passive); 0 when bolted").depending_on(FULL_CONTROL_REAR_RIGHT_CURRENT_COMMAND);
            var RoadFrontLeftZ [FullCar 133] input(RoadFrontLeftZ)
                = input(
                    "road.frontLeft.z",
                    "m",
                    MM,
                    "Road height under the front-left tyre when road.source = external; extrapolated in a step with road.frontLeft.v or its derivative",
                );
            var RoadFrontRightZ [FullCar 134] input(RoadFrontRightZ)
                = input(
                    "road.frontRight.z",
                    "m",
                    MM,
                    "Road height under the front-right tyre when road.source = external; extrapolated in a step with road.frontRight.v or its derivative",
                );
            var RoadRearLeftZ [FullCar 135] input(RoadRearLeftZ)
                = input(
                    "road.rearLeft.z",
                    "m",
                    MM,
                    "Road height under the rear-left tyre when road.source = external; extrapolated in a step with road.rearLeft.v or its derivative",
                );
            var RoadRearRightZ [FullCar 136] input(RoadRearRightZ)
                = input(
                    "road.rearRight.z",
                    "m",
                    MM,
                    "Road height under the rear-right tyre when road.source = external; extrapolated in a step with road.rearRight.v or its derivative",
                );
            var RoadFrontLeftV [FullCar 137] input(RoadFrontLeftV)
                = input("road.frontLeft.v", "m/s", Some("mm/s"), "Vertical velocity of the road under the front-left tyre when road.source = external");
            var RoadFrontRightV [FullCar 138] input(RoadFrontRightV)
                = input("road.frontRight.v", "m/s", Some("mm/s"), "Vertical velocity of the road under the front-right tyre when road.source = external");
            var RoadRearLeftV [FullCar 139] input(RoadRearLeftV)
                = input("road.rearLeft.v", "m/s", Some("mm/s"), "Vertical velocity of the road under the rear-left tyre when road.source = external");
            var RoadRearRightV [FullCar 140] input(RoadRearRightV)
                = input("road.rearRight.v", "m/s", Some("mm/s"), "Vertical velocity of the road under the rear-right tyre when road.source = external");
            var MountFrontLeftCurrentCommand [FullCar 141, Pack4 36] input(CommandFrontLeft)
                = input(
                    "mount.frontLeft.currentCommand",
                    "A",
                    None,
                    "Commanded coil current of the front-left pad when control.mode = external; clamped to [0, 2] A",
                );
            var MountFrontRightCurrentCommand [FullCar 142, Pack4 37] input(CommandFrontRight)
                = input(
                    "mount.frontRight.currentCommand",
                    "A",
                    None,
                    "Commanded coil current of the front-right pad when control.mode = external; clamped to [0, 2] A",
                );
            var MountRearLeftCurrentCommand [FullCar 143, Pack4 38] input(CommandRearLeft)
                = input(
                    "mount.rearLeft.currentCommand",
                    "A",
                    None,
                    "Commanded coil current of the rear-left pad when control.mode = external; clamped to [0, 2] A",
                );
            var MountRearRightCurrentCommand [FullCar 144, Pack4 39] input(CommandRearRight)
                = input(
                    "mount.rearRight.currentCommand",
                    "A",
                    None,
                    "Commanded coil current of the rear-right pad when control.mode = external; clamped to [0, 2] A",
                );
            var FullControlRhoHat [FullCar 145, Pack4 77] state(controller[0], full::RHO_HAT)
                = local("control.rhoHat", "1/kg", "Controller estimate rho_hat of 1/m_b; starts at 1/(initialMassRatio*m_b); frozen unless semiActive").depending_on(FULL_CONTROL_RHO_HAT).state(STATE_SCALE);
            var FullControlGHat1 [FullCar 146, Pack4 78] state(controller[1], full::G_HAT)
                = local("control.gHat[1]", "1/s", "Controller estimate g_hat, weight of battery.v in U; starts at 0; frozen unless semiActive").depending_on(FULL_CONTROL_G_HAT_1).state(STATE_SCALE);
            var FullControlGHat2 [FullCar 147, Pack4 79] state(controller[2], full::G_HAT + 1)
                = local("control.gHat[2]", "m/(s.rad)", "Controller estimate g_hat, weight of battery.omega in U; starts at 0; frozen unless semiActive").depending_on(FULL_CONTROL_G_HAT_2).state(STATE_SCALE);
            var FullControlGHat3 [FullCar 148, Pack4 80] state(controller[3], full::G_HAT + 2)
                = local("control.gHat[3]", "1/s2", "Controller estimate g_hat, weight of battery.z in U; starts at 0; frozen unless semiActive").depending_on(FULL_CONTROL_G_HAT_3).state(STATE_SCALE);
            var FullControlGHat4 [FullCar 149, Pack4 81] state(controller[4], full::G_HAT + 3)
                = local("control.gHat[4]", "m/(s2.rad)", "Controller estimate g_hat, weight of battery.theta in U; starts at 0; frozen unless semiActive").depending_on(FULL_CONTROL_G_HAT_4).state(STATE_SCALE);
            var ControlFrontLeftCoilCurrent [FullCar 150, Pack4 82] state(coil[0], full::COIL[0])
                = local("control.frontLeft.coilCurrent", "A", "State of the front-left coil's lag tau_coil*I' = I_cmd - I (semiActive, external); starts at 2 A, frozen when passive").min(0.0).max(2.0).depending_on(FULL_CONTROL_FRONT_LEFT_COIL_CURRENT).state(STATE_SCALE);
            var ControlFrontRightCoilCurrent [FullCar 151, Pack4 83] state(coil[1], full::COIL[1])
                = local("control.frontRight.coilCurrent", "A", "State of the front-right coil's lag tau_coil*I' = I_cmd - I (semiActive, external); starts at 2 A, frozen when passive").min(0.0).max(2.0).depending_on(FULL_CONTROL_FRONT_RIGHT_COIL_CURRENT).state(STATE_SCALE);
            var ControlRearLeftCoilCurrent [FullCar 152, Pack4 84] state(coil[2], full::COIL[2])
                = local("control.rearLeft.coilCurrent", "A", "State of the rear-left coil's lag tau_coil*I' = I_cmd - I (semiActive, external); starts at 2 A, frozen when passive").min(0.0).max(2.0).depending_on(FULL_CONTROL_REAR_LEFT_COIL_CURRENT).state(STATE_SCALE);
            var ControlRearRightCoilCurrent [FullCar 153, Pack4 85] state(coil[3], full::COIL[3])
                = local("control.rearRight.coilCurrent", "A", "State of the rear-right coil's lag tau_coil*I' = I_cmd - I (semiActive, external); starts at 2 A, frozen when passive").min(0.0).max(2.0).depending_on(FULL_CONTROL_REAR_RIGHT_COIL_CURRENT).state(STATE_SCALE);
            var DerFullControlRhoHat [FullCar 154, Pack4 86] rate(controller_rates[0])
                = local("der(control.rhoHat)", "1/(kg.s)", "rho_hat' = -sigma1*S*U/rho_hat (0 at the floor when it would go lower, and unless semiActive)").depending_on(FULL_DER_FULL_CONTROL_RHO_HAT).derivative_of(Var::FullControlRhoHat);
            var DerFullControlGHat1 [FullCar 155, Pack4 87] rate(controller_rates[1])
                = local("der(control.gHat[1])", "1/s2", "g_hat_1' = sigma2*S*battery.v (0 unless semiActive)").depending_on(FULL_DER_FULL_CONTROL_G_HAT_1).derivative_of(Var::FullControlGHat1);
            var DerFullControlGHat2 [FullCar 156, Pack4 88] rate(controller_rates[2])
                = local("der(control.gHat[2])", "m/(s2.rad)", "g_hat_2' = sigma2*S*battery.omega (0 unless semiActive)").depending_on(FULL_DER_FULL_CONTROL_G_HAT_2).derivative_of(Var::FullControlGHat2);
            var DerFullControlGHat3 [FullCar 157, Pack4 89] rate(controller_rates[3])
                = local("der(control.gHat[3])", "1/s3", "g_hat_3' = sigma2*S*battery.z (0 unless semiActive)").depending_on(FULL_DER_FULL_CONTROL_G_HAT_3).derivative_of(Var::FullControlGHat3);
            var DerFullControlGHat4 [FullCar 158, Pack4 90] rate(controller_rates[4])
                = local("der(control.gHat[4])", "m/(s3.rad)", "g_hat_4' = sigma2*S*battery.theta (0 unless semiActive)").depending_on(FULL_DER_FULL_CONTROL_G_HAT_4).derivative_of(Var::FullControlGHat4);
            var DerControlFrontLeftCoilCurrent [FullCar 159, Pack4 91] rate(coil_rates[0])
                = local("der(control.frontLeft.coilCurrent)", "A/s", "(control.frontLeft.currentCommand - control.frontLeft.coilCurrent)/tau_coil (0 when passive)").depending_on(FULL_DER_CONTROL_FRONT_LEFT_COIL_CURRENT).derivative_of(Var::ControlFrontLeftCoilCurrent);
            var DerControlFrontRightCoilCurrent [FullCar 160, Pack4 92] rate(coil_rates[1])
                = local("der(control.frontRight.coilCurrent)", "A/s", "(control.frontRight.currentCommand - control.frontRight.coilCurrent)/tau_coil (0 when passive)").depending_on(FULL_DER_CONTROL_FRONT_RIGHT_COIL_CURRENT).derivative_of(Var::ControlFrontRightCoilCurrent);
            var DerControlRearLeftCoilCurrent [FullCar 161, Pack4 93] rate(coil_rates[2])
                = local("der(control.rearLeft.coilCurrent)", "A/s", "(control.rearLeft.currentCommand - control.rearLeft.coilCurrent)/tau_coil (0 when passive)").depending_on(FULL_DER_CONTROL_REAR_LEFT_COIL_CURRENT).derivative_of(Var::ControlRearLeftCoilCurrent);
            var DerControlRearRightCoilCurrent [FullCar 162, Pack4 94] rate(coil_rates[3])
                = local("der(control.rearRight.coilCurrent)", "A/s", "(control.rearRight.currentCommand - control.rearRight.coilCurrent)/tau_coil (0 when passive)").depending_on(FULL_DER_CONTROL_REAR_RIGHT_COIL_CURRENT).derivative_of(Var::ControlRearRightCoilCurrent);
            var FullValidityTyreLiftOff [FullCar 163, FullBody 89] count(TyreLiftOff)
                = counter("validity.tyreLiftOff", "Episodes since the start in which a tyre's total force (static load plus the linear tyre's force) reached zero, all four tyres");
            var FullValiditySuspensionTravel [FullCar 164, FullBody 90] count(SuspensionTravel)
                = counter("validity.suspensionTravel", "Episodes since the start in which a suspension deflection exceeded vehicle.suspensionTravel, all four suspensions");
            var FullValidityMreDeflection [FullCar 165, Pack4 95] count(MreDeflection)
                = counter("validity.mreDeflection", "Episodes since the start in which a pad's deflection left the range its parameter set was identified over, all four pads");
            var FullValidityMreRate [FullCar 166, Pack4 96] count(MreRate)
                = counter("validity.mreRate", "Episodes since the start in which a pad's deflection rate left the range its parameter set was identified over, all four pads");
            var PadFrontLeftX [Pack4 7] real(pads.front_left_x)
                = param("pad.frontLeft.x", "Forward coordinate xi of the front-left pad on the battery, from its CG (battery frame)")
                    .unit("m").start(0.265);
            var PadFrontLeftY [Pack4 8] real(pads.front_left_y)
                = param("pad.frontLeft.y", "Lateral coordinate eta of the front-left pad on the battery, from its CG, left positive (battery frame)")
                    .unit("m").start(0.5);
            var PadFrontRightX [Pack4 9] real(pads.front_right_x)
                = param("pad.frontRight.x", "Forward coordinate xi of the front-right pad on the battery, from its CG (battery frame)")
                    .unit("m").start(0.265);
            var PadFrontRightY [Pack4 10] real(pads.front_right_y)
                = param("pad.frontRight.y", "Lateral coordinate eta of the front-right pad on the battery, from its CG, left positive (battery frame)")
                    .unit("m").start(-0.5);
            var PadRearLeftX [Pack4 11] real(pads.rear_left_x)
                = param("pad.rearLeft.x", "Forward coordinate xi of the rear-left pad on the battery, from its CG (battery frame)")
                    .unit("m").start(-0.265);
            var PadRearLeftY [Pack4 12] real(pads.rear_left_y)
                = param("pad.rearLeft.y", "Lateral coordinate eta of the rear-left pad on the battery, from its CG, left positive (battery frame)")
                    .unit("m").start(0.5);
            var PadRearRightX [Pack4 13] real(pads.rear_right_x)
                = param("pad.rearRight.x", "Forward coordinate xi of the rear-right pad on the battery, from its CG (battery frame)")
                    .unit("m").start(-0.265);
            var PadRearRightY [Pack4 14] real(pads.rear_right_y)
                = param("pad.rearRight.y", "Lateral coordinate eta of the rear-right pad on the battery, from its CG, left positive (battery frame)")
                    .unit("m").start(-0.5);
            var PackFrontLeftForce [Pack4 73] output(pad_load[0]) input(LoadFrontLeft)
                = output(
                    "pack.frontLeft.force",
                    "N",
                    None,
                    "Force of the front-left pad on the chassis at its attachment point, upward positive: -mount.frontLeft.force",
                )
                    .depending_on(FULL_PACK_FRONT_LEFT_FORCE);
            var PackFrontRightForce [Pack4 74] output(pad_load[1]) input(LoadFrontRight)
                = output(
                    "pack.frontRight.force",
                    "N",
                    None,
                    "Force of the front-right pad on the chassis at its attachment point, upward positive: -mount.frontRight.force",
                )
                    .depending_on(FULL_PACK_FRONT_RIGHT_FORCE);
            var PackRearLeftForce [Pack4 75] output(pad_load[2]) input(LoadRearLeft)
                = output(
                    "pack.rearLeft.force",
                    "N",
                    None,
                    "Force of the rear-left pad on the chassis at its attachment point, upward positive: -mount.rearLeft.force",
                )
                    .depending_on(FULL_PACK_REAR_LEFT_FORCE);
            var PackRearRightForce [Pack4 76] output(pad_load[3]) input(LoadRearRight)
                = output(
                    "pack.rearRight.force",
                    "N",
                    None,
                    "Force of the rear-right pad on the chassis at its attachment point, upward positive: -mount.rearRight.force",
                )
                    .depending_on(FULL_PACK_REAR_RIGHT_FORCE);
            var AttachmentFrontLeftZ [FullBody 81] output(attachment[0]) input(AttachmentFrontLeftZ)
                = output(
                    "attachment.frontLeft.z",
                    "m",
                    MM,
                    "Vertical position of the front-left pad's chassis attachment point, world frame, from static equilibrium",
                )
                    .depending_on(FULL_ATTACHMENT_FRONT_LEFT_Z);
            var AttachmentFrontRightZ [FullBody 82] output(attachment[1]) input(AttachmentFrontRightZ)
                = output(
                    "attachment.frontRight.z",
                    "m",
                    MM,
                    "Vertical position of the front-right pad's chassis attachment point, world frame, from static equilibrium",
                )
                    .depending_on(FULL_ATTACHMENT_FRONT_RIGHT_Z);
            var AttachmentRearLeftZ [FullBody 83] output(attachment[2]) input(AttachmentRearLeftZ)
                = output(
                    "attachment.rearLeft.z",
                    "m",
                    MM,
                    "Vertical position of the rear-left pad's chassis attachment point, world frame, from static equilibrium",
                )
                    .depending_on(FULL_ATTACHMENT_REAR_LEFT_Z);
            var AttachmentRearRightZ [FullBody 84] output(attachment[3]) input(AttachmentRearRightZ)
                = output(
                    "attachment.rearRight.z",
                    "m",
                    MM,
                    "Vertical position of the rear-right pad's chassis attachment point, world frame, from static equilibrium",
                )
                    .depending_on(FULL_ATTACHMENT_REAR_RIGHT_Z);
            var AttachmentFrontLeftV [FullBody 85] output(attachment[4]) input(AttachmentFrontLeftV)
                = output(
                    "attachment.frontLeft.v",
                    "m/s",
                    Some("mm/s"),
                    "Vertical velocity of the front-left pad's chassis attachment point",
                )
                    .depending_on(FULL_ATTACHMENT_FRONT_LEFT_V);
            var AttachmentFrontRightV [FullBody 86] output(attachment[5]) input(AttachmentFrontRightV)
                = output(
                    "attachment.frontRight.v",
                    "m/s",
                    Some("mm/s"),
                    "Vertical velocity of the front-right pad's chassis attachment point",
                )
                    .depending_on(FULL_ATTACHMENT_FRONT_RIGHT_V);
            var AttachmentRearLeftV [FullBody 87] output(attachment[6]) input(AttachmentRearLeftV)
                = output(
                    "attachment.rearLeft.v",
                    "m/s",
                    Some("mm/s"),
                    "Vertical velocity of the rear-left pad's chassis attachment point",
                )
                    .depending_on(FULL_ATTACHMENT_REAR_LEFT_V);
            var AttachmentRearRightV [FullBody 88] output(attachment[7]) input(AttachmentRearRightV)
                = output(
                    "attachment.rearRight.v",
                    "m/s",
                    Some("mm/s"),
                    "Vertical velocity of the rear-right pad's chassis attachment point",
                )
                    .depending_on(FULL_ATTACHMENT_REAR_RIGHT_V);
            view ChassisZ [Pack 20]
                = input(
                    "chassis.z",
                    "m",
                    MM,
                    "Chassis CG vertical displacement, up positive; extrapolated in a step with chassis.v or its derivative",
                );
            view ChassisV [Pack 22]
                = input("chassis.v", "m/s", Some("mm/s"), "Chassis CG vertical velocity, up positive");
            view ChassisTheta [Pack 21]
                = input(
                    "chassis.theta",
                    "rad",
                    DEG,
                    "Chassis pitch angle, nose-down positive; extrapolated in a step with chassis.omega or its derivative",
                );
            view ChassisOmega [Pack 23]
                = input("chassis.omega", "rad/s", None, "Chassis pitch rate, nose-down positive");
            view PackForce [Body 18]
                = input(
                    "pack.force",
                    "N",
                    None,
                    "Force of the battery pack on the chassis, upward positive (MRBDPack's pack.force)",
                );
            view PackMoment [Body 19]
                = input(
                    "pack.moment",
                    "N.m",
                    None,
                    "Moment of the battery pack on the chassis about its CG, nose-down positive (MRBDPack's pack.moment)",
                );
            view AttachmentFrontLeftZ [Pack4 28]
                = input(
                    "attachment.frontLeft.z",
                    "m",
                    MM,
                    "Vertical position of the front-left pad's chassis attachment point, world frame, from static equilibrium; extrapolated in a step with attachment.frontLeft.v or its derivative",
                );
            view AttachmentFrontRightZ [Pack4 29]
                = input(
                    "attachment.frontRight.z",
                    "m",
                    MM,
                    "Vertical position of the front-right pad's chassis attachment point, world frame, from static equilibrium; extrapolated in a step with attachment.frontRight.v or its derivative",
                );
            view AttachmentRearLeftZ [Pack4 30]
                = input(
                    "attachment.rearLeft.z",
                    "m",
                    MM,
                    "Vertical position of the rear-left pad's chassis attachment point, world frame, from static equilibrium; extrapolated in a step with attachment.rearLeft.v or its derivative",
                );
            view AttachmentRearRightZ [Pack4 31]
                = input(
                    "attachment.rearRight.z",
                    "m",
                    MM,
                    "Vertical position of the rear-right pad's chassis attachment point, world frame, from static equilibrium; extrapolated in a step with attachment.rearRight.v or its derivative",
                );
            view AttachmentFrontLeftV [Pack4 32]
                = input("attachment.frontLeft.v", "m/s", Some("mm/s"), "Vertical velocity of the front-left pad's chassis attachment point");
            view AttachmentFrontRightV [Pack4 33]
                = input("attachment.frontRight.v", "m/s", Some("mm/s"), "Vertical velocity of the front-right pad's chassis attachment point");
            view AttachmentRearLeftV [Pack4 34]
                = input("attachment.rearLeft.v", "m/s", Some("mm/s"), "Vertical velocity of the rear-left pad's chassis attachment point");
            view AttachmentRearRightV [Pack4 35]
                = input("attachment.rearRight.v", "m/s", Some("mm/s"), "Vertical velocity of the rear-right pad's chassis attachment point");
            view PackFrontLeftForce [FullBody 44]
                = input(
                    "pack.frontLeft.force",
                    "N",
                    None,
                    "Force of the front-left pad on the chassis at its attachment point, upward positive (MRBDPack4's pack.frontLeft.force)",
                );
            view PackFrontRightForce [FullBody 45]
                = input(
                    "pack.frontRight.force",
                    "N",
                    None,
                    "Force of the front-right pad on the chassis at its attachment point, upward positive (MRBDPack4's pack.frontRight.force)",
                );
            view PackRearLeftForce [FullBody 46]
                = input(
                    "pack.rearLeft.force",
                    "N",
                    None,
                    "Force of the rear-left pad on the chassis at its attachment point, upward positive (MRBDPack4's pack.rearLeft.force)",
                );
            view PackRearRightForce [FullBody 47]
                = input(
                    "pack.rearRight.force",
                    "N",
                    None,
                    "Force of the rear-right pad on the chassis at its attachment point, upward positive (MRBDPack4's pack.rearRight.force)",
                );
        }
    };
}
