//! Builds the cdylib for each platform with the same cargo that runs the
//! packaging tool: linux64 and aarch64-linux with cargo-zigbuild against
//! glibc 2.17 (linux64 falls back to a native build), win64 with Debian's
//! mingw-w64 as the linker, darwin with rustup's rust-lld (see darwin.rs).

use crate::darwin;
use std::path::{Path, PathBuf};
use std::process::Command;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Platform {
    Linux64,
    Win64,
    Aarch64Linux,
    Darwin,
}

/// One architecture of a platform: the Rust target that builds it and the
/// FMI 3.0 platform-tuple folder its thin binary goes to.
pub struct Arch {
    pub rust_target: &'static str,
    pub fmi3_folder: &'static str,
}

/// One row of the platform table.
pub struct PlatformRow {
    pub platform: Platform,
    /// The name `--platforms` takes.
    pub name: &'static str,
    /// The folder under `binaries/` in an FMI 2.0 FMU: one binary, on macOS
    /// the universal binary of all `arches`.
    pub fmi2_folder: &'static str,
    pub extension: &'static str,
    pub arches: &'static [Arch],
    /// Where the binary loads, for the documentation.
    pub runs_on: &'static str,
}

/// The platform table. FMI 2.0 names only x86 folders (linux64, win64,
/// darwin64); since 2.0.4 (section 2.3) any other platform uses the FMI 3.0
/// platform tuple, hence `aarch64-linux` in both versions. README, "Binaries
/// and platforms", says which importers look where.
pub const PLATFORMS: [PlatformRow; 4] = [
    PlatformRow {
        platform: Platform::Linux64,
        name: "linux64",
        fmi2_folder: "linux64",
        extension: "so",
        arches: &[Arch {
            rust_target: "x86_64-unknown-linux-gnu",
            fmi3_folder: "x86_64-linux",
        }],
        runs_on: "Linux on x86-64",
    },
    PlatformRow {
        platform: Platform::Win64,
        name: "win64",
        fmi2_folder: "win64",
        extension: "dll",
        arches: &[Arch {
            rust_target: "x86_64-pc-windows-gnu",
            fmi3_folder: "x86_64-windows",
        }],
        runs_on: "64-bit Windows on x86-64; tested under Wine against linux64",
    },
    PlatformRow {
        platform: Platform::Aarch64Linux,
        name: "aarch64-linux",
        fmi2_folder: "aarch64-linux",
        extension: "so",
        arches: &[Arch {
            rust_target: "aarch64-unknown-linux-gnu",
            fmi3_folder: "aarch64-linux",
        }],
        runs_on: "Linux on 64-bit ARM (aarch64); tested under qemu-aarch64 against linux64",
    },
    PlatformRow {
        platform: Platform::Darwin,
        name: "darwin",
        fmi2_folder: "darwin64",
        extension: "dylib",
        arches: &[
            Arch {
                rust_target: "x86_64-apple-darwin",
                fmi3_folder: "x86_64-darwin",
            },
            Arch {
                rust_target: "aarch64-apple-darwin",
                fmi3_folder: "aarch64-darwin",
            },
        ],
        runs_on: darwin::RUNS_ON,
    },
];

/// How a platform's binary came to be, for the log and the documentation.
pub struct Built {
    pub platform: Platform,
    /// Its FMI 2.0 folder: the platform's, except for `--aarch64-in-linux64`.
    pub folder: &'static str,
    /// The binary of the FMI 2.0 folder.
    pub library: PathBuf,
    /// The thin binary of each architecture, in the order of the row's `arches`
    /// (the same file as `library` where the platform has one architecture).
    pub slices: Vec<PathBuf>,
    pub how: String,
    /// The glibc floor is only promised for a zigbuild linux64 binary.
    pub portable: bool,
}

impl Built {
    /// (FMI 3.0 platform-tuple folder, binary) for each architecture.
    pub fn fmi3_binaries(&self) -> Vec<(&'static str, &Path)> {
        self.platform
            .row()
            .arches
            .iter()
            .map(|a| a.fmi3_folder)
            .zip(self.slices.iter().map(PathBuf::as_path))
            .collect()
    }
}

