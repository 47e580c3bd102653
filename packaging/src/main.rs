//! `cargo run --release -p packaging`: builds the FMU's cdylib and writes
//! `target/fmu/MRBDHalfCar.fmu`, and beside it `MRBDPack.fmu`, `HalfCarBody.fmu`,
//! `MRBDFullCar.fmu`, `MRBDPack4.fmu` and `FullCarBody.fmu` (the same binary under
//! their model identifiers), and the systems of each body and its pack:
//! `MRBDSystem.ssp`, `MRBDFullSystem.ssp` (Co-Simulation) and `MRBDSystemME.ssp`,
//! `MRBDFullSystemME.ssp` (Model Exchange). The same ten files as FMI 3.0 go to
//! `target/fmu/fmi3/` (standard.rs).

mod archive;
mod binary_checks;
mod build;
mod darwin;
mod documentation;
mod explorer;
mod fmi3_doc;
mod icon;
mod licenses;
mod markdown;
mod model_docs;
mod model_exchange_doc;
mod mre_params;
mod reference_results;
mod ssp;
mod standard;
mod timestamp;
mod universal_binary;

use build::{Built, Platform};
use standard::Standard;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

const USAGE: &str = "usage: cargo run --release -p packaging [-- options]\n\
Builds the MRBDHalfCar cdylib in release mode and packs it with its\n\
modelDescription.xml and documentation into an FMI 2.0 Model Exchange and Co-Simulation FMU,\n\
and the same as FMI 3.0 under fmi3/ beside it.\n\
  --out FILE                 the .fmu to write (default target/fmu/MRBDHalfCar.fmu; FMI 3.0: fmi3/ beside it)\n\
  --platforms LIST           from linux64, win64, aarch64-linux, darwin (default: every platform whose\n\
                             toolchain is installed)\n\
  --aarch64-in-linux64       an FMU for ARM Linux machines only: the aarch64-linux binary goes to\n\
                             binaries/linux64/, where fmpy 0.3 and FMI Library look on ARM (builds\n\
                             aarch64-linux only; the FMI 3.0 FMUs keep it in binaries/aarch64-linux/)\n\
  --validation-html FILE     add FILE as documentation/validation.html\n\
  --explorer DIR             put the explorer's site folder DIR (explorer/build.sh) into every FMU as\n\
                             documentation/explorer/, linked from documentation/index.html\n\
  --reference-results DIR    add DIR/MRBDHalfCar_out.csv (from mrbd-reference-results)\n\
                             under extra/org.fmi-standard.fmi-ls-ref/ with its manifest\n\
  --mre-params FILE          an mrbd-fit result (JSON): parameter set 'optimized' gets its 1 A and 2 A\n\
                             values. Builds the linux64 binary only, in target/fitted; default --out\n\
                             target/fitted/fmu/MRBDHalfCar.fmu. The GUID differs from the default FMU's";

fn workspace_root() -> PathBuf {
    // packaging/ sits directly under the workspace root.
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(PathBuf::from)
        .unwrap_or_default()
}

fn target_dir(root: &std::path::Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
}

