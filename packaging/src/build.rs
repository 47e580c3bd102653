//! Builds the cdylib for each platform with the same cargo that runs the
//! packaging tool: linux64 with cargo-zigbuild against glibc 2.17 (when it
//! is installed), win64 with Debian's mingw-w64 as the linker.

use std::path::{Path, PathBuf};
use std::process::Command;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Platform {
    Linux64,
    Win64,
    Darwin64,
}

/// How a platform's binary came to be, for the log and the documentation.
pub struct Built {
    pub platform: Platform,
    pub library: PathBuf,
    pub how: String,
    /// The glibc floor is only promised for a zigbuild linux64 binary.
    pub portable: bool,
}

const MINGW_LINKER: &str = "x86_64-w64-mingw32-gcc";

impl Platform {
    pub const ALL: [Platform; 3] = [Platform::Linux64, Platform::Win64, Platform::Darwin64];

    pub fn parse(name: &str) -> Result<Self, String> {
        match name {
            "linux64" => Ok(Self::Linux64),
            "win64" => Ok(Self::Win64),
            "darwin64" => Ok(Self::Darwin64),
            other => Err(format!("unknown platform {other:?}; choose from linux64, win64, darwin64")),
        }
    }

    /// The folder under `binaries/` (FMI 2.0 section 2.3).
    pub fn folder(self) -> &'static str {
        match self {
            Self::Linux64 => "linux64",
            Self::Win64 => "win64",
            Self::Darwin64 => "darwin64",
        }
    }

    pub fn extension(self) -> &'static str {
        match self {
            Self::Linux64 => "so",
            Self::Win64 => "dll",
            Self::Darwin64 => "dylib",
        }
    }
}

fn succeeds(program: &str, args: &[&str], path: &str) -> bool {
    Command::new(program).args(args).env("PATH", path).output().is_ok_and(|o| o.status.success())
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

/// Whether this machine can build `platform`; the error says why not.
pub fn toolchain(platform: Platform, path: &str) -> Result<(), String> {
    match platform {
        Platform::Linux64 => Ok(()),
        Platform::Win64 => {
            if !rust_target_installed("x86_64-pc-windows-gnu", path) {
                return Err("the Rust target is missing (rustup target add x86_64-pc-windows-gnu)".to_string());
            }
            if !succeeds(MINGW_LINKER, &["--version"], path) {
                return Err(format!("{MINGW_LINKER} is missing (apt-get install gcc-mingw-w64-x86-64)"));
            }
            Ok(())
        }
        Platform::Darwin64 => Err("not built by this project yet (no macOS SDK stub); the FMU carries no darwin64 binary".to_string()),
    }
}

pub fn cargo(root: &Path, target_dir: &Path, path: &str, args: &[&str], env: &[(&str, &str)]) -> Result<(), String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut command = Command::new(cargo);
    command.current_dir(root).args(args).env("CARGO_TARGET_DIR", target_dir).env("PATH", path);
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

fn found(library: PathBuf) -> Result<PathBuf, String> {
    if library.is_file() {
        Ok(library)
    } else {
        Err(format!("the build did not produce {}", library.display()))
    }
}

pub fn build(platform: Platform, root: &Path, target_dir: &Path) -> Result<Built, String> {
    let path = tool_path(root);
    let id = model_description::MODEL_IDENTIFIER;
    let lib_args = ["--release", "-p", "mrbd-fmu", "--lib"];
    match platform {
        Platform::Linux64 => {
            if succeeds("cargo-zigbuild", &["--help"], &path) {
                let target = "x86_64-unknown-linux-gnu.2.17";
                let args: Vec<&str> = ["zigbuild"].into_iter().chain(lib_args).chain(["--target", target]).collect();
                cargo(root, target_dir, &path, &args, &[])?;
                let library = found(target_dir.join("x86_64-unknown-linux-gnu/release").join(format!("lib{id}.so")))?;
                Ok(Built { platform, library, how: "cargo-zigbuild against glibc 2.17".to_string(), portable: true })
            } else {
                eprintln!(
                    "packaging: cargo-zigbuild not found: linux64 is built natively and needs this host's glibc \
                     (pip install cargo-zigbuild ziglang into .venv for a binary that loads on glibc >= 2.17)"
                );
                let args: Vec<&str> = ["build"].into_iter().chain(lib_args).collect();
                cargo(root, target_dir, &path, &args, &[])?;
                let library = found(target_dir.join("release").join(format!("lib{id}.so")))?;
                Ok(Built { platform, library, how: "cargo build for this host's glibc".to_string(), portable: false })
            }
        }
        Platform::Win64 => {
            let args: Vec<&str> = ["build"].into_iter().chain(lib_args).chain(["--target", "x86_64-pc-windows-gnu"]).collect();
            cargo(root, target_dir, &path, &args, &[("CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER", MINGW_LINKER)])?;
            let library = found(target_dir.join("x86_64-pc-windows-gnu/release").join(format!("{id}.dll")))?;
            Ok(Built { platform, library, how: "cargo build --target x86_64-pc-windows-gnu, linked by mingw-w64".to_string(), portable: true })
        }
        Platform::Darwin64 => Err(format!("darwin64: {}", toolchain(platform, &path).err().unwrap_or_default())),
    }
}
