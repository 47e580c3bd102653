//! Self-containment checks of each built binary, read with objdump (ELF,
//! PE) and llvm-objdump/llvm-nm (Mach-O): its architecture, the libraries it
//! needs, the newest glibc symbol version, and its exports.

use crate::build::{Built, Platform};
use std::collections::BTreeSet;
use std::path::Path;
use std::process::Command;

/// Every function of fmi2Functions.h, Model Exchange and Co-Simulation: exported, and nothing else.
pub const FMI2_FUNCTIONS: [&str; 44] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
];

/// Every function of fmi3Functions.h (Model Exchange, Co-Simulation and the
/// Scheduled Execution ones, which refuse): importers such as fmpy load them all.
pub const FMI3_FUNCTIONS: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

/// What each binary exports, and nothing else, on every platform: the one
/// list of expected exports (both standards' functions; one binary serves both).
fn expected_exports() -> BTreeSet<String> {
    FMI2_FUNCTIONS
        .iter()
        .chain(&FMI3_FUNCTIONS)
        .map(|s| s.to_string())
        .collect()
}

/// glibc's own libraries; the dynamic loader's name depends on the architecture.
const GLIBC_LIBRARIES: [&str; 4] = ["libc.so.6", "libm.so.6", "libdl.so.2", "libpthread.so.0"];
/// macOS: everything of the C runtime (libc, libm, libpthread, libunwind, dyld) is in libSystem.
const MACOS_SYSTEM: [&str; 1] = ["/usr/lib/libSystem.B.dylib"];
const GLIBC_FLOOR: (u32, u32) = (2, 17);
/// Windows system DLLs; anything else (libgcc_s_seh-1.dll, libwinpthread-1.dll) would have to ship along.
const WINDOWS_SYSTEM: [&str; 9] = [
    "kernel32.dll",
    "msvcrt.dll",
    "ntdll.dll",
    "userenv.dll",
    "ws2_32.dll",
    "bcryptprimitives.dll",
    "advapi32.dll",
    "bcrypt.dll",
    "ucrtbase.dll",
];

fn run(tool: &str, flags: &[&str], file: &Path) -> Result<String, String> {
    let out = Command::new(tool)
        .args(flags)
        .arg(file)
        .output()
        .map_err(|e| format!("cannot run {tool}: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "{tool} {} {} failed: {}",
            flags.join(" "),
            file.display(),
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

fn objdump(tool: &str, flag: &str, file: &Path) -> Result<String, String> {
    run(tool, &[flag], file)
}

fn expect_exports(found: BTreeSet<String>, what: &str) -> Result<(), String> {
    let wanted = expected_exports();
    let missing: Vec<_> = wanted.difference(&found).collect();
    let extra: Vec<_> = found.difference(&wanted).collect();
    if missing.is_empty() && extra.is_empty() {
        Ok(())
    } else {
        Err(format!("{what} exports: missing {missing:?}, extra {extra:?}"))
    }
}

/// (ELF e_machine, its name, the dynamic loader) of a Linux platform.
fn elf_machine(platform: Platform) -> (u16, &'static str, &'static str) {
    match platform {
        Platform::Aarch64Linux => (183, "aarch64", "ld-linux-aarch64.so.1"),
        _ => (62, "x86-64", "ld-linux-x86-64.so.2"),
    }
}

/// Debian's x86-64 objdump reads the dynamic section and symbols of any ELF
/// file but cannot name a foreign machine, so e_machine is read here.
fn check_elf_machine(b: &Built) -> Result<(), String> {
    let (machine, name, _) = elf_machine(b.platform);
    let bytes = std::fs::read(&b.library).map_err(|e| format!("reading {}: {e}", b.library.display()))?;
    let found = match bytes.get(..20) {
        Some(h) if h.starts_with(b"\x7fELF") && h[4] == 2 && h[5] == 1 => u16::from_le_bytes([h[18], h[19]]),
        _ => {
            return Err(format!(
                "{} is not a 64-bit little-endian ELF file",
                b.library.display()
            ))
        }
    };
    if found != machine {
        return Err(format!(
            "{} is built for ELF machine {found}, not {name} ({machine})",
            b.library.display()
        ));
    }
    Ok(())
}

fn check_linux(b: &Built) -> Result<String, String> {
    let folder = b.platform.folder();
    check_elf_machine(b)?;
    let dynamic = objdump("objdump", "-T", &b.library)?;
    let newest = dynamic
        // Versions appear as "GLIBC_2.14" or "(GLIBC_2.2.5)".
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '.'))
        .filter_map(|w| w.strip_prefix("GLIBC_"))
        .filter_map(|v| {
            let mut parts = v.split('.').map(|p| p.parse::<u32>().ok());
            Some((parts.next()??, parts.next().flatten().unwrap_or(0)))
        })
        .max()
        .unwrap_or((0, 0));
    if b.portable && newest > GLIBC_FLOOR {
        return Err(format!(
            "{folder} needs GLIBC_{}.{}, newer than {}.{}",
            newest.0, newest.1, GLIBC_FLOOR.0, GLIBC_FLOOR.1
        ));
    }
    let headers = objdump("objdump", "-p", &b.library)?;
    let needed: Vec<&str> = headers
        .lines()
        .filter_map(|l| l.trim().strip_prefix("NEEDED"))
        .map(str::trim)
        .collect();
    // A native build (no cargo-zigbuild) unwinds through the system's libgcc_s,
    // which every glibc distribution installs with glibc itself.
    let system_unwinder = |n: &&str| !b.portable && *n == "libgcc_s.so.1";
    let loader = elf_machine(b.platform).2;
    let foreign: Vec<&&str> = needed
        .iter()
        .filter(|n| !GLIBC_LIBRARIES.contains(n) && **n != loader && !system_unwinder(n))
        .collect();
    if !foreign.is_empty() {
        return Err(format!("{folder} needs libraries beyond the C runtime: {foreign:?}"));
    }
    // Defined, global symbols of the dynamic table.
    let exports = dynamic
        .lines()
        .filter(|l| l.contains(" g ") && !l.contains("*UND*"))
        .filter_map(|l| l.split_whitespace().last().map(str::to_string))
        .collect();
    expect_exports(exports, folder)?;
    Ok(format!(
        "needs GLIBC_{}.{} at most; libraries {}",
        newest.0,
        newest.1,
        needed.join(", ")
    ))
}

fn check_windows(b: &Built) -> Result<String, String> {
    let headers = objdump("x86_64-w64-mingw32-objdump", "-p", &b.library)?;
    let imports: Vec<String> = headers
        .lines()
        .filter_map(|l| l.trim().strip_prefix("DLL Name:"))
        .map(|s| s.trim().to_string())
        .collect();
    let foreign: Vec<&String> = imports
        .iter()
        .filter(|d| {
            let d = d.to_ascii_lowercase();
            !WINDOWS_SYSTEM.contains(&d.as_str()) && !d.starts_with("api-ms-win-")
        })
        .collect();
    if !foreign.is_empty() {
        return Err(format!("win64 imports non-system DLLs: {foreign:?}"));
    }
    // The export table lists "[   n] name" lines after "[Ordinal/Name Pointer] Table".
    let table = headers.split("[Ordinal/Name Pointer] Table").nth(1).unwrap_or("");
    let exports = table
        .lines()
        .skip(1)
        .take_while(|l| l.trim_start().starts_with('['))
        .filter_map(|l| l.split(']').nth(1).map(|n| n.trim().to_string()))
        .collect();
    expect_exports(exports, "win64")?;
    Ok(format!("imports {}", imports.join(", ")))
}

/// Mach-O's name of the architecture a Rust target builds.
fn macho_arch(rust_target: &str) -> &'static str {
    if rust_target.starts_with("aarch64") {
        "arm64"
    } else {
        "x86_64"
    }
}

