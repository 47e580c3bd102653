//! Why a step of the fit failed. Each variant's `Display` is the message
//! `mrbd-fit` prints after `mrbd-fit: error: `.

use crate::bounds::Bounds;
use crate::data::DataError;
use std::fmt::Display;
use std::path::Path;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    // The command line (cli.rs).
    #[error("{0} needs a value")]
    MissingValue(String),
    #[error("{flag}: `{text}` is not a valid value")]
    InvalidValue { flag: String, text: String },
    #[error("--bounds: `{0}` is not a current in A")]
    BoundsCurrent(String),
    #[error("--current: {0} A must be finite and >= 0")]
    InvalidCurrent(f64),
    #[error("unknown option {0}")]
    UnknownOption(String),
    #[error("no CSV file given")]
    NoInput,
    #[error("--bound-fraction must lie in (0, 1), not {0}")]
    BoundFraction(f64),

    // --bounds (bounds.rs).
    #[error("bounds: `{0}` is not NAME=LO:HI")]
    BoundsItem(String),
    #[error("bounds: unknown parameter `{name}` (expected {expected})")]
    BoundsName { name: String, expected: String },
    #[error("bounds: `{0}` is not LO:HI")]
    BoundsRange(String),
    #[error("bounds: `{0}` is not a number")]
    BoundsNumber(String),
    #[error("bounds: {gene} needs LO < HI, got {lo}:{hi}")]
    BoundsEmpty { gene: &'static str, lo: f64, hi: f64 },
    #[error("bounds: `{0}` is missing")]
    BoundsMissing(&'static str),

    // The GA's settings (ga.rs).
    #[error("the population must be at least 2, not {0}")]
    Population(usize),
    #[error("the tournament size must be at least 1")]
    Tournament,
    #[error("p_c and p_m must lie in [0, 1]")]
    Probabilities,
    #[error("ftol must be >= 0")]
    Ftol,
    #[error("every lower bound must lie below its upper bound: {0:?}")]
    BoundsOrder(Bounds),
    #[error("empty population")]
    EmptyPopulation,

    // The velocity (derivative.rs).
    #[error("the Savitzky-Golay window must be an odd number >= 3, not {0}")]
    SavitzkyGolayWindow(usize),
    #[error("the Savitzky-Golay order must be in 1..{window}, not {order}")]
    SavitzkyGolayOrder { window: usize, order: usize },
    #[error("the Savitzky-Golay window ({window}) is longer than the record ({points} points)")]
    SavitzkyGolayTooLong { window: usize, points: usize },
    /// nalgebra's SVD could not solve a window's least-squares problem.
    #[error("{0}")]
    Svd(&'static str),

    // The fit (least_squares.rs, fit.rs).
    #[error("the displacement is zero everywhere: nothing to fit")]
    NoDisplacement,
    #[error("no β on the grid gives a finite least-squares fit")]
    NoFiniteFit,
    #[error("{current} A: the estimate of {gene} is {estimate}, so the ±10 % box is empty; give --bounds")]
    EmptyBox {
        current: f64,
        gene: &'static str,
        estimate: f64,
    },
    #[error("{file} line {line}: {source}")]
    InRecord {
        file: String,
        line: usize,
        source: Box<Error>,
    },
    #[error("{current} A: {source}")]
    AtCurrent { current: f64, source: Box<Error> },

    // The input (data.rs).
    #[error(transparent)]
    Data(#[from] DataError),

    // The font of the plots (font.rs).
    #[error("MRBD_FIT_FONT=none")]
    FontOff,
    #[error(
        "no DejaVu Sans or Liberation Sans under /usr/share/fonts (apt-get install fonts-dejavu-core, or set \
         MRBD_FIT_FONT)"
    )]
    NoFont,
    #[error("{0} is not a usable TrueType font")]
    BadFont(String),

    // The outputs (report.rs, plot.rs, the binary).
    #[error("reading {path}: {message}")]
    Read { path: String, message: String },
    #[error("creating {path}: {message}")]
    CreateDir { path: String, message: String },
    #[error("writing {path}: {message}")]
    Write { path: String, message: String },
    #[error("writing the JSON: {0}")]
    Json(String),
    #[error("drawing the plot: {0}")]
    Plot(String),
}

fn io(path: &Path, e: impl Display) -> (String, String) {
    (path.display().to_string(), e.to_string())
}

impl Error {
    pub fn read(path: &Path, e: impl Display) -> Error {
        let (path, message) = io(path, e);
        Error::Read { path, message }
    }

    pub fn create_dir(path: &Path, e: impl Display) -> Error {
        let (path, message) = io(path, e);
        Error::CreateDir { path, message }
    }

    pub fn write(path: &Path, e: impl Display) -> Error {
        let (path, message) = io(path, e);
        Error::Write { path, message }
    }
}
