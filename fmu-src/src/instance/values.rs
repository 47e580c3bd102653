//! Reading and writing values: what each value reference is (resolved once
//! at instantiation into a slot, so a read is one index and one match), the
//! checks of a write, and the outputs computed as deep as a read needs.

use super::{as_f64, error, is_computed, Failure, Instance, Mode, Outcome, Value};
use crate::binding;
use crate::error::Error;
use crate::model::inputs::Input;
use crate::model::outputs::{Outputs, OUTPUT_VALUES};
use crate::model::parameters::CarLayout;
use crate::model::segment::Depth;
use crate::model::validity::Monitor;
use model_description::fmi3::{self, Fmi3Type};
use model_description::{Causality, ModelInterface, Var, VarType, Variability, Variable};

/// How a value reference is served.
#[derive(Debug, Clone, Copy)]
pub enum Slot {
    /// An output or a local variable that is a state (internal index): read
    /// from the state, nothing computed.
    State(usize),
    /// Computed by the model: an output or a local variable, how deep, and
    /// where it is in the flat layout of the outputs (model/outputs.rs).
    Computed {
        depth: Depth,
        index: usize,
    },
    Input(Input),
    RealParameter(Var),
    Calculated(Var),
    /// Integer and Enumeration parameters.
    IntegerParameter(Var),
    /// An Integer output: a validity monitor's episode count.
    Count(Monitor),
}

/// The slots of a model's table, by value reference.
pub fn slots(model: &ModelInterface) -> Result<Vec<Slot>, Error> {
    let numbered = Outputs::numbered();
    model
        .variables
        .iter()
        .map(|v| {
            Ok(match (v.causality, v.var_type) {
                (Causality::Output, VarType::Integer) => {
                    Slot::Count(binding::counter(v.var).ok_or(Error::NotWired {
                        name: v.name,
                        what: "counter",
                    })?)
                }
                _ if is_computed(v) && binding::output_depth(v.var) == Depth::Nothing => {
                    Slot::State(binding::state_index(v.var).ok_or(Error::NotWired {
                        name: v.name,
                        what: "state",
                    })?)
                }
                _ if is_computed(v) => Slot::Computed {
                    depth: binding::output_depth(v.var),
                    index: flat_index(v, &numbered)?,
                },
                (Causality::Input, _) => Slot::Input(binding::input(v.var).ok_or(Error::NotWired {
                    name: v.name,
                    what: "input",
                })?),
                (Causality::CalculatedParameter, _) => Slot::Calculated(v.var),
                (Causality::Parameter, VarType::Real) => Slot::RealParameter(v.var),
                _ => Slot::IntegerParameter(v.var),
            })
        })
        .collect()
}

/// The FMI 3.0 getter/setter family of a scalar variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fmi3Scalar {
    Float64,
    Int32,
    /// Enumerations.
    Int64,
}

/// By value reference: the family that serves each table row that is an
/// FMI 3.0 variable of its own (a scalar: its FMI 3.0 reference is its
/// row), `None` for an array's elements. Resolved once per instance, so
/// that an fmi3Get/fmi3Set of scalars checks each reference with one load
/// and then goes to the FMI 2.0 getters and setters below as its twin does.
pub fn fmi3_scalars(model: &ModelInterface) -> Vec<Option<Fmi3Scalar>> {
    (0..model.variables.len() as u32)
        .map(|vr| {
            let v = fmi3::lookup(model, vr).filter(|v| v.dimension.is_none() && !v.is_time())?;
            Some(match v.fmi3_type {
                Fmi3Type::Float64 => Fmi3Scalar::Float64,
                Fmi3Type::Int32 => Fmi3Scalar::Int32,
                Fmi3Type::Enumeration(_) => Fmi3Scalar::Int64,
            })
        })
        .collect()
}

/// Where `v` is in the flat layout: its reader applied to outputs that hold
/// their own positions (`numbered`), so the readers in binding.rs stay the
/// one mapping.
fn flat_index(v: &Variable, numbered: &Outputs) -> Result<usize, Error> {
    let read = binding::output_reader(v.var).ok_or(Error::NotWired {
        name: v.name,
        what: "output",
    })?;
    let position = read(numbered);
    // A whole number below OUTPUT_VALUES (NaN and negatives fail the test).
    let k = position as usize;
    if (k as f64) == position && k < OUTPUT_VALUES {
        Ok(k)
    } else {
        Err(Error::NotInFlatLayout(v.name))
    }
}