fn run() -> Result<PathBuf, String> {
    let root = workspace_root();
    let target = target_dir(&root);
    let mut out = target
        .join("fmu")
        .join(format!("{}.fmu", model_description::MODEL_IDENTIFIER));
    let (mut validation_html, mut reference_dir, mut platforms, mut explorer_dir) = (None, None, None, None);
    let mut aarch64_in_linux64 = false;
    let all: Vec<String> = std::env::args().skip(1).collect();
    if all.iter().any(|a| a == "--mre-params") && !all.iter().any(|a| a == "-h" || a == "--help") {
        return mre_params::build(&root, &target, &all);
    }
    let mut args = all.into_iter();
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--out" => out = PathBuf::from(args.next().ok_or("--out needs a file name")?),
            "--validation-html" => {
                validation_html = Some(PathBuf::from(args.next().ok_or("--validation-html needs a file")?))
            }
            "--platforms" => {
                let list = args
                    .next()
                    .ok_or("--platforms needs a list such as linux64,win64,aarch64-linux,darwin")?;
                platforms = Some(
                    list.split(',')
                        .map(|p| Platform::parse(p.trim()))
                        .collect::<Result<Vec<_>, _>>()?,
                );
            }
            "--aarch64-in-linux64" => aarch64_in_linux64 = true,
            "--explorer" => explorer_dir = Some(PathBuf::from(args.next().ok_or("--explorer needs a folder")?)),
            "--reference-results" => {
                reference_dir = Some(PathBuf::from(args.next().ok_or("--reference-results needs a folder")?))
            }
            "-h" | "--help" => {
                println!("{USAGE}");
                std::process::exit(0);
            }
            other => return Err(format!("unknown argument {other:?}\n{USAGE}")),
        }
    }
    if aarch64_in_linux64 {
        if platforms.as_ref().is_some_and(|p| *p != [Platform::Aarch64Linux]) {
            return Err(
                "--aarch64-in-linux64 builds aarch64-linux only; drop --platforms or give --platforms aarch64-linux"
                    .to_string(),
            );
        }
        platforms = Some(vec![Platform::Aarch64Linux]);
    }
    let mut built = build_platforms(&root, &target, platforms)?;
    if aarch64_in_linux64 {
        for b in &mut built {
            b.folder = Platform::Linux64.folder();
        }
    }
    let report = match validation_html {
        Some(path) => Some(std::fs::read(&path).map_err(|e| format!("reading {}: {e}", path.display()))?),
        None => None,
    };
    let folder = out.parent().map(PathBuf::from).unwrap_or_default();
    let name = out.file_name().map(PathBuf::from).unwrap_or_default();
    let licenses = licenses::entries(&root, &target)?;
    let explorer = match explorer_dir {
        Some(dir) => explorer::entries(&dir)?,
        None => Vec::new(),
    };
    for standard in Standard::ALL {
        write_fmus(
            standard,
            &standard.folder(&folder).join(&name),
            &Contents {
                built: &built,
                licenses: &licenses,
                explorer: &explorer,
            },
            report.as_deref(),
            reference_dir.as_deref(),
        )?;
    }
    Ok(out)
}

/// What every FMU of one packaging run carries besides its model description and documentation.
struct Contents<'a> {
    built: &'a [Built],
    /// documentation/licenses/ (licenses.rs).
    licenses: &'a [(String, Vec<u8>)],
    /// documentation/explorer/ (explorer.rs), or nothing.
    explorer: &'a [(String, Vec<u8>)],
}

/// The three FMUs of `standard` (MRBDHalfCar at `half_car`, the coupling FMUs
/// beside it) and the systems of the two coupling FMUs.
fn write_fmus(
    standard: Standard,
    half_car: &Path,
    contents: &Contents,
    report: Option<&[u8]>,
    reference_dir: Option<&Path>,
) -> Result<(), String> {
    let mut entries = fmu_entries(standard, &model_description::HALF_CAR, contents, report.is_some())?;
    if let Some(report) = report {
        entries.push(("documentation/validation.html".to_string(), report.to_vec()));
    }
    if let Some(dir) = reference_dir {
        entries.extend(reference_results::entries(dir)?);
    }
    archive::write_zip(half_car, &entries)?;
    if standard != Standard::Fmi2 {
        println!("packaging: wrote {}", half_car.display()); // FMI 2.0's is reported last, as before
    }
    // The coupling FMUs and the full car go beside it.
    let folder = half_car.parent().map(PathBuf::from).unwrap_or_default();
    for model in [
        &model_description::PACK,
        &model_description::BODY,
        &model_description::FULL_CAR,
        &model_description::PACK4,
        &model_description::FULL_BODY,
    ] {
        let path = folder.join(format!("{}.fmu", model.identifier));
        archive::write_zip(&path, &fmu_entries(standard, model, contents, false)?)?;
        println!("packaging: wrote {}", path.display());
    }
    // And the systems of each pair, for SSP importers (Co-Simulation, Model Exchange).
    for file in ssp::SYSTEM_FILES.iter().chain(&ssp::FULL_SYSTEM_FILES) {
        let body = folder.join(format!("{}.fmu", file.pair.body));
        let pack = folder.join(format!("{}.fmu", file.pair.pack));
        println!(
            "packaging: wrote {}",
            ssp::write_ssp(&folder, &body, &pack, file)?.display()
        );
    }
    Ok(())
}

