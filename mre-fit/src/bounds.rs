//! The GA's search box: ±10 % around the initial estimates (paper Sec. 2.3),
//! or explicit bounds from the command line.

use crate::error::Error;
use crate::model::{Params, GENE_NAMES};
use serde::Serialize;

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bounds {
    pub lower: Vec<f64>,
    pub upper: Vec<f64>,
}

impl Bounds {
    pub fn genes(&self) -> usize {
        self.lower.len()
    }

    pub fn contains(&self, genes: &[f64]) -> bool {
        genes.len() == self.genes()
            && genes
                .iter()
                .zip(self.lower.iter().zip(&self.upper))
                .all(|(g, (l, u))| l <= g && g <= u)
    }

    /// `fraction` of each estimate either side. F0 is often near 0, where a
    /// relative box would be empty: its half-width is at least `fraction` of
    /// 1 % of the peak force.
    pub fn around(estimate: &Params, with_offset: bool, fraction: f64, peak_force: f64) -> Self {
        let genes = estimate.genes(with_offset);
        let half = |i: usize, g: f64| {
            let floor = if i == 4 { 0.01 * peak_force } else { 0.0 };
            fraction * g.abs().max(floor)
        };
        Self {
            lower: genes.iter().enumerate().map(|(i, &g)| g - half(i, g)).collect(),
            upper: genes.iter().enumerate().map(|(i, &g)| g + half(i, g)).collect(),
        }
    }

    /// Parses `k0=LO:HI,c0=LO:HI,alpha=LO:HI,beta=LO:HI[,f0=LO:HI]` (test-rig
    /// units). Every gene of the fit must be given, F0 exactly when fitted.
    pub fn parse(spec: &str, with_offset: bool) -> Result<Self, Error> {
        let n = if with_offset { 5 } else { 4 };
        let (mut lower, mut upper) = (vec![f64::NAN; n], vec![f64::NAN; n]);
        for item in spec.split(',') {
            let (name, range) = item
                .split_once('=')
                .ok_or_else(|| Error::BoundsItem(item.to_string()))?;
            let i = GENE_NAMES[..n]
                .iter()
                .position(|g| *g == name.trim())
                .ok_or_else(|| Error::BoundsName {
                    name: name.trim().to_string(),
                    expected: GENE_NAMES[..n].join(", "),
                })?;
            let (lo, hi) = range
                .split_once(':')
                .ok_or_else(|| Error::BoundsRange(range.to_string()))?;
            let value = |s: &str| {
                s.trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| Error::BoundsNumber(s.to_string()))
            };
            let (lo, hi) = (value(lo)?, value(hi)?);
            if lo >= hi {
                return Err(Error::BoundsEmpty {
                    gene: GENE_NAMES[i],
                    lo,
                    hi,
                });
            }
            (lower[i], upper[i]) = (lo, hi);
        }
        if let Some(i) = lower.iter().position(|v| v.is_nan()) {
            return Err(Error::BoundsMissing(GENE_NAMES[i]));
        }
        Ok(Self { lower, upper })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ten_percent_around_the_estimate() {
        let p = Params {
            k0: 20.0,
            c0: 1.0,
            alpha: -5.0,
            beta: 1.2,
            f0: 0.0,
        };
        let b = Bounds::around(&p, true, 0.1, 200.0);
        assert_eq!(b.lower[..3], [18.0, 0.9, -5.5]);
        assert_eq!(b.upper[..3], [22.0, 1.1, -4.5]);
        assert!((b.lower[4] + 0.2).abs() < 1e-12 && (b.upper[4] - 0.2).abs() < 1e-12);
        assert!(b.contains(&p.genes(true)));
        assert!(!b.contains(&[22.1, 1.0, -5.0, 1.2, 0.0]));
        assert_eq!(Bounds::around(&p, false, 0.1, 200.0).genes(), 4);
    }

    #[test]
    fn explicit_bounds() {
        let b = Bounds::parse("beta=1:2, k0=10:30,c0=0.5:1,alpha=2:6", false).unwrap();
        assert_eq!(
            (b.lower, b.upper),
            (vec![10.0, 0.5, 2.0, 1.0], vec![30.0, 1.0, 6.0, 2.0])
        );
        assert!(Bounds::parse("k0=10:30,c0=0.5:1,alpha=2:6", false)
            .unwrap_err()
            .to_string()
            .contains("`beta` is missing"));
        assert!(Bounds::parse("k0=30:10,c0=0.5:1,alpha=2:6,beta=1:2", false)
            .unwrap_err()
            .to_string()
            .contains("LO < HI"));
        assert!(Bounds::parse("k0=1:2,c0=1:2,alpha=1:2,beta=1:2,f0=0:1", false)
            .unwrap_err()
            .to_string()
            .contains("unknown parameter `f0`"));
        assert!(Bounds::parse("k0=1:x,c0=1:2,alpha=1:2,beta=1:2", false).is_err());
    }
}
