//! The JSON result: per current the parameters in test-rig units and SI,
//! the RMSE, the generations used and the convergence history, plus the
//! initial estimates, the box and the least-squares optimum for comparison.

use crate::bounds::Bounds;
use crate::error::Error;
use crate::fit::{CurrentFit, Settings, Source};
use crate::ga::{self, Generation};
use crate::least_squares::LinearFit;
use crate::model::GENE_NAMES;
use crate::units::{self, Si, TestRigUnits};
use serde::Serialize;

#[derive(Debug, Clone, Serialize)]
pub struct Report {
    pub tool: String,
    /// RFC 3339, UTC.
    pub created: String,
    pub inputs: Vec<String>,
    pub model: &'static str,
    pub velocity: Velocity,
    pub ga_settings: ga::Settings,
    pub with_offset: bool,
    pub fits: Vec<FitReport>,
}

#[derive(Debug, Clone, Serialize)]
pub struct Velocity {
    pub method: &'static str,
    pub window: usize,
    pub order: usize,
}

#[derive(Debug, Clone, Serialize)]
pub struct FitReport {
    pub current_a: f64,
    pub sources: Vec<Source>,
    pub points: usize,
    /// The result (the GA's best, polished unless --no-polish).
    pub parameters_mm: TestRigUnits,
    pub parameters_si: Si,
    pub rmse_n: f64,
    pub polished: bool,
    /// The GA's best alone.
    pub ga: Candidate,
    pub generations: usize,
    pub converged: bool,
    pub evaluations: usize,
    pub wall_time_s: f64,
    pub bounds: BoundsReport,
    pub estimate: Candidate,
    pub least_squares: Candidate,
    pub history: Vec<Generation>,
}

#[derive(Debug, Clone, Serialize)]
pub struct BoundsReport {
    pub source: &'static str,
    pub names: Vec<&'static str>,
    pub lower: Vec<f64>,
    pub upper: Vec<f64>,
}

#[derive(Debug, Clone, Serialize)]
pub struct Candidate {
    pub parameters_mm: TestRigUnits,
    pub parameters_si: Si,
    pub rmse_n: f64,
}

fn candidate(fit: &LinearFit) -> Candidate {
    Candidate {
        parameters_mm: units::test_rig(&fit.params),
        parameters_si: units::si(&fit.params),
        rmse_n: fit.rmse,
    }
}

fn bounds_report(b: &Bounds, explicit: bool, fraction: f64) -> BoundsReport {
    let source = match (explicit, fraction == 0.1) {
        (true, _) => "explicit (--bounds)",
        (false, true) => "initial estimate ±10 %",
        (false, false) => "initial estimate ± --bound-fraction",
    };
    BoundsReport {
        source,
        names: GENE_NAMES[..b.genes()].to_vec(),
        lower: b.lower.clone(),
        upper: b.upper.clone(),
    }
}

pub fn report(fits: &[CurrentFit], settings: &Settings, inputs: &[String]) -> Report {
    Report {
        tool: format!("mrbd-fit {}", env!("CARGO_PKG_VERSION")),
        created: humantime::format_rfc3339_seconds(std::time::SystemTime::now()).to_string(),
        inputs: inputs.to_vec(),
        model: "F = k0*x + c0*dx/dt + alpha*sinh(beta*x) + F0 with x in mm, F in N (paper Eq. 3-4); fitness = RMSE of F (Eq. 5)",
        velocity: Velocity { method: "Savitzky-Golay smoothing derivative in the sample times", window: settings.velocity.window, order: settings.velocity.order },
        ga_settings: settings.ga.clone(),
        with_offset: settings.with_offset,
        fits: fits
            .iter()
            .map(|f| FitReport {
                current_a: f.current,
                sources: f.sources.clone(),
                points: f.data.len(),
                parameters_mm: units::test_rig(&f.params),
                parameters_si: units::si(&f.params),
                rmse_n: f.rmse,
                polished: settings.polish,
                ga: candidate(&LinearFit { params: f.ga_params, rmse: f.outcome.best_fitness }),
                generations: f.outcome.generations,
                converged: f.outcome.converged,
                evaluations: f.outcome.evaluations,
                wall_time_s: f.wall_time_s,
                bounds: bounds_report(&f.bounds, f.explicit_bounds, settings.bound_fraction),
                estimate: candidate(&f.scan.estimate),
                least_squares: candidate(&f.scan.optimum),
                history: f.outcome.history.clone(),
            })
            .collect(),
    }
}

pub fn to_json(report: &Report) -> Result<String, Error> {
    serde_json::to_string_pretty(report).map_err(|e| Error::Json(e.to_string()))
}
