//! The continuous states of an FMU as its host sees them: the state vector
//! in the order of `<ModelStructure><Derivatives>`, mapped onto the model's
//! fixed internal layout (model/half_car.rs), and their nominal values.

use crate::binding;
use crate::error::Error;
use crate::model::half_car::{State, N_STATES};
use model_description::{ModelInterface, ModelKind, BODY, FULL_BODY, FULL_CAR, HALF_CAR, N_MODELS, PACK, PACK4};

/// Position k of the host's state vector is internal state `index[k]`.
#[derive(Debug, Clone, Copy)]
pub struct StateMap {
    len: usize,
    index: [usize; N_STATES],
    nominal: [f64; N_STATES],
    /// The permutation as straight-line code for this model (a host's
    /// solver moves a state vector through it at every right-hand side).
    scatter: fn(&[f64], &mut State) -> bool,
    gather: fn(&State, &mut [f64]) -> bool,
}

/// The internal indices of a model's states in the host's order (that of
/// the derivatives in the table), and how many: evaluated at compile time.
const fn host_order(model: &ModelInterface) -> ([usize; N_STATES], usize) {
    let mut index = [usize::MAX; N_STATES];
    let (mut len, mut k) = (0, 0);
    while k < model.variables.len() {
        if let Some(state) = model.variables[k].derivative {
            // An unwired state, or too many, leaves an index out of range:
            // the assertion below stops the build.
            if len < N_STATES {
                index[len] = match binding::state_index(state) {
                    Some(i) => i,
                    None => usize::MAX,
                };
            }
            len += 1;
        }
        k += 1;
    }
    (index, len)
}

/// In the order of ModelKind: HalfCar, Pack, Body, FullCar, Pack4, FullBody.
const ORDERS: [([usize; N_STATES], usize); N_MODELS] = [
    host_order(&HALF_CAR),
    host_order(&PACK),
    host_order(&BODY),
    host_order(&FULL_CAR),
    host_order(&PACK4),
    host_order(&FULL_BODY),
];

const fn orders_are_valid() -> bool {
    let mut m = 0;
    while m < ORDERS.len() {
        let (index, len) = ORDERS[m];
        if len > N_STATES {
            return false;
        }
        let mut k = 0;
        while k < len {
            if index[k] >= N_STATES {
                return false;
            }
            k += 1;
        }
        m += 1;
    }
    true
}
const _: () = assert!(
    orders_are_valid(),
    "a model declares a state that is not wired to the internal layout"
);

/// Whether every value is finite, without a branch per value (the hot
/// path of a host's solver; the index of the first bad value is looked up
/// only when there is one). On the bits: a value is infinite or NaN when its
/// exponent field is all ones, and exactly then adding 1 to that field
/// carries into the sign bit; or-ing the results keeps any such carry. Three
/// integer operations per value, two values per SSE2 instruction.
fn all_finite(x: &[f64]) -> bool {
    const MAGNITUDE: u64 = !(1 << 63);
    const EXPONENT_ONE: u64 = 1 << 52;
    let carries = x
        .iter()
        .fold(0u64, |acc, v| acc | ((v.to_bits() & MAGNITUDE) + EXPONENT_ONE));
    carries >> 63 == 0
}

/// With the model a constant, the loops unroll into moves between fixed
/// slots (no index table, no bounds check per value) and a finiteness test
/// of fixed length. Nothing is written unless all nx values are finite.
fn scatter_model<const M: usize>(x: &[f64], y: &mut State) -> bool {
    let (index, len) = ORDERS[M];
    let Some(x) = x.get(..len) else { return false };
    if !all_finite(x) {
        return false;
    }
    for k in 0..len {
        y[index[k]] = x[k];
    }
    true
}

/// Writes nx values and says whether all of them are finite.
fn gather_model<const M: usize>(y: &State, x: &mut [f64]) -> bool {
    let (index, len) = ORDERS[M];
    let Some(x) = x.get_mut(..len) else { return false };
    for k in 0..len {
        x[k] = y[index[k]];
    }
    all_finite(x)
}

