//! `mrbd-linear`: the linear analysis of the half-car (docs/linear-analysis.md) from
//! the command line. Prints the modes and, with `--csv`, writes the battery
//! transmissibility T_b(f) on a log-spaced grid.

use model_description::{find_by_name, VarType};
use std::io::Write;
use std::process::ExitCode;
use MRBDHalfCar::binding;
use MRBDHalfCar::model::linear::{transmissibility, LinearModel};
use MRBDHalfCar::model::ModelParameters;

const USAGE: &str = "usage: mrbd-linear [options]
  --mount bolted|mre              battery attachment (default mre)
  --current A                     coil current, 0..2 A (default 2)
  --parameter-set optimized|yu2016|paper_units   (default optimized)
  --speed-kmh V                   vehicle speed in km/h (default 20); sets the wheelbase delay
  --set NAME=VALUE                any FMU parameter by name, in SI, e.g. --set vehicle.k_t1=90000
  --csv FILE                      write T_b(f) to FILE
  --points N                      grid points from 0.1 to 50 Hz, log-spaced (default 400)
  --frequencies F1,F2,...         write T_b at these frequencies [Hz] instead of the grid";

struct Options {
    parameters: ModelParameters,
    csv: Option<String>,
    points: usize,
    frequencies: Option<Vec<f64>>,
}

fn enum_value(name: &str, value: &str) -> Result<i32, String> {
    let v = find_by_name(name).ok_or_else(|| format!("no parameter {name}"))?;
    let e = v.enumeration().ok_or_else(|| format!("{name} is not an enumeration"))?;
    e.items
        .iter()
        .find(|(item, _, _)| *item == value)
        .map(|(_, i, _)| *i)
        .ok_or_else(|| {
            format!(
                "{name} must be one of {}",
                e.items.iter().map(|i| i.0).collect::<Vec<_>>().join(", ")
            )
        })
}

/// Sets a parameter by its FMU name, checked against the table's bounds.
fn set(p: &mut ModelParameters, name: &str, value: f64) -> Result<(), String> {
    let v = find_by_name(name)
        .filter(|v| v.is_parameter())
        .ok_or_else(|| format!("no parameter named {name}"))?;
    v.check_value(value).map_err(|e| e.to_string())?;
    match v.var_type {
        VarType::Real => *binding::real_parameter(p, v.var).ok_or("unwired parameter")? = value,
        _ => binding::set_integer_parameter(p, v.var, value as i32).map_err(|e| e.to_string())?,
    }
    Ok(())
}

fn parse(args: &[String]) -> Result<Options, String> {
    let mut o = Options {
        parameters: binding::parameters_from_table(&model_description::HALF_CAR).map_err(|e| e.to_string())?,
        csv: None,
        points: 400,
        frequencies: None,
    };
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        let mut value = || it.next().cloned().ok_or_else(|| format!("{flag} needs a value"));
        let number = |s: String| s.parse::<f64>().map_err(|_| format!("{flag}: {s:?} is not a number"));
        match flag.as_str() {
            "--mount" => {
                let v = enum_value("mount", &value()?)?;
                set(&mut o.parameters, "mount", f64::from(v))?
            }
            "--parameter-set" => {
                let v = enum_value("mre.parameterSet", &value()?)?;
                set(&mut o.parameters, "mre.parameterSet", f64::from(v))?
            }
            "--current" => set(&mut o.parameters, "current", number(value()?)?)?,
            "--speed-kmh" => set(&mut o.parameters, "speed", number(value()?)? / 3.6)?,
            "--set" => {
                let text = value()?;
                let (name, v) = text.split_once('=').ok_or("--set needs NAME=VALUE")?;
                set(&mut o.parameters, name, number(v.to_string())?)?
            }
            "--csv" => o.csv = Some(value()?),
            "--frequencies" => {
                let list: Result<Vec<f64>, String> =
                    value()?.split(',').map(|f| number(f.trim().to_string())).collect();
                o.frequencies = Some(list?.into_iter().filter(|f| *f > 0.0).collect());
            }
            "--points" => {
                o.points = value()?
                    .parse()
                    .ok()
                    .filter(|n| *n >= 2)
                    .ok_or("--points needs an integer >= 2")?
            }
            "-h" | "--help" => return Err(USAGE.to_string()),
            other => return Err(format!("unknown option {other}\n{USAGE}")),
        }
    }
    o.parameters.check().map_err(|e| e.to_string())?;
    Ok(o)
}

fn run(o: &Options) -> Result<(), String> {
    let car = o.parameters.half_car();
    let modes = LinearModel::new(&car)
        .modes()
        .ok_or("the mass matrix is not positive definite")?;
    let p = &o.parameters;
    println!(
        "mount {:?}, parameter set {:?}, current {} A, speed {:.3} km/h",
        p.mount,
        p.parameter_set,
        p.current,
        p.speed * 3.6
    );
    println!("mode  frequency [Hz]  damping ratio [1]");
    for (i, m) in modes.iter().enumerate() {
        println!("{:4}  {:14.6}  {:17.6}", i + 1, m.frequency, m.damping_ratio);
    }
    if let Some(path) = &o.csv {
        let mut out = String::from("frequency [Hz],road_transmissibility [1],wheel_transmissibility [1]\n");
        let (f0, f1) = (0.1f64, 50.0f64);
        let grid: Vec<f64> = match &o.frequencies {
            Some(list) => list.clone(),
            None => (0..o.points)
                .map(|k| f0 * (f1 / f0).powf(k as f64 / (o.points - 1) as f64))
                .collect(),
        };
        for &f in &grid {
            let (road, wheel) = transmissibility(&car, f).ok_or_else(|| format!("singular system at {f} Hz"))?;
            out.push_str(&format!("{f:.17e},{road:.17e},{wheel:.17e}\n"));
        }
        std::fs::File::create(path)
            .and_then(|mut file| file.write_all(out.as_bytes()))
            .map_err(|e| format!("writing {path}: {e}"))?;
        println!("wrote T_b(f) at {} frequencies to {path}", grid.len());
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match parse(&args).and_then(|o| run(&o)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("mrbd-linear: {message}");
            ExitCode::from(2)
        }
    }
}
