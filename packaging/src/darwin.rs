//! The macOS binaries without Apple's SDK: each architecture is linked by
//! rustup's own `rust-lld` (ld64 flavour) against the `libSystem.tbd` text
//! stub that the ziglang pip package ships, and the two thin dylibs are
//! joined into one universal binary for `binaries/darwin64/`.
//!
//! Why not `cargo zigbuild --target universal2-apple-darwin`: zig's Mach-O
//! linker ignores `-exported_symbols_list` (cargo-zigbuild drops it), so its
//! dylib exported ~3600 Rust-internal symbols besides the fmi2 functions,
//! was not dead-stripped (1.7 MB per slice instead of 0.75 MB) and recorded
//! the build folder as its install name.

use crate::build::{self, Built, Platform};
use crate::universal_binary;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The oldest macOS each slice loads on (MACOSX_DEPLOYMENT_TARGET): the floor
/// of Rust's standard library on Intel, and the first macOS on Apple silicon.
pub const DEPLOYMENT_TARGETS: [(&str, &str); 2] = [("x86_64-apple-darwin", "10.12"), ("aarch64-apple-darwin", "11.0")];

pub const RUNS_ON: &str = "macOS 10.12 or newer on Intel (x86_64) and macOS 11 or newer on Apple silicon (arm64), \
    one universal binary; built and inspected (Mach-O headers, exports, libraries) but not run by the project's tests";

/// The tools the macOS build needs.
pub struct Toolchain {
    rust_lld: PathBuf,
    lib_system: PathBuf,
}

fn output(program: &str, args: &[&str], path: &str) -> Result<String, String> {
    let out = Command::new(program)
        .args(args)
        .env("PATH", path)
        .output()
        .map_err(|e| format!("cannot run {program}: {e}"))?;
    if !out.status.success() {
        return Err(format!("{program} {} failed", args.join(" ")));
    }
    Ok(String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// rust-lld of the toolchain that cargo uses: `<sysroot>/lib/rustlib/<host>/bin/rust-lld`.
fn rust_lld(path: &str) -> Result<PathBuf, String> {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".to_string());
    let sysroot = output(&rustc, &["--print", "sysroot"], path)?;
    let version = output(&rustc, &["-vV"], path)?;
    let host = version
        .lines()
        .find_map(|l| l.strip_prefix("host: "))
        .ok_or("rustc -vV names no host")?;
    let lld = Path::new(&sysroot).join("lib/rustlib").join(host).join("bin/rust-lld");
    if lld.is_file() {
        Ok(lld)
    } else {
        Err(format!("{} is missing (it ships with rustup's rustc)", lld.display()))
    }
}

/// `libSystem.tbd` from the ziglang package in the venv.
fn lib_system(root: &Path) -> Result<PathBuf, String> {
    let python = root.join(".venv/bin/python");
    let script = "import os, ziglang; print(os.path.dirname(ziglang.__file__))";
    let dir = output(&python.display().to_string(), &["-c", script], "").map_err(|_| {
        "the ziglang package is missing (pip install -r packaging/requirements-build.txt into .venv)".to_string()
    })?;
    let tbd = Path::new(&dir).join("lib/libc/darwin/libSystem.tbd");
    if tbd.is_file() {
        Ok(tbd)
    } else {
        Err(format!("{} is missing from the ziglang package", tbd.display()))
    }
}

/// Whether this machine can build and check the macOS binaries; the error says why not.
pub fn toolchain(root: &Path, path: &str) -> Result<Toolchain, String> {
    build::need_rust_targets(Platform::Darwin, path)?;
    let rust_lld = rust_lld(path)?;
    let lib_system = lib_system(root)?;
    for tool in ["llvm-objdump", "llvm-nm"] {
        if !build::succeeds(tool, &["--version"], path) {
            return Err(format!(
                "{tool} is missing to check the Mach-O binaries (apt-get install llvm)"
            ));
        }
    }
    Ok(Toolchain { rust_lld, lib_system })
}

/// A minimal SDK root: usr/lib/libSystem.tbd, and libc/libm, which rustc
/// also links and which are libSystem on macOS. zig's stub lists the Apple
/// silicon system libraries as arm64e (and arm64e.x1, which LLVM does not
/// know); an arm64 program links against them, so the stub says arm64.
fn write_sdk(tbd: &Path, sdk: &Path) -> Result<(), String> {
    let text = std::fs::read_to_string(tbd).map_err(|e| format!("reading {}: {e}", tbd.display()))?;
    let arm64 = text.replace("arm64e.x1-", "arm64-").replace("arm64e-", "arm64-");
    let lib = sdk.join("usr/lib");
    std::fs::create_dir_all(&lib).map_err(|e| format!("creating {}: {e}", lib.display()))?;
    for name in ["libSystem.tbd", "libc.tbd", "libm.tbd"] {
        std::fs::write(lib.join(name), &arm64).map_err(|e| format!("writing {}: {e}", lib.join(name).display()))?;
    }
    Ok(())
}

pub fn build(root: &Path, target_dir: &Path, path: &str) -> Result<Built, String> {
    let tools = toolchain(root, path)?;
    let sdk = target_dir.join("darwin-sdk");
    write_sdk(&tools.lib_system, &sdk)?;
    let id = model_description::MODEL_IDENTIFIER;
    let lld = tools.rust_lld.display().to_string();
    let sdk_root = sdk.display().to_string();
    let mut slices = vec![];
    // In the platform table's order: slices[i] is the binary of arches[i]'s FMI 3.0 folder.
    for rust_target in Platform::Darwin.row().arches.iter().map(|a| a.rust_target) {
        let deployment = DEPLOYMENT_TARGETS
            .iter()
            .find(|(t, _)| *t == rust_target)
            .map(|(_, v)| *v)
            .ok_or_else(|| format!("no deployment target for {rust_target}"))?;
        // cargo rustc: the link flags reach the cdylib's link only, and a
        // RUSTFLAGS of the caller's cannot replace them. The install name is
        // @rpath/<id>.dylib, not the build folder; importers dlopen by path.
        let linker = format!("linker={lld}");
        let install_name = format!("link-arg=@rpath/{id}.dylib");
        let link = [
            "--target",
            rust_target,
            "--",
            "-C",
            &linker,
            "-C",
            "linker-flavor=ld64.lld",
        ];
        let name = ["-C", "link-arg=-install_name", "-C", &install_name];
        let args: Vec<&str> = ["rustc"]
            .into_iter()
            .chain(build::LIB_ARGS)
            .chain(link)
            .chain(name)
            .collect();
        build::cargo(
            root,
            target_dir,
            path,
            &args,
            &[("SDKROOT", &sdk_root), ("MACOSX_DEPLOYMENT_TARGET", deployment)],
        )?;
        slices.push(build::found(
            target_dir
                .join(rust_target)
                .join("release")
                .join(format!("lib{id}.dylib")),
        )?);
    }
    let library = target_dir
        .join("universal-apple-darwin/release")
        .join(format!("{id}.dylib"));
    universal_binary::write(&slices, &library)?;
    Ok(Built {
        platform: Platform::Darwin,
        folder: Platform::Darwin.folder(),
        library,
        slices,
        how: "cargo rustc for x86_64- and aarch64-apple-darwin, linked by rust-lld against zig's libSystem stub, joined into one universal binary"
            .to_string(),
        portable: true,
    })
}
