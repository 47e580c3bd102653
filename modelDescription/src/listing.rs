//! The order in which `<ModelVariables>` lists a table's rows, in both
//! standards. A row's value reference is its position in the table and never
//! changes; the listing order may differ from it.
//!
//! The rule: table order, except that a derivative reached before its state
//! waits and is listed right after that state (after its own derivative,
//! recursively, for a chain such as position, velocity, acceleration). So every
//! state precedes its derivative, and the rows that do not move keep their
//! relative order. FMI 2.0 allows any order, but importers assume this one:
//! OMSimulator's Python API fails with an IndexError on a derivative listed
//! before its state (MRBDHalfCar's `mount.power` before `mount.energy`).
//!
//! In FMI 2.0 the `<ModelStructure>` indices are 1-based positions in this
//! listing ([`positions`]), not value reference + 1. The state vector's order
//! is not the listing's: it is the order of `<Derivatives>`
//! ([`ModelInterface::states`]), which this does not touch.

use crate::interface::ModelInterface;

/// The table rows (value references) in `<ModelVariables>` order.
pub fn listing_order(model: &ModelInterface) -> Vec<usize> {
    let rows = model.variables;
    let state_row = |row: usize| {
        rows[row]
            .derivative
            .and_then(|state| rows.iter().position(|v| v.var == state))
    };
    let mut order = Vec::with_capacity(rows.len());
    let mut listed = vec![false; rows.len()];
    // Derivatives reached before their state, in table order.
    let mut waiting: Vec<usize> = vec![];
    for row in 0..rows.len() {
        match state_row(row) {
            Some(state) if !listed[state] && state != row => waiting.push(row),
            _ => list(row, &mut order, &mut listed, &mut waiting, &state_row),
        }
    }
    // Unreachable for a table whose derivatives name states of the same table;
    // kept so that the listing is always a permutation.
    order.extend(waiting);
    order
}

/// Lists `row`, then each waiting derivative of it (and theirs).
fn list(
    row: usize,
    order: &mut Vec<usize>,
    listed: &mut [bool],
    waiting: &mut Vec<usize>,
    state_row: &impl Fn(usize) -> Option<usize>,
) {
    order.push(row);
    listed[row] = true;
    while let Some(k) = waiting.iter().position(|&d| state_row(d) == Some(row)) {
        let derivative = waiting.remove(k);
        list(derivative, order, listed, waiting, state_row);
    }
}

/// The FMI 2.0 ScalarVariable index (1-based position in the listing) of
/// each table row, by row.
pub fn positions(model: &ModelInterface) -> Vec<usize> {
    let mut index = vec![0; model.variables.len()];
    for (position, row) in listing_order(model).into_iter().enumerate() {
        index[row] = position + 1;
    }
    index
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::MODELS;

    #[test]
    fn the_listing_is_a_permutation_with_every_state_before_its_derivative() {
        for model in MODELS {
            let order = listing_order(model);
            let mut sorted = order.clone();
            sorted.sort_unstable();
            assert_eq!(
                sorted,
                (0..model.variables.len()).collect::<Vec<_>>(),
                "{}",
                model.identifier
            );
            let index = positions(model);
            for (state, derivative) in model.states() {
                let at = |v: &crate::Variable| model.vr(v.var).map(|vr| index[vr as usize]);
                assert!(
                    at(state) < at(derivative),
                    "{}: {} after {}",
                    model.identifier,
                    state.name,
                    derivative.name
                );
            }
        }
    }

    #[test]
    fn only_derivatives_that_came_before_their_state_move() {
        for model in MODELS {
            let order = listing_order(model);
            // A derivative moves if its state comes later in the table or moves itself.
            fn moved(model: &ModelInterface, row: usize) -> bool {
                let state = model.variables[row]
                    .derivative
                    .and_then(|s| model.vr(s))
                    .map(|s| s as usize);
                state.is_some_and(|s| s > row || moved(model, s))
            }
            let moved = |row: usize| moved(model, row);
            // The rows that stay are in table order.
            let stayed: Vec<usize> = order.iter().copied().filter(|&r| !moved(r)).collect();
            assert!(stayed.windows(2).all(|w| w[0] < w[1]), "{}", model.identifier);
            // A moved derivative sits right after its state.
            for (k, &row) in order.iter().enumerate().filter(|&(_, &r)| moved(r)) {
                let state = model.variables[row].derivative.and_then(|s| model.vr(s));
                assert_eq!(
                    state.map(|s| s as usize),
                    k.checked_sub(1).map(|p| order[p]),
                    "{}",
                    model.variables[row].name
                );
            }
        }
    }

    #[test]
    fn the_half_car_lists_mount_energy_before_mount_power() {
        let order = listing_order(&crate::HALF_CAR);
        let at = |name| {
            let vr = crate::HALF_CAR.find(name).and_then(|v| crate::HALF_CAR.vr(v.var));
            order.iter().position(|&r| Some(r as u32) == vr)
        };
        assert!(at("mount.energy") < at("mount.power"));
        // It was not so in table order (value references).
        assert!(
            crate::HALF_CAR
                .find("mount.power")
                .and_then(|v| crate::HALF_CAR.vr(v.var))
                < crate::HALF_CAR
                    .find("mount.energy")
                    .and_then(|v| crate::HALF_CAR.vr(v.var))
        );
    }
}
