//! The full car's model core (model/full_car.rs) against docs/full-car.md: with the same road
//! on both sides it is the half car; a pure roll, the bolted sharing, the body and the pack
//! coupled, the exact derivatives and the static loads against independent computations.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[allow(dead_code)]
mod common;

use common::Lcg;
use MRBDHalfCar::model::control::ControlMode;
use MRBDHalfCar::model::dual::Dual;
use MRBDHalfCar::model::full_car::{
    self, Drive4, FullCar, FullCarParameters, State4, COIL, G_HAT, N_DOF, PHI_B, PHI_S, RHO_HAT, THETA_B, THETA_S, Z_B,
    Z_S, Z_U,
};
use MRBDHalfCar::model::half_car::{self, Drive, HalfCar, RoadInput, Subsystem};
use MRBDHalfCar::model::road::RoadPoint;
use MRBDHalfCar::model::tyre::TyreContact;
use MRBDHalfCar::model::vehicle::{VehicleParameters, GRAVITY};
use MRBDHalfCar::model::{ModelParameters, Mount};

/// The largest relative difference a test saw: its measured figure (printed with --nocapture).
#[derive(Default)]
struct Worst(f64);

impl Worst {
    /// Asserts |got − expected| <= tol·scale and records the ratio.
    fn check(&mut self, got: f64, expected: f64, scale: f64, tol: f64, what: &str) {
        let err = if got == expected {
            0.0
        } else {
            (got - expected).abs() / scale
        };
        self.0 = self.0.max(err);
        assert!(err <= tol, "{what}: {got} vs {expected} ({err:e} of {scale})");
    }
}

fn half_car(mount: Mount, control: ControlMode, contact: TyreContact) -> HalfCar {
    ModelParameters {
        mount,
        control,
        tyre_contact: contact,
        ..Default::default()
    }
    .half_car()
}

/// The default half car with its front and rear made different (the defaults have equal wheel
/// masses and lever arms r_1 = r_2, where a front-rear mix-up would not show).
fn lopsided() -> VehicleParameters {
    VehicleParameters {
        m_u1: 34.0,
        m_u2: 27.0,
        r_1: 0.31,
        r_2: 0.22,
        k_s2: 19_000.0,
        c_t2: 150.0,
        i_b: 41.0,
        ..ModelParameters::default().vehicle
    }
}

/// A random half-car state: millimetres to centimetres, milliradians, the controller's
/// estimates around their initial values and coils anywhere in [0, 2] A. `wheel` scales the
/// wheels' motion (large enough and a unilateral tyre leaves the road).
fn random_half_state(rng: &mut Lcg, car: &HalfCar, wheel: f64) -> half_car::State {
    let mut y = car.initial_state();
    let scale = [wheel, wheel, 0.02, 0.01, 0.02, 0.01];
    for (i, s) in scale.into_iter().enumerate() {
        y[i] = s * rng.normal();
        y[i + half_car::N_DOF] = 10.0 * s * rng.normal();
    }
    y[half_car::ENERGY] = rng.uniform();
    y[half_car::RHO_HAT] = (0.1 + rng.uniform()) / car.vehicle.m_b;
    for k in 0..4 {
        y[half_car::G_HAT + k] = rng.normal();
    }
    for i in half_car::COIL {
        y[i] = 2.0 * rng.uniform();
    }
    y
}

/// Which full-car states hold each half-car state when left equals right.
fn full_slots(i: usize) -> Vec<usize> {
    use half_car as h;
    let position = |k: usize| match k {
        h::Z_U1 => vec![Z_U[0], Z_U[1]],
        h::Z_U2 => vec![Z_U[2], Z_U[3]],
        h::Z_S => vec![Z_S],
        h::THETA_S => vec![THETA_S],
        h::Z_B => vec![Z_B],
        _ => vec![THETA_B],
    };
    match i {
        _ if i < h::N_DOF => position(i),
        _ if i < 2 * h::N_DOF => position(i - h::N_DOF).into_iter().map(|j| j + N_DOF).collect(),
        h::ENERGY => vec![full_car::ENERGY],
        h::RHO_HAT => vec![RHO_HAT],
        _ if (h::G_HAT..h::G_HAT + 4).contains(&i) => vec![G_HAT + i - h::G_HAT],
        _ if i == h::COIL[0] => vec![COIL[0], COIL[1]],
        _ => vec![COIL[2], COIL[3]],
    }
}

