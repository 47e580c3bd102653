#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! The `mrbd-fit` binary end to end: CSV in, JSON and PNGs out, and bad
//! CSV refused with the line number.

use mrbd_fit::data::to_csv;
use mrbd_fit::model::Params;
use mrbd_fit::synthetic::{self, Loop};
use std::path::PathBuf;
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mrbd-fit-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn run(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_mrbd-fit"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn fits_two_currents_and_writes_json_and_pngs() {
    let dir = scratch("ok");
    let one = Params {
        k0: 12.0,
        c0: 0.6,
        alpha: 1.2,
        beta: 2.2,
        f0: 0.0,
    };
    let two = Params {
        k0: 16.0,
        c0: 0.9,
        alpha: 3.0,
        beta: 2.0,
        f0: 0.0,
    };
    let records = [
        synthetic::record(&one, 1.0, &Loop::default()),
        synthetic::record(
            &two,
            2.0,
            &Loop {
                seed: 2,
                ..Loop::default()
            },
        ),
    ];
    let csv = dir.join("loops.csv");
    std::fs::write(&csv, to_csv(&records)).unwrap();
    let json = dir.join("out/result.json");
    let (ok, stdout, stderr) = run(&["--seed", "9", "--out", json.to_str().unwrap(), csv.to_str().unwrap()]);
    assert!(ok, "{stderr}");
    // One progress line per generation per current, with the RMSE and the time.
    assert!(
        stderr.contains("mrbd-fit: 1 A  generation   0/500  best RMSE"),
        "{stderr}"
    );
    assert!(stderr.lines().filter(|l| l.contains("generation")).count() > 100);
    assert!(stdout.contains("wrote"), "{stdout}");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let fits = v["fits"].as_array().unwrap();
    assert_eq!(fits.len(), 2);
    assert_eq!(fits[1]["current_a"], 2.0);
    let k0_mm = fits[0]["parameters_mm"]["k0_n_per_mm"].as_f64().unwrap();
    assert!((k0_mm / 12.0 - 1.0).abs() < 0.05, "{k0_mm}");
    let si = |name: &str| fits[0]["parameters_si"][name].as_f64().unwrap();
    assert!((si("k0_n_per_m") / (k0_mm * 1e3) - 1.0).abs() < 1e-15);
    assert!((si("beta_per_m") / (fits[0]["parameters_mm"]["beta_per_mm"].as_f64().unwrap() * 1e3) - 1.0).abs() < 1e-15);
    let generations = fits[0]["generations"].as_u64().unwrap();
    assert_eq!(fits[0]["history"].as_array().unwrap().len() as u64, generations + 1);
    assert!(fits[0]["rmse_n"].as_f64().unwrap() > 0.0);
    assert_eq!(v["ga_settings"]["seed"], 9);
    for png in ["fit_loops.png", "convergence.png"] {
        let bytes = std::fs::read(dir.join("out").join(png)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{png}");
        assert!(bytes.len() > 10_000, "{png} is only {} bytes", bytes.len());
    }
}

#[test]
fn bad_csv_is_refused_with_the_line() {
    let dir = scratch("bad");
    let good: String = (0..60)
        .map(|k| format!("{},{},{}\n", k as f64 * 1e-3, (k as f64 * 0.1).sin(), k))
        .collect();
    let cases = [
        (
            "missing.csv",
            format!("time,force\n{good}"),
            "missing.csv line 1: missing column `displacement`",
        ),
        (
            "text.csv",
            format!("time,displacement,force\n{}", good.replacen(",4\n", ",four\n", 1)),
            "text.csv line 6: column `force`: `four` is not a number",
        ),
        (
            "short.csv",
            format!(
                "time,displacement,force\n{}",
                &good[..good.match_indices('\n').nth(29).unwrap().0 + 1]
            ),
            "short.csv line 2: the record at 1 A (lines 2-31) has 30 points",
        ),
        (
            "back.csv",
            format!("time,displacement,force\n{good}0.01,0,0\n"),
            "back.csv line 62: time 0.01 s is not after",
        ),
    ];
    for (name, text, expected) in cases {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let (ok, _, stderr) = run(&[
            "--current",
            "1",
            "--no-plots",
            "--out",
            dir.join("r.json").to_str().unwrap(),
            path.to_str().unwrap(),
        ]);
        assert!(!ok, "{name} was accepted");
        assert!(stderr.contains(expected), "{name}: {stderr}");
    }
    assert!(!dir.join("r.json").exists());
}