fn unwired(var: Var) -> Failure {
    Failure::Fatal(format!("{var:?} is not wired to a model field"))
}

impl Instance {
    /// The variable behind a value reference, checked to be served by the
    /// getter/setter family `accessor` ("Real", "Integer", ...).
    pub(super) fn lookup(&self, vr: u32, accessor: &str) -> Outcome<&'static Variable> {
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

    /// Whether every one of `refs` is a scalar that `family` serves (values::fmi3_scalars).
    #[inline(always)]
    pub fn fmi3_scalars_of(&self, refs: &[u32], family: Fmi3Scalar) -> bool {
        refs.iter()
            .all(|&vr| self.fmi3_scalars.get(vr as usize) == Some(&Some(family)))
    }

    /// Whether initialisation has ended (the simulation runs).
    pub(super) fn running(&self) -> bool {
        matches!(self.mode, Mode::EventMode | Mode::ContinuousTimeMode | Mode::StepMode)
    }

    /// Checks that `value` may be written to `v` now, without writing it.
    fn check_set(&self, v: &Variable, value: Value) -> Outcome {
        match v.causality {
            Causality::Parameter => {}
            Causality::Input => return v.check_value(as_f64(value)).map_err(|e| Failure::Error(e.to_string())),
            Causality::CalculatedParameter => return error(format!("{} is calculated and cannot be set", v.name)),
            Causality::Output => return error(format!("{} is an output and cannot be set", v.name)),
            Causality::Local => return error(format!("{} is computed by the model and cannot be set", v.name)),
        }
        if self.running() && v.variability != Variability::Tunable {
            return error(format!(
                "{} is a fixed parameter and cannot be set after initialisation",
                v.name
            ));
        }
        if self.mode == Mode::ContinuousTimeMode {
            return error(format!(
                "{} is a tunable parameter: it can be set in event mode, not in continuous-time mode",
                v.name
            ));
        }
        v.check_value(as_f64(value)).map_err(|e| Failure::Error(e.to_string()))
    }

    /// Writes values after checking all of them: either all are set or none.
    /// `value` turns each of the importer's values into a [`Value`].
    pub fn set<T: Copy>(&mut self, refs: &[u32], values: &[T], accessor: &str, value: impl Fn(T) -> Value) -> Outcome {
        // Two passes rather than a list of the variables: no allocation per call.
        for (&vr, &x) in refs.iter().zip(values) {
            let v = self.lookup(vr, accessor)?;
            self.check_set(v, value(x))?;
        }
        for (&vr, &x) in refs.iter().zip(values) {
            let value = value(x);
            let v = self.lookup(vr, accessor)?;
            if v.causality == Causality::Input {
                self.set_input(v, as_f64(value))?;
                continue;
            }
            self.modes = None;
            match value {
                Value::Real(x) => {
                    let slot = binding::real_parameter(&mut self.parameters, v.var)
                        .ok_or_else(|| Failure::Fatal(format!("{} is not wired to a model field", v.name)))?;
                    *slot = x;
                }
                Value::Integer(i) => binding::set_integer_parameter(&mut self.parameters, v.var, i)?,
            }
            if let Some(sim) = self.simulation.as_mut() {
                if v.var == Var::Current {
                    sim.set_current(self.parameters.current);
                } else {
                    // The other tunable parameters are the controller's gains.
                    sim.set_gains(self.parameters.gains);
                }
                self.depth = Depth::Nothing;
            }
        }
        Ok(())
    }

    /// The model input behind an input variable.
    pub(super) fn model_input(v: &Variable) -> Outcome<Input> {
        binding::input(v.var).ok_or_else(|| Failure::Fatal(format!("{} is not wired to a model input", v.name)))
    }

