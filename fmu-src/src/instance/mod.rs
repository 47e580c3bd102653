//! One FMU instance, whatever the standard and the interface: its mode,
//! parameters, inputs and simulation, and the checks each call makes. Safe
//! Rust; the C ABIs (`fmi2/`, `fmi3/`) convert pointers and status codes and
//! call in here. The interface-specific parts are in `co_simulation.rs` and
//! `model_exchange.rs`.

mod co_simulation;
mod directional;
mod mode;
mod model_exchange;
pub mod snapshot;
mod states;
mod unused;
mod values;

pub use mode::{bits as mode_bits, Interface, Mode};
pub use states::StateMap;
pub use values::Fmi3Scalar;

use crate::binding;
use crate::error::Error;
use crate::logger::{Category, Logger};
use crate::model::half_car::N_STATES;
use crate::model::inputs::Inputs;
use crate::model::outputs::OUTPUT_VALUES;
use crate::model::segment::Depth;
use crate::model::{ModelParameters, ParameterSet, Simulation, Stepping};
use model_description::{Causality, ModelInterface, Variable};
use snapshot::Snapshot;
use values::Slot;

/// Marks a live instance; a freed or foreign pointer will not carry it.
pub const INSTANCE_MAGIC: u64 = 0x4d52_4244_4861_6c66; // "MRBDHalf"

/// Why a call failed, and how badly.
#[derive(Debug)]
pub enum Failure {
    /// The call had no effect and may be retried differently (for example by
    /// a solver with a smaller step); the instance stays usable.
    Discard(String),
    Error(String),
    Fatal(String),
}

/// A refused argument or saved state is an error of the call.
impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        Failure::Error(e.to_string())
    }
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
    pub interface: Interface,
    pub logger: Logger,
    pub mode: Mode,
    parameters: ModelParameters,
    start_time: f64,
    stop_time: Option<f64>,
    /// Exists from the end of initialisation on.
    simulation: Option<Simulation>,
    /// The outputs at the present time and state in their flat layout
    /// (model/outputs.rs), computed on the first read as deep as that read
    /// needs (`depth`) and kept until something changes.
    flat: [f64; OUTPUT_VALUES],
    /// fmi2GetDerivatives' right-hand side in the internal layout, kept
    /// between calls so it need not be cleared each time (every call
    /// overwrites all of it).
    derivative: [f64; N_STATES],
    depth: Depth,
    /// How each value reference is read and written, by value reference.
    slots: Vec<Slot>,
    /// The FMI 3.0 accessor of each row that is a scalar variable of its
    /// own, by value reference (values::fmi3_scalars).
    fmi3_scalars: Vec<Option<Fmi3Scalar>>,
    /// The linear modes for the present parameters, computed on first read.
    modes: Option<binding::ModeTable>,
    /// Inputs set before the simulation exists.
    inputs: Inputs,
    /// Whether the clamping of a current command has been reported.
    warned_clamp: bool,
    /// Whether a Model Exchange time past the stop time has been reported.
    told_past_stop: bool,
    /// Where the continuous states of this FMU sit in the model's state.
    states: StateMap,
}

/// Whether a variable's value is computed by the model (read from outputs).
fn is_computed(v: &Variable) -> bool {
    matches!(v.causality, Causality::Output | Causality::Local)
}

impl Instance {
    pub fn new(model: &'static ModelInterface, interface: Interface, logger: Logger) -> Outcome<Self> {
        let parameters = binding::parameters_from_table(model).map_err(|e| Failure::Fatal(e.to_string()))?;
        Ok(Self {
            magic: INSTANCE_MAGIC,
            model,
            interface,
            logger,
            mode: Mode::Instantiated,
            parameters,
            start_time: 0.0,
            stop_time: None,
            simulation: None,
            flat: [0.0; OUTPUT_VALUES],
            derivative: [0.0; N_STATES],
            depth: Depth::Nothing,
            slots: values::slots(model).map_err(|e| Failure::Fatal(e.to_string()))?,
            fmi3_scalars: values::fmi3_scalars(model),
            modes: None,
            inputs: Inputs::new(0.0),
            warned_clamp: false,
            told_past_stop: false,
            states: StateMap::of(model).map_err(|e| Failure::Fatal(e.to_string()))?,
        })
    }

    fn stepping(&self) -> Stepping {
        match self.interface {
            Interface::ModelExchange => Stepping::ModelExchange,
            Interface::CoSimulation => Stepping::CoSimulation,
        }
    }

