//! Initial estimates and the least-squares optimum by variable projection.
//! For a fixed β the law is linear in k0, c0, α (and F0), so those come from
//! one linear least-squares solve; β is scanned on a log grid (the best grid
//! point is the GA's initial estimate) and then refined by golden-section
//! search (the least-squares optimum the GA is judged against).

use crate::error::Error;
use crate::model::{sinh, Dataset, Params};
use nalgebra::{DMatrix, DVector};

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LinearFit {
    pub params: Params,
    pub rmse: f64,
}

/// β·max|x| spans this range on the grid: from nearly linear to strongly
/// stiffening (sinh(12) ≈ 8e4 times its slope at 0).
const BETA_X_RANGE: (f64, f64) = (0.05, 12.0);
/// 550 points: neighbours differ by 1 % in β, so the estimate's β is within
/// 0.5 % of the optimum and its α within a few % (α and β trade off).
const GRID_POINTS: usize = 550;

/// Sums of the normal equations over the basis [x, ẋ, sinh(βx), 1].
struct Normal {
    gram: [[f64; 4]; 4],
    rhs: [f64; 4],
    ff: f64,
}

fn normal_equations(data: &Dataset, beta: f64) -> Normal {
    let mut n = Normal {
        gram: [[0.0; 4]; 4],
        rhs: [0.0; 4],
        ff: 0.0,
    };
    for ((&x, &v), &f) in data.x.iter().zip(&data.v).zip(&data.f) {
        let phi = [x, v, sinh(beta * x), 1.0];
        for i in 0..4 {
            n.rhs[i] += phi[i] * f;
            for j in 0..=i {
                n.gram[i][j] += phi[i] * phi[j];
            }
        }
        n.ff += f * f;
    }
    n
}

/// The best k0, c0, α (and F0) for this β, or None if the basis is
/// degenerate (e.g. all displacements zero). The RMSE comes from the same
/// sums: ΣF² − 2θᵀb + θᵀGθ, accurate to ~1e-12 relative.
pub fn at_beta(data: &Dataset, beta: f64, with_offset: bool) -> Option<LinearFit> {
    let cols = if with_offset { 4 } else { 3 };
    let n = normal_equations(data, beta);
    let g = |i: usize, j: usize| n.gram[i.max(j)][i.min(j)];
    // Equilibrate: x, ẋ and sinh differ by orders of magnitude.
    let d: Vec<f64> = (0..cols).map(|i| g(i, i).sqrt()).collect();
    if d.iter().any(|&s| s <= 0.0 || !s.is_finite()) {
        return None;
    }
    let m = DMatrix::from_fn(cols, cols, |i, j| g(i, j) / (d[i] * d[j]));
    let y = m.cholesky()?.solve(&DVector::from_fn(cols, |i, _| n.rhs[i] / d[i]));
    let theta: Vec<f64> = (0..4).map(|i| if i < cols { y[i] / d[i] } else { 0.0 }).collect();
    let mut sse = n.ff;
    for i in 0..cols {
        sse -= 2.0 * theta[i] * n.rhs[i];
        for j in 0..cols {
            sse += theta[i] * g(i, j) * theta[j];
        }
    }
    let params = Params {
        k0: theta[0],
        c0: theta[1],
        alpha: theta[2],
        beta,
        f0: theta[3],
    };
    let rmse = (sse.max(0.0) / data.len() as f64).sqrt();
    rmse.is_finite().then_some(LinearFit { params, rmse })
}

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Scan {
    /// The best point of the β grid.
    pub estimate: LinearFit,
    /// The grid's best refined by golden section: the least-squares optimum.
    pub optimum: LinearFit,
}

/// The refinement sums the RMSE directly: the normal-equation form cannot
/// resolve β beyond ~1e-6 on noise-free data.
fn fit_or_inf(data: &Dataset, beta: f64, with_offset: bool) -> f64 {
    at_beta(data, beta, with_offset).map_or(f64::INFINITY, |f| data.rmse(&f.params))
}

