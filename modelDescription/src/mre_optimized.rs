//! The coefficients of the MRE parameter set `optimized` and where they come
//! from, chosen at build time (see build.rs): the paper's Table 1 by default,
//! or an mrbd-fit result built in by `packaging --mre-params`.

/// The provenance of fitted coefficients, for the documentation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fitted {
    /// The mrbd-fit result file (name only).
    pub result_file: &'static str,
    /// When mrbd-fit wrote it (RFC 3339).
    pub fit_date: &'static str,
    /// The program that made it, e.g. "mrbd-fit 0.1.0".
    pub tool: &'static str,
    /// The measured loops it was fitted to.
    pub inputs: &'static str,
    /// RMSE of the fit at 1 A and at 2 A [N].
    pub rmse_n: [f64; 2],
}

include!(concat!(env!("OUT_DIR"), "/mre_optimized.rs"));