    /// Back to the state right after instantiation; the logger settings stay.
    pub fn reset(&mut self) -> Outcome {
        *self = Self::new(self.model, self.interface, self.logger.clone())?;
        self.logger
            .event("reset to the instantiated state with default parameters");
        Ok(())
    }

    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Outcome {
        if !start_time.is_finite() {
            return error(format!("startTime = {start_time} is not finite"));
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return error(format!(
                    "stopTime = {stop} must be finite and >= startTime = {start_time}"
                ));
            }
        }
        self.start_time = start_time;
        self.stop_time = stop_time;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> Outcome {
        self.mode = Mode::InitializationMode;
        Ok(())
    }

    /// A simulation of the parameters as set so far, at rest at the start
    /// time with the inputs set so far.
    fn fresh_simulation(&self) -> Outcome<Simulation> {
        let mut sim = Simulation::with_stepping(&self.parameters, self.start_time, self.stepping())?;
        sim.set_inputs(&self.inputs);
        Ok(sim)
    }

    pub fn exit_initialization_mode(&mut self) -> Outcome {
        let mut simulation = self.fresh_simulation()?;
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
        for warning in unused::unused_parameter_warnings(self.model, p) {
            self.logger.validity(&warning);
        }
        if let Some(warning) = unused::standstill_warning(p) {
            self.logger.validity(warning);
        }
        if p.control == crate::model::control::ControlMode::SemiActive
            && p.gains.adaptation == crate::model::control::Adaptation::Paper
        {
            self.logger.validity(
                "control.adaptation = paper: the paper's gradient adaptation has no leakage or projection, so \
                 under a persistent road excitation control.gHat and control.rhoHat drift without bound and, \
                 after a few minutes of driving, the battery acceleration exceeds the passive car's. Use \
                 control.adaptation = leakage for long drives (documentation/controller.html).",
            );
        }
        let message = if p.subsystem == crate::model::half_car::Subsystem::Pack {
            // The pack alone has no speed, mount or road: its chassis motion is an input.
            format!(
                "initialised at t = {} s: the pack alone, parameter set {:?}, current {} A; driven by its chassis inputs",
                self.start_time, p.parameter_set, p.current,
            )
        } else {
            format!(
                "initialised at t = {} s: speed {} m/s, mount {:?}, parameter set {:?}, current {} A; rear wheel reaches the road at {}",
                self.start_time,
                p.speed,
                p.mount,
                p.parameter_set,
                p.current,
                simulation.rear_entry_time().map_or("never (standstill)".to_string(), |t| format!("t = {t} s")),
            )
        };
        self.logger.event(&message);
        self.simulation = Some(simulation);
        self.depth = Depth::Nothing;
        self.mode = match self.interface {
            Interface::ModelExchange => Mode::EventMode,
            Interface::CoSimulation => Mode::StepMode,
        };
        Ok(())
    }

    pub fn terminate(&mut self) -> Outcome {
        self.mode = Mode::Terminated;
        Ok(())
    }

    pub fn snapshot(&self) -> Snapshot {
        Snapshot::new(
            self.interface,
            self.mode,
            self.parameters.clone(),
            self.start_time,
            self.stop_time,
            self.simulation.clone(),
        )
    }

    pub fn restore(&mut self, s: &Snapshot) -> Outcome {
        if s.interface != self.interface {
            return error(format!(
                "the state was taken from an instance of the other interface ({:?}); this one is {:?}",
                s.interface, self.interface
            ));
        }
        self.inputs = s.simulation.as_ref().map_or(self.inputs, |sim| *sim.inputs());
        self.mode = s.mode;
        self.parameters = s.parameters.clone();
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.simulation = s.simulation.clone();
        self.depth = Depth::Nothing;
        self.modes = None;
        Ok(())
    }

    /// The parameters as set so far.
    pub fn parameters(&self) -> &ModelParameters {
        &self.parameters
    }

    /// The instance's time: the simulation's, or the start time before there is one.
    pub fn time(&self) -> f64 {
        self.simulation.as_ref().map_or(self.start_time, |s| s.time())
    }

    /// The number of continuous states the host sees (nx).
    pub fn state_count(&self) -> usize {
        self.states.len()
    }

    /// Logs the validity episodes not yet logged, one warning each (allocates only
    /// when there are some).
    fn log_validity(&mut self) {
        let Some(sim) = self.simulation.as_mut() else {
            return;
        };
        if !sim.validity().has_unlogged() {
            return;
        }
        let (episodes, more) = sim.validity_mut().drain_log();
        for e in episodes {
            self.logger.validity(&e.message());
        }
        if more > 0 {
            self.logger.validity(&format!(
                "{more} more validity episodes started in the same call (counted in validity.*)"
            ));
        }
    }

    fn log_events(&self) -> bool {
        self.logger.is_enabled(Category::Events)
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
        Causality::Local => "local variable",
    }
}
