//! Test-rig units (mm, as the CSV and the paper's Table 1) to SI, as in
//! docs/mre-mount.md: k0 and c0 ×1000, β ×1000, α and F0 unchanged.

use crate::model::Params;
use serde::Serialize;

/// The parameters in the test rig's units, named with their units for the JSON.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TestRigUnits {
    pub k0_n_per_mm: f64,
    pub c0_n_s_per_mm: f64,
    pub alpha_n: f64,
    pub beta_per_mm: f64,
    pub f0_n: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Si {
    pub k0_n_per_m: f64,
    pub c0_n_s_per_m: f64,
    pub alpha_n: f64,
    pub beta_per_m: f64,
    pub f0_n: f64,
}

pub fn test_rig(p: &Params) -> TestRigUnits {
    TestRigUnits {
        k0_n_per_mm: p.k0,
        c0_n_s_per_mm: p.c0,
        alpha_n: p.alpha,
        beta_per_mm: p.beta,
        f0_n: p.f0,
    }
}

pub fn si(p: &Params) -> Si {
    Si {
        k0_n_per_m: p.k0 * 1e3,
        c0_n_s_per_m: p.c0 * 1e3,
        alpha_n: p.alpha,
        beta_per_m: p.beta * 1e3,
        f0_n: p.f0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table1_optimized_1a_in_si() {
        let p = Params {
            k0: 18.02,
            c0: 0.713,
            alpha: 4.174,
            beta: 1.35,
            f0: 0.0,
        };
        let s = si(&p);
        assert_eq!(
            (s.k0_n_per_m, s.c0_n_s_per_m, s.alpha_n, s.beta_per_m),
            (18_020.0, 713.0, 4.174, 1_350.0)
        );
        // The same force at 1 mm = 1e-3 m and 10 mm/s = 1e-2 m/s.
        let f_si = s.k0_n_per_m * 1e-3 + s.c0_n_s_per_m * 1e-2 + s.alpha_n * (s.beta_per_m * 1e-3).sinh();
        assert!((f_si - p.force(1.0, 10.0)).abs() < 1e-12);
        assert_eq!(test_rig(&p).beta_per_mm, 1.35);
    }
}
