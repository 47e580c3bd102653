//! Physics checks of the model against independent facts: the linear
//! matrices, conservation of energy and the frequency response.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use MRBDHalfCar::model::half_car::{HalfCar, RoadInput, State, N_DOF, N_PASSIVE_STATES, N_STATES};
use MRBDHalfCar::model::integrator::{Dopri5, Ode, Tolerance};
use MRBDHalfCar::model::linear::{battery_response, LinearModel};
use MRBDHalfCar::model::{ModelParameters, Mount, ParameterSet, Simulation};

fn configurations() -> Vec<ModelParameters> {
    let mut all = vec![];
    for mount in [Mount::Bolted, Mount::Mre] {
        for set in [ParameterSet::Optimized, ParameterSet::Yu2016, ParameterSet::PaperUnits] {
            for current in [0.0, 1.0, 1.5, 2.0] {
                all.push(ModelParameters {
                    mount,
                    parameter_set: set,
                    current,
                    ..Default::default()
                });
            }
        }
    }
    all
}

fn n_dof(car: &HalfCar) -> usize {
    if car.mount == Mount::Mre {
        6
    } else {
        4
    }
}

/// The generalised coordinate i of the state (bolted uses the first four).
fn accelerations(car: &HalfCar, y: &State) -> Vec<f64> {
    car.response(y, &RoadInput::default()).acceleration[..n_dof(car)].to_vec()
}

#[test]
fn matrices_are_symmetric_and_are_the_jacobian_of_the_equations_of_motion() {
    for p in configurations() {
        let car = p.half_car();
        let lin = LinearModel::new(&car);
        let n = n_dof(&car);
        for m in [&lin.mass, &lin.damping, &lin.stiffness] {
            assert!((m - m.transpose()).abs().max() == 0.0, "{p:?} not symmetric");
        }
        // K = −M·∂a/∂q and C = −M·∂a/∂q' at rest, by central differences.
        for (offset, matrix, name) in [(0, &lin.stiffness, "K"), (N_DOF, &lin.damping, "C")] {
            for j in 0..n {
                let h = 1e-9;
                let (mut yp, mut ym) = ([0.0; N_STATES], [0.0; N_STATES]);
                yp[offset + j] = h;
                ym[offset + j] = -h;
                let (ap, am) = (accelerations(&car, &yp), accelerations(&car, &ym));
                for i in 0..n {
                    let force: f64 = (0..n).map(|r| lin.mass[(i, r)] * (ap[r] - am[r]) / (2.0 * h)).sum();
                    let expected = matrix[(i, j)];
                    let scale = matrix.abs().max();
                    // Measured: at most 6.2e-11 of the scale (differences of 1e-9 steps).
                    assert!(
                        (-force - expected).abs() <= 6e-10 * scale,
                        "{name}[{i},{j}] {p:?}: {} vs {expected}",
                        -force
                    );
                }
            }
        }
    }
}

/// The half-car plus two quadratures: road input work and total dissipation.
/// The model's states plus road work and dissipation in tyres and suspensions.
const AUDIT: usize = N_STATES + 2;

struct EnergyAudit<'a> {
    car: &'a HalfCar,
    rear_on_road: bool,
}

impl EnergyAudit<'_> {
    fn road(&self, t: f64) -> RoadInput {
        RoadInput {
            front: self.car.road.front(t),
            rear: self.car.road.rear(t, self.rear_on_road),
        }
    }
}

impl Ode<AUDIT> for EnergyAudit<'_> {
    fn rhs(&self, t: f64, y: &[f64; AUDIT], dy: &mut [f64; AUDIT]) {
        let mut s = [0.0; N_STATES];
        s.copy_from_slice(&y[..N_STATES]);
        let road = self.road(t);
        let mut ds = [0.0; N_STATES];
        self.car.derivative(&s, &road, &mut ds);
        dy[..N_STATES].copy_from_slice(&ds);
        let e = self.car.elements(&s, &road);
        let p = &self.car.vehicle;
        dy[N_STATES] = e.tyre_force[0] * road.front.v + e.tyre_force[1] * road.rear.v;
        dy[N_STATES + 1] = p.c_t1 * e.tyre_rate[0].powi(2)
            + p.c_t2 * e.tyre_rate[1].powi(2)
            + p.c_s1 * e.suspension_rate[0].powi(2)
            + p.c_s2 * e.suspension_rate[1].powi(2)
            + ds[12];
    }
}

