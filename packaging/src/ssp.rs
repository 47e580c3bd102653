//! The system files: HalfCarBody and MRBDPack connected into the half-car, and
//! FullCarBody and MRBDPack4 into the full car, so an SSP importer runs the coupled
//! system without a script. Two SSP 1.0 archives per pair with the same FMUs,
//! connectors and connections (six for the half car, twelve for the full car):
//! `MRBDSystem.ssp` / `MRBDFullSystem.ssp` couple them as Co-Simulation FMUs (fmpy's SSP
//! master, OMSimulator's fixed-step master); `MRBDSystemME.ssp` / `MRBDFullSystemME.ssp`
//! as Model Exchange FMUs that OMSimulator integrates as one ODE. Each holds `SystemStructure.ssd` at
//! its root and both FMUs under `resources/`; OMSimulator's system type and
//! solver, and its own experiment settings next to `ssd:DefaultExperiment`,
//! ride in its vendor annotation (`oms_annotation`).

mod fmu_interface;
mod oms_annotation;
mod ssd;

use fmu_interface::FmuInterface;
pub use oms_annotation::Master;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

pub const BODY: &str = model_description::BODY.identifier;
pub const PACK: &str = model_description::PACK.identifier;
pub const FULL_BODY: &str = model_description::FULL_BODY.identifier;
pub const PACK4: &str = model_description::PACK4.identifier;

/// A body and its pack, and how they connect.
#[derive(Debug, PartialEq)]
pub struct Pair {
    pub body: &'static str,
    pub pack: &'static str,
    /// (start component, its output) → (end component, its input).
    pub connections: &'static [(&'static str, &'static str, &'static str, &'static str)],
    /// Outputs declared as connectors without a connection: an SSP master
    /// records connector values, and these are what one wants to look at.
    pub monitored: &'static [(&'static str, &'static str)],
}

pub const HALF_CAR_PAIR: Pair = Pair {
    body: BODY,
    pack: PACK,
    connections: &CONNECTIONS,
    monitored: &MONITORED,
};

pub const FULL_CAR_PAIR: Pair = Pair {
    body: FULL_BODY,
    pack: PACK4,
    connections: &FULL_CONNECTIONS,
    monitored: &FULL_MONITORED,
};

/// One system file: its name (file stem, SSD and system name), the FMU
/// interface its components are instantiated through and how OMSimulator runs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SystemFile {
    pub name: &'static str,
    pub description: &'static str,
    /// SSP 1.0's `implementation` of each component.
    pub implementation: &'static str,
    pub master: Master,
    pub pair: &'static Pair,
}

const COUPLING: &str =
    "Half-car body and battery pack on MRE mounts, coupled through the chassis motion and the pack's \
                        force and moment on the chassis";

const FULL_COUPLING: &str = "Full-car body and battery pack on four MRE pads, coupled through the motion of the \
                             pads' four chassis attachment points and the four pad forces on the chassis";

/// Co-Simulation: the FMUs' default experiment (1 ms communication step,
/// 0–20 s, the FMUs' own tolerance handed to fmi2SetupExperiment).
pub const CO_SIMULATION: SystemFile = SystemFile {
    name: "MRBDSystem",
    description: COUPLING,
    implementation: "CoSimulation",
    master: FIXED_STEP,
    pair: &HALF_CAR_PAIR,
};

const FIXED_STEP: Master = Master::FixedStep {
    step_size: model_description::DEFAULT_EXPERIMENT.step_size,
    relative_tolerance: model_description::DEFAULT_EXPERIMENT.tolerance,
};

/// Model Exchange: CVODE over the states of both FMUs. Relative tolerance
/// 1e-8, the FMUs' own solver.tolerance, so the coupled ODE is integrated as
/// tightly as each FMU integrates itself in Co-Simulation; OMSimulator's
/// absolute tolerance is that × the state nominals (mm, mrad, mm/s, mJ), i.e.
/// 1e-11 m. Results every 1 ms (the maximum step), as in Co-Simulation.
pub const MODEL_EXCHANGE: SystemFile = SystemFile {
    name: "MRBDSystemME",
    description: COUPLING,
    implementation: "ModelExchange",
    master: CVODE,
    pair: &HALF_CAR_PAIR,
};

