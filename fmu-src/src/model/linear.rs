//! The linearised model (docs/linear-analysis.md): M, C and K assembled element by
//! element, and the steady-state response to the sinusoidal road.
//!
//! Each element contributes k·a·aᵀ to K and c·a·aᵀ to C, where a maps the
//! generalised coordinates to the element's deflection; this makes the
//! matrices symmetric by construction. Coordinates are
//! [z_u1, z_u2, z_s, θ_s, z_b, θ_b] (the first four when bolted).

use super::half_car::{HalfCar, Mount};
use nalgebra::{Complex, DMatrix, DVector};

pub struct LinearModel {
    pub mass: DMatrix<f64>,
    pub damping: DMatrix<f64>,
    pub stiffness: DMatrix<f64>,
    /// Road-to-force gains: force on DOF i is `k_road[(i, j)]·z_rj + c_road[(i, j)]·ż_rj`.
    pub k_road: DMatrix<f64>,
    pub c_road: DMatrix<f64>,
}

impl LinearModel {
    pub fn new(car: &HalfCar) -> Self {
        let p = &car.vehicle;
        let n = match car.mount {
            Mount::Mre => 6,
            Mount::Bolted => 4,
        };
        let mut m = DMatrix::zeros(n, n);
        let mut c = DMatrix::zeros(n, n);
        let mut k = DMatrix::zeros(n, n);
        let mut add = |a: &[f64], stiffness: f64, damping: f64| {
            let a = DVector::from_iterator(n, a.iter().copied().chain(std::iter::repeat(0.0)).take(n));
            let aat = &a * a.transpose();
            k += stiffness * &aat;
            c += damping * &aat;
        };
        // Tyres (deflection −z_ui plus the road), suspensions, mounts.
        add(&[1.0, 0.0], p.k_t1, p.c_t1);
        add(&[0.0, 1.0], p.k_t2, p.c_t2);
        add(&[1.0, 0.0, -1.0, p.l_f], p.k_s1, p.c_s1);
        add(&[0.0, 1.0, -1.0, -p.l_r], p.k_s2, p.c_s2);
        match car.mount {
            Mount::Mre => {
                let pad = |i: usize| {
                    (
                        car.n_pad * car.mre[i].small_signal_stiffness(),
                        car.n_pad * car.mre[i].c0,
                    )
                };
                let (k1, c1) = pad(0);
                let (k2, c2) = pad(1);
                add(&[0.0, 0.0, 1.0, p.r_f, -1.0, p.r_1], k1, c1);
                add(&[0.0, 0.0, 1.0, p.r_r, -1.0, -p.r_2], k2, c2);
                for (i, mi) in [p.m_u1, p.m_u2, p.m_s, p.i_s, p.m_b, p.i_b].into_iter().enumerate() {
                    m[(i, i)] = mi;
                }
            }
            Mount::Bolted => {
                let x_b = p.bolted_battery_x();
                m[(0, 0)] = p.m_u1;
                m[(1, 1)] = p.m_u2;
                m[(2, 2)] = p.m_s + p.m_b;
                m[(2, 3)] = -p.m_b * x_b;
                m[(3, 2)] = -p.m_b * x_b;
                m[(3, 3)] = p.i_s + p.i_b + p.m_b * x_b * x_b;
            }
        }
        let mut k_road = DMatrix::zeros(n, 2);
        let mut c_road = DMatrix::zeros(n, 2);
        k_road[(0, 0)] = p.k_t1;
        k_road[(1, 1)] = p.k_t2;
        c_road[(0, 0)] = p.c_t1;
        c_road[(1, 1)] = p.c_t2;
        Self {
            mass: m,
            damping: c,
            stiffness: k,
            k_road,
            c_road,
        }
    }

