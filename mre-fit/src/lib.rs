#![cfg_attr(test, allow(clippy::unwrap_used, clippy::expect_used, clippy::panic))]
//! mrbd-fit: identifies the MRE pad law `F = k0·x + c0·ẋ + α·sinh(β·x) + F0`
//! from measured hysteresis loops with the genetic algorithm of the paper's
//! Sec. 2.3 (fitness: RMSE, Eq. 5). Units are the test rig's, as in the CSV:
//! x in mm, F in N; the JSON also gives SI (docs/mre-mount.md).
//!
//! [`data`] reads the CSV, [`derivative`] gives the velocity, [`least_squares`]
//! the initial estimates and the least-squares optimum, [`ga`] with
//! [`operators`] is the GA, [`polish`] its local finish, [`fit`] ties them
//! per current, [`report`] and [`plot`] write the JSON and PNGs; [`error`] says
//! why a step failed.

pub mod bounds;
pub mod cli;
pub mod data;
pub mod derivative;
pub mod error;
pub mod fit;
pub mod font;
pub mod ga;
pub mod least_squares;
pub mod model;
pub mod operators;
pub mod plot;
pub mod polish;
pub mod report;
pub mod rng;
pub mod sinh;
pub mod synthetic;
pub mod units;
