//! Validity monitors (docs/model.md, "Where the model stops being valid"): they watch
//! the elements at every accepted instant and count the episodes in which one leaves the
//! range the model is valid in. They only observe: the equations never see them.
//!
//! - tyre lift-off: the tyre's total force, its static load plus the linear tyre's
//!   dynamic force k_t (z_r − z_u) + c_t (ż_r − ż_u), reaches zero (the wheel would
//!   leave the road; the linear tyre pulls it down instead);
//! - suspension travel: |z_u − chassis attachment| exceeds `vehicle.suspensionTravel`;
//! - MRE deflection and rate: a pad's deflection or deflection rate leaves `mre.rangeFactor`
//!   times the range its parameter set was identified over (docs/mre-mount.md, "Identified range").
//!
//! An episode starts when an element goes outside and ends when it is back inside;
//! each start counts once (the `validity.*` outputs) and is reported once (the log).

use super::full_car::Elements4;
use super::half_car::{Elements, Mount, Subsystem};
use super::mre::ParameterSet;
use super::parameters::CarLayout;
use super::parameters::ModelParameters;
use super::tyre::TyreContact;

/// What is watched, in the order of the counters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Monitor {
    TyreLiftOff = 0,
    SuspensionTravel = 1,
    MreDeflection = 2,
    MreRate = 3,
}

pub const N_MONITORS: usize = 4;
pub const MONITORS: [Monitor; N_MONITORS] = [
    Monitor::TyreLiftOff,
    Monitor::SuspensionTravel,
    Monitor::MreDeflection,
    Monitor::MreRate,
];

/// The range over which a parameter set's pad law was identified: the test rig's loops
/// of 2 mm amplitude at 4 Hz (peak rate 2π·4 Hz·2 mm = 50.27 mm/s), in the units the set
/// reads the law in: SI for `optimized` and `yu2016`; `paper_units` takes the rig's mm
/// as m, so its law was identified over 2 m and 50.27 m/s. Returns (deflection [m],
/// rate [m/s]).
pub fn identified_range(set: ParameterSet) -> (f64, f64) {
    let (amplitude, frequency) = (2e-3, 4.0);
    let rate = 2.0 * std::f64::consts::PI * frequency * amplitude;
    match set {
        ParameterSet::Optimized | ParameterSet::Yu2016 => (amplitude, rate),
        ParameterSet::PaperUnits => (amplitude * 1e3, rate * 1e3),
    }
}

/// What the monitors watch at one instant, per side: front and rear (the half car, in the
/// first two slots) or the four corners (the full car).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Watched {
    pub tyre_deflection: [f64; 4],
    pub tyre_rate: [f64; 4],
    pub suspension_deflection: [f64; 4],
    pub mount_deflection: [f64; 4],
    pub mount_rate: [f64; 4],
}

impl Watched {
    pub fn from_half(e: &Elements) -> Self {
        let two = |a: [f64; 2]| [a[0], a[1], 0.0, 0.0];
        Self {
            tyre_deflection: two(e.tyre_deflection),
            tyre_rate: two(e.tyre_rate),
            suspension_deflection: two(e.suspension_deflection),
            mount_deflection: two(e.mount_deflection),
            mount_rate: two(e.mount_rate),
        }
    }

    pub fn from_full(e: &Elements4) -> Self {
        Self {
            tyre_deflection: e.tyre_deflection,
            tyre_rate: e.tyre_rate,
            suspension_deflection: e.suspension_deflection,
            mount_deflection: e.pad_deflection,
            mount_rate: e.pad_rate,
        }
    }
}

/// The limits of one configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// How many sides are watched: 2 (front, rear) or 4 (the corners).
    pub sides: usize,
    /// Static load of each tyre [N] (VehicleParameters::static_tyre_loads,
    /// FullCarParameters::static_tyre_loads).
    pub static_tyre_load: [f64; 4],
    pub k_t: [f64; 4],
    pub c_t: [f64; 4],
    /// Allowed |suspension deflection| [m].
    pub suspension_travel: f64,
    /// Identified |pad deflection| [m] and |pad deflection rate| [m/s].
    pub mre_deflection: f64,
    pub mre_rate: f64,
    /// Which monitors apply to this FMU and mount.
    pub watched: [bool; N_MONITORS],
    /// Whether the tyres can leave the road (tyre.contact = unilateral): lift-off is then
    /// part of the model, and its message says so.
    pub unilateral: bool,
}