fn symmetric_state(yh: &half_car::State) -> State4 {
    let mut y = [0.0; full_car::N_STATES];
    for (i, &value) in yh.iter().enumerate().take(half_car::N_HALF_STATES) {
        for j in full_slots(i) {
            y[j] = value;
        }
    }
    y
}

#[test]
fn with_the_same_road_on_both_sides_the_full_car_is_the_half_car() {
    let mut rng = Lcg::new(11);
    let mut worst = Worst::default();
    let cases = [
        (Mount::Mre, ControlMode::Passive, TyreContact::Linear),
        (Mount::Mre, ControlMode::Passive, TyreContact::Unilateral),
        (Mount::Bolted, ControlMode::Passive, TyreContact::Linear),
        (Mount::Bolted, ControlMode::SemiActive, TyreContact::Unilateral),
        (Mount::Mre, ControlMode::SemiActive, TyreContact::Linear),
        (Mount::Mre, ControlMode::SemiActive, TyreContact::Unilateral),
        (Mount::Mre, ControlMode::External, TyreContact::Linear),
    ];
    for ((mount, control, contact), vehicle) in cases.into_iter().flat_map(|c| [(c, None), (c, Some(lopsided()))]) {
        let mut half = half_car(mount, control, contact);
        if let Some(v) = vehicle {
            half.vehicle = v;
            half.static_load = v.static_tyre_loads(mount == Mount::Bolted);
        }
        let full = FullCar::from_half_car(&half);
        let mut lifted = 0;
        for n in 0..200 {
            let wheel = if n % 2 == 0 { 0.01 } else { 0.08 };
            let yh = random_half_state(&mut rng, &half, wheel);
            let y = symmetric_state(&yh);
            let (front, rear) = (
                RoadPoint {
                    z: 0.02 * rng.normal(),
                    v: 0.2 * rng.normal(),
                },
                RoadPoint {
                    z: 0.02 * rng.normal(),
                    v: 0.2 * rng.normal(),
                },
            );
            let commands = [2.0 * rng.uniform(), 2.0 * rng.uniform()];
            let drive_h = Drive {
                road: RoadInput { front, rear },
                commands,
                ..Default::default()
            };
            let drive = Drive4 {
                road: [front, front, rear, rear],
                commands: [commands[0], commands[0], commands[1], commands[1]],
                ..Default::default()
            };
            let (mut dh, mut df) = ([0.0; half_car::N_STATES], [0.0; full_car::N_STATES]);
            half.derivative_driven(&yh, &drive_h, &mut dh);
            full.derivative_driven(&y, &drive, &mut df);
            let r = full.respond(&y, &drive);
            lifted += r.elements.contact_indicator.iter().filter(|g| **g < 0.0).count();
            for (i, &expected) in dh.iter().enumerate().take(half_car::N_HALF_STATES) {
                for j in full_slots(i) {
                    let what = format!("{mount:?} {control:?} {contact:?}: slot {i} -> {j}");
                    // Measured: at most 5.0e-16 relative.
                    worst.check(df[j], expected, expected.abs(), 5e-15, &what);
                }
            }
            for i in [PHI_S, PHI_B, PHI_S + N_DOF, PHI_B + N_DOF] {
                assert_eq!(df[i], 0.0, "{mount:?} {control:?}: roll slot {i}");
            }
            // Each left corner is its right corner, bit for bit.
            assert_eq!(r.battery_force[0], r.battery_force[1]);
            assert_eq!(r.battery_force[2], r.battery_force[3]);
        }
        if contact == TyreContact::Unilateral {
            assert!(lifted > 20, "{mount:?} {control:?}: only {lifted} tyres off the road");
        }
    }
    println!("worst relative difference to the half car: {:e}", worst.0);
}