fn stored_energy(car: &HalfCar, y: &[f64; AUDIT], road: &RoadInput) -> f64 {
    let mut s = [0.0; N_STATES];
    s.copy_from_slice(&y[..N_STATES]);
    let lin = LinearModel::new(car);
    let n = n_dof(car);
    let mut kinetic = 0.0;
    for i in 0..n {
        for j in 0..n {
            kinetic += 0.5 * lin.mass[(i, j)] * s[i + N_DOF] * s[j + N_DOF];
        }
    }
    let e = car.elements(&s, road);
    let p = &car.vehicle;
    let mut potential = 0.5 * p.k_t1 * e.tyre_deflection[0].powi(2)
        + 0.5 * p.k_t2 * e.tyre_deflection[1].powi(2)
        + 0.5 * p.k_s1 * e.suspension_deflection[0].powi(2)
        + 0.5 * p.k_s2 * e.suspension_deflection[1].powi(2);
    if car.mount == Mount::Mre {
        for i in 0..2 {
            potential += car.n_pad * car.mre[i].potential(e.mount_deflection[i]);
        }
    }
    kinetic + potential
}

#[test]
fn road_work_equals_stored_plus_dissipated_energy() {
    for mount in [Mount::Bolted, Mount::Mre] {
        for set in [ParameterSet::Optimized, ParameterSet::PaperUnits] {
            let p = ModelParameters {
                mount,
                parameter_set: set,
                current: 1.5,
                ..Default::default()
            };
            let car = p.half_car();
            let entry = car.road.rear_entry_time().unwrap();
            let tol = Tolerance {
                relative: 1e-11,
                absolute: 1e-14,
            };
            let mut solver = Dopri5::<AUDIT>::default();
            let mut y = [0.0; AUDIT];
            let first = EnergyAudit {
                car: &car,
                rear_on_road: false,
            };
            solver.integrate(&first, 0.0, &mut y, entry, &tol).unwrap();
            solver.invalidate();
            let second = EnergyAudit {
                car: &car,
                rear_on_road: true,
            };
            let t_end = 6.0;
            solver.integrate(&second, entry, &mut y, t_end, &tol).unwrap();
            let stored = stored_energy(&car, &y, &second.road(t_end));
            let (work, dissipated) = (y[N_STATES], y[N_STATES + 1]);
            let residual = (work - stored - dissipated).abs() / work.abs();
            eprintln!("energy balance {mount:?} {set:?}: work {work:.6} J, residual {residual:.2e}");
            assert!(work > 1.0, "{work}");
            // Measured: at most 1.5e-12 (the integrator at rtol 1e-11).
            assert!(
                residual < 1.5e-11,
                "{mount:?} {set:?}: work {work} J, stored {stored} J, dissipated {dissipated} J, residual {residual:e}"
            );
            // The mount share is what the FMU reports as mount.energy.
            if mount == Mount::Bolted {
                assert_eq!(y[12], 0.0);
            } else {
                assert!(y[12] > 0.0 && y[12] < dissipated);
            }
        }
    }
}