    fn set_input(&mut self, v: &Variable, x: f64) -> Outcome {
        let input = Self::model_input(v)?;
        if matches!(input, Input::CommandFront | Input::CommandRear)
            && !(0.0..=crate::model::mre::I_MAX).contains(&x)
            && !self.warned_clamp
        {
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
        self.depth = Depth::Nothing;
        Ok(())
    }

    /// The outputs as deep as `depth`, computed once per time and state.
    /// Before initialisation has ended, they are those of the system at rest
    /// with the parameters as set so far.
    #[inline(always)]
    fn ensure(&mut self, depth: Depth) -> Outcome {
        if self.depth >= depth {
            return Ok(());
        }
        self.compute_outputs(depth)
    }

    /// Out of line: a read that finds the outputs computed stays small.
    #[inline(never)]
    fn compute_outputs(&mut self, depth: Depth) -> Outcome {
        let mut outputs = Outputs::default();
        match &self.simulation {
            Some(sim) => sim.outputs_to(depth, &mut outputs),
            None => self.fresh_simulation()?.outputs_to(depth, &mut outputs),
        }
        outputs.flatten(&mut self.flat, self.parameters.layout == CarLayout::Full);
        self.depth = depth;
        Ok(())
    }

    /// The linear modes of the system as it is now configured.
    pub(super) fn modes(&mut self) -> Outcome<binding::ModeTable> {
        if let Some(m) = self.modes {
            return Ok(m);
        }
        let table = match &self.simulation {
            Some(sim) => sim
                .car()
                .half()
                .map_or(Err(Error::NotPositiveDefinite), binding::mode_table),
            None => {
                self.parameters.check()?;
                binding::mode_table(&self.parameters.half_car())
            }
        }?;
        self.modes = Some(table);
        Ok(table)
    }

    pub fn get_real(&mut self, refs: &[u32], values: &mut [f64]) -> Outcome {
        self.get_real_of(refs.iter().copied(), values)
    }

    /// [`Instance::get_real`] of references given one by one (an FMI 3.0
    /// array's rows).
    #[inline(always)]
    pub fn get_real_of(&mut self, refs: impl Iterator<Item = u32>, values: &mut [f64]) -> Outcome {
        for (vr, value) in refs.zip(values.iter_mut()) {
            // The two kinds a master reads after every step first, by plain
            // comparisons; everything else out of line.
            let slot = self.slots.get(vr as usize).copied();
            *value = match (slot, &self.simulation) {
                (Some(Slot::Computed { depth, index }), _) => {
                    self.ensure(depth)?;
                    self.flat.get(index).copied().unwrap_or(f64::NAN)
                }
                (Some(Slot::State(i)), Some(sim)) => sim.state_output(i),
                _ => self.read_other(vr, slot)?,
            };
        }
        Ok(())
    }

    /// A Real that is neither a computed output nor a state of the running
    /// simulation: inputs, parameters, calculated parameters, states before
    /// initialisation has ended, or a reference that is not a Real.
    #[inline(never)]
    fn read_other(&mut self, vr: u32, slot: Option<Slot>) -> Outcome<f64> {
        Ok(match slot {
            Some(Slot::State(i)) => match &self.simulation {
                Some(sim) => sim.state_output(i),
                None => self.state_at_rest(i)?,
            },
            Some(Slot::Input(input)) => self
                .simulation
                .as_ref()
                .map_or(&self.inputs, |s| s.inputs())
                .value(input),
            Some(Slot::RealParameter(var)) => {
                *binding::real_parameter(&mut self.parameters, var).ok_or_else(|| unwired(var))?
            }
            Some(Slot::Calculated(var)) => self.calculated(var)?,
            // Unknown, or not a Real: the lookup says which.
            _ => return self.lookup(vr, "Real").and_then(|v| Err(unwired(v.var))),
        })
    }

    /// A state before initialisation has ended: the system at rest with the
    /// parameters as set so far.
    #[inline(never)]
    fn state_at_rest(&self, i: usize) -> Outcome<f64> {
        Ok(self.fresh_simulation()?.state_output(i))
    }

    /// A calculated parameter (a linear mode's frequency or damping, or a
    /// static tyre load), out of line: the mode table is large and rarely read.
    #[inline(never)]
    fn calculated(&mut self, var: Var) -> Outcome<f64> {
        match binding::calculation(var) {
            Some(binding::Calculation::Mode(row, i)) => Ok(self.modes()?[row][i]),
            Some(binding::Calculation::Derived(f)) => Ok(f(&self.parameters)),
            None => Err(unwired(var)),
        }
    }

    pub fn get_integer(&mut self, refs: &[u32], values: &mut [i32]) -> Outcome {
        for (&vr, value) in refs.iter().zip(values.iter_mut()) {
            *value = match self.slots.get(vr as usize) {
                Some(&Slot::IntegerParameter(var)) => {
                    binding::integer_parameter(&self.parameters, var).ok_or_else(|| unwired(var))?
                }
                // 0 before initialisation has ended: nothing has been watched yet.
                Some(&Slot::Count(monitor)) => self.simulation.as_ref().map_or(0, |sim| {
                    i32::try_from(sim.validity().count(monitor)).unwrap_or(i32::MAX)
                }),
                _ => return self.lookup(vr, "Integer").and_then(|v| Err(unwired(v.var))),
            };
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
}