/// The page's defaults and the mapping of the half car's axle values.
#[test]
fn the_mapping_halves_the_axle_values_and_keeps_the_bodies() {
    let v = ModelParameters::default().vehicle;
    let p = FullCarParameters::from_half_car(&v);
    let front = [p.front.m_u, p.front.k_s, p.front.c_s, p.front.k_t, p.front.c_t];
    let rear = [p.rear.m_u, p.rear.k_s, p.rear.c_s, p.rear.k_t, p.rear.c_t];
    assert_eq!(front, [15.0, 8_000.0, 1_250.0, 45_000.0, 90.0]);
    assert_eq!(rear, [15.0, 8_000.0, 750.0, 80_000.0, 65.0]);
    assert_eq!((p.t_f, p.t_r, p.y_p, p.i_sx), (1.55, 1.55, 0.5, 255.0));
    assert!((p.i_bx - 24.6667).abs() < 1e-4, "{}", p.i_bx);
    assert_eq!(
        [p.m_s, p.i_s, p.m_b, p.i_b, p.l_f, p.l_r, p.r_f, p.r_r, p.r_1, p.r_2],
        [v.m_s, v.i_s, v.m_b, v.i_b, v.l_f, v.l_r, v.r_f, v.r_r, v.r_1, v.r_2]
    );
    assert!(p.check().is_ok());
    // The bolts share the roll moment over ±y_p; the roll inertias divide.
    for bad in [
        FullCarParameters { y_p: 0.0, ..p },
        FullCarParameters { i_sx: 0.0, ..p },
        FullCarParameters { i_bx: f64::NAN, ..p },
    ] {
        assert!(bad.check().is_err(), "{bad:?}");
    }
    let half = half_car(Mount::Mre, ControlMode::Passive, TyreContact::Linear);
    assert_eq!(FullCar::from_half_car(&half).n_pad, 1.0);
}

#[test]
fn a_pure_chassis_roll_meets_the_springs_and_pads_roll_stiffness_alone() {
    let mut worst = Worst::default();
    for mount in [Mount::Mre, Mount::Bolted] {
        let full = FullCar::from_half_car(&half_car(mount, ControlMode::Passive, TyreContact::Linear));
        let p = full.vehicle;
        for phi in [1e-3, -4e-3, 2e-2] {
            let mut y = full.initial_state();
            y[PHI_S] = phi;
            if mount == Mount::Bolted {
                // The bolted battery rolls with the chassis.
                y[PHI_B] = phi;
            }
            let r = full.respond(&y, &Drive4::default());
            let a = r.acceleration;
            let springs = -(p.front.k_s * p.t_f * p.t_f + p.rear.k_s * p.t_r * p.t_r) / 2.0 * phi;
            // The pads, at δ_p = Y_p·φ: the pad law evaluated here, at the passive current.
            let pad = |d: f64| {
                let c = ModelParameters::default().parameter_set.at_current(full.current);
                full.n_pad * (c.k0 * d + c.alpha * (c.beta * d).sinh())
            };
            let pads = if mount == Mount::Mre {
                -2.0 * p.y_p * (pad(p.y_p * phi) - pad(-p.y_p * phi))
            } else {
                0.0
            };
            let inertia = if mount == Mount::Mre { p.i_sx } else { p.i_sx + p.i_bx };
            let expected = (springs + pads) / inertia;
            let what = format!("{mount:?} {phi}");
            // Measured (all of this test): at most 2.0e-16 relative.
            worst.check(a[PHI_S], expected, expected.abs(), 2e-15, &what);
            if mount == Mount::Mre {
                let battery = 2.0 * p.y_p * (pad(p.y_p * phi) - pad(-p.y_p * phi)) / p.i_bx;
                worst.check(a[PHI_B], battery, battery.abs(), 2e-15, &what);
            } else {
                assert_eq!(a[PHI_B], a[PHI_S]);
            }
            // No heave or pitch: only the rounding of the pads' ±sinh.
            for i in [Z_S, THETA_S, Z_B, THETA_B] {
                worst.check(a[i], 0.0, expected.abs(), 2e-15, &format!("{what}: slot {i}"));
            }
            // Each wheel is pulled by its own spring: z̈_u = −F_s/m_u, F_s = −k_s·y_j·φ.
            for (j, ([_, yj], c)) in p.wheel_points().into_iter().zip(p.corners()).enumerate() {
                let wheel = c.k_s * yj * phi / c.m_u;
                worst.check(a[Z_U[j]], wheel, wheel.abs(), 2e-15, &format!("{what}: wheel {j}"));
            }
        }
    }
    println!("worst relative difference in the pure roll: {:e}", worst.0);
}

