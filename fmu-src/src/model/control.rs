//! Where the coil currents come from (docs/controller.md): the `current`
//! parameter, the adaptive sliding-mode controller with the clipped on-off
//! law, or external commands; and the coil's first-order lag.

use super::dual::Real;
use super::mre::{MreCoefficients, ParameterSet, I_MAX};

/// The controller's settings. All zero by `Default`: the defaults (docs/controller.md)
/// are `ModelParameters::default().gains`, the variable table's start values.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControllerGains {
    /// λ_ss [1/s]: S = ż_b + λ_ss·z_b
    pub lambda: f64,
    /// k [1/s]
    pub k: f64,
    /// Γ [m/s²]
    pub gamma: f64,
    /// φ_bl [m/s]
    pub boundary_layer: f64,
    pub sigma1: f64,
    pub sigma2: f64,
    /// ρ̂(0) = 1/(ratio·m_b)
    pub initial_mass_ratio: f64,
    /// ε_H [N²]
    pub epsilon_h: f64,
    /// τ_coil [s]
    pub coil_time_constant: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControlMode {
    /// Both coils at the `current` parameter, no lag.
    Passive,
    SemiActive,
    /// The commands come from inputs, clamped to [0, I_max].
    External,
}

impl ControlMode {
    pub fn from_value(value: i32) -> Option<Self> {
        match value {
            1 => Some(Self::Passive),
            2 => Some(Self::SemiActive),
            3 => Some(Self::External),
            _ => None,
        }
    }

    pub fn value(self) -> i32 {
        match self {
            Self::Passive => 1,
            Self::SemiActive => 2,
            Self::External => 3,
        }
    }

    /// Whether the coil currents are states (they lag their commands).
    pub fn has_coil_states(self) -> bool {
        self != Self::Passive
    }
}

/// The MRE coefficients as a function of coil current, with what does not
/// depend on the current computed once (it is evaluated in every RHS).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurrentRule {
    at_1a: MreCoefficients,
    at_2a: MreCoefficients,
    exponent: f64,
}

impl CurrentRule {
    pub fn new(set: ParameterSet) -> Self {
        let [at_1a, at_2a] = set.at_1a_and_2a();
        Self {
            at_1a,
            at_2a,
            exponent: (at_2a.alpha / at_1a.alpha).log2(),
        }
    }

    /// The current rule of docs/mre-mount.md, as [`ParameterSet::at_current`].
    #[inline]
    pub fn at<T: Real>(&self, current: T) -> MreCoefficients<T> {
        let (p1, p2) = (&self.at_1a, &self.at_2a);
        let linear = |a: f64, b: f64| (current - 1.0) * (b - a) + a;
        MreCoefficients {
            k0: linear(p1.k0, p2.k0),
            c0: linear(p1.c0, p2.c0),
            alpha: current.max_constant(0.0).powf(self.exponent) * p1.alpha,
            beta: linear(p1.beta, p2.beta),
        }
    }
}

/// What the controller computes at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControlLaw<T = f64> {
    /// S [m/s]
    pub surface: T,
    /// F_c [N], the demanded total mount force on the battery.
    pub force_demand: T,
    /// U [m/s²]
    pub u: T,
    /// φ = [ż_b, θ̇_b, z_b, θ_b]
    pub regressor: [T; 4],
}

/// The adaptive sliding-mode law for the battery motion [z_b, ż_b, θ_b, θ̇_b],
/// the estimates ρ̂ and ĝ, and the battery mass (for ρ̂'s floor).
pub fn control_law<T: Real>(
    g: &ControllerGains,
    battery: [T; 4],
    rho_hat: T,
    g_hat: &[T; 4],
    m_b: f64,
) -> ControlLaw<T> {
    let [zb, vb, thb, wb] = battery;
    let surface = vb + zb * g.lambda;
    let regressor = [vb, wb, zb, thb];
    // Summed from -0.0 as std's f64 Sum does, so the f64 result is unchanged.
    let adaptive = g_hat
        .iter()
        .zip(&regressor)
        .fold(T::constant(-0.0), |sum, (a, b)| sum + *a * *b);
    let u = surface * g.k + adaptive + vb * g.lambda + (surface / g.boundary_layer).tanh() * g.gamma;
    let rho = rho_hat.max_constant(rho_floor(m_b));
    ControlLaw {
        surface,
        force_demand: -u / rho,
        u,
        regressor,
    }
}

