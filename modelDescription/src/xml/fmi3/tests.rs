//! The FMI 3.0 XML read back (serde) and checked against the table.

use super::*;
use crate::variables::{Causality, Var};
use crate::MODELS;
use serde::Deserialize;
use std::collections::{HashMap, HashSet};

#[derive(Deserialize)]
struct Document {
    #[serde(rename = "@fmiVersion")]
    fmi_version: String,
    #[serde(rename = "@instantiationToken")]
    token: String,
    #[serde(rename = "ModelVariables")]
    variables: Variables,
    #[serde(rename = "ModelStructure")]
    structure: Structure,
}

#[derive(Deserialize)]
struct Variables {
    #[serde(rename = "$value")]
    list: Vec<Element>,
}

#[derive(Deserialize, Debug)]
enum Element {
    Float64(Read),
    Int32(Read),
    Enumeration(Read),
}

impl Element {
    fn parts(&self) -> (&'static str, &Read) {
        match self {
            Element::Float64(r) => ("Float64", r),
            Element::Int32(r) => ("Int32", r),
            Element::Enumeration(r) => ("Enumeration", r),
        }
    }
}

/// Every attribute any of the three elements has.
#[derive(Deserialize, Debug)]
struct Read {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    vr: u32,
    #[serde(rename = "@causality")]
    causality: String,
    #[serde(rename = "@variability")]
    variability: String,
    #[serde(rename = "@initial")]
    initial: Option<String>,
    #[serde(rename = "@unit")]
    unit: Option<String>,
    #[serde(rename = "@displayUnit")]
    display_unit: Option<String>,
    #[serde(rename = "@min")]
    min: Option<f64>,
    #[serde(rename = "@max")]
    max: Option<f64>,
    #[serde(rename = "@nominal")]
    nominal: Option<f64>,
    #[serde(rename = "@start")]
    start: Option<f64>,
    #[serde(rename = "@derivative")]
    derivative: Option<u32>,
    #[serde(rename = "@declaredType")]
    declared_type: Option<String>,
    #[serde(rename = "Dimension", default)]
    dimensions: Vec<Dimension>,
}

#[derive(Deserialize, Debug)]
struct Dimension {
    #[serde(rename = "@start")]
    start: usize,
}

#[derive(Deserialize)]
struct Structure {
    #[serde(rename = "Output", default)]
    outputs: Vec<Unknown>,
    #[serde(rename = "ContinuousStateDerivative", default)]
    derivatives: Vec<Unknown>,
    #[serde(rename = "InitialUnknown", default)]
    initial_unknowns: Vec<Unknown>,
}

#[derive(Deserialize)]
struct Unknown {
    #[serde(rename = "@valueReference")]
    vr: u32,
    #[serde(rename = "@dependencies")]
    dependencies: String,
}

impl Unknown {
    fn refs(&self) -> Vec<u32> {
        self.dependencies
            .split_whitespace()
            .map(|d| d.parse().unwrap())
            .collect()
    }
}

fn read(model: &ModelInterface) -> Document {
    let xml = model_description_xml(model, "2026-01-01T00:00:00Z").unwrap();
    quick_xml::de::from_str(&xml).unwrap()
}

fn name(v: Causality) -> &'static str {
    causality(v)
}

