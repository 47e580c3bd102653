//! One FMU instance: its lifecycle state, parameters and simulation, and
//! the checks each FMI call makes. Safe Rust; the raw pointers are handled
//! in `functions.rs`.

use super::logger::Logger;
use super::snapshot::Snapshot;
use super::state::State;
use crate::binding;
use crate::model::{ModelParameters, Outputs, ParameterSet, Simulation};
use model_description::{variable, Causality, Variability, Variable};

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
    pub logger: Logger,
    pub state: State,
    parameters: ModelParameters,
    start_time: f64,
    stop_time: Option<f64>,
    /// Exists from fmi2ExitInitializationMode on.
    simulation: Option<Simulation>,
    /// Outputs at the present time, computed once per step on first read.
    outputs: Option<Outputs>,
    /// The linear modes for the present parameters, computed on first read.
    modes: Option<binding::ModeTable>,
}

impl Instance {
    pub fn new(logger: Logger) -> Outcome<Self> {
        let parameters = binding::parameters_from_table().map_err(Failure::Fatal)?;
        Ok(Self {
            magic: INSTANCE_MAGIC,
            logger,
            state: State::Instantiated,
            parameters,
            start_time: 0.0,
            stop_time: None,
            simulation: None,
            outputs: None,
            modes: None,
        })
    }

    /// Back to the state right after fmi2Instantiate; the logger settings stay.
    pub fn reset(&mut self) -> Outcome {
        *self = Self::new(self.logger.clone())?;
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
        self.outputs = None;
        self.state = State::StepComplete;
        Ok(())
    }

    pub fn terminate(&mut self) -> Outcome {
        self.state = State::Terminated;
        Ok(())
    }

    /// The variable behind a value reference, checked to be served by the
    /// getter/setter family `accessor` ("Real", "Integer", ...).
    fn lookup(vr: u32, accessor: &str) -> Outcome<&'static Variable> {
        let Some(v) = variable(vr) else {
            return error(format!("unknown value reference {vr}"));
        };
        if v.var_type.accessor() != accessor {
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
            Causality::CalculatedParameter => return error(format!("{} is calculated and cannot be set", v.name)),
            Causality::Output => return error(format!("{} is an output and cannot be set", v.name)),
        }
        if self.state == State::StepComplete && v.variability != Variability::Tunable {
            return error(format!("{} is a fixed parameter and cannot be set after initialisation", v.name));
        }
        let x = match value {
            Value::Real(x) => x,
            Value::Integer(i) => f64::from(i),
        };
        v.check_value(x).map_err(Failure::Error)
    }

    /// Writes values after checking all of them: either all are set or none.
    pub fn set(&mut self, refs: &[u32], values: &[Value], accessor: &str) -> Outcome {
        let mut vars = Vec::with_capacity(refs.len());
        for (&vr, &value) in refs.iter().zip(values) {
            let v = Self::lookup(vr, accessor)?;
            self.check_set(v, value)?;
            vars.push(v);
        }
        self.modes = None;
        for (v, &value) in vars.into_iter().zip(values) {
            match value {
                Value::Real(x) => {
                    let slot = binding::real_parameter(&mut self.parameters, v.var)
                        .ok_or_else(|| Failure::Fatal(format!("{} is not wired to a model field", v.name)))?;
                    *slot = x;
                }
                Value::Integer(i) => binding::set_integer_parameter(&mut self.parameters, v.var, i).map_err(Failure::Error)?,
            }
            if let (Some(sim), model_description::Var::Current) = (self.simulation.as_mut(), v.var) {
                sim.set_current(self.parameters.current);
                self.outputs = None;
            }
        }
        Ok(())
    }

    /// Outputs at the present time. Before initialisation has ended, they
    /// are those of the system at rest with the parameters as set so far.
    fn outputs(&mut self) -> Outcome<Outputs> {
        if let Some(o) = self.outputs {
            return Ok(o);
        }
        let o = match &self.simulation {
            Some(sim) => sim.outputs(),
            None => Simulation::new(&self.parameters, self.start_time).map_err(Failure::Error)?.outputs(),
        };
        self.outputs = Some(o);
        Ok(o)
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
            let v = Self::lookup(vr, "Real")?;
            *value = match binding::real_parameter(&mut self.parameters, v.var) {
                Some(x) => *x,
                None if v.causality == Causality::CalculatedParameter => {
                    let modes = self.modes()?;
                    binding::calculated(&modes, v.var)
                        .ok_or_else(|| Failure::Fatal(format!("{} is not wired to a model field", v.name)))?
                }
                None => {
                    let outputs = self.outputs()?;
                    binding::output(&outputs, v.var)
                        .ok_or_else(|| Failure::Fatal(format!("{} is not wired to a model field", v.name)))?
                }
            };
        }
        Ok(())
    }

    pub fn get_integer(&mut self, refs: &[u32], values: &mut [i32]) -> Outcome {
        for (&vr, value) in refs.iter().zip(values.iter_mut()) {
            let v = Self::lookup(vr, "Integer")?;
            *value = binding::integer_parameter(&self.parameters, v.var)
                .ok_or_else(|| Failure::Fatal(format!("{} is not wired to a model field", v.name)))?;
        }
        Ok(())
    }

    /// There are no Boolean or String variables: any reference is an error.
    pub fn no_variables_of(&self, refs: &[u32], accessor: &str) -> Outcome {
        match refs.first() {
            Some(&vr) => Self::lookup(vr, accessor).map(|_| ()),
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
        self.outputs = None;
        if let Some(te) = crossing {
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
        self.state = s.state;
        self.parameters = s.parameters.clone();
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.simulation = s.simulation.clone();
        self.outputs = None;
        self.modes = None;
    }
}