impl Limits {
    pub fn of(p: &ModelParameters) -> Self {
        let v = &p.vehicle;
        let (deflection, rate) = identified_range(p.parameter_set);
        let (mre_deflection, mre_rate) = (deflection * p.mre_range_factor, rate * p.mre_range_factor);
        let wheels = p.subsystem != Subsystem::Pack;
        let mounts = p.mount == Mount::Mre && p.subsystem != Subsystem::Body;
        let bolted = p.mount == Mount::Bolted;
        let (sides, static_tyre_load, k_t, c_t) = match p.layout {
            CarLayout::Half => {
                let [f, r] = v.static_tyre_loads(bolted);
                (
                    2,
                    [f, r, 0.0, 0.0],
                    [v.k_t1, v.k_t2, 0.0, 0.0],
                    [v.c_t1, v.c_t2, 0.0, 0.0],
                )
            }
            CarLayout::Full => {
                let full = p.full_car_parameters();
                let corners = full.corners();
                (
                    4,
                    full.static_tyre_loads(bolted),
                    corners.map(|c| c.k_t),
                    corners.map(|c| c.c_t),
                )
            }
        };
        Self {
            sides,
            static_tyre_load,
            k_t,
            c_t,
            suspension_travel: v.suspension_travel,
            mre_deflection,
            mre_rate,
            watched: [wheels, wheels, mounts, mounts],
            unilateral: p.tyre_contact == TyreContact::Unilateral,
        }
    }

    /// The value monitor `m` watches on side `i` and whether it is outside its range.
    fn check(&self, m: Monitor, i: usize, e: &Watched) -> (f64, bool) {
        match m {
            Monitor::TyreLiftOff => {
                // The linear tyre's force, not e.tyre_force (a contact model may clamp that).
                let total =
                    self.static_tyre_load[i] + self.k_t[i] * e.tyre_deflection[i] + self.c_t[i] * e.tyre_rate[i];
                (total, total <= 0.0)
            }
            Monitor::SuspensionTravel => {
                let x = e.suspension_deflection[i];
                (x, x.abs() > self.suspension_travel)
            }
            Monitor::MreDeflection => {
                let x = e.mount_deflection[i];
                (x, x.abs() > self.mre_deflection)
            }
            Monitor::MreRate => {
                let x = e.mount_rate[i];
                (x, x.abs() > self.mre_rate)
            }
        }
    }

    fn limit(&self, m: Monitor) -> f64 {
        match m {
            Monitor::TyreLiftOff => 0.0,
            Monitor::SuspensionTravel => self.suspension_travel,
            Monitor::MreDeflection => self.mre_deflection,
            Monitor::MreRate => self.mre_rate,
        }
    }
}

/// The start of an episode: when, where, the value and the limit it crossed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Episode {
    pub monitor: Monitor,
    /// 0 front, 1 rear (the half car); the corner in corner order (the full car).
    pub side: usize,
    /// How many sides the car has (Limits::sides).
    pub sides: usize,
    pub time: f64,
    pub value: f64,
    pub limit: f64,
    /// The last episode of its monitor that is logged (LOGGED_PER_MONITOR).
    pub last_logged: bool,
    /// The tyres can leave the road (Limits::unilateral).
    pub unilateral: bool,
}

impl Episode {
    #[cfg(test)]
    fn message_with(&self, unilateral: bool) -> String {
        Episode { unilateral, ..*self }.message()
    }

    /// The log message: time, element, value against its limit, with units.
    pub fn message(&self) -> String {
        let text = self.what();
        if self.last_logged {
            format!("{text}; further episodes of this kind are counted, not logged")
        } else {
            text
        }
    }