    /// Complex amplitudes of all coordinates for road amplitudes `z_road`
    /// (front, rear) at angular frequency `omega` [rad/s]; none if singular.
    pub fn response(&self, omega: f64, z_road: [Complex<f64>; 2]) -> Option<DVector<Complex<f64>>> {
        let j = Complex::new(0.0, 1.0);
        let to_c = |x: &DMatrix<f64>| x.map(|v| Complex::new(v, 0.0));
        let dynamic = to_c(&self.stiffness) + to_c(&self.damping) * (j * omega)
            - to_c(&self.mass) * Complex::new(omega * omega, 0.0);
        let zr = DVector::from_column_slice(&z_road);
        let b = (to_c(&self.k_road) + to_c(&self.c_road) * (j * omega)) * zr;
        dynamic.lu().solve(&b)
    }
}

/// Complex amplitudes of all coordinates for the road sine of unit
/// amplitude at `omega` [rad/s], the rear input delayed by the wheelbase.
fn road_response(car: &HalfCar, omega: f64) -> Option<DVector<Complex<f64>>> {
    let delay = if car.road.speed > 0.0 {
        car.road.wheelbase / car.road.speed
    } else {
        0.0
    };
    let rear = Complex::new(0.0, -omega * delay).exp();
    LinearModel::new(car).response(omega, [Complex::new(1.0, 0.0), rear])
}

/// The battery's vertical amplitude among the coordinates.
fn battery_of(car: &HalfCar, z: &DVector<Complex<f64>>) -> Complex<f64> {
    match car.mount {
        Mount::Mre => z[4],
        Mount::Bolted => z[2] - z[3] * car.vehicle.bolted_battery_x(),
    }
}

/// Battery vertical response to the road sine of unit amplitude at angular
/// frequency `omega`, with the rear input delayed by the wheelbase.
pub fn battery_response(car: &HalfCar, omega: f64) -> Option<Complex<f64>> {
    road_response(car, omega).map(|z| battery_of(car, &z))
}

/// One vibration mode of the linearised model.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// Undamped natural frequency [Hz], from K·φ = λ·M·φ (Eq. 35).
    pub frequency: f64,
    /// ζ = −Re(s)/|s| of the damped eigenvalue s matched to this mode.
    pub damping_ratio: f64,
    /// Mass-normalised mode shape over the coordinates.
    pub shape: DVector<f64>,
}

/// A damped eigenvalue s and the position part of its eigenvector.
type DampedMode = (Complex<f64>, DVector<Complex<f64>>);

impl LinearModel {
    /// Undamped modes in ascending frequency, each with the damping ratio of
    /// its damped counterpart. None if M is not positive definite.
    pub fn modes(&self) -> Option<Vec<Mode>> {
        let n = self.mass.nrows();
        // K φ = λ M φ with M = L Lᵀ becomes the symmetric (L⁻¹ K L⁻ᵀ) ψ = λ ψ.
        let l = self.mass.clone().cholesky()?.l();
        let l_inv = l.clone().try_inverse()?;
        let a = &l_inv * &self.stiffness * l_inv.transpose();
        let a = (&a + a.transpose()) * 0.5;
        let eigen = a.symmetric_eigen();
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&i, &j| eigen.eigenvalues[i].total_cmp(&eigen.eigenvalues[j]));
        let undamped: Vec<(f64, DVector<f64>)> = order
            .iter()
            .map(|&i| {
                let omega = eigen.eigenvalues[i].max(0.0).sqrt();
                let shape = l_inv.transpose() * eigen.eigenvectors.column(i);
                (omega / (2.0 * std::f64::consts::PI), shape)
            })
            .collect();
        let damped = self.damped_eigenvalues()?;
        let ratios = match_damping_ratios(&undamped, &damped, &self.mass);
        Some(
            undamped
                .into_iter()
                .zip(ratios)
                .map(|((frequency, shape), damping_ratio)| Mode {
                    frequency,
                    damping_ratio,
                    shape,
                })
                .collect(),
        )
    }

    /// Eigenvalues s of the first-order system [q, q']' = A·[q, q'] with
    /// A = [[0, I], [−M⁻¹K, −M⁻¹C]], one of each conjugate pair (Im ≥ 0),
    /// with their eigenvectors' position part.
    fn damped_eigenvalues(&self) -> Option<Vec<DampedMode>> {
        let n = self.mass.nrows();
        let m_inv = self.mass.clone().try_inverse()?;
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((0, n), (n, n)).copy_from(&DMatrix::identity(n, n));
        a.view_mut((n, 0), (n, n)).copy_from(&(-&m_inv * &self.stiffness));
        a.view_mut((n, n), (n, n)).copy_from(&(-&m_inv * &self.damping));
        let values = a.complex_eigenvalues();
        let a_c = a.map(|v| Complex::new(v, 0.0));
        let mut out = vec![];
        for s in values.iter().filter(|s| s.im >= 0.0) {
            // The eigenvector from the null space of (A − sI), by inverse iteration.
            let shifted = &a_c - DMatrix::identity(2 * n, 2 * n) * (*s + Complex::new(1e-9 * (1.0 + s.norm()), 0.0));
            let lu = shifted.lu();
            let mut v = DVector::from_element(2 * n, Complex::new(1.0, 0.0));
            for _ in 0..3 {
                v = lu.solve(&v)?;
                let norm = v.norm();
                v /= Complex::new(norm, 0.0);
            }
            out.push((*s, v.rows(0, n).into_owned()));
        }
        Some(out)
    }
}

