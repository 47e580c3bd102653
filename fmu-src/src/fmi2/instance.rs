//! One FMU instance: its lifecycle state, parameters and simulation, and
//! the checks each FMI call makes. Safe Rust; the raw pointers are handled
//! in `functions.rs`.

use super::logger::Logger;
use super::snapshot::Snapshot;
use super::state::State;
use crate::binding;
use crate::model::inputs::{Input, Inputs};
use crate::model::{ModelParameters, Outputs, ParameterSet, Simulation};
use model_description::{Causality, ModelInterface, Var, Variability, Variable};

/// Marks a live instance; a freed or foreign pointer will not carry it.
pub const INSTANCE_MAGIC: u64 = 0x4d52_4244_4861_6c66; // "MRBDHalf"

/// Why a call failed, and how badly.
#[derive(Debug)]
pub enum Failure {
    Error(String),
    Fatal(String),
}

pub type Outcome<T = ()> = Result<T, Failure>;

fn error<T>(message: impl Into<String>) -> Outcome<T> {
    Err(Failure::Error(message.into()))
}

/// A value on its way into a variable.
#[derive(Debug, Clone, Copy)]
pub enum Value {
    Real(f64),
    Integer(i32),
}

pub struct Instance {
    pub magic: u64,
    /// Which of the workspace's FMUs this instance is.
    pub model: &'static ModelInterface,
    pub logger: Logger,
    pub state: State,
    parameters: ModelParameters,
    start_time: f64,
    stop_time: Option<f64>,
    /// Exists from fmi2ExitInitializationMode on.
    simulation: Option<Simulation>,
    /// Outputs at the present time, computed once per step on first read.
    /// Every output's value at the present time by value reference, filled
    /// once per step on the first read (`outputs_valid`).
    output_values: Vec<f64>,
    outputs_valid: bool,
    /// The outputs' value references and quantities, compact for that fill.
    output_vars: Vec<(usize, Var)>,
    /// The linear modes for the present parameters, computed on first read.
    modes: Option<binding::ModeTable>,
    /// Inputs set before the simulation exists.
    inputs: Inputs,
    /// Whether the clamping of a current command has been reported.
    warned_clamp: bool,
}