const CVODE: Master = Master::Cvode {
    relative_tolerance: 1e-8,
    minimum_step_size: 1e-12,
    maximum_step_size: 1e-3,
    initial_step_size: 1e-6,
};

/// The full car's pair, as the half car's.
pub const FULL_CO_SIMULATION: SystemFile = SystemFile {
    name: "MRBDFullSystem",
    description: FULL_COUPLING,
    implementation: "CoSimulation",
    master: FIXED_STEP,
    pair: &FULL_CAR_PAIR,
};

pub const FULL_MODEL_EXCHANGE: SystemFile = SystemFile {
    name: "MRBDFullSystemME",
    description: FULL_COUPLING,
    implementation: "ModelExchange",
    master: CVODE,
    pair: &FULL_CAR_PAIR,
};

pub const SYSTEM_FILES: [SystemFile; 2] = [CO_SIMULATION, MODEL_EXCHANGE];
pub const FULL_SYSTEM_FILES: [SystemFile; 2] = [FULL_CO_SIMULATION, FULL_MODEL_EXCHANGE];

/// (start component, its output) → (end component, its input).
pub const CONNECTIONS: [(&str, &str, &str, &str); 6] = [
    (BODY, "chassis.z", PACK, "chassis.z"),
    (BODY, "chassis.theta", PACK, "chassis.theta"),
    (BODY, "chassis.v", PACK, "chassis.v"),
    (BODY, "chassis.omega", PACK, "chassis.omega"),
    (PACK, "pack.force", BODY, "pack.force"),
    (PACK, "pack.moment", BODY, "pack.moment"),
];

/// Outputs declared as connectors without a connection: an SSP master
/// records connector values, and these are what one wants to look at.
pub const MONITORED: [(&str, &str); 3] = [(PACK, "battery.z"), (PACK, "battery.a"), (BODY, "chassis.a")];

/// The full car's: each pad's chassis point's motion to the pack, each pad's force to the body.
pub const FULL_CONNECTIONS: [(&str, &str, &str, &str); 12] = [
    (FULL_BODY, "attachment.frontLeft.z", PACK4, "attachment.frontLeft.z"),
    (FULL_BODY, "attachment.frontRight.z", PACK4, "attachment.frontRight.z"),
    (FULL_BODY, "attachment.rearLeft.z", PACK4, "attachment.rearLeft.z"),
    (FULL_BODY, "attachment.rearRight.z", PACK4, "attachment.rearRight.z"),
    (FULL_BODY, "attachment.frontLeft.v", PACK4, "attachment.frontLeft.v"),
    (FULL_BODY, "attachment.frontRight.v", PACK4, "attachment.frontRight.v"),
    (FULL_BODY, "attachment.rearLeft.v", PACK4, "attachment.rearLeft.v"),
    (FULL_BODY, "attachment.rearRight.v", PACK4, "attachment.rearRight.v"),
    (PACK4, "pack.frontLeft.force", FULL_BODY, "pack.frontLeft.force"),
    (PACK4, "pack.frontRight.force", FULL_BODY, "pack.frontRight.force"),
    (PACK4, "pack.rearLeft.force", FULL_BODY, "pack.rearLeft.force"),
    (PACK4, "pack.rearRight.force", FULL_BODY, "pack.rearRight.force"),
];

pub const FULL_MONITORED: [(&str, &str); 4] = [
    (PACK4, "battery.z"),
    (PACK4, "battery.a"),
    (PACK4, "battery.phi"),
    (FULL_BODY, "chassis.phi"),
];

/// The connectors of `component` of `pair`: (name, kind), in declaration order.
fn connectors_of(pair: &Pair, component: &str) -> Vec<(&'static str, &'static str)> {
    let mut list = vec![];
    for &(from, output, to, input) in pair.connections {
        if to == component {
            list.push((input, "input"));
        }
        if from == component {
            list.push((output, "output"));
        }
    }
    list.extend(
        pair.monitored
            .iter()
            .filter(|(c, _)| *c == component)
            .map(|&(_, name)| (name, "output")),
    );
    list
}

