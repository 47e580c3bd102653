//! FMU states: an in-memory copy for Get/SetFMUState, and its byte form for
//! Serialize/DeSerializeFMUState (both standards, both interfaces).
//!
//! Byte layout (little-endian): magic "MRBDFMUS", format version (u32),
//! total length (u64), GUID length (u32) and GUID, then the payload as f64
//! words, then an FNV-1a 64 checksum of everything before it. No pointers.

use super::{Interface, Mode};
use crate::binding;
use crate::error::Error;
use crate::model::parameters::CarLayout;
use crate::model::{ModelParameters, Simulation, Stepping};
use model_description::{ModelInterface, Variable, FULL_BODY, FULL_CAR, HALF_CAR, PACK4, VARIABLES};

const MAGIC: u64 = 0x4d52_4244_5374_6174; // "MRBDStat", marks a live in-memory state
const BYTES_MAGIC: &[u8; 8] = b"MRBDFMUS";
// 2: the integrator's own time and state and its dense-output step.
// 3: the interface, the modes of both standards, the rear tyre's entry event.
// 4: the validity monitors (per monitor: the front and rear outside flags, the count
//    shown, the count pending), after the road events handled.
// 5: the state vector of the full car's length (30), four sides per validity monitor, the
//    full car's own parameters after MRBDHalfCar's.
const FORMAT_VERSION: u32 = 5;

/// The parameters an FMU state holds: all quantities any model has, MRBDHalfCar's in its order,
/// then, for the full car and its parts, those only they have: MRBDFullCar's, then MRBDPack4's and
/// FullCarBody's own, each once, in table order.
fn saved_parameters(layout: CarLayout) -> impl Iterator<Item = &'static Variable> {
    let half = VARIABLES.iter().filter(|v| v.is_parameter());
    let in_table = |m: &ModelInterface, var| m.variables.iter().any(|v| v.var == var);
    let full_only = FULL_CAR
        .variables
        .iter()
        .chain(PACK4.variables.iter().filter(move |v| !in_table(&FULL_CAR, v.var)))
        .chain(
            FULL_BODY
                .variables
                .iter()
                .filter(move |v| !in_table(&FULL_CAR, v.var) && !in_table(&PACK4, v.var)),
        )
        .filter(move |v| layout == CarLayout::Full && v.is_parameter() && !in_table(&HALF_CAR, v.var));
    half.chain(full_only)
}

/// A copy of everything that evolves in an instance.
#[derive(Clone)]
pub struct Snapshot {
    magic: u64,
    pub interface: Interface,
    pub mode: Mode,
    pub parameters: ModelParameters,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub simulation: Option<Simulation>,
}

fn fnv1a_64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

impl Snapshot {
    pub fn new(
        interface: Interface,
        mode: Mode,
        parameters: ModelParameters,
        start_time: f64,
        stop_time: Option<f64>,
        simulation: Option<Simulation>,
    ) -> Self {
        Self {
            magic: MAGIC,
            interface,
            mode,
            parameters,
            start_time,
            stop_time,
            simulation,
        }
    }

    pub fn is_valid(&self) -> bool {
        self.magic == MAGIC
    }

    /// Marks a freed state, so that a second free of the same pointer is caught.
    pub fn invalidate(&mut self) {
        self.magic = 0;
    }

    fn payload(&self) -> Result<Vec<f64>, Error> {
        let interface = match self.interface {
            Interface::ModelExchange => 0.0,
            Interface::CoSimulation => 1.0,
        };
        let mode = Mode::ALL.iter().position(|m| *m == self.mode).unwrap_or(0) as f64;
        let mut words = vec![interface, mode, self.start_time];
        words.extend([
            f64::from(u8::from(self.stop_time.is_some())),
            self.stop_time.unwrap_or(0.0),
        ]);
        let mut p = self.parameters.clone();
        for v in saved_parameters(p.layout) {
            let value = match binding::real_parameter(&mut p, v.var) {
                Some(x) => *x,
                None => f64::from(binding::integer_parameter(&p, v.var).ok_or(Error::ParameterNotWired(v.name))?),
            };
            words.push(value);
        }
        words.push(f64::from(u8::from(self.simulation.is_some())));
        if let Some(sim) = &self.simulation {
            sim.save(&mut words);
        }
        Ok(words)
    }