impl StateMap {
    pub fn of(model: &ModelInterface) -> Result<Self, Error> {
        type Scatter = fn(&[f64], &mut State) -> bool;
        type Gather = fn(&State, &mut [f64]) -> bool;
        let (scatter, gather, order): (Scatter, Gather, _) = match model.kind {
            ModelKind::HalfCar => (scatter_model::<0>, gather_model::<0>, ORDERS[0]),
            ModelKind::Pack => (scatter_model::<1>, gather_model::<1>, ORDERS[1]),
            ModelKind::Body => (scatter_model::<2>, gather_model::<2>, ORDERS[2]),
            ModelKind::FullCar => (scatter_model::<3>, gather_model::<3>, ORDERS[3]),
            ModelKind::Pack4 => (scatter_model::<4>, gather_model::<4>, ORDERS[4]),
            ModelKind::FullBody => (scatter_model::<5>, gather_model::<5>, ORDERS[5]),
        };
        let mut map = Self {
            len: 0,
            index: [0; N_STATES],
            nominal: [1.0; N_STATES],
            scatter,
            gather,
        };
        for (state, _) in model.states() {
            let i = binding::state_index(state.var).ok_or(Error::NotWired {
                name: state.name,
                what: "state",
            })?;
            if map.len == N_STATES {
                return Err(Error::TooManyStates {
                    model: model.identifier,
                    max: N_STATES,
                });
            }
            map.index[map.len] = i;
            map.nominal[map.len] = state.nominal.unwrap_or(1.0);
            map.len += 1;
        }
        // The compiled permutation must be the one the table declares (a
        // model built from another table than its kind's would differ).
        if order.0.get(..order.1) != Some(map.indices()) {
            return Err(Error::StateOrder(model.identifier));
        }
        Ok(map)
    }

    /// The host's state vector `x` (nx values) into the internal state `y`
    /// (the states the model does not declare are left as they are), if all
    /// are finite; false, and `y` unchanged, if not.
    #[must_use]
    pub fn scatter(&self, x: &[f64], y: &mut State) -> bool {
        (self.scatter)(x, y)
    }

    /// The internal vector `y` (state or derivative) in the host's order
    /// into `x` (nx values); whether they are all finite.
    pub fn gather(&self, y: &State, x: &mut [f64]) -> bool {
        (self.gather)(y, x)
    }

    /// The number of continuous states, nx.
    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The internal indices of the states, in the host's order.
    pub fn indices(&self) -> &[usize] {
        &self.index[..self.len]
    }

    pub fn nominals(&self) -> &[f64] {
        &self.nominal[..self.len]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_compiled_permutation_moves_each_host_state_to_its_slot_and_back() {
        for model in model_description::MODELS {
            let map = StateMap::of(model).unwrap();
            let x: Vec<f64> = (1..=map.len()).map(|k| k as f64).collect();
            let mut y = [0.0; N_STATES];
            assert!(map.scatter(&x, &mut y));
            for (k, &i) in map.indices().iter().enumerate() {
                assert_eq!(y[i], x[k], "{}: host state {k} is not in slot {i}", model.identifier);
            }
            // Every slot no state maps to stays as it was.
            let untouched = (0..N_STATES).filter(|i| !map.indices().contains(i)).count();
            assert_eq!(
                y.iter().filter(|&&v| v == 0.0).count(),
                untouched,
                "{}",
                model.identifier
            );
            let mut back = vec![0.0; map.len()];
            assert!(map.gather(&y, &mut back));
            assert_eq!(back, x, "{}", model.identifier);
        }
    }

    #[test]
    fn all_finite_finds_every_kind_of_non_finite_value_anywhere() {
        let finite = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
            1e300,
            -1e-300,
        ];
        assert!(all_finite(&finite));
        assert!(all_finite(&[]));
        for bad in [
            f64::NAN,
            -f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::from_bits(0x7ff0_0000_0000_0001),
            f64::from_bits(0xfff8_dead_beef_0000),
        ] {
            for k in 0..=finite.len() {
                let mut x = finite.to_vec();
                x.insert(k, bad);
                assert!(!all_finite(&x), "{bad} at {k} passed");
            }
        }
    }
}
