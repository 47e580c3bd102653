//! The command line of `mrbd-fit`.

use crate::bounds::Bounds;
use crate::error::Error;
use crate::fit::Settings;
use std::path::PathBuf;

pub const USAGE: &str = "usage: mrbd-fit [options] [--current A] FILE.csv [[--current A] FILE.csv ...]
Fits F = k0*x + c0*dx/dt + alpha*sinh(beta*x) [+ F0] (x in mm, F in N) to measured
MRE loops with the genetic algorithm of the paper's Sec. 2.3, one fit per current.

Input: CSV with a header naming the columns time [s], displacement [mm], force [N]
and optionally current [A] (any order, other columns ignored, # comments allowed).
With a current column a new record starts where the current changes; a file
without one takes the current of the last --current before it. Every record
needs >= 50 points and increasing time. Velocity: Savitzky-Golay derivative.

  --current A           current of the following files (those without a current column)
  --out FILE            JSON result (default mrbd-fit.json)
  --plots DIR           fit_loops.png and convergence.png (default: the folder of --out)
  --no-plots            write no PNG
  --seed N              fixes the run (default: from the clock; the JSON records it)
  --offset              also fit the force offset F0
  --no-polish           report the GA's best as it is, without the local
                        Levenberg-Marquardt finish inside the GA's box
  --bounds [I/]SPEC     explicit box instead of +-10 % around the estimates, SPEC =
                        k0=LO:HI,c0=LO:HI,alpha=LO:HI,beta=LO:HI[,f0=LO:HI] in N, mm, s;
                        with I/ only for current I, repeatable
  --bound-fraction F    half-width of the box around the estimates (default 0.1)
  --population N        (default 100)    --generations N   (default 500)
  --ftol X              stop when the best RMSE improves by < X N ... (default 1e-6)
  --stall N             ... over N generations (default 50); --ftol 0 runs all generations
  --sg-window N         Savitzky-Golay window, odd (default 11)
  --sg-order N          Savitzky-Golay polynomial degree (default 3)
  --quiet               no progress lines
  -h, --help";

#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Each file with the current given for it on the command line.
    pub inputs: Vec<(PathBuf, Option<f64>)>,
    pub out: PathBuf,
    pub plots: Option<PathBuf>,
    pub settings: Settings,
    pub seed_given: bool,
    pub quiet: bool,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    Help,
    Fit(Box<Options>),
}

fn value<T: std::str::FromStr>(flag: &str, text: Option<String>) -> Result<T, Error> {
    let text = text.ok_or_else(|| Error::MissingValue(flag.to_string()))?;
    text.parse().map_err(|_| Error::InvalidValue {
        flag: flag.to_string(),
        text: text.clone(),
    })
}

fn current_bounds(spec: &str, with_offset: bool) -> Result<(Option<f64>, Bounds), Error> {
    match spec.split_once('/') {
        Some((current, rest)) => {
            let i: f64 = current
                .trim()
                .parse()
                .map_err(|_| Error::BoundsCurrent(current.to_string()))?;
            Ok((Some(i), Bounds::parse(rest, with_offset)?))
        }
        None => Ok((None, Bounds::parse(spec, with_offset)?)),
    }
}