    fn what(&self) -> String {
        let side = if self.sides == 4 {
            ["front-left", "front-right", "rear-left", "rear-right"][self.side.min(3)]
        } else {
            ["front", "rear"][self.side.min(1)]
        };
        let t = self.time;
        // The full car's corners each have a pad; the half car's ends a mount (two pads).
        let pad = if self.sides == 4 { "pad" } else { "mount" };
        match self.monitor {
            Monitor::TyreLiftOff if self.unilateral => format!(
                "t = {t:.6} s: the {side} wheel leaves the road: its total force (static load plus the linear \
                 tyre's force) is {:.1} N <= 0 N; the unilateral tyre (tyre.contact) lets it hop \
                 (validity.tyreLiftOff)",
                self.value
            ),
            Monitor::TyreLiftOff => format!(
                "t = {t:.6} s: the {side} tyre lifts off: its total force (static load plus the linear tyre's \
                 force) is {:.1} N <= 0 N; the linear tyre holds the wheel on the road, so the results are \
                 not physical from here (validity.tyreLiftOff)",
                self.value
            ),
            Monitor::SuspensionTravel => format!(
                "t = {t:.6} s: the {side} suspension deflection {:.1} mm exceeds the travel limit +/-{:.1} mm \
                 (vehicle.suspensionTravel; validity.suspensionTravel)",
                self.value * 1e3,
                self.limit * 1e3
            ),
            Monitor::MreDeflection => format!(
                "t = {t:.6} s: the {side} MRE {pad}'s deflection {:.3} mm is outside +/-{:.3} mm, mre.rangeFactor \
                 times the range its parameter set was identified over (validity.mreDeflection)",
                self.value * 1e3,
                self.limit * 1e3
            ),
            Monitor::MreRate => format!(
                "t = {t:.6} s: the {side} MRE {pad}'s deflection rate {:.1} mm/s is outside +/-{:.1} mm/s, \
                 mre.rangeFactor times the range its parameter set was identified over (validity.mreRate)",
                self.value * 1e3,
                self.limit * 1e3
            ),
        }
    }
}

/// Episode starts kept for the log between two drains; more in one call are counted
/// but reported as a number.
const LOG_CAPACITY: usize = 8;
/// Episodes logged per monitor and instance: a rough road makes one per cycle, and a
/// sweep of thousands of cases needs the counts, not thousands of lines.
pub const LOGGED_PER_MONITOR: u32 = 20;

/// The monitors' state: which elements are outside, the counts shown, the counts
/// detected but not yet shown (Model Exchange shows them at the next event), and the
/// episodes not yet logged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Monitors {
    limits: Limits,
    outside: [[bool; 4]; N_MONITORS],
    counts: [u32; N_MONITORS],
    pending: [u32; N_MONITORS],
    log: [Option<Episode>; LOG_CAPACITY],
    n_log: usize,
    unlogged: u32,
    /// Episodes logged so far, per monitor.
    logged: [u32; N_MONITORS],
}

impl Monitors {
    pub fn new(limits: Limits) -> Self {
        Self {
            limits,
            outside: [[false; 4]; N_MONITORS],
            counts: [0; N_MONITORS],
            pending: [0; N_MONITORS],
            log: [None; LOG_CAPACITY],
            n_log: 0,
            unlogged: 0,
            logged: [0; N_MONITORS],
        }
    }

    /// Watches the elements `e` at the accepted instant `t`. Returns whether an episode
    /// started (its count is pending until [`Monitors::commit`]).
    pub fn observe(&mut self, t: f64, e: &Watched) -> bool {
        let mut started = false;
        for m in MONITORS {
            let k = m as usize;
            if !self.limits.watched[k] {
                continue;
            }
            for i in 0..self.limits.sides {
                let (value, out) = self.limits.check(m, i, e);
                if out && !self.outside[k][i] {
                    started = true;
                    self.pending[k] = self.pending[k].saturating_add(1);
                    if self.logged[k] >= LOGGED_PER_MONITOR {
                        self.outside[k][i] = out;
                        continue;
                    }
                    self.logged[k] += 1;
                    let episode = Episode {
                        monitor: m,
                        side: i,
                        sides: self.limits.sides,
                        time: t,
                        value,
                        limit: self.limits.limit(m),
                        last_logged: self.logged[k] == LOGGED_PER_MONITOR,
                        unilateral: self.limits.unilateral,
                    };
                    match self.log.get_mut(self.n_log) {
                        Some(slot) => {
                            *slot = Some(episode);
                            self.n_log += 1;
                        }
                        None => self.unlogged = self.unlogged.saturating_add(1),
                    }
                }
                self.outside[k][i] = out;
            }
        }
        started
    }

    /// The pending episodes join the counts shown.
    pub fn commit(&mut self) {
        for (c, p) in self.counts.iter_mut().zip(self.pending.iter_mut()) {
            *c = c.saturating_add(*p);
            *p = 0;
        }
    }

