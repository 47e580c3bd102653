//! Why a value was refused by the variable table ([`crate::Variable::check_value`]).
//! The `Display` is the message the FMU logs after the function's name.

/// A value a variable may not hold.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ValueError {
    #[error("{name} = {value} is not a finite number")]
    NotFinite { name: &'static str, value: f64 },
    #[error("{name} = {value} is not one of {items}")]
    NotAnItem {
        name: &'static str,
        value: f64,
        items: String,
    },
    #[error(
        "{name} = {value}{} is outside its range [{}, {}]{}",
        unit_suffix(*.unit), bound(*.min), bound(*.max), unit_suffix(*.unit)
    )]
    OutOfRange {
        name: &'static str,
        value: f64,
        min: Option<f64>,
        max: Option<f64>,
        unit: Option<&'static str>,
    },
}

fn unit_suffix(unit: Option<&str>) -> String {
    unit.map_or(String::new(), |u| format!(" {u}"))
}

fn bound(b: Option<f64>) -> String {
    b.map_or("..".to_string(), |b| b.to_string())
}
