//! `mrbd-fit`: MRE parameters from measured loops; see `mrbd-fit --help`.

use mrbd_fit::cli::{self, Command, Options};
use mrbd_fit::error::Error;
use mrbd_fit::{data, fit, plot, report};
use std::process::ExitCode;

fn run(o: &Options) -> Result<(), Error> {
    let mut records = vec![];
    for (path, current) in &o.inputs {
        records.extend(data::read(path, *current)?);
    }
    if !o.seed_given {
        eprintln!(
            "mrbd-fit: seed {} (give --seed {} to repeat this run)",
            o.settings.ga.seed, o.settings.ga.seed
        );
    }
    let max = o.settings.ga.max_generations;
    let quiet = o.quiet;
    let fits = fit::fit_all(&records, &o.settings, &mut |current, g| {
        if !quiet {
            eprintln!(
                "mrbd-fit: {current} A  generation {:>3}/{max}  best RMSE {:.7} N  {:.3} s",
                g.generation, g.best_rmse, g.elapsed_s
            );
        }
    })?;
    let inputs: Vec<String> = o.inputs.iter().map(|(p, _)| p.display().to_string()).collect();
    let json = report::to_json(&report::report(&fits, &o.settings, &inputs))?;
    if let Some(dir) = o.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::create_dir(dir, e))?;
    }
    std::fs::write(&o.out, json + "\n").map_err(|e| Error::write(&o.out, e))?;
    println!("current [A]  k0 [N/mm]  c0 [N.s/mm]  alpha [N]  beta [1/mm]  F0 [N]  RMSE [N]  LSQ RMSE [N]  generations  time [s]");
    for f in &fits {
        let p = f.params;
        println!(
            "{:>11}  {:>9.5}  {:>11.6}  {:>9.5}  {:>11.6}  {:>6.3}  {:>8.5}  {:>12.5}  {:>11}  {:>8.3}",
            f.current,
            p.k0,
            p.c0,
            p.alpha,
            p.beta,
            p.f0,
            f.rmse,
            f.scan.optimum.rmse,
            f.outcome.generations,
            f.wall_time_s
        );
    }
    println!("mrbd-fit: wrote {}", o.out.display());
    if let Some(dir) = &o.plots {
        let (paths, no_text) = plot::write(dir, &fits)?;
        if let Some(why) = no_text {
            eprintln!("mrbd-fit: warning: the plots have no text: {why}");
        }
        for p in paths {
            println!("mrbd-fit: wrote {}", p.display());
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let result = match cli::parse(std::env::args().skip(1)) {
        Ok(Command::Help) => {
            println!("{}", cli::USAGE);
            return ExitCode::SUCCESS;
        }
        Ok(Command::Fit(options)) => run(&options).map_err(|e| e.to_string()),
        Err(e) => Err(format!("{e}\n{}", cli::USAGE)),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("mrbd-fit: error: {e}");
            ExitCode::FAILURE
        }
    }
}