    pub fn to_bytes(&self, guid: &str) -> Result<Vec<u8>, Error> {
        let words = self.payload()?;
        let length = 8 + 4 + 8 + 4 + guid.len() + 8 * words.len() + 8;
        let mut bytes = Vec::with_capacity(length);
        bytes.extend_from_slice(BYTES_MAGIC);
        bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        bytes.extend_from_slice(&(length as u64).to_le_bytes());
        bytes.extend_from_slice(&(guid.len() as u32).to_le_bytes());
        bytes.extend_from_slice(guid.as_bytes());
        for w in words {
            bytes.extend_from_slice(&w.to_le_bytes());
        }
        let checksum = fnv1a_64(&bytes);
        bytes.extend_from_slice(&checksum.to_le_bytes());
        Ok(bytes)
    }

    /// Parses bytes written by [`Snapshot::to_bytes`] with `guid` (the model's, known at build
    /// time: computing it from the table takes milliseconds), checking every field.
    pub fn from_bytes(bytes: &[u8], model: &ModelInterface, guid: &str) -> Result<Self, Error> {
        let take = |at: usize, n: usize| bytes.get(at..at + n).ok_or(Error::Truncated(bytes.len()));
        if take(0, 8)? != BYTES_MAGIC {
            return Err(Error::WrongMagic);
        }
        let u32_at = |at| take(at, 4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
        let u64_at = |at| take(at, 8).map(|b| u64::from_le_bytes(b.try_into().unwrap_or_default()));
        let version = u32_at(8)?;
        if version != FORMAT_VERSION {
            return Err(Error::UnsupportedVersion {
                found: version,
                supported: FORMAT_VERSION,
            });
        }
        let length = u64_at(12)?;
        if length != bytes.len() as u64 {
            return Err(Error::WrongLength {
                declared: length,
                given: bytes.len(),
            });
        }
        let body_end = bytes.len() - 8;
        if u64_at(body_end)? != fnv1a_64(&bytes[..body_end]) {
            return Err(Error::Checksum);
        }
        let guid_len = u32_at(20)? as usize;
        let saved_guid = take(24, guid_len)?;
        if saved_guid != guid.as_bytes() {
            return Err(Error::ForeignState {
                saved: String::from_utf8_lossy(saved_guid).into_owned(),
                this: guid.to_string(),
            });
        }
        let words_at = 24 + guid_len;
        if words_at > body_end || !(body_end - words_at).is_multiple_of(8) {
            return Err(Error::PartialValue);
        }
        let mut words = bytes[words_at..body_end]
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap_or_default()));
        Self::from_payload(&mut words, model)
    }

    fn from_payload(words: &mut impl Iterator<Item = f64>, model: &ModelInterface) -> Result<Self, Error> {
        let interface = match words.next().ok_or(Error::PayloadTruncated)? {
            0.0 => Interface::ModelExchange,
            1.0 => Interface::CoSimulation,
            _ => return Err(Error::InvalidInterface),
        };
        let mode_index = words.next().ok_or(Error::PayloadTruncated)?;
        // Only modes a state can be taken in.
        let mode = Mode::ALL
            .get(mode_index as usize)
            .copied()
            .filter(|m| mode_index.fract() == 0.0 && *m != Mode::Fatal)
            .ok_or(Error::InvalidMode)?;
        let start_time = words.next().filter(|t| t.is_finite()).ok_or(Error::InvalidStartTime)?;
        let has_stop = words.next().ok_or(Error::PayloadTruncated)?;
        let stop = words.next().ok_or(Error::PayloadTruncated)?;
        let stop_time = match has_stop {
            0.0 => None,
            1.0 if stop.is_finite() && stop >= start_time => Some(stop),
            _ => return Err(Error::InvalidStopTime),
        };
        let mut parameters = ModelParameters {
            subsystem: binding::subsystem(model),
            layout: binding::layout(model),
            ..Default::default()
        };
        for v in saved_parameters(parameters.layout) {
            let value = words.next().ok_or(Error::PayloadTruncated)?;
            v.check_value(value)?;
            match binding::real_parameter(&mut parameters, v.var) {
                Some(slot) => *slot = value,
                None => binding::set_integer_parameter(&mut parameters, v.var, value as i32)?,
            }
        }
        let simulation = match words.next().ok_or(Error::PayloadTruncated)? {
            0.0 => None,
            1.0 => {
                let stepping = match interface {
                    Interface::ModelExchange => Stepping::ModelExchange,
                    Interface::CoSimulation => Stepping::CoSimulation,
                };
                Some(Simulation::restore(&parameters, stepping, words)?)
            }
            _ => return Err(Error::InvalidSimulationFlag),
        };
        if let Some(sim) = &simulation {
            check_state_ranges(sim, model)?;
            // A host's solver may look a little past the stop time; Co-Simulation never steps past it.
            let past_stop = interface == Interface::CoSimulation && stop_time.is_some_and(|stop| sim.time() > stop);
            if sim.start_time() != start_time || sim.time() < start_time || past_stop {
                return Err(Error::OutsideExperiment {
                    time: sim.time(),
                    start: start_time,
                    stop: stop_time,
                });
            }
        }
        if words.next().is_some() {
            return Err(Error::TrailingData);
        }
        // A running or terminated instance has a simulation; one before the end of initialisation has none.
        let runs = matches!(
            mode,
            Mode::EventMode | Mode::ContinuousTimeMode | Mode::StepMode | Mode::Terminated
        );
        let before = matches!(
            mode,
            Mode::Instantiated | Mode::ConfigurationMode | Mode::InitializationMode
        );
        if (runs && simulation.is_none()) || (before && simulation.is_some()) {
            return Err(Error::ModeWithoutSimulation(mode));
        }
        let stepping_mode = match interface {
            Interface::ModelExchange => matches!(mode, Mode::StepMode),
            Interface::CoSimulation => matches!(mode, Mode::EventMode | Mode::ContinuousTimeMode),
        };
        if stepping_mode {
            return Err(Error::ModeOfOtherInterface { mode, interface });
        }
        if mode != Mode::Instantiated && mode != Mode::InitializationMode {
            parameters.check()?;
        }
        Ok(Self::new(
            interface, mode, parameters, start_time, stop_time, simulation,
        ))
    }
}