/// A random asymmetric full-car state (rolled, twisted).
fn random_state(rng: &mut Lcg, car: &FullCar) -> State4 {
    let mut y = car.initial_state();
    let scale = [0.01, 0.01, 0.01, 0.01, 0.02, 0.01, 0.01, 0.02, 0.01, 0.01];
    for (i, s) in scale.into_iter().enumerate() {
        y[i] = s * rng.normal();
        y[i + N_DOF] = 10.0 * s * rng.normal();
    }
    y[full_car::ENERGY] = rng.uniform();
    y[RHO_HAT] = (0.5 + rng.uniform()) / car.vehicle.m_b;
    for k in 0..4 {
        y[G_HAT + k] = rng.normal();
    }
    for i in COIL {
        y[i] = 2.0 * rng.uniform();
    }
    y
}

fn random_road(rng: &mut Lcg) -> [RoadPoint; 4] {
    std::array::from_fn(|_| RoadPoint {
        z: 0.02 * rng.normal(),
        v: 0.2 * rng.normal(),
    })
}

#[test]
fn the_bolted_reactions_move_the_battery_with_the_least_norm_sharing() {
    use nalgebra::{Matrix3x4, Vector3, Vector4};
    let mut rng = Lcg::new(5);
    let full = FullCar::from_half_car(&half_car(Mount::Bolted, ControlMode::Passive, TyreContact::Linear));
    let p = full.vehicle;
    let x_b = p.bolted_battery_x();
    let mut worst = Worst::default();
    for _ in 0..50 {
        let y = random_state(&mut rng, &full);
        let r = full.respond(&y, &Drive4::road(random_road(&mut rng)));
        let (a, f) = (r.acceleration, r.battery_force);
        // The one rigid body: M_sb·[z̈_s, θ̈_s, φ̈_s] is the suspensions' force and moments.
        let fs = r.elements.suspension_force;
        let points = p.wheel_points();
        let load = [
            fs.iter().sum::<f64>(),
            -fs.iter().zip(&points).map(|(f, [x, _])| x * f).sum::<f64>(),
            fs.iter().zip(&points).map(|(f, [_, y])| y * f).sum::<f64>(),
        ];
        let m = [
            [p.m_s + p.m_b, -p.m_b * x_b, 0.0],
            [-p.m_b * x_b, p.i_s + p.i_b + p.m_b * x_b * x_b, 0.0],
            [0.0, 0.0, p.i_sx + p.i_bx],
        ];
        let q = [a[Z_S], a[THETA_S], a[PHI_S]];
        let load_scale = load.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (row, expected) in m.iter().zip(load) {
            let got: f64 = row.iter().zip(q).map(|(m, q)| m * q).sum();
            // Measured (all of this test): at most 4.2e-16 of the scale.
            worst.check(got, expected, load_scale, 5e-15, "M_sb·q''");
        }
        assert_eq!(
            [a[Z_B], a[THETA_B], a[PHI_B]],
            [a[Z_S] - a[THETA_S] * x_b, a[THETA_S], a[PHI_S]]
        );
        // The battery's three equations.
        let pads = p.battery_pad_points();
        let needed = [a[Z_B] * p.m_b, a[THETA_B] * p.i_b, a[PHI_B] * p.i_bx];
        let got = [
            f.iter().sum::<f64>(),
            -f.iter().zip(&pads).map(|(f, [x, _])| x * f).sum::<f64>(),
            f.iter().zip(&pads).map(|(f, [_, y])| y * f).sum::<f64>(),
        ];
        let scale = f.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let needed_scale = scale * (1.0 + p.r_1.max(p.r_2) + p.y_p);
        for (g, n) in got.iter().zip(needed) {
            worst.check(*g, n, needed_scale, 5e-15, "the battery's equations");
        }
        // The least-norm solution of those three equations, by the pseudo-inverse.
        let rows = Matrix3x4::from_fn(|i, j| [1.0, -pads[j][0], pads[j][1]][i]);
        let pinv = rows.transpose() * (rows * rows.transpose()).try_inverse().unwrap();
        let least = pinv * Vector3::from(needed);
        let got = Vector4::from(f);
        for k in 0..4 {
            worst.check(got[k], least[k], scale, 5e-15, "the pseudo-inverse's reactions");
        }
        // Orthogonal to the one sharing that moves nothing, +FL −FR −RL +RR.
        worst.check(f[0] - f[1] - f[2] + f[3], 0.0, scale, 5e-15, "the null sharing");
    }
    println!("worst relative difference of the bolted reactions: {:e}", worst.0);
}

