//! Directional derivatives: sum over k of d(unknown)/d(known_k) * seed_k,
//! exact (one evaluation of the equations in dual numbers, model/dual.rs).
//! Knowns are the inputs, and in Model Exchange the continuous states;
//! unknowns are the values the model computes (outputs, state derivatives,
//! local states) and the calculated parameters, whose derivative with
//! respect to the continuous-time knowns is 0. Derivatives with respect to
//! parameters are not provided.

use super::{error, is_computed, Instance, Interface, Outcome};
use crate::binding;
use crate::model::half_car::N_STATES;
use crate::model::inputs::N_INPUTS;
use model_description::Causality;
use std::borrow::Cow;

impl Instance {
    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        result: &mut [f64],
    ) -> Outcome {
        let me = self.interface == Interface::ModelExchange;
        let (mut state_direction, mut input_direction) = ([0.0; N_STATES], [0.0; N_INPUTS]);
        for (&vr, &s) in knowns.iter().zip(seed) {
            let v = self.lookup(vr, "Real")?;
            if !s.is_finite() {
                return error(format!("the seed for {} = {s} is not finite", v.name));
            }
            match binding::state_index(v.var) {
                _ if v.causality == Causality::Input => input_direction[Self::model_input(v)?.index()] += s,
                Some(i) if me && self.model.is_state(v.var) => state_direction[i] += s,
                _ => {
                    let knowns = if me { "inputs and continuous states" } else { "inputs" };
                    return error(format!(
                        "{} is not a known: directional derivatives are taken with respect to {knowns}",
                        v.name
                    ));
                }
            }
        }
        for &vr in unknowns {
            let v = self.lookup(vr, "Real")?;
            if !(is_computed(v) || v.causality == Causality::CalculatedParameter) {
                return error(format!("{} is not an unknown: directional derivatives are of outputs, state derivatives and calculated values", v.name));
            }
        }
        let sim = match &self.simulation {
            Some(sim) => Cow::Borrowed(sim),
            None => Cow::Owned(self.fresh_simulation()?),
        };
        let derivatives = sim.directional(&state_direction, &input_direction);
        for (&vr, r) in unknowns.iter().zip(result.iter_mut()) {
            let v = self.lookup(vr, "Real")?;
            *r = match v.causality {
                Causality::CalculatedParameter => 0.0,
                _ => binding::output(&derivatives, v.var)
                    .ok_or_else(|| super::Failure::Fatal(format!("{} is not wired to a model field", v.name)))?,
            };
        }
        Ok(())
    }
}

impl Instance {
    /// seedᵀ·J: for each known k, sum over the unknowns i of seed_i ·
    /// d(unknown_i)/d(known_k). One directional derivative per known (the
    /// dual numbers carry one direction); the arguments are checked by it.
    pub fn adjoint_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        result: &mut [f64],
    ) -> Outcome {
        if let Some(s) = seed.iter().find(|s| !s.is_finite()) {
            return error(format!("a seed value ({s}) is not finite"));
        }
        let mut column = vec![0.0; unknowns.len()];
        for (k, r) in knowns.iter().zip(result.iter_mut()) {
            self.directional_derivative(unknowns, std::slice::from_ref(k), &[1.0], &mut column)?;
            *r = column.iter().zip(seed).map(|(c, s)| c * s).sum();
        }
        Ok(())
    }
}