/// Golden-section search for the β of least RMSE on [lo, hi].
fn golden(data: &Dataset, mut lo: f64, mut hi: f64, with_offset: bool) -> f64 {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (hi - r * (hi - lo), lo + r * (hi - lo));
    let (mut fa, mut fb) = (fit_or_inf(data, a, with_offset), fit_or_inf(data, b, with_offset));
    while hi - lo > 1e-10 * hi {
        if fa < fb {
            (hi, b, fb) = (b, a, fa);
            a = hi - r * (hi - lo);
            fa = fit_or_inf(data, a, with_offset);
        } else {
            (lo, a, fa) = (a, b, fb);
            b = lo + r * (hi - lo);
            fb = fit_or_inf(data, b, with_offset);
        }
    }
    0.5 * (lo + hi)
}

pub fn scan(data: &Dataset, with_offset: bool) -> Result<Scan, Error> {
    let (x_peak, _) = data.peaks();
    if x_peak <= 0.0 || !x_peak.is_finite() {
        return Err(Error::NoDisplacement);
    }
    let (lo, hi) = (BETA_X_RANGE.0 / x_peak, BETA_X_RANGE.1 / x_peak);
    let ratio = (hi / lo).powf(1.0 / (GRID_POINTS - 1) as f64);
    let grid: Vec<f64> = (0..GRID_POINTS).map(|k| lo * ratio.powi(k as i32)).collect();
    let fits: Vec<Option<LinearFit>> = grid.iter().map(|&b| at_beta(data, b, with_offset)).collect();
    let best = (0..GRID_POINTS)
        .filter_map(|k| fits[k].map(|f| (k, f)))
        .min_by(|a, b| a.1.rmse.total_cmp(&b.1.rmse))
        .ok_or(Error::NoFiniteFit)?;
    let (k, estimate) = best;
    let beta = golden(
        data,
        grid[k.saturating_sub(1)],
        grid[(k + 1).min(GRID_POINTS - 1)],
        with_offset,
    );
    // Report RMSEs summed directly, as the GA computes its fitness.
    let direct = |f: LinearFit| LinearFit {
        rmse: data.rmse(&f.params),
        ..f
    };
    let estimate = direct(estimate);
    let refined = at_beta(data, beta, with_offset)
        .map(direct)
        .filter(|f| f.rmse <= estimate.rmse)
        .unwrap_or(estimate);
    Ok(Scan {
        estimate,
        optimum: refined,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn loop_data(p: &Params) -> Dataset {
        let w = 2.0 * std::f64::consts::PI * 4.0;
        let t: Vec<f64> = (0..500).map(|k| k as f64 * 1e-3).collect();
        let x: Vec<f64> = t.iter().map(|&s| 2.0 * (w * s).sin()).collect();
        let v: Vec<f64> = t.iter().map(|&s| 2.0 * w * (w * s).cos()).collect();
        let f = x.iter().zip(&v).map(|(&x, &v)| p.force(x, v)).collect();
        Dataset { x, v, f }
    }

    #[test]
    fn exact_data_is_recovered_exactly() {
        let truth = Params {
            k0: 18.02,
            c0: 0.713,
            alpha: 4.174,
            beta: 1.35,
            f0: 0.3,
        };
        let data = loop_data(&truth);
        let fit = at_beta(&data, 1.35, true).unwrap();
        // Measured: RMSE 6.2e-14 N, k0 off by 1.8e-13 N/mm, F0 by 5.6e-15 N (rounding).
        assert!(data.rmse(&fit.params) < 1e-12, "{fit:?}");
        assert!((fit.params.k0 - 18.02).abs() < 2e-12 && (fit.params.f0 - 0.3).abs() < 1e-13);
        let s = scan(&data, true).unwrap();
        // Measured: 1.2e-12 (beta) and 4.5e-12 (alpha), relative.
        assert!((s.optimum.params.beta / 1.35 - 1.0).abs() < 1.2e-11, "{s:?}");
        assert!((s.optimum.params.alpha / 4.174 - 1.0).abs() < 5e-11);
        // The grid point is within half a grid step (0.5 %) of the truth.
        assert!((s.estimate.params.beta / 1.35 - 1.0).abs() < 0.005, "{:?}", s.estimate);
        assert!(s.estimate.rmse > s.optimum.rmse);
    }

    #[test]
    fn zero_displacement_is_an_error() {
        let data = Dataset {
            x: vec![0.0; 60],
            v: vec![0.0; 60],
            f: vec![1.0; 60],
        };
        assert!(scan(&data, false).is_err());
    }
}
