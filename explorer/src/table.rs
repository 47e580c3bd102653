//! MRBDHalfCar's variable table as JSON, for the page's controls and labels:
//! the same rows the modelDescription.xml is written from, with the
//! standard's spelling of causality and variability.

use model_description::attributes::{causality, variability};
use model_description::units::unit;
use model_description::{VarType, Variable, HALF_CAR};
use std::fmt::Write;

/// A JSON string literal of `s`.
fn string(out: &mut String, s: &str) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
}

/// A JSON number (shortest round-trip form), or null where JSON has none.
fn number(out: &mut String, x: Option<f64>) {
    match x {
        Some(x) if x.is_finite() => {
            let _ = write!(out, "{x:?}");
        }
        _ => out.push_str("null"),
    }
}

fn optional_string(out: &mut String, s: Option<&str>) {
    match s {
        Some(s) => string(out, s),
        None => out.push_str("null"),
    }
}

fn type_name(v: &Variable) -> &'static str {
    match v.var_type {
        VarType::Real => "Real",
        VarType::Integer => "Integer",
        VarType::Enumeration(_) => "Enumeration",
    }
}

/// value_in_display_unit = factor · value, from the unit table.
fn display_factor(v: &Variable) -> Option<f64> {
    let display = v.display_unit?;
    unit(v.unit?)?
        .display
        .iter()
        .find(|d| d.name == display)
        .map(|d| d.factor)
}

fn row(out: &mut String, vr: usize, v: &Variable) {
    out.push_str("{\"name\":");
    string(out, v.name);
    let _ = write!(out, ",\"valueReference\":{vr},\"causality\":");
    string(out, causality(v.causality));
    out.push_str(",\"variability\":");
    string(out, variability(v.variability));
    out.push_str(",\"type\":");
    string(out, type_name(v));
    out.push_str(",\"unit\":");
    optional_string(out, v.unit);
    out.push_str(",\"displayUnit\":");
    optional_string(out, v.display_unit);
    out.push_str(",\"displayFactor\":");
    number(out, display_factor(v));
    for (key, x) in [("start", v.start), ("min", v.min), ("max", v.max)] {
        let _ = write!(out, ",\"{key}\":");
        number(out, x);
    }
    out.push_str(",\"description\":");
    string(out, v.description);
    if let Some(e) = v.enumeration() {
        out.push_str(",\"items\":[");
        for (i, (name, value, description)) in e.items.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            out.push_str("{\"name\":");
            string(out, name);
            let _ = write!(out, ",\"value\":{value},\"description\":");
            string(out, description);
            out.push('}');
        }
        out.push(']');
    }
    out.push('}');
}

/// `items` as a JSON array of strings.
pub fn string_array_json(items: &[String]) -> String {
    let mut out = String::from("[");
    for (i, s) in items.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        string(&mut out, s);
    }
    out.push(']');
    out
}

/// The table as a JSON array, one object per variable in value-reference order.
pub fn variables_json() -> String {
    let mut out = String::with_capacity(64 * 1024);
    out.push('[');
    for (vr, v) in HALF_CAR.variables.iter().enumerate() {
        if vr > 0 {
            out.push(',');
        }
        row(&mut out, vr, v);
    }
    out.push(']');
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_row_is_there_with_its_reference() {
        let json = super::variables_json();
        assert!(
            json.starts_with("[{\"name\":\"speed\",\"valueReference\":0,"),
            "{}",
            &json[..80]
        );
        assert_eq!(
            json.matches("\"valueReference\":").count(),
            model_description::HALF_CAR.variables.len()
        );
        assert!(json.contains("{\"name\":\"bolted\",\"value\":1,"));
    }
}