    /// Whether episodes are detected but not yet in the counts.
    pub fn has_pending(&self) -> bool {
        self.pending.iter().any(|&p| p > 0)
    }

    /// The count of episodes shown for monitor `m`.
    pub fn count(&self, m: Monitor) -> u32 {
        self.counts[m as usize]
    }

    /// Whether any episode is waiting to be logged (cheap: checked after every step).
    pub fn has_unlogged(&self) -> bool {
        self.n_log > 0 || self.unlogged > 0
    }

    /// The episodes not yet logged, and how many more started than the buffer kept;
    /// empties the buffer.
    pub fn drain_log(&mut self) -> (Vec<Episode>, u32) {
        let episodes = self.log[..self.n_log].iter().flatten().copied().collect();
        let more = self.unlogged;
        self.n_log = 0;
        self.unlogged = 0;
        (episodes, more)
    }

    /// What evolves, as numbers (part of an FMU state).
    pub fn save(&self, out: &mut Vec<f64>) {
        for k in 0..N_MONITORS {
            out.extend(self.outside[k].map(|o| f64::from(u8::from(o))));
            out.extend([f64::from(self.counts[k]), f64::from(self.pending[k])]);
        }
    }

    /// The inverse of [`Monitors::save`]; None for a value that is not a flag or a count.
    pub fn restore(limits: Limits, values: &mut impl Iterator<Item = f64>) -> Option<Self> {
        let mut m = Self::new(limits);
        let flag = |x: f64| (x == 0.0 || x == 1.0).then_some(x == 1.0);
        let count = |x: f64| (x.fract() == 0.0 && (0.0..=f64::from(u32::MAX)).contains(&x)).then_some(x as u32);
        for k in 0..N_MONITORS {
            for o in m.outside[k].iter_mut() {
                *o = flag(values.next()?)?;
            }
            m.counts[k] = count(values.next()?)?;
            m.pending[k] = count(values.next()?)?;
        }
        Some(m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> Limits {
        Limits::of(&ModelParameters::default())
    }

    #[test]
    fn the_identified_range_is_the_rigs_2_mm_at_4_hz() {
        let (x, v) = identified_range(ParameterSet::Optimized);
        assert_eq!(x, 2e-3);
        assert!((v - 0.050_265).abs() < 1e-6, "{v}");
        assert_eq!(identified_range(ParameterSet::PaperUnits).0, 2.0);
    }

    #[test]
    fn an_episode_counts_once_until_the_element_is_back_inside() {
        let mut m = Monitors::new(limits());
        let mut e = Elements::default();
        assert!(!m.observe(0.0, &Watched::from_half(&e)));
        // Front tyre: static load 4 426.5 N, k_t1 = 90 kN/m: lift-off below -49.2 mm.
        e.tyre_deflection[0] = -0.05;
        assert!(m.observe(0.1, &Watched::from_half(&e)));
        assert!(!m.observe(0.2, &Watched::from_half(&e)), "still the same episode");
        assert_eq!(m.count(Monitor::TyreLiftOff), 0, "pending until committed");
        m.commit();
        assert_eq!(m.count(Monitor::TyreLiftOff), 1);
        e.tyre_deflection[0] = -0.04;
        assert!(!m.observe(0.3, &Watched::from_half(&e)));
        e.tyre_deflection[0] = -0.06;
        assert!(m.observe(0.4, &Watched::from_half(&e)), "a second hop");
        m.commit();
        assert_eq!(m.count(Monitor::TyreLiftOff), 2);
        let (log, more) = m.drain_log();
        assert_eq!((log.len(), more), (2, 0));
        assert_eq!((log[1].time, log[1].side, log[1].limit), (0.4, 0, 0.0));
        assert!((log[1].value - (4426.5 - 5400.0)).abs() < 0.1, "{}", log[1].value);
        assert!(
            log[1].message().contains("front tyre lifts off"),
            "{}",
            log[1].message()
        );
        assert!(!m.has_unlogged());
        // With the unilateral tyre the hop is part of the model: the message says so.
        let unilateral = log[1].message_with(true);
        assert!(unilateral.contains("front wheel leaves the road") && !unilateral.contains("not physical"));
    }

    #[test]
    fn each_monitor_watches_its_element_and_limit() {
        let mut m = Monitors::new(limits());
        let mut e = Elements::default();
        e.suspension_deflection[1] = 0.0999;
        e.mount_deflection[0] = 5.99e-3;
        e.mount_rate[1] = -0.15;
        assert!(
            !m.observe(0.0, &Watched::from_half(&e)),
            "inside: 0.1 m travel, 3 x 2 mm and 3 x 50.3 mm/s"
        );
        e.suspension_deflection[1] = -0.1001;
        e.mount_deflection[0] = 6.01e-3;
        e.mount_rate[1] = -0.151;
        assert!(m.observe(0.1, &Watched::from_half(&e)));
        m.commit();
        let counts = MONITORS.map(|k| m.count(k));
        assert_eq!(counts, [0, 1, 1, 1]);
    }

    #[test]
    fn the_full_car_watches_four_corners_by_name() {
        let p = crate::binding::parameters_from_table(&model_description::FULL_CAR).unwrap();
        let mut m = Monitors::new(Limits::of(&p));
        // The rear-right pad (slot 3) past 3 x 2 mm, and the front-left tyre: its corner's static
        // load is 2 213.3 N on k_t = 45 kN/m, so it lifts off below -49.2 mm.
        let mut w = Watched::default();
        w.mount_deflection[3] = 6.01e-3;
        w.tyre_deflection[0] = -0.0493;
        assert!(m.observe(0.5, &w));
        m.commit();
        assert_eq!(MONITORS.map(|k| m.count(k)), [1, 0, 1, 0]);
        let (log, _) = m.drain_log();
        let messages: Vec<String> = log.iter().map(Episode::message).collect();
        assert!(messages[0].contains("the front-left tyre lifts off"), "{messages:?}");
        assert!(
            messages[1].contains("the rear-right MRE pad's deflection 6.010 mm"),
            "{messages:?}"
        );
        // Inside again, and the mirror corner alone: a new episode on another side.
        w = Watched::default();
        assert!(!m.observe(0.6, &w));
        w.tyre_deflection[1] = -0.0493;
        assert!(m.observe(0.7, &w));
    }

    #[test]
    fn unwatched_monitors_stay_silent() {
        let p = ModelParameters {
            mount: Mount::Bolted,
            ..Default::default()
        };
        let mut m = Monitors::new(Limits::of(&p));
        let e = Elements {
            mount_deflection: [1.0; 2],
            ..Default::default()
        };
        assert!(!m.observe(0.0, &Watched::from_half(&e)), "no pads when bolted");
    }

    #[test]
    fn a_full_buffer_still_counts_and_says_how_many_it_dropped() {
        let mut m = Monitors::new(limits());
        let inside = Elements::default();
        let outside = Elements {
            suspension_deflection: [1.0; 2],
            ..Default::default()
        };
        for k in 0..6 {
            m.observe(f64::from(k), &Watched::from_half(&outside));
            m.observe(f64::from(k) + 0.5, &Watched::from_half(&inside));
        }
        m.commit();
        assert_eq!(m.count(Monitor::SuspensionTravel), 12);
        let (log, more) = m.drain_log();
        assert_eq!((log.len(), more), (LOG_CAPACITY, 12 - LOG_CAPACITY as u32));
        // After LOGGED_PER_MONITOR episodes of a monitor, the rest are counted only.
        for k in 0..30 {
            m.observe(f64::from(k), &Watched::from_half(&outside));
            m.observe(f64::from(k) + 0.5, &Watched::from_half(&inside));
            let _ = m.drain_log();
        }
        m.commit();
        assert_eq!(m.count(Monitor::SuspensionTravel), 72);
        assert_eq!(m.logged[Monitor::SuspensionTravel as usize], LOGGED_PER_MONITOR);
    }

    #[test]
    fn save_and_restore_round_trip_and_refuse_non_counts() {
        let mut m = Monitors::new(limits());
        let e = Elements {
            mount_rate: [1.0; 2],
            ..Default::default()
        };
        m.observe(0.0, &Watched::from_half(&e));
        m.commit();
        let mut saved = vec![];
        m.save(&mut saved);
        let back = Monitors::restore(limits(), &mut saved.iter().copied()).unwrap();
        assert_eq!(
            (back.outside, back.counts, back.pending),
            (m.outside, m.counts, m.pending)
        );
        saved[4] = 6.8e38;
        assert!(Monitors::restore(limits(), &mut saved.iter().copied()).is_none());
        saved[4] = 0.5;
        assert!(Monitors::restore(limits(), &mut saved.iter().copied()).is_none());
    }
}