pub fn parse(args: impl IntoIterator<Item = String>) -> Result<Command, Error> {
    let mut args = args.into_iter();
    let mut s = Settings::default();
    let (mut inputs, mut current, mut bounds) = (vec![], None, vec![]);
    let (mut out, mut plots, mut no_plots, mut seed, mut quiet) =
        (PathBuf::from("mrbd-fit.json"), None, false, None, false);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "-h" | "--help" => return Ok(Command::Help),
            "--current" => {
                let i: f64 = value(&arg, args.next())?;
                if !(i.is_finite() && i >= 0.0) {
                    return Err(Error::InvalidCurrent(i));
                }
                current = Some(i);
            }
            "--out" => out = value(&arg, args.next())?,
            "--plots" => plots = Some(value::<PathBuf>(&arg, args.next())?),
            "--no-plots" => no_plots = true,
            "--seed" => seed = Some(value(&arg, args.next())?),
            "--offset" => s.with_offset = true,
            "--no-polish" => s.polish = false,
            "--bounds" => bounds.push(value::<String>(&arg, args.next())?),
            "--bound-fraction" => s.bound_fraction = value(&arg, args.next())?,
            "--population" => s.ga.population = value(&arg, args.next())?,
            "--generations" => s.ga.max_generations = value(&arg, args.next())?,
            "--ftol" => s.ga.ftol = value(&arg, args.next())?,
            "--stall" => s.ga.stall_generations = value(&arg, args.next())?,
            "--sg-window" => s.velocity.window = value(&arg, args.next())?,
            "--sg-order" => s.velocity.order = value(&arg, args.next())?,
            "--quiet" => quiet = true,
            flag if flag.starts_with("--") => return Err(Error::UnknownOption(flag.to_string())),
            file => inputs.push((PathBuf::from(file), current)),
        }
    }
    if inputs.is_empty() {
        return Err(Error::NoInput);
    }
    if !(s.bound_fraction > 0.0 && s.bound_fraction < 1.0) {
        return Err(Error::BoundFraction(s.bound_fraction));
    }
    s.bounds = bounds
        .iter()
        .map(|b| current_bounds(b, s.with_offset))
        .collect::<Result<_, _>>()?;
    s.ga.seed = seed.unwrap_or_else(clock_seed);
    let plots = if no_plots {
        None
    } else {
        Some(plots.unwrap_or_else(|| out.parent().map(PathBuf::from).unwrap_or_default()))
    };
    Ok(Command::Fit(Box::new(Options {
        inputs,
        out,
        plots,
        settings: s,
        seed_given: seed.is_some(),
        quiet,
    })))
}

fn clock_seed() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn currents_apply_to_the_files_after_them() {
        let Ok(Command::Fit(o)) = parse(args(&[
            "a.csv",
            "--current",
            "1",
            "b.csv",
            "--seed",
            "4",
            "--current",
            "2",
            "c.csv",
            "--no-plots",
        ])) else {
            unreachable!("parse failed")
        };
        let currents: Vec<Option<f64>> = o.inputs.iter().map(|i| i.1).collect();
        assert_eq!(currents, vec![None, Some(1.0), Some(2.0)]);
        assert_eq!((o.settings.ga.seed, o.seed_given, o.plots), (4, true, None));
    }

    #[test]
    fn bounds_per_current_and_settings() {
        let Ok(Command::Fit(o)) = parse(args(&[
            "--offset",
            "--bounds",
            "2/k0=1:2,c0=1:2,alpha=1:2,beta=1:2,f0=-1:1",
            "--population",
            "40",
            "--out",
            "r/x.json",
            "f.csv",
        ])) else {
            unreachable!("parse failed")
        };
        assert_eq!(o.settings.bounds.len(), 1);
        assert_eq!(o.settings.bounds[0].0, Some(2.0));
        assert_eq!(o.settings.bounds[0].1.upper[4], 1.0);
        assert_eq!((o.settings.ga.population, o.plots), (40, Some(PathBuf::from("r"))));
    }

    #[test]
    fn mistakes_are_named() {
        assert!(parse(args(&["--current"]))
            .unwrap_err()
            .to_string()
            .contains("--current needs a value"));
        assert!(parse(args(&["--current", "x", "a.csv"]))
            .unwrap_err()
            .to_string()
            .contains("`x` is not a valid value"));
        assert!(parse(args(&["--frobnicate", "a.csv"]))
            .unwrap_err()
            .to_string()
            .contains("unknown option"));
        assert!(parse(args(&[])).unwrap_err().to_string().contains("no CSV"));
        assert!(parse(args(&["--bounds", "k0=1:2", "a.csv"]))
            .unwrap_err()
            .to_string()
            .contains("missing"));
        assert_eq!(parse(args(&["-h"])), Ok(Command::Help));
    }
}
