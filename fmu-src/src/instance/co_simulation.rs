//! What only Co-Simulation does: step the FMU's own integrator, take input
//! derivatives and give output derivatives.

use super::{causality_name, error, Failure, Instance, Outcome};
use crate::binding;
use crate::logger::Category;
use crate::model::segment::Depth;
use crate::status::Status;
use model_description::{Causality, Variable};

impl Instance {
    /// The input (or output) variables behind `refs`, each with order 1.
    fn derivative_targets(
        &self,
        refs: &[u32],
        orders: &[i32],
        causality: Causality,
        function: &str,
    ) -> Outcome<Vec<&'static Variable>> {
        let mut vars = Vec::with_capacity(refs.len());
        for (&vr, &order) in refs.iter().zip(orders) {
            let v = self.lookup(vr, "Real")?;
            if v.causality != causality {
                return error(format!(
                    "{} is not an {}: {function} applies to Real {}s only",
                    v.name,
                    causality_name(causality),
                    causality_name(causality)
                ));
            }
            if order != 1 {
                return error(format!(
                    "order = {order} for {}: this FMU provides first derivatives only (maxOutputDerivativeOrder=\"1\")",
                    v.name
                ));
            }
            vars.push(v);
        }
        Ok(vars)
    }

    pub fn set_input_derivatives(&mut self, refs: &[u32], orders: &[i32], values: &[f64], function: &str) -> Outcome {
        let vars = self.derivative_targets(refs, orders, Causality::Input, function)?;
        if let Some((v, x)) = vars.iter().zip(values).find(|(_, x)| !x.is_finite()) {
            return error(format!("the derivative of {} = {x} is not finite", v.name));
        }
        for (v, &x) in vars.iter().zip(values) {
            let input = Self::model_input(v)?;
            match self.simulation.as_mut() {
                Some(sim) => sim.set_input_derivative(input, x),
                None => self.inputs.set_derivative(input, x),
            }
        }
        self.depth = Depth::Nothing;
        Ok(())
    }

    pub fn output_derivatives(&mut self, refs: &[u32], orders: &[i32], values: &mut [f64], function: &str) -> Outcome {
        let vars = self.derivative_targets(refs, orders, Causality::Output, function)?;
        let Some(sim) = self.simulation.as_ref() else {
            return Err(Failure::Fatal("no simulation in this state".to_string()));
        };
        let rates = sim.output_derivatives();
        for (v, value) in vars.iter().zip(values.iter_mut()) {
            *value = binding::output(&rates, v.var)
                .ok_or_else(|| Failure::Fatal(format!("{} is not wired to a model field", v.name)))?;
        }
        Ok(())
    }

    pub fn do_step(&mut self, communication_point: f64, step: f64) -> Outcome {
        let Some(sim) = self.simulation.as_mut() else {
            return Err(Failure::Fatal("no simulation in step mode".to_string()));
        };
        // Two comparisons (NaN fails both): the same test as is_finite, cheaper.
        if !(step > 0.0 && step < f64::INFINITY) {
            return error(format!("communicationStepSize = {step} s must be finite and > 0"));
        }
        let t = sim.time();
        // Importers that accumulate time drift by a few ulps; more than that is a mistake.
        // Written so that NaN and ±inf fail the comparison itself.
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        if !((communication_point - t).abs() <= 1e-9 * t.abs().max(1.0)) {
            return error(format!(
                "currentCommunicationPoint = {communication_point} s does not match the instance's time {t} s"
            ));
        }
        let t_end = communication_point + step;
        if let Some(stop) = self.stop_time {
            if t_end > stop + 1e-9 * stop.abs().max(1.0) {
                return error(format!("a step to t = {t_end} s goes past stopTime = {stop} s"));
            }
        }
        if let Err(e) = sim.advance(t_end) {
            return error(format!(
                "integration from t = {t} s to {t_end} s failed: {e}; the state at t = {t} s is kept"
            ));
        }
        self.depth = Depth::Nothing;
        self.log_validity();
        // Formatted only when someone listens: the step path must not allocate.
        if self.log_events() {
            if let Some(sim) = self.simulation.as_ref() {
                for e in sim.road_events().filter(|e| t < e.time && e.time <= t_end) {
                    self.logger.event(&format!(
                        "the {} wheel {} at t = {} s",
                        sim.car().tyre_name(e.tyre),
                        e.what,
                        e.time
                    ));
                }
            }
        }
        if self.logger.is_enabled(Category::All) {
            self.logger
                .log(Status::OK, Category::All, &format!("step to t = {t_end} s"));
        }
        Ok(())
    }

    /// Time of the last successful step (the start time before any step).
    pub fn last_successful_time(&self) -> f64 {
        self.time()
    }
}
