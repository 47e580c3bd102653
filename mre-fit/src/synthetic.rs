//! Synthetic hysteresis loops with known parameters, for the tests and the
//! benchmark: x = X·sin(2πft) [mm] and F from the law plus Gaussian noise
//! whose standard deviation is a fraction of the peak noise-free force.

use crate::data::Record;
use crate::model::Params;
use crate::rng::Rng;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Loop {
    /// [mm]
    pub amplitude: f64,
    /// [Hz]
    pub frequency: f64,
    pub points: usize,
    /// [s] between samples
    pub dt: f64,
    /// Noise standard deviation as a fraction of the peak force.
    pub noise: f64,
    pub seed: u64,
}

impl Default for Loop {
    /// 2 mm at 4 Hz (the paper's test), 2000 points at 1 kHz (8 cycles), 1 % noise.
    fn default() -> Self {
        Self {
            amplitude: 2.0,
            frequency: 4.0,
            points: 2000,
            dt: 1e-3,
            noise: 0.01,
            seed: 1,
        }
    }
}

pub fn record(p: &Params, current: f64, l: &Loop) -> Record {
    let w = 2.0 * std::f64::consts::PI * l.frequency;
    let time: Vec<f64> = (0..l.points).map(|k| k as f64 * l.dt).collect();
    let displacement: Vec<f64> = time.iter().map(|&t| l.amplitude * (w * t).sin()).collect();
    let clean: Vec<f64> = time
        .iter()
        .zip(&displacement)
        .map(|(&t, &x)| p.force(x, l.amplitude * w * (w * t).cos()))
        .collect();
    let sigma = l.noise * clean.iter().fold(0.0f64, |m, f| m.max(f.abs()));
    let mut rng = Rng::new(l.seed);
    let force = clean.iter().map(|f| f + sigma * rng.normal()).collect();
    Record {
        file: "synthetic".to_string(),
        first_line: 2,
        last_line: l.points + 1,
        current,
        time,
        displacement,
        force,
    }
}
