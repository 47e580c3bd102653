//! The linearised model (model-spec §8): M, C and K assembled element by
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
                let pad = |i: usize| (car.n_pad * car.mre[i].small_signal_stiffness(), car.n_pad * car.mre[i].c0);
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
        Self { mass: m, damping: c, stiffness: k, k_road, c_road }
    }

    /// Complex amplitudes of all coordinates for road amplitudes `z_road`
    /// (front, rear) at angular frequency `omega` [rad/s]; none if singular.
    pub fn response(&self, omega: f64, z_road: [Complex<f64>; 2]) -> Option<DVector<Complex<f64>>> {
        let j = Complex::new(0.0, 1.0);
        let to_c = |x: &DMatrix<f64>| x.map(|v| Complex::new(v, 0.0));
        let dynamic = to_c(&self.stiffness) + to_c(&self.damping) * (j * omega) - to_c(&self.mass) * Complex::new(omega * omega, 0.0);
        let zr = DVector::from_column_slice(&z_road);
        let b = (to_c(&self.k_road) + to_c(&self.c_road) * (j * omega)) * zr;
        dynamic.lu().solve(&b)
    }
}

/// Battery vertical response to the road sine of unit amplitude at angular
/// frequency `omega`, with the rear input delayed by the wheelbase.
pub fn battery_response(car: &HalfCar, omega: f64) -> Option<Complex<f64>> {
    let lin = LinearModel::new(car);
    let delay = if car.road.speed > 0.0 { car.road.wheelbase / car.road.speed } else { 0.0 };
    let rear = Complex::new(0.0, -omega * delay).exp();
    let z = lin.response(omega, [Complex::new(1.0, 0.0), rear])?;
    Some(match car.mount {
        Mount::Mre => z[4],
        Mount::Bolted => z[2] - z[3] * car.vehicle.bolted_battery_x(),
    })
}