/// Assigns each undamped mode the damped eigenvalue whose position vector
/// best matches its shape (largest total M-weighted MAC), trying every assignment: with
/// at most six modes that is 720 permutations. Modes without a partner (an
/// overdamped pair has two real eigenvalues) get ζ = 1.
fn match_damping_ratios(undamped: &[(f64, DVector<f64>)], damped: &[DampedMode], mass: &DMatrix<f64>) -> Vec<f64> {
    let n = undamped.len();
    let m_c = mass.map(|v| Complex::new(v, 0.0));
    let score = |i: usize, j: usize| -> f64 {
        let phi = undamped[i].1.map(|v| Complex::new(v, 0.0));
        let psi = &damped[j].1;
        let dot = (phi.adjoint() * &m_c * psi)[(0, 0)].norm();
        let norm = ((phi.adjoint() * &m_c * &phi)[(0, 0)].norm() * (psi.adjoint() * &m_c * psi)[(0, 0)].norm()).sqrt();
        // The modal assurance criterion (MAC).
        if norm > 0.0 {
            (dot / norm).powi(2)
        } else {
            0.0
        }
    };
    let mut best: (f64, Vec<usize>) = (f64::NEG_INFINITY, vec![]);
    let mut perm: Vec<usize> = (0..damped.len()).collect();
    permutations(&mut perm, 0, &mut |p| {
        let total: f64 = (0..n.min(p.len())).map(|i| score(i, p[i])).sum();
        if total > best.0 {
            best = (total, p.to_vec());
        }
    });
    (0..n)
        .map(|i| match best.1.get(i).map(|&j| damped[j].0) {
            Some(s) if s.norm() > 0.0 => -s.re / s.norm(),
            _ => 1.0,
        })
        .collect()
}

fn permutations(items: &mut Vec<usize>, k: usize, visit: &mut impl FnMut(&[usize])) {
    if k == items.len() {
        visit(items);
        return;
    }
    for i in k..items.len() {
        items.swap(k, i);
        permutations(items, k + 1, visit);
        items.swap(k, i);
    }
}

/// Battery transmissibility at frequency `f` [Hz] (Eq. 37–40): road-referenced
/// |Z_b| / √(|Z_r1|² + |Z_r2|²), which tends to 1/√2 as f → 0, and
/// wheel-referenced |Z_b| / √(|Z_u1|² + |Z_u2|²) as in the paper's wording.
pub fn transmissibility(car: &HalfCar, f: f64) -> Option<(f64, f64)> {
    let z = road_response(car, 2.0 * std::f64::consts::PI * f)?;
    let zb = battery_of(car, &z).norm();
    let wheels = (z[0].norm_sqr() + z[1].norm_sqr()).sqrt();
    Some((zb / 2f64.sqrt(), zb / wheels))
}