#[test]
fn the_body_and_the_pack_coupled_are_the_full_car() {
    let mut rng = Lcg::new(3);
    for control in [ControlMode::Passive, ControlMode::SemiActive] {
        let full = FullCar::from_half_car(&half_car(Mount::Mre, control, TyreContact::Unilateral));
        let body = FullCar {
            subsystem: Subsystem::Body,
            ..full.clone()
        };
        let pack = FullCar {
            subsystem: Subsystem::Pack,
            ..full.clone()
        };
        for _ in 0..50 {
            let y = random_state(&mut rng, &full);
            let road = random_road(&mut rng);
            let mut whole = [0.0; full_car::N_STATES];
            full.derivative(&y, &road, &mut whole);
            // The body's attachment motions drive the pack; the pack's forces load the body.
            let pack_drive = Drive4 {
                attachments: body.attachment_motion(&y),
                ..Default::default()
            };
            let mut dp = [0.0; full_car::N_STATES];
            pack.derivative_driven(&y, &pack_drive, &mut dp);
            let load = pack.respond(&y, &pack_drive).pack_load;
            let mut db = [0.0; full_car::N_STATES];
            body.derivative_driven(
                &y,
                &Drive4 {
                    road,
                    load,
                    ..Default::default()
                },
                &mut db,
            );
            let battery = [Z_B, THETA_B, PHI_B];
            for i in 0..full_car::N_STATES {
                let position = i % N_DOF;
                let expected = if i >= 2 * N_DOF || battery.contains(&position) {
                    dp[i]
                } else {
                    db[i]
                };
                // Measured: equal bit for bit (the same pad and chassis arithmetic).
                assert_eq!(whole[i], expected, "{control:?}: slot {i}");
            }
        }
    }
}

/// Max over the state derivative of |exact − central difference|, relative to the largest exact
/// component, along a random direction of the state (and of the pack's and the body's inputs).
fn derivative_error(car: &FullCar, rng: &mut Lcg) -> f64 {
    let y = random_state(rng, car);
    let dir: State4 = std::array::from_fn(|i| 0.01 * rng.normal() * y[i].abs().max(1e-3));
    let drive = Drive4 {
        road: random_road(rng),
        attachments: std::array::from_fn(|_| [0.01 * rng.normal(), 0.1 * rng.normal()]),
        load: std::array::from_fn(|_| 300.0 * rng.normal()),
        commands: std::array::from_fn(|_| 2.0 * rng.uniform()),
    };
    let drive_dir: Drive4 = Drive4 {
        attachments: std::array::from_fn(|_| [1e-3 * rng.normal(), 1e-2 * rng.normal()]),
        load: std::array::from_fn(|_| 30.0 * rng.normal()),
        ..Default::default()
    };
    let at = |s: f64| -> (State4, Drive4) {
        let y: State4 = std::array::from_fn(|i| y[i] + s * dir[i]);
        let mut d = drive;
        for p in 0..4 {
            d.load[p] += s * drive_dir.load[p];
            for k in 0..2 {
                d.attachments[p][k] += s * drive_dir.attachments[p][k];
            }
        }
        (y, d)
    };
    let yd: State4<Dual> = std::array::from_fn(|i| Dual::new(y[i], dir[i]));
    let mut dd = Drive4::<Dual> {
        road: drive.road.map(|r| r.lift()),
        commands: drive.commands.map(|c| Dual::new(c, 0.0)),
        ..Default::default()
    };
    for p in 0..4 {
        dd.load[p] = Dual::new(drive.load[p], drive_dir.load[p]);
        for k in 0..2 {
            dd.attachments[p][k] = Dual::new(drive.attachments[p][k], drive_dir.attachments[p][k]);
        }
    }
    let mut exact = [Dual::default(); full_car::N_STATES];
    car.derivative_driven(&yd, &dd, &mut exact);
    let mut value = [0.0; full_car::N_STATES];
    car.derivative_driven(&y, &drive, &mut value);
    let h = 1e-4;
    let (mut plus, mut minus) = ([0.0; full_car::N_STATES], [0.0; full_car::N_STATES]);
    let (yp, dp) = at(h);
    car.derivative_driven(&yp, &dp, &mut plus);
    let (ym, dm) = at(-h);
    car.derivative_driven(&ym, &dm, &mut minus);
    let scale = exact.iter().fold(0.0f64, |m, d| m.max(d.eps.abs()));
    assert!(scale > 0.0);
    let mut worst = 0.0f64;
    for i in 0..full_car::N_STATES {
        assert_eq!(exact[i].re, value[i], "slot {i}: the value is the f64 evaluation");
        let numeric = (plus[i] - minus[i]) / (2.0 * h);
        worst = worst.max((exact[i].eps - numeric).abs() / scale);
    }
    worst
}