/// The component's connectors, checked against what its FMU declares: each
/// must be a Real variable of the same causality; its unit is the FMU's.
fn component(
    pair: &Pair,
    name: &str,
    fmu: &FmuInterface,
    implementation: &'static str,
    units: &mut BTreeMap<String, ssd::BaseUnit>,
) -> Result<ssd::Component, String> {
    let mut connectors = vec![];
    for (connector, kind) in connectors_of(pair, name) {
        let v = fmu
            .variables
            .get(connector)
            .ok_or_else(|| format!("{name}.fmu has no variable {connector}"))?;
        if v.causality != kind || !v.is_real {
            return Err(format!(
                "{name}.fmu: {connector} is {} (Real: {}), the system needs a Real {kind}",
                v.causality, v.is_real
            ));
        }
        if let Some(unit) = &v.unit {
            let base = *fmu
                .units
                .get(unit)
                .ok_or_else(|| format!("{name}.fmu: unit {unit} of {connector} is not defined"))?;
            match units.insert(unit.clone(), base) {
                Some(other) if other != base => return Err(format!("the FMUs define unit {unit} differently")),
                _ => {}
            }
        }
        connectors.push(ssd::Connector {
            name: connector.to_string(),
            kind,
            real: ssd::Real { unit: v.unit.clone() },
        });
    }
    Ok(ssd::Component {
        name: name.to_string(),
        mime_type: "application/x-fmu-sharedlibrary",
        source: resource(name),
        implementation,
        connectors: ssd::Connectors { connectors },
    })
}

fn resource(component: &str) -> String {
    format!("resources/{component}.fmu")
}

/// `SystemStructure.ssd` of `file` for the two FMUs' model descriptions.
fn system_structure(
    file: &SystemFile,
    body: &FmuInterface,
    pack: &FmuInterface,
    generated: &str,
) -> Result<String, String> {
    let mut units = BTreeMap::new();
    let pair = file.pair;
    let components = vec![
        component(pair, pair.body, body, file.implementation, &mut units)?,
        component(pair, pair.pack, pack, file.implementation, &mut units)?,
    ];
    let connections = pair
        .connections
        .iter()
        .map(|&(from, output, to, input)| ssd::Connection {
            start_element: from.to_string(),
            start_connector: output.to_string(),
            end_element: to.to_string(),
            end_connector: input.to_string(),
        })
        .collect();
    let system = ssd::System {
        name: file.name.to_string(),
        description: file.description.to_string(),
        elements: ssd::Elements { components },
        connections: ssd::Connections { connections },
        annotations: ssd::Annotations {
            annotations: vec![oms_annotation::Annotation::new(file.master)],
        },
    };
    let units = ssd::Units {
        units: units
            .into_iter()
            .map(|(name, base_unit)| ssd::Unit { name, base_unit })
            .collect(),
    };
    let experiment = model_description::DEFAULT_EXPERIMENT;
    let document = ssd::SystemStructureDescription::new(
        file.name.to_string(),
        format!("mrbd-fmu packaging {}", env!("CARGO_PKG_VERSION")),
        generated.to_string(),
        system,
        units,
        ssd::DefaultExperiment {
            start_time: experiment.start_time,
            stop_time: experiment.stop_time,
            annotations: ssd::Annotations {
                annotations: vec![oms_annotation::Annotation::default_experiment(file.name)],
            },
        },
    );
    ssd::to_xml(&document)
}

fn read_fmu(path: &Path) -> Result<(Vec<u8>, FmuInterface), String> {
    let bytes = std::fs::read(path).map_err(|e| format!("reading {}: {e}", path.display()))?;
    let interface = fmu_interface::read(&bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok((bytes, interface))
}

/// Writes `out_dir/<file.name>.ssp` from the two .fmu files and returns its path.
pub fn write_ssp(out_dir: &Path, body_fmu: &Path, pack_fmu: &Path, file: &SystemFile) -> Result<PathBuf, String> {
    let (body_bytes, body) = read_fmu(body_fmu)?;
    let (pack_bytes, pack) = read_fmu(pack_fmu)?;
    let ssd = system_structure(file, &body, &pack, &crate::timestamp::generation_date_and_time())?;
    let out = out_dir.join(format!("{}.ssp", file.name));
    let entries = vec![
        ("SystemStructure.ssd".to_string(), ssd.into_bytes()),
        (resource(file.pair.body), body_bytes),
        (resource(file.pair.pack), pack_bytes),
    ];
    crate::archive::write_zip(&out, &entries)?;
    Ok(out)
}

#[cfg(test)]
mod tests;
