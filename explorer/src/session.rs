//! One explorer run: an MRBDHalfCar Co-Simulation instance of the FMU's own
//! instance core, its parameters set by name or value reference, run as
//! fmpy's `simulate_fmu` drives a Co-Simulation FMU, with the messages the
//! FMU would have logged kept for the page.

use model_description::{VarType, Variable, HALF_CAR};
use std::cell::RefCell;
use std::rc::Rc;
use MRBDHalfCar::instance::{Failure, Instance, Interface, Value};
use MRBDHalfCar::logger::{Logger, Sink};
use MRBDHalfCar::model::control::ControlMode;
use MRBDHalfCar::model::linear;
use MRBDHalfCar::model::mre::I_MAX;

/// The instance core's message, whatever the failure's severity.
fn message(f: Failure) -> String {
    match f {
        Failure::Discard(m) | Failure::Error(m) | Failure::Fatal(m) => m,
    }
}

/// Python's `math.isclose(a, b)` with its default tolerances, as fmpy's
/// stepping loop compares times.
fn isclose(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// The most values (times and outputs) one run may return.
pub const MAX_VALUES: f64 = 2e7;

pub struct Session {
    instance: Instance,
    messages: Rc<RefCell<Vec<String>>>,
    ran: bool,
}

/// A run's result: times, and one series per output, all of the same length.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub time: Vec<f64>,
    pub values: Vec<Vec<f64>>,
}

impl Session {
    pub fn new() -> Result<Self, String> {
        let messages = Rc::new(RefCell::new(Vec::new()));
        // The categories an importer gets without debug logging: warnings, errors, validity.
        let logger = Logger::new(
            Sink::Collect(Rc::clone(&messages)),
            std::ptr::null_mut(),
            "explorer",
            false,
        );
        let instance = Instance::new(&HALF_CAR, Interface::CoSimulation, logger).map_err(message)?;
        Ok(Self {
            instance,
            messages,
            ran: false,
        })
    }

    /// The messages logged so far, in order.
    pub fn messages(&self) -> Vec<String> {
        self.messages.borrow().clone()
    }

    /// Sets the variable called `name` (its FMI name) to `value` (SI).
    pub fn set_by_name(&mut self, name: &str, value: f64) -> Result<(), String> {
        let vr = HALF_CAR
            .variables
            .iter()
            .position(|v| v.name == name)
            .ok_or_else(|| format!("MRBDHalfCar has no variable called \"{name}\""))?;
        self.set(vr as u32, value)
    }

    /// Sets the variable of value reference `vr` through the instance's setter
    /// of its type (an Integer or Enumeration takes a whole `value`).
    pub fn set(&mut self, vr: u32, value: f64) -> Result<(), String> {
        if self.ran {
            return Err("the session has run; parameters go to a new session".to_string());
        }
        let v: &Variable = HALF_CAR
            .variable(vr)
            .ok_or_else(|| format!("unknown value reference {vr}"))?;
        match v.var_type {
            VarType::Real => self.instance.set(&[vr], &[value], "Real", Value::Real),
            VarType::Integer | VarType::Enumeration(_) => {
                let whole = value.is_finite() && value.fract() == 0.0 && value.abs() <= f64::from(i32::MAX);
                if !whole {
                    // The table's own wording for a value no item or range admits.
                    v.check_value(value).map_err(|e| e.to_string())?;
                    return Err(format!("{} = {value} is not a whole number", v.name));
                }
                self.instance.set(&[vr], &[value as i32], "Integer", Value::Integer)
            }
        }
        .map_err(message)
    }

    /// Initialises at t = 0 with stop time `stop_time`, then steps every
    /// `interval` as fmpy does (communication point n·interval, the last step
    /// cut to the stop time), reading the Real variables `outputs` (value
    /// references) at t = 0 and after every step.
    pub fn run(&mut self, stop_time: f64, interval: f64, outputs: &[u32]) -> Result<Series, String> {
        if self.ran {
            return Err("the session has run already; simulate again in a new session".to_string());
        }
        if !(interval > 0.0 && interval.is_finite()) {
            return Err(format!("the output interval {interval} s must be finite and > 0"));
        }
        if !(stop_time.is_finite() && stop_time > 0.0) {
            return Err(format!("the stop time {stop_time} s must be finite and > 0"));
        }
        let steps = (stop_time / interval).ceil();
        // The result is held twice for a moment (here and in the export's buffer): 20 million
        // values are 160 MB each, well inside wasm32's 4 GB, so an allocation cannot fail.
        let values = (steps + 1.0) * (outputs.len() + 1) as f64;
        if values > MAX_VALUES {
            return Err(format!(
                "{stop_time} s at {interval} s with {} outputs is {values} values; the explorer keeps to {MAX_VALUES}",
                outputs.len()
            ));
        }
        self.ran = true;
        let inst = &mut self.instance;
        inst.setup_experiment(0.0, Some(stop_time)).map_err(message)?;
        inst.enter_initialization_mode().map_err(message)?;
        inst.exit_initialization_mode().map_err(message)?;
        let n = steps as usize + 1;
        let mut series = Series {
            time: Vec::with_capacity(n),
            values: vec![Vec::with_capacity(n); outputs.len()],
        };
        let mut row = vec![0.0; outputs.len()];
        let mut record = |inst: &mut Instance, t: f64, row: &mut Vec<f64>| -> Result<(), String> {
            inst.get_real(outputs, row).map_err(message)?;
            series.time.push(t);
            for (column, &x) in series.values.iter_mut().zip(row.iter()) {
                column.push(x);
            }
            Ok(())
        };
        let mut t = 0.0;
        record(inst, t, &mut row)?;
        let mut k = 0u64;
        while !(t > stop_time || isclose(t, stop_time)) {
            let mut next = (k + 1) as f64 * interval;
            if next > stop_time && !isclose(next, stop_time) {
                next = stop_time;
            }
            inst.do_step(t, next - t).map_err(message)?;
            t = next;
            k += 1;
            record(inst, t, &mut row)?;
        }
        Ok(series)
    }

