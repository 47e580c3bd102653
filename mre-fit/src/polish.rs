//! A local finish after the GA (a "hybrid function" as in MATLAB's `ga`):
//! Levenberg–Marquardt on the RMSE from the GA's best, projected onto the
//! GA's box. Why: k0, α and β trade off along a narrow curved valley that
//! the GA's per-gene operators cannot follow. The GA stops with an RMSE
//! within ~0.1 % of the optimum but with α several % off; this step walks
//! down the valley. It never leaves the box and never makes the RMSE worse.

use crate::bounds::Bounds;
use crate::model::{Dataset, Params};
use crate::sinh::exp;
use nalgebra::{DMatrix, DVector};

/// Jᵀ·J and Jᵀ·r of the residual r = F − model over the genes.
fn normal_equations(data: &Dataset, p: &Params, genes: usize) -> (DMatrix<f64>, DVector<f64>) {
    let (mut jtj, mut jtr) = (DMatrix::zeros(genes, genes), DVector::zeros(genes));
    for ((&x, &v), &f) in data.x.iter().zip(&data.v).zip(&data.f) {
        let e = exp(p.beta * x);
        let (sinh, cosh) = (0.5 * (e - 1.0 / e), 0.5 * (e + 1.0 / e));
        let grad = [x, v, sinh, p.alpha * x * cosh, 1.0];
        let r = f - p.force(x, v);
        for i in 0..genes {
            jtr[i] += grad[i] * r;
            for j in 0..=i {
                jtj[(i, j)] += grad[i] * grad[j];
            }
        }
    }
    jtj.fill_upper_triangle_with_lower_triangle();
    (jtj, jtr)
}

fn project(genes: &mut [f64], b: &Bounds) {
    for ((g, l), u) in genes.iter_mut().zip(&b.lower).zip(&b.upper) {
        *g = g.clamp(*l, *u);
    }
}

/// Returns the polished genes and their RMSE; `start` if nothing improves.
pub fn polish(data: &Dataset, bounds: &Bounds, start: &[f64]) -> (Vec<f64>, f64) {
    let n = start.len();
    let mut genes = start.to_vec();
    let mut rmse = data.rmse(&Params::from_genes(&genes));
    let mut lambda = 1e-3;
    for _ in 0..200 {
        let (jtj, jtr) = normal_equations(data, &Params::from_genes(&genes), n);
        // Marquardt's scaling by diag(JᵀJ), floored so a dead gene cannot make it singular.
        let floor = 1e-12 * (0..n).map(|i| jtj[(i, i)]).fold(0.0, f64::max);
        let mut improved = false;
        while lambda < 1e12 {
            let mut a = jtj.clone();
            for i in 0..n {
                a[(i, i)] += lambda * jtj[(i, i)].max(floor);
            }
            let Some(step) = a.cholesky().map(|c| c.solve(&jtr)) else {
                lambda *= 10.0;
                continue;
            };
            let mut trial: Vec<f64> = genes.iter().zip(step.iter()).map(|(g, d)| g + d).collect();
            project(&mut trial, bounds);
            let trial_rmse = data.rmse(&Params::from_genes(&trial));
            if trial_rmse < rmse {
                let gain = rmse - trial_rmse;
                (genes, rmse) = (trial, trial_rmse);
                lambda = (lambda / 10.0).max(1e-12);
                improved = gain > 1e-15 * rmse;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    (genes, rmse)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::least_squares::scan;
    use crate::synthetic::{record, Loop};

    #[test]
    fn walks_down_the_valley_to_the_least_squares_optimum() {
        let truth = Params {
            k0: 10.0,
            c0: 0.8,
            alpha: 0.4,
            beta: 3.0,
            f0: 0.0,
        };
        let r = record(&truth, 1.0, &Loop::default());
        let v = crate::derivative::SavitzkyGolay::default()
            .derivative(&r.time, &r.displacement)
            .unwrap();
        let data = Dataset {
            x: r.displacement,
            v,
            f: r.force,
        };
        let optimum = scan(&data, false).unwrap().optimum;
        // A start along the valley: α 6 % low, β and k0 compensating.
        let start = [10.4, 0.8, 0.376, 3.05];
        let bounds = Bounds::around(&truth, false, 0.1, 100.0);
        let (genes, rmse) = polish(&data, &bounds, &start);
        // A rounding allowance: measured 4.4e-16 above the optimum (the sum's
        // rounding differs with and without FMA, so not tighter).
        assert!(rmse <= optimum.rmse * (1.0 + 1e-12), "{rmse} vs {}", optimum.rmse);
        let p = Params::from_genes(&genes);
        // Measured: 3.0e-8 (alpha) and 4.6e-9 (beta) from the optimum, relative.
        assert!(
            (p.alpha / optimum.params.alpha - 1.0).abs() < 3e-7,
            "{p:?} vs {optimum:?}"
        );
        assert!((p.beta / optimum.params.beta - 1.0).abs() < 5e-8);
        assert!(bounds.contains(&genes));
    }

    #[test]
    fn stays_in_the_box() {
        let truth = Params {
            k0: 10.0,
            c0: 0.8,
            alpha: 0.4,
            beta: 3.0,
            f0: 0.0,
        };
        let r = record(
            &truth,
            1.0,
            &Loop {
                points: 400,
                noise: 0.0,
                ..Loop::default()
            },
        );
        let v = crate::derivative::SavitzkyGolay::default()
            .derivative(&r.time, &r.displacement)
            .unwrap();
        let data = Dataset {
            x: r.displacement,
            v,
            f: r.force,
        };
        // The optimum (the truth) lies below this box in k0.
        let bounds = Bounds {
            lower: vec![10.3, 0.7, 0.3, 2.7],
            upper: vec![11.0, 0.9, 0.5, 3.3],
        };
        let start = [10.6, 0.75, 0.45, 2.8];
        let (genes, rmse) = polish(&data, &bounds, &start);
        assert!(bounds.contains(&genes));
        assert_eq!(genes[0], 10.3);
        assert!(rmse < 0.2 * data.rmse(&Params::from_genes(&start)), "{rmse}");
    }
}