/// The dylibs `file`'s `arch` slice loads (LC_LOAD_DYLIB and its weak, lazy, upward and re-export forms).
fn macho_libraries(file: &Path, arch: &str) -> Result<Vec<String>, String> {
    let headers = run(
        "llvm-objdump",
        &["--macho", "--private-headers", &format!("--arch={arch}")],
        file,
    )?;
    let mut command = "";
    let mut libraries = vec![];
    for line in headers.lines().map(str::trim) {
        if let Some(c) = line.strip_prefix("cmd ") {
            command = c.trim();
        } else if let Some(name) = line.strip_prefix("name ") {
            let loads = matches!(
                command,
                "LC_LOAD_DYLIB"
                    | "LC_LOAD_WEAK_DYLIB"
                    | "LC_LAZY_LOAD_DYLIB"
                    | "LC_LOAD_UPWARD_DYLIB"
                    | "LC_REEXPORT_DYLIB"
            );
            if loads {
                libraries.push(name.split(" (offset").next().unwrap_or(name).to_string());
            }
        }
    }
    Ok(libraries)
}

/// Exports and libraries of one architecture of a Mach-O file (thin or universal).
fn check_macho_slice(file: &Path, arch: &str) -> Result<Vec<String>, String> {
    let what = format!("{} ({arch})", file.display());
    // "<address> T _fmi2DoStep": C names carry a leading underscore.
    let symbols = run(
        "llvm-nm",
        &["--extern-only", "--defined-only", &format!("--arch={arch}")],
        file,
    )?;
    let exports = symbols
        .lines()
        .filter_map(|l| match l.split_whitespace().collect::<Vec<_>>().as_slice() {
            [_, _, name] => Some(name.strip_prefix('_').unwrap_or(name).to_string()),
            _ => None,
        })
        .collect();
    expect_exports(exports, &what)?;
    let libraries = macho_libraries(file, arch)?;
    let foreign: Vec<&String> = libraries
        .iter()
        .filter(|l| !MACOS_SYSTEM.contains(&l.as_str()))
        .collect();
    if !foreign.is_empty() {
        return Err(format!("{what} loads dylibs beyond libSystem: {foreign:?}"));
    }
    Ok(libraries)
}

fn check_darwin(b: &Built) -> Result<String, String> {
    let arches: Vec<&str> = b
        .platform
        .row()
        .arches
        .iter()
        .map(|a| macho_arch(a.rust_target))
        .collect();
    let fat = run("llvm-objdump", &["--macho", "--universal-headers"], &b.library)?;
    let found: BTreeSet<&str> = fat
        .lines()
        .filter_map(|l| l.trim().strip_prefix("architecture "))
        .map(str::trim)
        .collect();
    if found != arches.iter().copied().collect() {
        return Err(format!(
            "{} holds the architectures {found:?}, not {arches:?}",
            b.library.display()
        ));
    }
    let mut libraries = BTreeSet::new();
    for (arch, thin) in arches.iter().zip(&b.slices) {
        libraries.extend(check_macho_slice(&b.library, arch)?);
        check_macho_slice(thin, arch)?;
    }
    Ok(format!(
        "universal {}; libraries {}",
        arches.join(" + "),
        libraries.into_iter().collect::<Vec<_>>().join(", ")
    ))
}

/// A summary line for a binary that passes, or why it fails.
pub fn check(b: &Built) -> Result<String, String> {
    match b.platform {
        Platform::Linux64 | Platform::Aarch64Linux => check_linux(b),
        Platform::Win64 => check_windows(b),
        Platform::Darwin => check_darwin(b),
    }
}
