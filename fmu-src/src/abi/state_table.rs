//! What the state machines of both standards share: a standard's table is
//! one [`Row`] per function that takes an instance (the modes in which each
//! interface may call it, and the interface it belongs to if only one),
//! and [`standard!`] declares the function enum and the [`Standard`] impl
//! from the list of functions, the rows and the names of the modes. The
//! rows themselves are each standard's own (fmi2/state.rs, fmi3/state.rs).

use crate::instance::{Interface, Mode};

/// The modes (bits of [`Mode::bit`]) in which one function may be called,
/// per interface.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Row {
    pub model_exchange: u32,
    pub co_simulation: u32,
    /// The interface the function belongs to, if only one: a call from the
    /// other is refused with a message that says so.
    pub only: Option<Interface>,
}

impl Row {
    /// A function of both interfaces.
    pub const fn both(model_exchange: u32, co_simulation: u32) -> Row {
        Row {
            model_exchange,
            co_simulation,
            only: None,
        }
    }

    /// A function of Model Exchange only.
    pub const fn model_exchange(modes: u32) -> Row {
        Row {
            model_exchange: modes,
            co_simulation: 0,
            only: Some(Interface::ModelExchange),
        }
    }

    /// A function of Co-Simulation only.
    pub const fn co_simulation(modes: u32) -> Row {
        Row {
            model_exchange: 0,
            co_simulation: modes,
            only: Some(Interface::CoSimulation),
        }
    }

    /// Whether an instance of `interface` in `mode` may make the call.
    #[inline(always)]
    pub fn allows(&self, interface: Interface, mode: Mode) -> bool {
        let modes = match interface {
            Interface::ModelExchange => self.model_exchange,
            Interface::CoSimulation => self.co_simulation,
        };
        modes & mode.bit() != 0
    }
}

/// What the common call frame (frame.rs) needs to know of a standard. The
/// impl is written by [`standard!`].
pub trait Standard {
    /// The standard's functions that take an instance.
    type Function: Copy;
    /// One row per function, in the order of the enum.
    const TABLE: &'static [Row];
    /// The standard's names of the modes, in the order of [`Mode::ALL`].
    const MODE_NAMES: [&'static str; Mode::ALL.len()];
    /// The function's position in the enum (and in [`Standard::TABLE`]).
    fn index(function: Self::Function) -> usize;
    fn name(function: Self::Function) -> &'static str;

    /// The interface a function belongs to, if only one.
    fn interface_of(function: Self::Function) -> Option<Interface> {
        Self::TABLE.get(Self::index(function)).and_then(|row| row.only)
    }

    /// Whether `function` may be called on an instance of `interface` in `mode`.
    #[inline(always)]
    fn allowed(function: Self::Function, interface: Interface, mode: Mode) -> bool {
        Self::TABLE
            .get(Self::index(function))
            .is_some_and(|row| row.allows(interface, mode))
    }

    /// The standard's name of a state, for messages.
    fn mode_name(mode: Mode) -> &'static str {
        Self::MODE_NAMES[mode as usize]
    }
}

/// Declares a standard's function enum (`Function`, with `ALL` and `name`,
/// which is the prefix and the variant's name) and its [`Standard`] impl on
/// `$standard`, whose table is `$row` of each function.
macro_rules! standard {
    ($standard:ident, $prefix:literal, rows: $row:ident, mode_names: $mode_names:expr; $($f:ident),* $(,)?) => {
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum Function {
            $($f),*
        }

        impl Function {
            pub const ALL: &'static [Function] = &[$(Function::$f),*];

            pub fn name(self) -> &'static str {
                match self {
                    $(Function::$f => concat!($prefix, stringify!($f))),*
                }
            }
        }

        impl $crate::abi::state_table::Standard for $standard {
            type Function = Function;
            const TABLE: &'static [$crate::abi::state_table::Row] = &[$($row(Function::$f)),*];
            const MODE_NAMES: [&'static str; $crate::instance::Mode::ALL.len()] = $mode_names;

            #[inline(always)]
            fn index(function: Function) -> usize {
                function as usize
            }

            fn name(function: Function) -> &'static str {
                function.name()
            }
        }
    };
}
pub(crate) use standard;

/// Checks a standard's function enum: `count` functions, in table order,
/// each named `prefix` and its variant, no name twice.
#[cfg(test)]
pub fn check_names<S: Standard>(all: &[S::Function], prefix: &str, count: usize) {
    assert_eq!(all.len(), count);
    assert_eq!(S::TABLE.len(), count);
    let mut names = std::collections::HashSet::new();
    for (i, &f) in all.iter().enumerate() {
        assert_eq!(S::index(f), i);
        assert!(S::name(f).starts_with(prefix), "{}", S::name(f));
        assert!(names.insert(S::name(f)), "{} twice", S::name(f));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::mode_bits::*;

    #[test]
    fn a_row_allows_exactly_its_modes_and_only_its_interface() {
        let row = Row::model_exchange(EVENT | CONT);
        for mode in Mode::ALL {
            let expected = matches!(mode, Mode::EventMode | Mode::ContinuousTimeMode);
            assert_eq!(row.allows(Interface::ModelExchange, mode), expected, "{mode:?}");
            assert!(!row.allows(Interface::CoSimulation, mode), "{mode:?}");
        }
        assert_eq!(row.only, Some(Interface::ModelExchange));
        let row = Row::both(INST, STEP);
        assert!(row.allows(Interface::ModelExchange, Mode::Instantiated));
        assert!(!row.allows(Interface::CoSimulation, Mode::Instantiated));
        assert!(row.allows(Interface::CoSimulation, Mode::StepMode));
        assert_eq!(row.only, None);
    }
}