const MINGW_LINKER: &str = "x86_64-w64-mingw32-gcc";

impl Platform {
    pub const ALL: [Platform; 4] = [
        Platform::Linux64,
        Platform::Win64,
        Platform::Aarch64Linux,
        Platform::Darwin,
    ];

    pub fn row(self) -> &'static PlatformRow {
        // Every platform has its row; the table is indexed in ALL's order.
        &PLATFORMS[self as usize]
    }

    pub fn parse(name: &str) -> Result<Self, String> {
        if name == "darwin64" {
            return Ok(Self::Darwin); // the FMI 2.0 folder's name, as before
        }
        let names: Vec<&str> = PLATFORMS.iter().map(|r| r.name).collect();
        PLATFORMS
            .iter()
            .find(|r| r.name == name)
            .map(|r| r.platform)
            .ok_or_else(|| format!("unknown platform {name:?}; choose from {}", names.join(", ")))
    }

    /// The folder under `binaries/` in an FMI 2.0 FMU.
    pub fn folder(self) -> &'static str {
        self.row().fmi2_folder
    }

    pub fn extension(self) -> &'static str {
        self.row().extension
    }
}

pub fn succeeds(program: &str, args: &[&str], path: &str) -> bool {
    Command::new(program)
        .args(args)
        .env("PATH", path)
        .output()
        .is_ok_and(|o| o.status.success())
}

/// PATH with the project's venv first: cargo-zigbuild and ziglang are pip packages.
pub fn tool_path(root: &Path) -> String {
    let venv = root.join(".venv").join("bin");
    let rest = std::env::var("PATH").unwrap_or_default();
    format!("{}:{rest}", venv.display())
}

fn rust_target_installed(target: &str, path: &str) -> bool {
    Command::new("rustup")
        .args(["target", "list", "--installed"])
        .env("PATH", path)
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).lines().any(|l| l.trim() == target))
}

pub fn need_rust_targets(platform: Platform, path: &str) -> Result<(), String> {
    for arch in platform.row().arches {
        if !rust_target_installed(arch.rust_target, path) {
            return Err(format!(
                "the Rust target is missing (rustup target add {})",
                arch.rust_target
            ));
        }
    }
    Ok(())
}

fn zigbuild_installed(path: &str) -> bool {
    succeeds("cargo-zigbuild", &["--help"], path)
}

/// Whether this machine can build `platform`; the error says why not.
pub fn toolchain(platform: Platform, root: &Path, path: &str) -> Result<(), String> {
    match platform {
        Platform::Linux64 => Ok(()),
        Platform::Win64 => {
            need_rust_targets(platform, path)?;
            if !succeeds(MINGW_LINKER, &["--version"], path) {
                return Err(format!(
                    "{MINGW_LINKER} is missing (apt-get install gcc-mingw-w64-x86-64)"
                ));
            }
            Ok(())
        }
        Platform::Aarch64Linux => {
            need_rust_targets(platform, path)?;
            if !zigbuild_installed(path) {
                return Err(
                    "cargo-zigbuild is missing (pip install -r packaging/requirements-build.txt into .venv)"
                        .to_string(),
                );
            }
            Ok(())
        }
        Platform::Darwin => darwin::toolchain(root, path).map(|_| ()),
    }
}

pub fn cargo(root: &Path, target_dir: &Path, path: &str, args: &[&str], env: &[(&str, &str)]) -> Result<(), String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut command = Command::new(cargo);
    command
        .current_dir(root)
        .args(args)
        .env("CARGO_TARGET_DIR", target_dir)
        .env("PATH", path);
    for (k, v) in env {
        command.env(k, v);
    }
    let status = command.status().map_err(|e| format!("cannot run cargo: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("cargo {} failed ({status})", args.join(" ")))
    }
}

pub fn found(library: PathBuf) -> Result<PathBuf, String> {
    if library.is_file() {
        Ok(library)
    } else {
        Err(format!("the build did not produce {}", library.display()))
    }
}

pub const LIB_ARGS: [&str; 4] = ["--release", "-p", "mrbd-fmu", "--lib"];

