#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! The GA on a 2 000-point loop: a fixed seed gives the same result twice,
//! and the GA's own final RMSE (before the local finish) is within 1 % of
//! the least-squares optimum.

use mrbd_fit::fit::{fit_all, CurrentFit, Settings};
use mrbd_fit::ga;
use mrbd_fit::model::Params;
use mrbd_fit::synthetic::{self, Loop};

fn fit(truth: &Params, data_seed: u64, ga_seed: u64, with_offset: bool) -> CurrentFit {
    let record = synthetic::record(
        truth,
        2.0,
        &Loop {
            seed: data_seed,
            ..Loop::default()
        },
    );
    let settings = Settings {
        ga: ga::Settings {
            seed: ga_seed,
            ..ga::Settings::default()
        },
        with_offset,
        ..Settings::default()
    };
    fit_all(&[record], &settings, &mut |_, _| {}).unwrap().remove(0)
}

#[test]
fn a_fixed_seed_repeats_exactly() {
    let truth = Params {
        k0: 14.0,
        c0: 0.7,
        alpha: 0.9,
        beta: 2.4,
        f0: 0.0,
    };
    let (a, b) = (fit(&truth, 3, 42, false), fit(&truth, 3, 42, false));
    assert_eq!(a.outcome.best, b.outcome.best);
    assert_eq!(a.params, b.params);
    let curve = |f: &CurrentFit| f.outcome.history.iter().map(|g| g.best_rmse).collect::<Vec<_>>();
    assert_eq!(curve(&a), curve(&b));
    assert_eq!(a.outcome.generations, b.outcome.generations);
    let c = fit(&truth, 3, 43, false);
    assert_ne!(a.outcome.best, c.outcome.best, "another seed must give another run");
}

#[test]
fn ga_rmse_is_within_0_15_percent_of_the_least_squares_optimum() {
    let sets = [
        Params {
            k0: 10.0,
            c0: 0.8,
            alpha: 0.4,
            beta: 3.0,
            f0: 0.0,
        },
        Params {
            k0: 25.0,
            c0: 0.9,
            alpha: 15.0,
            beta: 0.9,
            f0: 0.0,
        },
        Params {
            k0: 18.02,
            c0: 0.713,
            alpha: 4.174,
            beta: 1.35,
            f0: 1.5,
        },
    ];
    for (i, truth) in sets.iter().enumerate() {
        let f = fit(truth, 10 + i as u64, 1, truth.f0 != 0.0);
        let (ga, lsq) = (f.outcome.best_fitness, f.scan.optimum.rmse);
        println!(
            "set {i}: GA {ga:.6} N, least squares {lsq:.6} N, ratio {:.6}, polished {:.6} N",
            ga / lsq,
            f.rmse
        );
        // Measured: 1.3e-4, 1.7e-5 and 5.4e-5 above it (the README quotes 0.16 %).
        assert!(ga <= (1.0 + 1.5e-3) * lsq, "set {i}: GA {ga} vs least squares {lsq}");
        // The GA is confined to its box; the optimum lies inside it here, so it cannot beat it.
        assert!(ga >= lsq * (1.0 - 1e-9), "set {i}");
        // Measured: at most 8.9e-16 (the polished result is the optimum; rounding).
        assert!((f.rmse / lsq - 1.0).abs() < 1e-13, "polished {} vs {lsq}", f.rmse);
    }
}
