//! One fit per current: the records at that current become one dataset
//! (velocity by the smoothing derivative), the β scan gives the initial
//! estimates and the least-squares optimum, and the GA searches the box.

use crate::bounds::Bounds;
use crate::data::Record;
use crate::derivative::SavitzkyGolay;
use crate::error::Error;
use crate::ga::{self, Generation, Outcome};
use crate::least_squares::{self, Scan};
use crate::model::{Dataset, Params, GENE_NAMES};
use crate::polish::polish;
use std::time::Instant;

/// Currents closer than this [A] are the same current.
const SAME_CURRENT: f64 = 1e-9;

#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    pub ga: ga::Settings,
    /// Fit F0 as a fifth parameter.
    pub with_offset: bool,
    pub velocity: SavitzkyGolay,
    /// Half-width of the box around the estimates, relative (paper: 0.1).
    pub bound_fraction: f64,
    /// Explicit boxes: for one current, or (None) for every current.
    pub bounds: Vec<(Option<f64>, Bounds)>,
    /// Finish the GA's best with the local step of [`crate::polish`].
    pub polish: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            ga: ga::Settings::default(),
            with_offset: false,
            velocity: SavitzkyGolay::default(),
            bound_fraction: 0.1,
            bounds: vec![],
            polish: true,
        }
    }
}

/// Where the record came from: file and line range.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Source {
    pub file: String,
    pub first_line: usize,
    pub last_line: usize,
    pub points: usize,
}

#[derive(Debug, Clone, PartialEq)]
pub struct CurrentFit {
    pub current: f64,
    pub sources: Vec<Source>,
    pub data: Dataset,
    pub scan: Scan,
    pub bounds: Bounds,
    pub explicit_bounds: bool,
    pub outcome: Outcome,
    /// The GA's best alone.
    pub ga_params: Params,
    /// The result: the GA's best, polished when `Settings::polish`.
    pub params: Params,
    pub rmse: f64,
    pub wall_time_s: f64,
}

/// Records grouped by current, ascending.
pub fn group(records: &[Record]) -> Vec<(f64, Vec<&Record>)> {
    let mut groups: Vec<(f64, Vec<&Record>)> = vec![];
    for r in records {
        match groups.iter_mut().find(|(c, _)| (c - r.current).abs() < SAME_CURRENT) {
            Some((_, list)) => list.push(r),
            None => groups.push((r.current, vec![r])),
        }
    }
    groups.sort_by(|a, b| a.0.total_cmp(&b.0));
    groups
}

/// Concatenates records; each record's velocity is its own derivative.
pub fn dataset(records: &[&Record], velocity: &SavitzkyGolay) -> Result<Dataset, Error> {
    let mut data = Dataset::default();
    for r in records {
        let v = velocity
            .derivative(&r.time, &r.displacement)
            .map_err(|e| Error::InRecord {
                file: r.file.clone(),
                line: r.first_line,
                source: Box::new(e),
            })?;
        data.x.extend_from_slice(&r.displacement);
        data.v.extend(v);
        data.f.extend_from_slice(&r.force);
    }
    Ok(data)
}

fn explicit_bounds(current: f64, settings: &Settings) -> Option<&Bounds> {
    let exact = settings
        .bounds
        .iter()
        .find(|(c, _)| c.is_some_and(|c| (c - current).abs() < SAME_CURRENT));
    exact
        .or_else(|| settings.bounds.iter().find(|(c, _)| c.is_none()))
        .map(|(_, b)| b)
}

pub fn fit_current(
    current: f64,
    records: &[&Record],
    settings: &Settings,
    progress: &mut dyn FnMut(&Generation),
) -> Result<CurrentFit, Error> {
    let start = Instant::now();
    let data = dataset(records, &settings.velocity)?;
    let scan = least_squares::scan(&data, settings.with_offset).map_err(|e| Error::AtCurrent {
        current,
        source: Box::new(e),
    })?;
    let explicit = explicit_bounds(current, settings);
    let bounds = match explicit {
        Some(b) => b.clone(),
        None => Bounds::around(
            &scan.estimate.params,
            settings.with_offset,
            settings.bound_fraction,
            data.peaks().1,
        ),
    };
    if let Some(i) = bounds.lower.iter().zip(&bounds.upper).position(|(l, u)| l >= u) {
        return Err(Error::EmptyBox {
            current,
            gene: GENE_NAMES[i],
            estimate: bounds.lower[i],
        });
    }
    let objective = |g: &[f64]| data.rmse(&Params::from_genes(g));
    let outcome = ga::run(objective, &bounds, &settings.ga, progress)?;
    let (genes, rmse) = if settings.polish {
        polish(&data, &bounds, &outcome.best)
    } else {
        (outcome.best.clone(), outcome.best_fitness)
    };
    let sources = records
        .iter()
        .map(|r| Source {
            file: r.file.clone(),
            first_line: r.first_line,
            last_line: r.last_line,
            points: r.time.len(),
        })
        .collect();
    Ok(CurrentFit {
        current,
        sources,
        ga_params: Params::from_genes(&outcome.best),
        params: Params::from_genes(&genes),
        rmse,
        scan,
        bounds,
        explicit_bounds: explicit.is_some(),
        outcome,
        data,
        wall_time_s: start.elapsed().as_secs_f64(),
    })
}

/// Fits every current in `records`; `progress` sees (current, generation).
pub fn fit_all(
    records: &[Record],
    settings: &Settings,
    progress: &mut dyn FnMut(f64, &Generation),
) -> Result<Vec<CurrentFit>, Error> {
    group(records)
        .into_iter()
        .map(|(current, list)| fit_current(current, &list, settings, &mut |g| progress(current, g)))
        .collect()
}