/// modelDescription.xml, icon, documentation, licences and binaries of one FMU in `standard`.
fn fmu_entries(
    standard: Standard,
    model: &model_description::ModelInterface,
    contents: &Contents,
    with_validation: bool,
) -> Result<Vec<(String, Vec<u8>)>, String> {
    let built = contents.built;
    let generated = timestamp::generation_date_and_time();
    let xml = standard.model_description_xml(model, &generated)?;
    let with_explorer = !contents.explorer.is_empty();
    let html = documentation::index_html(model, standard, with_validation, with_explorer, built);
    let mut entries = vec![
        ("modelDescription.xml".to_string(), xml.into_bytes()),
        (icon::path(standard).to_string(), icon::png(model).to_vec()),
        ("documentation/index.html".to_string(), html.into_bytes()),
    ];
    entries.extend(contents.licenses.iter().cloned());
    entries.extend(contents.explorer.iter().cloned());
    // The model explained (docs/*.md as HTML, with the schematic), linked from index.html.
    entries.extend(model_docs::entries(&workspace_root(), model.identifier)?);
    // FMI 2.0: one binary per platform folder (on macOS the universal one);
    // FMI 3.0: one per architecture's platform tuple.
    for b in built {
        for (folder, library) in standard.binaries(b) {
            let binary = std::fs::read(library).map_err(|e| format!("reading {}: {e}", library.display()))?;
            entries.push((
                format!("binaries/{folder}/{}.{}", model.identifier, b.platform.extension()),
                binary,
            ));
        }
    }
    Ok(entries)
}

/// Builds and checks each requested platform; by default every platform
/// whose toolchain is installed, saying which were skipped and why.
fn build_platforms(root: &Path, target: &Path, requested: Option<Vec<Platform>>) -> Result<Vec<Built>, String> {
    let path = build::tool_path(root);
    let chosen = match requested {
        Some(list) => {
            for &p in &list {
                build::toolchain(p, root, &path).map_err(|why| format!("{} was requested but {why}", p.row().name))?;
            }
            list
        }
        None => Platform::ALL
            .into_iter()
            .filter(|&p| match build::toolchain(p, root, &path) {
                Ok(()) => true,
                Err(why) => {
                    eprintln!("packaging: skipping {}: {why}", p.row().name);
                    false
                }
            })
            .collect(),
    };
    let mut built = vec![];
    for platform in chosen {
        let start = std::time::Instant::now();
        let name = platform.row().name;
        eprintln!("packaging: building {name}");
        let b = build::build(platform, root, target)?;
        let seconds = start.elapsed().as_secs_f64();
        let summary = binary_checks::check(&b).map_err(|e| format!("{name} failed its check: {e}"))?;
        let bytes = std::fs::metadata(&b.library).map(|m| m.len()).unwrap_or(0);
        eprintln!(
            "packaging: {name} built by {} in {seconds:.1} s, {bytes} bytes; {summary}",
            b.how
        );
        built.push(b);
    }
    Ok(built)
}

fn main() -> ExitCode {
    match run() {
        Ok(path) => {
            println!("packaging: wrote {}", path.display());
            ExitCode::SUCCESS
        }
        Err(message) => {
            eprintln!("packaging: error: {message}");
            ExitCode::FAILURE
        }
    }
}
