//! The car a simulation carries: the half car with its road (model/half_car.rs) or the full car
//! with its two tracks (model/full_car.rs, model/road/tracks.rs). Both use the same state vector
//! ([`N_STATES`] slots, each its own layout), so the integrator, the FMU states and the host's
//! state vector treat them alike; what differs is dispatched here.

use super::control::ControllerGains;
use super::full_car::{self, Drive4, FullCar};
use super::half_car::{self, Drive, HalfCar, Mount, State, Subsystem, N_STATES};
use super::mre::MreCoefficients;
use super::road::tracks::{Pieces4, RoadEvent4, Tracks, MAX_EVENTS4};
use super::road::RoadEvent;
use super::tyre::TyreContact;

// One per simulation and read on every right-hand side: kept inline, not boxed.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum Car {
    Half(HalfCar),
    Full { car: FullCar, tracks: Tracks },
}

/// The drive of either car.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AnyDrive<T = f64> {
    Half(Drive<T>),
    Full(Drive4<T>),
}

impl Car {
    pub fn half(&self) -> Option<&HalfCar> {
        match self {
            Car::Half(c) => Some(c),
            Car::Full { .. } => None,
        }
    }

    pub fn full(&self) -> Option<&FullCar> {
        match self {
            Car::Full { car, .. } => Some(car),
            Car::Half(_) => None,
        }
    }

    pub fn subsystem(&self) -> Subsystem {
        match self {
            Car::Half(c) => c.subsystem,
            Car::Full { car, .. } => car.subsystem,
        }
    }

    pub fn mount(&self) -> Mount {
        match self {
            Car::Half(c) => c.mount,
            Car::Full { car, .. } => car.mount,
        }
    }

    pub fn contact(&self) -> TyreContact {
        match self {
            Car::Half(c) => c.contact,
            Car::Full { car, .. } => car.contact,
        }
    }

    pub fn gains(&self) -> &ControllerGains {
        match self {
            Car::Half(c) => &c.gains,
            Car::Full { car, .. } => &car.gains,
        }
    }

    pub fn set_gains(&mut self, gains: ControllerGains) {
        match self {
            Car::Half(c) => c.gains = gains,
            Car::Full { car, .. } => car.gains = gains,
        }
    }

    /// Every pad's (or mount's) coefficients at the passive current `current`.
    pub fn set_current(&mut self, current: f64, coefficients: MreCoefficients) {
        match self {
            Car::Half(c) => {
                c.mre = [coefficients; 2];
                c.current = current;
            }
            Car::Full { car, .. } => {
                car.mre = [coefficients; 4];
                car.current = current;
            }
        }
    }

    /// Model Exchange keeps the bolted battery's own states (every declared state evolves).
    pub fn set_bolted_battery_states(&mut self, on: bool) {
        match self {
            Car::Half(c) => c.bolted_battery_states = on,
            Car::Full { car, .. } => car.bolted_battery_states = on,
        }
    }

    pub fn initial_state(&self) -> State {
        match self {
            Car::Half(c) => c.initial_state(),
            Car::Full { car, .. } => car.initial_state(),
        }
    }

    /// How many leading states the integrator must carry.
    pub fn active_states(&self) -> usize {
        match self {
            Car::Half(c) => c.active_states(),
            Car::Full { car, .. } => car.active_states(),
        }
    }

    /// How many tyres touch the road (the event indicators' count where there are wheels).
    pub fn tyres(&self) -> usize {
        match self {
            Car::Half(_) => 2,
            Car::Full { .. } => 4,
        }
    }

    /// The wheels' positions and velocities lead the state vector: all a contact indicator
    /// needs.
    pub fn mechanical_states(&self) -> usize {
        match self {
            Car::Half(_) => 2 * half_car::N_DOF,
            Car::Full { .. } => 2 * full_car::N_DOF,
        }
    }

    /// The name of tyre `i` in log messages.
    pub fn tyre_name(&self, i: usize) -> &'static str {
        match self {
            Car::Half(_) => ["front", "rear"].get(i).copied().unwrap_or(""),
            Car::Full { .. } => super::road::tracks::tyre_name(i),
        }
    }

    /// The output that is internal state `i`: the state itself, except the bolted battery's
    /// motion in Co-Simulation, which follows the chassis (HalfCar::battery_motion,
    /// FullCar::battery_pose).
    #[inline]
    pub fn state_output(&self, y: &State, i: usize) -> f64 {
        match self {
            Car::Half(c) if c.battery_follows_chassis() => {
                use half_car::{N_DOF, THETA_B, Z_B};
                let [z, v, theta, omega] = c.battery_motion(y);
                match i {
                    Z_B => return z,
                    THETA_B => return theta,
                    i if i == Z_B + N_DOF => return v,
                    i if i == THETA_B + N_DOF => return omega,
                    _ => {}
                }
            }
            Car::Full { car, .. } if car.battery_follows_chassis() => {
                use full_car::{N_DOF, PHI_B, THETA_B, Z_B};
                let pose = car.battery_pose(y);
                let slots = [Z_B, THETA_B, PHI_B, Z_B + N_DOF, THETA_B + N_DOF, PHI_B + N_DOF];
                if let Some(k) = slots.iter().position(|&s| s == i) {
                    return pose[k];
                }
            }
            _ => {}
        }
        y.get(i).copied().unwrap_or(f64::NAN)
    }

    /// The tyres' arrivals at the road's kinks after the start, in time order, as the full
    /// car's events (the half car's tyres 0 front, 1 rear); none without an internal road.
    pub fn road_events(&self, has_road: bool) -> ([RoadEvent4; MAX_EVENTS4], usize) {
        let mut events = [RoadEvent4::default(); MAX_EVENTS4];
        if !has_road {
            return (events, 0);
        }
        match self {
            Car::Half(c) => {
                let (half, n) = c.road.events();
                for (slot, &RoadEvent { time, tyre, what }) in events.iter_mut().zip(&half[..n]) {
                    *slot = RoadEvent4 { time, tyre, what };
                }
                (events, n)
            }
            Car::Full { tracks, .. } => tracks.events(),
        }
    }

    /// The pieces of the road the tyres start on (the half car's in the first two slots).
    pub fn initial_pieces(&self) -> Pieces4 {
        match self {
            Car::Half(c) => {
                let [front, rear] = c.road.initial_pieces();
                [front, rear, 0, 0]
            }
            Car::Full { tracks, .. } => tracks.initial_pieces(),
        }
    }

    /// When the (left) rear tyre reaches the road, after the start [s]; none at standstill.
    pub fn rear_entry_delay(&self) -> Option<f64> {
        match self {
            Car::Half(c) => c.road.rear_entry_time(),
            Car::Full { tracks, .. } => tracks.left().or(tracks.right()).and_then(|r| r.rear_entry_time()),
        }
    }
}

/// The half car's layout must fit the shared vector.
const _: () = assert!(half_car::N_HALF_STATES <= N_STATES);