#[test]
fn every_variable_is_the_table_s_row_under_its_reference() {
    for model in MODELS {
        let doc = read(model);
        assert_eq!(doc.fmi_version, "3.0");
        assert_eq!(doc.token, crate::guid::instantiation_token(model));
        assert_ne!(doc.token, crate::guid::guid(model));
        let expected: Vec<Fmi3Variable> = view::variables(model).collect();
        assert_eq!(doc.variables.list.len(), expected.len());
        for (element, v) in doc.variables.list.iter().zip(&expected) {
            let (kind, x) = element.parts();
            assert_eq!(
                (kind, x.name.as_str(), x.vr),
                (v.fmi3_type.element(), v.name, v.value_reference)
            );
            let Some(row) = v.row(model) else {
                assert_eq!(
                    (x.causality.as_str(), x.variability.as_str(), x.unit.as_deref()),
                    ("independent", "continuous", Some("s"))
                );
                assert!(x.start.is_none() && x.initial.is_none());
                continue;
            };
            assert_eq!(x.causality, name(row.causality), "{}", x.name);
            assert_eq!(x.variability, variability(row.variability), "{}", x.name);
            assert_eq!(x.initial.as_deref(), row.initial.map(initial), "{}", x.name);
            assert_eq!(
                (x.unit.as_deref(), x.display_unit.as_deref()),
                (row.unit, row.display_unit),
                "{}",
                x.name
            );
            assert_eq!(
                (x.min, x.max, x.start, x.nominal),
                (row.min, row.max, row.start, row.nominal),
                "{}",
                x.name
            );
            assert_eq!(
                x.declared_type.as_deref(),
                row.enumeration().map(|e| e.name),
                "{}",
                x.name
            );
            assert_eq!(
                x.dimensions.iter().map(|d| d.start).collect::<Vec<_>>(),
                v.dimension.into_iter().collect::<Vec<_>>()
            );
            // derivative names the state's value reference (FMI 3.0), not an index.
            assert_eq!(x.derivative, row.derivative.and_then(|s| model.vr(s)), "{}", x.name);
        }
    }
}

#[test]
fn the_half_car_has_two_arrays_of_six_and_time() {
    let doc = read(&crate::HALF_CAR);
    let by_name: HashMap<&str, &Read> = doc
        .variables
        .list
        .iter()
        .map(|e| e.parts().1)
        .map(|r| (r.name.as_str(), r))
        .collect();
    for (array, first) in [
        ("modes.frequency", Var::ModesFrequency1),
        ("modes.dampingRatio", Var::ModesDampingRatio1),
    ] {
        let x = by_name[array];
        assert_eq!((x.vr, x.dimensions.len(), x.dimensions[0].start), (first as u32, 1, 6));
        assert_eq!(
            (x.causality.as_str(), x.initial.as_deref()),
            ("calculatedParameter", Some("calculated"))
        );
        assert!(!by_name.contains_key(format!("{array}[1]").as_str()));
    }
    assert_eq!(by_name["modes.frequency"].unit.as_deref(), Some("Hz"));
    assert_eq!(by_name["time"].vr, view::TIME_VALUE_REFERENCE);
    assert_eq!(by_name["mount"].declared_type.as_deref(), Some("MountType"));
    assert_eq!(doc.variables.list.len(), 1 + crate::HALF_CAR.variables.len() - 10);
}

#[test]
fn model_structure_follows_the_view_and_references_declared_variables() {
    for model in MODELS {
        let doc = read(model);
        let declared: HashMap<u32, &Read> = doc
            .variables
            .list
            .iter()
            .map(|e| e.parts().1)
            .map(|r| (r.vr, r))
            .collect();
        let s = &doc.structure;
        let table = |v: &Unknown| model.variable(v.vr).unwrap();
        let outputs: Vec<u32> = s.outputs.iter().map(|u| u.vr).collect();
        // In <ModelVariables> order (crate::listing).
        let expected: Vec<u32> = crate::listing::listing_order(model)
            .into_iter()
            .filter(|&row| model.variables[row].causality == Causality::Output)
            .map(|row| row as u32)
            .collect();
        assert_eq!(outputs, expected, "{}: every output once", model.identifier);
        let derivatives: Vec<u32> = s.derivatives.iter().map(|u| u.vr).collect();
        let states: Vec<u32> = model.states().filter_map(|(_, d)| model.vr(d.var)).collect();
        assert_eq!(derivatives, states, "{}: the FMI 2.0 state order", model.identifier);
        for u in s.outputs.iter().chain(&s.derivatives) {
            assert_eq!(u.refs(), view::dependencies(model, table(u)));
        }
        for u in &s.initial_unknowns {
            assert_eq!(u.refs(), view::initial_dependencies(model, table(u)));
        }
        let initial: HashSet<u32> = s.initial_unknowns.iter().map(|u| u.vr).collect();
        assert_eq!(initial.len(), s.initial_unknowns.len());
        for (vr, x) in &declared {
            let exposed = matches!(x.causality.as_str(), "output" | "calculatedParameter")
                || x.derivative.is_some()
                || declared.values().any(|d| d.derivative == Some(*vr));
            assert_eq!(initial.contains(vr), exposed, "{}", x.name);
        }
        // The continuous states: what the listed derivatives are the derivatives of.
        let state_refs: HashSet<u32> = s
            .derivatives
            .iter()
            .filter_map(|u| declared[&u.vr].derivative)
            .collect();
        assert_eq!(state_refs.len(), states.len());
        for u in s.outputs.iter().chain(&s.derivatives).chain(&s.initial_unknowns) {
            for d in u.refs() {
                let known = declared
                    .get(&d)
                    .unwrap_or_else(|| panic!("{}: {d} is not declared", model.identifier));
                assert!(
                    matches!(known.causality.as_str(), "input" | "parameter" | "independent")
                        || state_refs.contains(&d),
                    "{} depends on {}, which is no known",
                    table(u).name,
                    known.name
                );
            }
        }
    }
}

