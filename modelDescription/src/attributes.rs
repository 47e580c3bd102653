//! The standards' spelling of the table's causality, variability and
//! initial (FMI 2.0 and 3.0 agree), for the XML writers and the GUID's
//! canonical text.

use crate::variables::{Causality, Initial, Variability};

pub fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

pub fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

pub fn initial(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Calculated => "calculated",
    }
}
