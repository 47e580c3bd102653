#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! From synthetic loops with known parameters (2 mm at 4 Hz, 1 % Gaussian
//! force noise: σ = 1 % of the peak force) the fit recovers k0, c0 and α
//! within 2 % and β within 5 %, for parameter sets that are not in the
//! paper's Table 1.
//!
//! Why 50 000 points (20 cycles at 10 kHz): at this noise the Cramér–Rao
//! bound on α is 2.5-3 % (1σ) with 2 000 points for every set we tried,
//! the paper's own included (α and β trade off), so no estimator could meet
//! 2 % there. With 50 000 points it is 0.5-0.6 %, and 2 % is > 3σ.

use mrbd_fit::fit::{fit_all, Settings};
use mrbd_fit::ga;
use mrbd_fit::model::Params;
use mrbd_fit::synthetic::{self, Loop};

const SETS: [Params; 3] = [
    Params {
        k0: 10.0,
        c0: 0.8,
        alpha: 0.4,
        beta: 3.0,
        f0: 0.0,
    },
    Params {
        k0: 15.0,
        c0: 0.6,
        alpha: 0.5,
        beta: 2.8,
        f0: 0.0,
    },
    Params {
        k0: 10.0,
        c0: 0.5,
        alpha: 1.0,
        beta: 2.5,
        f0: 0.0,
    },
];

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

#[test]
fn recovers_known_parameters() {
    for (i, truth) in SETS.iter().enumerate() {
        let record = synthetic::record(
            truth,
            1.0,
            &Loop {
                points: 50_000,
                dt: 1e-4,
                seed: 100 + i as u64,
                ..Loop::default()
            },
        );
        let settings = Settings {
            ga: ga::Settings {
                seed: 7,
                ..ga::Settings::default()
            },
            ..Settings::default()
        };
        let fit = &fit_all(&[record], &settings, &mut |_, _| {}).unwrap()[0];
        let p = fit.params;
        let e = [
            rel(p.k0, truth.k0),
            rel(p.c0, truth.c0),
            rel(p.alpha, truth.alpha),
            rel(p.beta, truth.beta),
        ];
        let g = fit.ga_params;
        let eg = [
            rel(g.k0, truth.k0),
            rel(g.c0, truth.c0),
            rel(g.alpha, truth.alpha),
            rel(g.beta, truth.beta),
        ];
        let pct = |e: [f64; 4]| {
            format!(
                "k0 {:.3} %, c0 {:.3} %, alpha {:.3} %, beta {:.3} %",
                100.0 * e[0],
                100.0 * e[1],
                100.0 * e[2],
                100.0 * e[3]
            )
        };
        println!(
            "set {i}: fit {}; GA alone {}; RMSE {:.6} N (GA {:.6}, least squares {:.6}), {} generations",
            pct(e),
            pct(eg),
            fit.rmse,
            fit.outcome.best_fitness,
            fit.scan.optimum.rmse,
            fit.outcome.generations
        );
        // Measured at worst (of the three sets): k0 0.74 %, c0 0.03 %, alpha 1.5 %,
        // beta 0.26 %. Alpha's bound is set by the noise, not by mrbd-fit: its
        // Cramér–Rao bound is 0.52–0.61 % (mrbd_validation.fit_identifiability), so 1.5 % is
        // a 2.5-sigma draw and 2 % (3.3 sigma) the tightest honest bound.
        assert!(e[0] < 0.02 && e[1] < 0.003 && e[2] < 0.02, "set {i}: {e:?}");
        assert!(e[3] < 0.05, "set {i}: {e:?}");
        // The true values lie inside the ±10 % box around the estimates.
        assert!(
            fit.bounds.contains(&truth.genes(false)),
            "set {i}: {:?} not in {:?}",
            truth,
            fit.bounds
        );
    }
}
