// The default coefficients of the MRE parameter set `optimized`: the paper's
// Table 1 "Optimized" 1A*/2A*. `packaging --mre-params` replaces this file
// at build time with one generated from an mrbd-fit result (see build.rs).

/// k0 [N/mm], c0 [N·s/mm], α [N], β [1/mm] at 1 A and at 2 A (test-rig units).
pub const AT_1A_AND_2A: [[f64; 4]; 2] = [[18.02, 0.713, 4.174, 1.350], [22.096, 1.063, 33.916, 0.648]];

/// The description of the enumeration item `optimized` in modelDescription.xml.
pub const DESCRIPTION: &str = "Table 1 'Optimized' 1A*/2A*, read in test-rig units (N/mm, N.s/mm, 1/mm) and converted to SI";

/// Where fitted coefficients come from; None for the paper's Table 1.
pub const FITTED: Option<Fitted> = None;