#[test]
fn small_amplitude_time_response_equals_the_frequency_response() {
    for mount in [Mount::Bolted, Mount::Mre] {
        for kmh in [10.0, 30.0] {
            let amplitude = 1e-6;
            let p = ModelParameters {
                mount,
                speed: kmh / 3.6,
                road_amplitude: amplitude,
                tolerance: 1e-12,
                ..Default::default()
            };
            let mut sim = Simulation::new(&p, 0.0).unwrap();
            let omega = 2.0 * std::f64::consts::PI * p.speed / p.road_wavelength;
            let period = 2.0 * std::f64::consts::PI / omega;
            // Let the start transient die out, then take Fourier coefficients
            // over whole periods (the trapezoidal rule is exact for them).
            let settle = (20.0 / period).ceil() * period;
            let (periods, per_period) = (10, 400);
            sim.advance(settle).unwrap();
            let (mut a, mut b) = (0.0, 0.0);
            let dt = period / f64::from(per_period);
            for n in 1..=(periods * per_period) {
                let t = settle + f64::from(n) * dt;
                sim.advance(t).unwrap();
                let z = sim.outputs().battery[0];
                a += z * (omega * t).sin();
                b += z * (omega * t).cos();
            }
            let scale = 2.0 / f64::from(periods * per_period);
            let measured = nalgebra::Complex::new(a * scale, b * scale) / amplitude;
            let predicted = battery_response(sim.car().half().unwrap(), omega).unwrap();
            let error = (measured - predicted).norm() / predicted.norm();
            eprintln!(
                "small amplitude {mount:?} {kmh} km/h: |H| = {:.6}, rel. error {error:.2e}",
                predicted.norm()
            );
            // Measured: at most 2.7e-10.
            assert!(
                error < 3e-9,
                "{mount:?} {kmh} km/h: time {measured}, frequency {predicted}, rel. error {error:e}"
            );
        }
    }
}

#[test]
fn standstill_stays_at_rest() {
    let p = ModelParameters {
        speed: 0.0,
        ..Default::default()
    };
    let mut sim = Simulation::new(&p, 0.0).unwrap();
    sim.advance(5.0).unwrap();
    // Nothing moves; the controller's states keep their initial values.
    assert!(sim.state()[..N_PASSIVE_STATES].iter().all(|&v| v == 0.0));
    assert_eq!(
        sim.state()[N_PASSIVE_STATES..],
        sim.car().initial_state()[N_PASSIVE_STATES..]
    );
    assert_eq!(sim.rear_entry_time(), None);
}

#[test]
fn the_integrator_stops_at_the_rear_wheel_entry() {
    // Integrating to just past the entry must match integrating to the entry
    // and then on: the kink is never stepped across.
    let p = ModelParameters::default();
    let entry = p.half_car().road.rear_entry_time().unwrap();
    let mut through = Simulation::new(&p, 0.0).unwrap();
    through.advance(entry + 0.05).unwrap();
    let mut split = Simulation::new(&p, 0.0).unwrap();
    split.advance(entry).unwrap();
    split.advance(entry + 0.05).unwrap();
    // Bit-identical (measured): both land on the entry and go on from there.
    assert_eq!(through.state(), split.state());
    // Right after the entry the rear tyre's road velocity is the sine's.
    let road = through.road_input();
    assert!(road.rear.v > 0.0);
}

#[test]
fn communication_points_only_sample_the_solution() {
    // The integrator steps by its error control and interpolates at the
    // communication points, across the rear-wheel entry too (0.405 s here):
    // 10, 2 and 0.5 ms steps must report the same states at common points.
    let p = ModelParameters::default();
    let sample = |h: f64| {
        let mut sim = Simulation::new(&p, 0.0).unwrap();
        let per_sample = (0.01 / h).round() as u32;
        let mut out = vec![];
        for n in 1..=300u32 {
            for k in 1..=per_sample {
                sim.advance(f64::from(n - 1) * 0.01 + f64::from(k) * h).unwrap();
            }
            out.push(*sim.state());
        }
        (out, sim.statistics())
    };
    let (coarse, coarse_stats) = sample(0.01);
    let scale: f64 = coarse.iter().flatten().fold(0.0, |m, v| m.max(v.abs()));
    for h in [0.002, 0.0005] {
        let (fine, stats) = sample(h);
        let worst = coarse
            .iter()
            .flatten()
            .zip(fine.iter().flatten())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        // Bit-identical (measured): the same steps, interpolated at the same points.
        assert!(worst == 0.0, "{h} s steps: worst difference {worst} (scale {scale})");
        // Same steps whatever the communication step: only sampling differs.
        assert_eq!(
            stats.accepted_steps, coarse_stats.accepted_steps,
            "{stats:?} vs {coarse_stats:?}"
        );
    }
}
