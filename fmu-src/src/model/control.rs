//! Where the coil currents come from (docs/controller.md): the `current`
//! parameter, the adaptive sliding-mode controller with the clipped on-off
//! law, or external commands; and the coil's first-order lag.

use super::dual::Real;
use super::math;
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
    /// Which adaptation law drives ρ̂ and ĝ.
    pub adaptation: Adaptation,
    /// σ_ℓ [1/s]: the leakage rate of the robust law.
    pub leakage: f64,
}

/// The adaptation law of ρ̂ and ĝ (docs/controller.md, "Adaptation").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Adaptation {
    /// The paper's gradient law (Eq. 46–47, with the stabilising sign of ρ̂'):
    /// under a persistent disturbance its estimates drift without bound.
    #[default]
    Paper,
    /// The paper's law with σ-modification: a leakage σ_ℓ pulls each
    /// estimate towards its initial value, so it stays bounded.
    Leakage,
}

impl Adaptation {
    pub fn from_value(value: i32) -> Option<Self> {
        match value {
            1 => Some(Self::Paper),
            2 => Some(Self::Leakage),
            _ => None,
        }
    }

    pub fn value(self) -> i32 {
        match self {
            Self::Paper => 1,
            Self::Leakage => 2,
        }
    }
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
            exponent: math::log2(at_2a.alpha / at_1a.alpha),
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
    /// ĝ, the estimates the law was computed with (the leakage acts on them).
    pub estimates: [T; 4],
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
        estimates: *g_hat,
    }
}

/// ρ̂ is kept at or above 0.2/m_b (docs/controller.md).
pub fn rho_floor(m_b: f64) -> f64 {
    0.2 / m_b
}

/// ρ̂' and ĝ' (docs/controller.md, with the stabilising sign); ρ̂ stops
/// at its floor rather than cross it. The robust law adds the leakage
/// −σ_ℓ·(ρ̂ − ρ̂(0)) and −σ_ℓ·ĝ (ĝ(0) = 0).
pub fn adaptation<T: Real>(g: &ControllerGains, law: &ControlLaw<T>, rho_hat: T, m_b: f64) -> (T, [T; 4]) {
    let floor = rho_floor(m_b);
    let mut rho_dot = law.surface * -g.sigma1 * law.u / rho_hat.max_constant(floor);
    let mut g_dot = law.regressor.map(|phi| law.surface * g.sigma2 * phi);
    if g.adaptation == Adaptation::Leakage {
        let rho_0 = 1.0 / (g.initial_mass_ratio * m_b);
        rho_dot = rho_dot - (rho_hat - rho_0) * g.leakage;
        let g_hat = law.estimates;
        for (rate, estimate) in g_dot.iter_mut().zip(g_hat) {
            *rate = *rate - estimate * g.leakage;
        }
    }
    if rho_hat.re() <= floor && rho_dot.re() < 0.0 {
        rho_dot = T::constant(0.0);
    }
    (rho_dot, g_dot)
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

    fn leaky_gains() -> ControllerGains {
        ControllerGains {
            adaptation: Adaptation::Leakage,
            leakage: 0.1,
            ..crate::model::ModelParameters::default().gains
        }
    }

    #[test]
    fn leakage_pulls_the_estimates_towards_their_initial_values() {
        let g = leaky_gains();
        let m_b = 200.0;
        let rho_0 = 1.0 / (g.initial_mass_ratio * m_b);
        // No surface error: only the leakage acts, −σ_ℓ·ĝ and −σ_ℓ·(ρ̂ − ρ̂(0)).
        let law = ControlLaw {
            estimates: [2.0, -3.0, 0.5, 0.0],
            ..Default::default()
        };
        let (rho_dot, g_dot) = adaptation(&g, &law, 2.0 * rho_0, m_b);
        for (rate, expected) in g_dot.iter().zip([-0.2, 0.3, -0.05, 0.0]) {
            assert!((rate - expected).abs() <= 1e-15, "{g_dot:?}");
        }
        assert!((rho_dot + 0.1 * rho_0).abs() <= 1e-18, "{rho_dot}");
        // The paper's law, same point: nothing moves.
        let paper = ControllerGains {
            adaptation: Adaptation::Paper,
            ..g
        };
        assert_eq!(adaptation(&paper, &law, 2.0 * rho_0, m_b), (0.0, [0.0; 4]));
    }

    #[test]
    fn with_leakage_a_persistent_excitation_leaves_the_estimates_bounded() {
        // S·φ_1 = ż_b·S has a positive mean under any excitation: the paper's ĝ_1
        // grows by σ_2·mean(S·φ_1) per second, the leaky one settles at σ_2·mean/σ_ℓ.
        let m_b = 200.0;
        let (dt, steps) = (1e-3, 400_000);
        let run = |g: &ControllerGains| {
            let (mut rho, mut g_hat) = (1.0 / (g.initial_mass_ratio * m_b), [0.0; 4]);
            for n in 0..steps {
                let t = n as f64 * dt;
                let (s, c) = (t * 20.0).sin_cos();
                let battery = [0.005 * s, 0.1 * c, 0.001 * s, 0.02 * c];
                let law = control_law(g, battery, rho, &g_hat, m_b);
                let (rho_dot, g_dot) = adaptation(g, &law, rho, m_b);
                rho += dt * rho_dot;
                for (x, d) in g_hat.iter_mut().zip(g_dot) {
                    *x += dt * d;
                }
            }
            (rho, g_hat)
        };
        let g = leaky_gains();
        let (rho, g_hat) = run(&g);
        // mean(S·ż_b) = 0.1²/2 = 5e-3 m²/s²: the bound σ_2·5e-3/σ_ℓ = 0.05 (measured 0.0500).
        assert!((g_hat[0] - 0.05).abs() < 1e-3, "{g_hat:?}");
        assert!(rho > rho_floor(m_b) && rho < 2.0 / m_b, "{rho}");
        let (_, drifted) = run(&ControllerGains {
            adaptation: Adaptation::Paper,
            ..g
        });
        // The paper's law over the same 400 s: 5e-3·400 = 2 (measured 2.00).
        assert!((drifted[0] - 2.0).abs() < 0.05, "{drifted:?}");
    }
}