/// ρ̂ is kept at or above 0.2/m_b (docs/controller.md).
pub fn rho_floor(m_b: f64) -> f64 {
    0.2 / m_b
}

/// ρ̂' and ĝ' (docs/controller.md, with the stabilising sign); ρ̂ stops
/// at its floor rather than cross it.
pub fn adaptation<T: Real>(g: &ControllerGains, law: &ControlLaw<T>, rho_hat: T, m_b: f64) -> (T, [T; 4]) {
    let floor = rho_floor(m_b);
    let mut rho_dot = law.surface * -g.sigma1 * law.u / rho_hat.max_constant(floor);
    if rho_hat.re() <= floor && rho_dot.re() < 0.0 {
        rho_dot = T::constant(0.0);
    }
    (rho_dot, law.regressor.map(|phi| law.surface * g.sigma2 * phi))
}

/// The clipped on-off law, smoothed: I_max·H((F_c/2 − F_i)·F_i) with
/// H(u) = (1 + tanh(u/ε_H))/2.
pub fn on_off_command<T: Real>(g: &ControllerGains, force_demand: T, mount_force: T) -> T {
    let u = (force_demand * 0.5 - mount_force) * mount_force;
    ((u / g.epsilon_h).tanh() + 1.0) * (I_MAX * 0.5)
}

/// An external command clamped to what the coil driver can deliver.
pub fn clamp_command<T: Real>(command: T) -> T {
    let c = command.re();
    // NaN fails every comparison: it is clamped to 0 A with the negative values.
    if c.is_nan() || c < 0.0 {
        T::constant(0.0)
    } else if c > I_MAX {
        T::constant(I_MAX)
    } else {
        command
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rule_matches_the_parameter_set() {
        for set in [ParameterSet::Optimized, ParameterSet::Yu2016, ParameterSet::PaperUnits] {
            let rule = CurrentRule::new(set);
            for i in [0.0, 0.3, 1.0, 1.7, 2.0] {
                let (a, b) = (rule.at(i), set.at_current(i));
                for (x, y) in [(a.k0, b.k0), (a.c0, b.c0), (a.alpha, b.alpha), (a.beta, b.beta)] {
                    // Measured: equal; a few ulps allowed.
                    assert!((x - y).abs() <= 1e-15 * y.abs().max(1.0), "{set:?} {i}: {x} vs {y}");
                }
            }
        }
    }

    #[test]
    fn on_off_is_i_max_exactly_when_the_demand_is_in_the_force_direction() {
        let g = crate::model::ModelParameters::default().gains;
        // F_c/2 = 50 N, F_i = 20 N: u = 600 N² > 0.
        assert!(on_off_command(&g, 100.0, 20.0) > 0.5 * I_MAX);
        assert!(on_off_command(&g, 100.0, -20.0) < 0.5 * I_MAX);
        assert!((on_off_command(&g, 1e4, 100.0) - I_MAX).abs() < 1e-12);
        assert!(on_off_command(&g, -1e4, 100.0).abs() < 1e-12);
        assert_eq!(clamp_command(5.0), I_MAX);
        assert_eq!(clamp_command(-1.0), 0.0);
    }

    #[test]
    fn rho_hat_does_not_cross_its_floor() {
        let g = ControllerGains {
            sigma1: 1.0,
            ..crate::model::ModelParameters::default().gains
        };
        let m_b = 200.0;
        let law = ControlLaw {
            surface: 1.0,
            u: 1.0,
            ..Default::default()
        };
        let (rho_dot, _) = adaptation(&g, &law, rho_floor(m_b), m_b);
        assert_eq!(rho_dot, 0.0);
        let (rho_dot, _) = adaptation(&g, &law, 1.0, m_b);
        assert!(rho_dot < 0.0);
    }
}