/// cargo-zigbuild for a glibc-2.17 Linux target: `lib<id>.so` under the target's folder.
fn zigbuild_linux(platform: Platform, root: &Path, target_dir: &Path, path: &str) -> Result<Built, String> {
    let rust_target = platform.row().arches[0].rust_target;
    let versioned = format!("{rust_target}.2.17");
    let args: Vec<&str> = ["zigbuild"]
        .into_iter()
        .chain(LIB_ARGS)
        .chain(["--target", &versioned])
        .collect();
    cargo(root, target_dir, path, &args, &[])?;
    let library = found(
        target_dir
            .join(rust_target)
            .join("release")
            .join(format!("lib{}.so", model_description::MODEL_IDENTIFIER)),
    )?;
    Ok(Built {
        platform,
        folder: platform.folder(),
        slices: vec![library.clone()],
        library,
        how: "cargo-zigbuild against glibc 2.17".to_string(),
        portable: true,
    })
}

pub fn build(platform: Platform, root: &Path, target_dir: &Path) -> Result<Built, String> {
    let path = tool_path(root);
    let id = model_description::MODEL_IDENTIFIER;
    match platform {
        Platform::Linux64 => {
            if zigbuild_installed(&path) {
                zigbuild_linux(platform, root, target_dir, &path)
            } else {
                eprintln!(
                    "packaging: cargo-zigbuild not found: linux64 is built natively and needs this host's glibc \
                     (pip install cargo-zigbuild ziglang into .venv for a binary that loads on glibc >= 2.17)"
                );
                let args: Vec<&str> = ["build"].into_iter().chain(LIB_ARGS).collect();
                cargo(root, target_dir, &path, &args, &[])?;
                let library = found(target_dir.join("release").join(format!("lib{id}.so")))?;
                let how = "cargo build for this host's glibc".to_string();
                Ok(Built {
                    platform,
                    folder: platform.folder(),
                    slices: vec![library.clone()],
                    library,
                    how,
                    portable: false,
                })
            }
        }
        Platform::Aarch64Linux => zigbuild_linux(platform, root, target_dir, &path),
        Platform::Win64 => {
            let args: Vec<&str> = ["build"]
                .into_iter()
                .chain(LIB_ARGS)
                .chain(["--target", "x86_64-pc-windows-gnu"])
                .collect();
            cargo(
                root,
                target_dir,
                &path,
                &args,
                &[("CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER", MINGW_LINKER)],
            )?;
            let library = found(
                target_dir
                    .join("x86_64-pc-windows-gnu/release")
                    .join(format!("{id}.dll")),
            )?;
            Ok(Built {
                platform,
                folder: platform.folder(),
                slices: vec![library.clone()],
                library,
                how: "cargo build --target x86_64-pc-windows-gnu, linked by mingw-w64".to_string(),
                portable: true,
            })
        }
        Platform::Darwin => darwin::build(root, target_dir, &path),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_platform_finds_its_own_row_and_name() {
        for p in Platform::ALL {
            assert_eq!(p.row().platform, p);
            assert_eq!(Platform::parse(p.row().name), Ok(p));
        }
        assert_eq!(Platform::parse("darwin64"), Ok(Platform::Darwin));
        assert!(Platform::parse("linux32").is_err_and(|e| e.contains("linux64, win64, aarch64-linux, darwin")));
    }

    #[test]
    fn fmi2_and_fmi3_folders() {
        let folders = |p: Platform| {
            (
                p.folder(),
                p.row().arches.iter().map(|a| a.fmi3_folder).collect::<Vec<_>>(),
            )
        };
        assert_eq!(folders(Platform::Linux64), ("linux64", vec!["x86_64-linux"]));
        assert_eq!(folders(Platform::Win64), ("win64", vec!["x86_64-windows"]));
        assert_eq!(
            folders(Platform::Aarch64Linux),
            ("aarch64-linux", vec!["aarch64-linux"])
        );
        assert_eq!(
            folders(Platform::Darwin),
            ("darwin64", vec!["x86_64-darwin", "aarch64-darwin"])
        );
    }
}