#[test]
fn the_dual_number_derivatives_are_the_central_differences() {
    let mut rng = Lcg::new(17);
    let mut worst = 0.0f64;
    for (mount, control, subsystem) in [
        (Mount::Mre, ControlMode::Passive, Subsystem::Full),
        (Mount::Mre, ControlMode::SemiActive, Subsystem::Full),
        (Mount::Mre, ControlMode::External, Subsystem::Full),
        (Mount::Bolted, ControlMode::SemiActive, Subsystem::Full),
        (Mount::Mre, ControlMode::SemiActive, Subsystem::Pack),
        (Mount::Mre, ControlMode::Passive, Subsystem::Body),
    ] {
        let car = FullCar {
            subsystem,
            ..FullCar::from_half_car(&half_car(mount, control, TyreContact::Linear))
        };
        for _ in 0..20 {
            let err = derivative_error(&car, &mut rng);
            // Measured: at most 1.8e-8 (the central difference's truncation and rounding).
            assert!(err <= 2e-7, "{mount:?} {control:?} {subsystem:?}: {err:e}");
            worst = worst.max(err);
        }
    }
    println!("worst relative difference to the central differences: {worst:e}");
}

#[test]
fn the_static_loads_are_the_pages_and_the_half_cars_halves() {
    let mut worst = Worst::default();
    for (v, bolted) in [ModelParameters::default().vehicle, lopsided()]
        .into_iter()
        .flat_map(|v| [(v, false), (v, true)])
    {
        let p = FullCarParameters::from_half_car(&v);
        let loads = p.static_tyre_loads(bolted);
        let half = v.static_tyre_loads(bolted);
        let expected = [half[0] / 2.0, half[0] / 2.0, half[1] / 2.0, half[1] / 2.0];
        for (l, e) in loads.iter().zip(expected) {
            // Measured (all of this test): at most 2.8e-16 relative.
            worst.check(*l, e, e, 3e-15, "a corner's static load");
        }
        let weight = (p.m_s + p.m_b + 2.0 * p.front.m_u + 2.0 * p.rear.m_u) * GRAVITY;
        worst.check(loads.iter().sum::<f64>(), weight, weight, 3e-15, "the total");
    }
    println!("worst relative difference of the static loads: {:e}", worst.0);
    let p = FullCarParameters::from_half_car(&ModelParameters::default().vehicle);
    // docs/full-car.md: 2 213.3 N per front corner and 3 229.4 N per rear corner.
    let loads = p.static_tyre_loads(false);
    assert!(
        (loads[0] - 2213.3).abs() < 0.05 && (loads[2] - 3229.4).abs() < 0.05,
        "{loads:?}"
    );
    let full = FullCar::from_half_car(&half_car(Mount::Mre, ControlMode::Passive, TyreContact::Linear));
    assert_eq!(full.static_load, loads);
}