#[test]
fn the_pack_declares_what_its_outputs_depend_on() {
    let pack = &crate::PACK;
    let doc = read(pack);
    let vr = |name: &str| pack.find(name).and_then(|v| pack.vr(v.var)).unwrap();
    let deps = |name: &str| {
        doc.structure
            .outputs
            .iter()
            .find(|u| u.vr == vr(name))
            .map(Unknown::refs)
            .unwrap()
    };
    let force = deps("pack.force");
    for known in [
        "chassis.z",
        "chassis.theta",
        "chassis.v",
        "chassis.omega",
        "battery.z",
        "battery.v",
        "control.front.coilCurrent",
        "current",
    ] {
        assert!(
            force.contains(&vr(known)),
            "pack.force should depend on {known}: {force:?}"
        );
    }
    for other in ["mount.front.currentCommand", "mount.energy", "control.k", "vehicle.m_b"] {
        assert!(
            !force.contains(&vr(other)),
            "pack.force does not depend on {other}: {force:?}"
        );
    }
    assert!(!force.contains(&view::TIME_VALUE_REFERENCE), "the pack has no road");
    assert_eq!(deps("battery.z"), vec![vr("battery.z")]);
    let command = deps("control.front.currentCommand");
    assert!(
        command.contains(&vr("mount.front.currentCommand"))
            && command.contains(&vr("control.epsilonH"))
            && command.contains(&vr("current"))
    );
    let initial = doc
        .structure
        .initial_unknowns
        .iter()
        .find(|u| u.vr == vr("pack.force"))
        .map(Unknown::refs)
        .unwrap();
    assert!(
        initial.contains(&vr("chassis.z"))
            && initial.contains(&vr("vehicle.m_b"))
            && !initial.contains(&vr("battery.z"))
    );
}

#[test]
fn the_body_s_road_is_a_function_of_time() {
    let body = &crate::BODY;
    let doc = read(body);
    let vr = |name: &str| body.find(name).and_then(|v| body.vr(v.var)).unwrap();
    let deps = |name: &str| {
        doc.structure
            .outputs
            .iter()
            .find(|u| u.vr == vr(name))
            .map(Unknown::refs)
            .unwrap()
    };
    assert_eq!(deps("road.front.height"), vec![view::TIME_VALUE_REFERENCE]);
    assert!(
        deps("wheel.front.a").contains(&view::TIME_VALUE_REFERENCE)
            && deps("wheel.front.a").contains(&vr("wheel.front.z"))
    );
    assert!(deps("chassis.a").contains(&vr("pack.force")) && !deps("chassis.a").contains(&view::TIME_VALUE_REFERENCE));
}

#[test]
fn the_fmi2_writer_is_untouched_by_the_fmi3_one() {
    // The FMI 2.0 description still lists scalar elements under the FMI 2.0 GUID.
    let xml = crate::xml::model_description_xml(&crate::HALF_CAR, "2026-01-01T00:00:00Z").unwrap();
    assert!(xml.contains("name=\"modes.frequency[6]\" valueReference=\"56\""));
    assert!(xml.contains(&crate::guid::guid(&crate::HALF_CAR)) && !xml.contains("instantiationToken"));
    assert!(!xml.contains("fmi3") && !xml.contains("\"time\""));
}