    /// The battery transmissibility |T_b(f)| (road-referenced, docs/linear-analysis.md)
    /// of the configuration as set, at each of `frequencies` [Hz].
    ///
    /// Passive and bolted: the linear model at the `current` parameter, as the
    /// FMU's modes. Semi-active: the linearisation about static equilibrium,
    /// where the clipped on-off law's argument (F_c/2 − F_i)·F_i is of second
    /// order in the motion, so the command stays at its rest value I_max/2 =
    /// 1 A on both coils: the passive car at 1 A. It describes motions whose
    /// mount forces stay below about √ε_H; larger ones switch the coils
    /// between 0 and 2 A. External commands have no transmissibility of their own.
    pub fn transmissibility(&self, frequencies: &[f64]) -> Result<Vec<f64>, String> {
        let p = self.instance.parameters();
        p.check().map_err(|e| e.to_string())?;
        let mut car = p.half_car();
        match p.control {
            ControlMode::Passive => {}
            ControlMode::SemiActive => {
                let rest = 0.5 * I_MAX;
                car.current = rest;
                car.mre = [p.parameter_set.at_current(rest); 2];
            }
            ControlMode::External => {
                return Err(
                    "control.mode = external: the coil currents come from the inputs, so the \
                            configuration has no transmissibility of its own"
                        .to_string(),
                )
            }
        }
        frequencies
            .iter()
            .map(|&f| {
                if !(f.is_finite() && f >= 0.0) {
                    return Err(format!("the frequency {f} Hz must be finite and >= 0"));
                }
                linear::transmissibility(&car, f)
                    .map(|(road_referenced, _)| road_referenced)
                    .ok_or_else(|| format!("the linear model is singular at {f} Hz"))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_steps_are_fmpy_s_communication_points() {
        let mut s = Session::new().unwrap();
        let out = s.run(0.01, 0.003, &[]).unwrap();
        // As Python computes them: 3 * 0.003 is 0.009000000000000001.
        assert_eq!(out.time, vec![0.0, 0.003, 2.0 * 0.003, 3.0 * 0.003, 0.01]);
    }

    #[test]
    fn a_run_too_long_to_hold_is_refused_before_it_starts() {
        let vr = |name| HALF_CAR.variables.iter().position(|v| v.name == name).unwrap() as u32;
        let outputs = [vr("battery.z"), vr("battery.a")];
        let mut s = Session::new().unwrap();
        let e = s.run(1e4, 1e-4, &outputs).unwrap_err();
        assert!(e.contains("the explorer keeps to"), "{e}");
        let out = s.run(0.01, 1e-3, &outputs);
        assert!(out.is_ok(), "{out:?}");
    }

    #[test]
    fn a_bad_value_is_refused_with_the_table_s_message() {
        let mut s = Session::new().unwrap();
        let e = s.set_by_name("mount", 3.0).unwrap_err();
        assert!(e.starts_with("mount = 3 is not one of"), "{e}");
        let e = s.set_by_name("speed", f64::NAN).unwrap_err();
        assert!(e.contains("not a finite number"), "{e}");
        assert!(s.set_by_name("no.such.variable", 1.0).is_err());
        let e = s.set_by_name("battery.z", 1.0).unwrap_err();
        assert!(e.contains("output"), "{e}");
    }

    #[test]
    fn semi_active_transmissibility_is_the_passive_car_at_the_rest_command() {
        let f = [0.5, 1.0, 3.0, 8.0];
        let mut semi = Session::new().unwrap();
        semi.set_by_name("control.mode", 2.0).unwrap();
        let mut passive = Session::new().unwrap();
        passive.set_by_name("current", 1.0).unwrap();
        assert_eq!(
            semi.transmissibility(&f).unwrap(),
            passive.transmissibility(&f).unwrap()
        );
    }
}