impl Instance {
    pub fn new(model: &'static ModelInterface, logger: Logger) -> Outcome<Self> {
        let parameters = binding::parameters_from_table(model).map_err(Failure::Fatal)?;
        Ok(Self {
            magic: INSTANCE_MAGIC,
            model,
            logger,
            state: State::Instantiated,
            parameters,
            start_time: 0.0,
            stop_time: None,
            simulation: None,
            output_values: vec![0.0; model.variables.len()],
            outputs_valid: false,
            output_vars: model.variables.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output).map(|(i, v)| (i, v.var)).collect(),
            modes: None,
            inputs: Inputs::new(0.0),
            warned_clamp: false,
        })
    }

    /// Back to the state right after fmi2Instantiate; the logger settings stay.
    pub fn reset(&mut self) -> Outcome {
        *self = Self::new(self.model, self.logger.clone())?;
        self.logger.event("reset to the instantiated state with default parameters");
        Ok(())
    }

    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Outcome {
        if !start_time.is_finite() {
            return error(format!("startTime = {start_time} is not finite"));
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return error(format!("stopTime = {stop} must be finite and >= startTime = {start_time}"));
            }
        }
        self.start_time = start_time;
        self.stop_time = stop_time;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> Outcome {
        self.state = State::InitializationMode;
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> Outcome {
        let mut simulation = Simulation::new(&self.parameters, self.start_time).map_err(Failure::Error)?;
        if let Some(stop) = self.stop_time {
            simulation.set_horizon(stop);
        }
        simulation.set_inputs(&self.inputs);
        let p = &self.parameters;
        if p.parameter_set == ParameterSet::PaperUnits && p.mount == crate::model::Mount::Mre {
            self.logger.warning(
                "mre.parameterSet = paper_units takes Table 1's N/mm numbers as N/m: the mounts are about \
                 1000 times too soft (the 200 kg pack would sag about 4 m under gravity). Use it only to \
                 reproduce the paper's vehicle-level figures.",
            );
        }
        self.logger.event(&format!(
            "initialised at t = {} s: speed {} m/s, mount {:?}, parameter set {:?}, current {} A; rear wheel reaches the road at {}",
            self.start_time,
            p.speed,
            p.mount,
            p.parameter_set,
            p.current,
            simulation.rear_entry_time().map_or("never (standstill)".to_string(), |t| format!("t = {t} s")),
        ));
        self.simulation = Some(simulation);
        self.outputs_valid = false;
        self.state = State::StepComplete;
        Ok(())
    }

    pub fn terminate(&mut self) -> Outcome {
        self.state = State::Terminated;
        Ok(())
    }

    /// The variable behind a value reference, checked to be served by the
    /// getter/setter family `accessor` ("Real", "Integer", ...).
    fn lookup(&self, vr: u32, accessor: &str) -> Outcome<&'static Variable> {
        let Some(v) = self.model.variable(vr) else {
            return error(format!("unknown value reference {vr}"));
        };
        // The four accessor names differ in length and first letter: a cheap
        // comparison on the hottest path (every value of every fmi2GetReal).
        let served = v.var_type.accessor();
        if served.len() != accessor.len() || served.as_bytes().first() != accessor.as_bytes().first() {
            return error(format!(
                "value reference {vr} ({}) is of type {}, not {accessor}",
                v.name,
                v.var_type.accessor()
            ));
        }
        Ok(v)
    }

    /// Checks that `value` may be written to `v` now, without writing it.
    fn check_set(&self, v: &Variable, value: Value) -> Outcome {
        match v.causality {
            Causality::Parameter => {}
            Causality::Input => return v.check_value(as_f64(value)).map_err(Failure::Error),
            Causality::CalculatedParameter => return error(format!("{} is calculated and cannot be set", v.name)),
            Causality::Output => return error(format!("{} is an output and cannot be set", v.name)),
        }
        if self.state == State::StepComplete && v.variability != Variability::Tunable {
            return error(format!("{} is a fixed parameter and cannot be set after initialisation", v.name));
        }
        v.check_value(as_f64(value)).map_err(Failure::Error)
    }

    /// Writes values after checking all of them: either all are set or none.
    pub fn set(&mut self, refs: &[u32], values: &[Value], accessor: &str) -> Outcome {
        let mut vars = Vec::with_capacity(refs.len());
        for (&vr, &value) in refs.iter().zip(values) {
            let v = self.lookup(vr, accessor)?;
            self.check_set(v, value)?;
            vars.push(v);
        }
        self.modes = None;
        for (v, &value) in vars.into_iter().zip(values) {
            if v.causality == Causality::Input {
                self.set_input(v, as_f64(value))?;
                continue;
            }
            match value {
                Value::Real(x) => {
                    let slot = binding::real_parameter(&mut self.parameters, v.var)
                        .ok_or_else(|| Failure::Fatal(format!("{} is not wired to a model field", v.name)))?;
                    *slot = x;
                }
                Value::Integer(i) => binding::set_integer_parameter(&mut self.parameters, v.var, i).map_err(Failure::Error)?,
            }
            if let Some(sim) = self.simulation.as_mut() {
                if v.var == Var::Current {
                    sim.set_current(self.parameters.current);
                } else {
                    // The other tunable parameters are the controller's gains.
                    sim.set_gains(self.parameters.gains);
                }
                self.outputs_valid = false;
            }
        }
        Ok(())
    }

    /// The model input behind an input variable.
    fn model_input(v: &Variable) -> Outcome<Input> {
        binding::input(v.var).ok_or_else(|| Failure::Fatal(format!("{} is not wired to a model input", v.name)))
    }

    fn set_input(&mut self, v: &Variable, x: f64) -> Outcome {
        let input = Self::model_input(v)?;
        if matches!(input, Input::CommandFront | Input::CommandRear) && !(0.0..=crate::model::mre::I_MAX).contains(&x) && !self.warned_clamp {
            self.warned_clamp = true;
            self.logger.warning(&format!(
                "{} = {x} A is outside [0, {}] A and is clamped (reported once per instance)",
                v.name,
                crate::model::mre::I_MAX
            ));
        }
        match self.simulation.as_mut() {
            Some(sim) => sim.set_input(input, x),
            None => self.inputs.set(input, x, self.start_time),
        }
        self.outputs_valid = false;
        Ok(())
    }

    /// The input variables behind `refs`, each once with order 1.
    fn derivative_targets(&self, refs: &[u32], orders: &[i32], causality: Causality, function: &str) -> Outcome<Vec<&'static Variable>> {
        let mut vars = Vec::with_capacity(refs.len());
        for (&vr, &order) in refs.iter().zip(orders) {
            let v = self.lookup(vr, "Real")?;
            if v.causality != causality {
                return error(format!("{} is not an {}: {function} applies to Real {}s only", v.name, causality_name(causality), causality_name(causality)));
            }
            if order != 1 {
                return error(format!("order = {order} for {}: this FMU provides first derivatives only (maxOutputDerivativeOrder=\"1\")", v.name));
            }
            vars.push(v);
        }
        Ok(vars)
    }

    pub fn set_input_derivatives(&mut self, refs: &[u32], orders: &[i32], values: &[f64]) -> Outcome {
        let vars = self.derivative_targets(refs, orders, Causality::Input, "fmi2SetRealInputDerivatives")?;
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
        self.outputs_valid = false;
        Ok(())
    }

    pub fn output_derivatives(&mut self, refs: &[u32], orders: &[i32], values: &mut [f64]) -> Outcome {
        let vars = self.derivative_targets(refs, orders, Causality::Output, "fmi2GetRealOutputDerivatives")?;
        let Some(sim) = self.simulation.as_ref() else {
            return Err(Failure::Fatal("no simulation in this state".to_string()));
        };
        let rates = sim.output_derivatives();
        for (v, value) in vars.iter().zip(values.iter_mut()) {
            *value = binding::output(&rates, v.var).ok_or_else(|| Failure::Fatal(format!("{} is not wired to a model field", v.name)))?;
        }
        Ok(())
    }

    /// Σ_k ∂unknown/∂known_k · seed_k, with knowns the inputs and unknowns
    /// the outputs (the outputs depend on the inputs algebraically).
    pub fn directional_derivative(&mut self, unknowns: &[u32], knowns: &[u32], seed: &[f64], result: &mut [f64]) -> Outcome {
        let mut inputs = Vec::with_capacity(knowns.len());
        for &vr in knowns {
            let v = self.lookup(vr, "Real")?;
            if v.causality != Causality::Input {
                return error(format!("{} is not an input: directional derivatives are taken with respect to inputs", v.name));
            }
            inputs.push(Self::model_input(v)?);
        }
        let mut outputs = Vec::with_capacity(unknowns.len());
        for &vr in unknowns {
            let v = self.lookup(vr, "Real")?;
            if v.causality != Causality::Output {
                return error(format!("{} is not an output: directional derivatives are of outputs", v.name));
            }
            outputs.push(v);
        }
        let sim = match &self.simulation {
            Some(sim) => sim.clone(),
            None => {
                let mut sim = Simulation::new(&self.parameters, self.start_time).map_err(Failure::Error)?;
                sim.set_inputs(&self.inputs);
                sim
            }
        };
        result.fill(0.0);
        for (&input, &s) in inputs.iter().zip(seed) {
            if s == 0.0 {
                continue;
            }
            let sensitivity = sim.input_sensitivities(input).ok_or_else(|| Failure::Fatal(format!("no sensitivities for {input:?}")))?;
            for (v, r) in outputs.iter().zip(result.iter_mut()) {
                *r += s * binding::output(&sensitivity, v.var).ok_or_else(|| Failure::Fatal(format!("{} is not wired to a model field", v.name)))?;
            }
        }
        Ok(())
    }

    /// Outputs at the present time. Before initialisation has ended, they
    /// are those of the system at rest with the parameters as set so far.
    fn outputs(&self) -> Outcome<Outputs> {
        Ok(match &self.simulation {
            Some(sim) => sim.outputs(),
            None => {
                let mut sim = Simulation::new(&self.parameters, self.start_time).map_err(Failure::Error)?;
                sim.set_inputs(&self.inputs);
                sim.outputs()
            }
        })
    }

    /// The value of output `vr` now, from the per-step cache.
    fn output_value(&mut self, vr: u32) -> Outcome<f64> {
        if !self.outputs_valid {
            let o = self.outputs()?;
            for &(vr, var) in &self.output_vars {
                self.output_values[vr] = binding::output(&o, var).ok_or_else(|| Failure::Fatal(format!("{var:?} is not wired to a model field")))?;
            }
            self.outputs_valid = true;
        }
        Ok(self.output_values[vr as usize])
    }

    /// The linear modes of the system as it is now configured.
    fn modes(&mut self) -> Outcome<binding::ModeTable> {
        if let Some(m) = self.modes {
            return Ok(m);
        }
        let table = match &self.simulation {
            Some(sim) => binding::mode_table(sim.car()),
            None => {
                self.parameters.check().map_err(Failure::Error)?;
                binding::mode_table(&self.parameters.half_car())
            }
        }
        .map_err(Failure::Error)?;
        self.modes = Some(table);
        Ok(table)
    }

    pub fn get_real(&mut self, refs: &[u32], values: &mut [f64]) -> Outcome {
        for (&vr, value) in refs.iter().zip(values.iter_mut()) {
            let v = self.lookup(vr, "Real")?;
            if v.causality == Causality::Output {
                *value = self.output_value(vr)?;
                continue;
            }
            if v.causality == Causality::Input {
                let input = Self::model_input(v)?;
                *value = self.simulation.as_ref().map_or(&self.inputs, |s| s.inputs()).value(input);
                continue;
            }
            *value = match binding::real_parameter(&mut self.parameters, v.var) {
                Some(x) => *x,
                None if v.causality == Causality::CalculatedParameter => {
                    let modes = self.modes()?;
                    binding::calculated(&modes, v.var)
                        .ok_or_else(|| Failure::Fatal(format!("{} is not wired to a model field", v.name)))?
                }
                None => return Err(Failure::Fatal(format!("{} is not wired to a model field", v.name))),
            };
        }
        Ok(())
    }

    pub fn get_integer(&mut self, refs: &[u32], values: &mut [i32]) -> Outcome {
        for (&vr, value) in refs.iter().zip(values.iter_mut()) {
            let v = self.lookup(vr, "Integer")?;
            *value = binding::integer_parameter(&self.parameters, v.var)
                .ok_or_else(|| Failure::Fatal(format!("{} is not wired to a model field", v.name)))?;
        }
        Ok(())
    }

    /// There are no Boolean or String variables: any reference is an error.
    pub fn no_variables_of(&self, refs: &[u32], accessor: &str) -> Outcome {
        match refs.first() {
            Some(&vr) => self.lookup(vr, accessor).map(|_| ()),
            None => Ok(()),
        }
    }

    pub fn do_step(&mut self, communication_point: f64, step: f64) -> Outcome {
        let Some(sim) = self.simulation.as_mut() else {
            return Err(Failure::Fatal("no simulation in state stepComplete".to_string()));
        };
        if !(step > 0.0 && step.is_finite()) {
            return error(format!("communicationStepSize = {step} s must be finite and > 0"));
        }
        let t = sim.time();
        // Importers that accumulate time drift by a few ulps; more than that is a mistake.
        if !communication_point.is_finite() || (communication_point - t).abs() > 1e-9 * t.abs().max(1.0) {
            return error(format!("currentCommunicationPoint = {communication_point} s does not match the instance's time {t} s"));
        }
        let t_end = communication_point + step;
        if let Some(stop) = self.stop_time {
            if t_end > stop + 1e-9 * stop.abs().max(1.0) {
                return error(format!("a step to t = {t_end} s goes past stopTime = {stop} s"));
            }
        }
        let crossing = sim.rear_entry_time().filter(|&te| t < te && te <= t_end);
        if let Err(e) = sim.advance(t_end) {
            return error(format!("integration from t = {t} s to {t_end} s failed: {e}; the state at t = {t} s is kept"));
        }
        self.outputs_valid = false;
        // Formatted only when someone listens: the step path must not allocate.
        if let Some(te) = crossing.filter(|_| self.logger.is_enabled(super::logger::Category::Events)) {
            self.logger.event(&format!("the rear wheel reached the road at t = {te} s"));
        }
        if self.logger.is_enabled(super::logger::Category::All) {
            self.logger.log(super::types::fmi2Status::OK, super::logger::Category::All, &format!("step to t = {t_end} s"));
        }
        Ok(())
    }

    /// Time of the last successful step (the start time before any step).
    pub fn last_successful_time(&self) -> f64 {
        self.simulation.as_ref().map_or(self.start_time, |s| s.time())
    }

    pub fn snapshot(&self) -> Snapshot {
        Snapshot::new(self.state, self.parameters.clone(), self.start_time, self.stop_time, self.simulation.clone())
    }

    pub fn restore(&mut self, s: &Snapshot) {
        self.inputs = s.simulation.as_ref().map_or(self.inputs, |sim| *sim.inputs());
        self.state = s.state;
        self.parameters = s.parameters.clone();
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.simulation = s.simulation.clone();
        self.outputs_valid = false;
        self.modes = None;
    }
}

fn as_f64(value: Value) -> f64 {
    match value {
        Value::Real(x) => x,
        Value::Integer(i) => f64::from(i),
    }
}

fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculated parameter",
    }
}