/// The states of a restored simulation within the ranges the variable table declares
/// (the coil currents in [0, 2] A, the energy and rho_hat >= 0), to a margin of 1e-3
/// of the range for a solver's overshoot: a crafted state is refused before a step
/// integrates it (a coil current of 6.8e38 A would make the next step run for seconds).
fn check_state_ranges(sim: &Simulation, model: &ModelInterface) -> Result<(), Error> {
    // The model's own table: each car has its own state layout.
    for v in model.variables {
        let Some(slot) = binding::state_index(v.var) else {
            continue;
        };
        if v.min.is_none() && v.max.is_none() {
            continue;
        }
        let span = match (v.min, v.max) {
            (Some(lo), Some(hi)) => hi - lo,
            (Some(b), None) | (None, Some(b)) => b.abs(),
            (None, None) => 0.0,
        };
        let margin = 1e-3 * span.max(1.0);
        for y in sim.saved_states() {
            let x = y.get(slot).copied().unwrap_or(f64::NAN);
            let below = v.min.is_some_and(|lo| x < lo - margin);
            let above = v.max.is_some_and(|hi| x > hi + margin);
            if below || above {
                // Exponent notation for the huge values a crafted state holds.
                let shown = if x.abs() >= 1e6 {
                    format!("{x:e}")
                } else {
                    format!("{x}")
                };
                return Err(Error::Invalid(format!(
                    "the state holds {} = {shown} {}, outside its declared range [{}, {}]",
                    v.name,
                    v.unit.unwrap_or(""),
                    v.min.map_or("-inf".to_string(), |m| m.to_string()),
                    v.max.map_or("inf".to_string(), |m| m.to_string()),
                )));
            }
        }
    }
    Ok(())
}
