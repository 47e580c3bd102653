//! Adaptive Dormand–Prince 5(4) (Hairer, Nørsett & Wanner, "Solving ODEs I",
//! II.5) for smooth, non-stiff systems. It integrates exactly to a given end
//! time, carries its step size across calls (so small communication steps do
//! not shrink it), reuses the last stage (FSAL) until told the system
//! changed, and interpolates inside its last step (dense output), so the
//! solution between communication points costs nothing. It never allocates.

use super::math;

/// A system y' = f(t, y) with N states.
pub trait Ode<const N: usize> {
    fn rhs(&self, t: f64, y: &[f64; N], dy: &mut [f64; N]);

    /// How many leading states evolve; the rest have derivative 0 and are
    /// left out of the error norm (they would dilute it). The stage loops
    /// still run over all N: a fixed trip count lets them be unrolled and
    /// vectorised, which costs less than skipping the constant states.
    fn dimension(&self) -> usize {
        N
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    pub relative: f64,
    pub absolute: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub enum IntegratorError {
    /// The step size fell below what floating point can resolve at `t`.
    StepSizeUnderflow {
        t: f64,
        h: f64,
    },
    /// The right-hand side stayed non-finite however small the step.
    NonFinite {
        t: f64,
    },
    TooManySteps {
        t: f64,
    },
    /// A communication point outside the last step: a bug, never expected.
    NoInterpolant {
        t: f64,
    },
}

impl std::fmt::Display for IntegratorError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::StepSizeUnderflow { t, h } => write!(f, "step size underflow (h = {h:e} s) at t = {t} s"),
            Self::NonFinite { t } => write!(f, "the state became non-finite at t = {t} s"),
            Self::NoInterpolant { t } => write!(f, "internal error: no interpolant covers t = {t} s"),
            Self::TooManySteps { t } => write!(f, "more than {MAX_STEPS} internal steps in one call, at t = {t} s"),
        }
    }
}

/// Guards against an endless loop; 20 s at the default tolerance takes ~2·10⁴.
pub const MAX_STEPS: u64 = 10_000_000;

// Butcher tableau of DOPRI5.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Difference between the 5th- and the embedded 4th-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

const SAFETY: f64 = 0.9;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 5.0;

/// Counters, for benchmarks and tests.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Statistics {
    pub rhs_evaluations: u64,
    pub accepted_steps: u64,
    pub rejected_steps: u64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Dopri5<const N: usize> {
    /// Step size to try next; 0 until the first step has been chosen.
    h: f64,
    /// f(t, y) at the current point, valid while the system is unchanged.
    k1: Option<[f64; N]>,
    /// The continuous extension of the last accepted step.
    dense: Option<DenseStep<N>>,
    pub stats: Statistics,
}

impl<const N: usize> Default for Dopri5<N> {
    fn default() -> Self {
        Self {
            h: 0.0,
            k1: None,
            dense: None,
            stats: Statistics::default(),
        }
    }
}

fn error_norm<const N: usize>(n: usize, err: &[f64; N], y0: &[f64; N], y1: &[f64; N], tol: &Tolerance) -> f64 {
    let mut sum = 0.0;
    for i in 0..n {
        let scale = tol.absolute + tol.relative * y0[i].abs().max(y1[i].abs());
        let r = err[i] / scale;
        sum += r * r;
    }
    (sum / n as f64).sqrt()
}

impl<const N: usize> Dopri5<N> {
    /// Forget the cached derivative: the system changed discontinuously
    /// (new parameter, road kink, restored state). The step size is kept,
    /// and so is the interpolant of the last step: it still describes the
    /// past up to the discontinuity.
    pub fn invalidate(&mut self) {
        self.k1 = None;
    }

    /// Forget everything, as after a reset.
    pub fn restart(&mut self) {
        self.h = 0.0;
        self.k1 = None;
        self.dense = None;
    }

    /// The integrator's memory as numbers (step size, cached derivative,
    /// counters), so an FMU state can be serialised without pointers.
    pub fn save(&self, out: &mut Vec<f64>) {
        out.push(self.h);
        out.push(if self.k1.is_some() { 1.0 } else { 0.0 });
        out.extend_from_slice(&self.k1.unwrap_or([0.0; N]));
        let s = &self.stats;
        out.extend([s.rhs_evaluations, s.accepted_steps, s.rejected_steps].map(|n| n as f64));
        match &self.dense {
            Some(d) => {
                out.push(1.0);
                d.save(out);
            }
            None => out.push(0.0),
        }
    }

    /// The inverse of [`Dopri5::save`]; none if the numbers run out or are invalid.
    pub fn restore(values: &mut impl Iterator<Item = f64>) -> Option<Self> {
        let h = values.next().filter(|h| h.is_finite() && *h >= 0.0)?;
        let has_k1 = values.next()?;
        let mut k1 = [0.0; N];
        for k in k1.iter_mut() {
            *k = values.next()?;
        }
        // Counters are whole numbers below 2^53, exact as f64.
        let mut count = || {
            values
                .next()
                .filter(|n| (0.0..9.0e15).contains(n) && n.fract() == 0.0)
                .map(|n| n as u64)
        };
        let stats = Statistics {
            rhs_evaluations: count()?,
            accepted_steps: count()?,
            rejected_steps: count()?,
        };
        let k1 = match has_k1 {
            0.0 => None,
            1.0 => Some(k1),
            _ => return None,
        };
        let dense = match values.next()? {
            0.0 => None,
            1.0 => Some(DenseStep::restore(values)?),
            _ => return None,
        };
        Some(Self { h, k1, dense, stats })
    }

    /// Hairer's starting step size (algorithm of II.4).
    fn initial_step<S: Ode<N>>(
        &mut self,
        sys: &S,
        t: f64,
        y: &[f64; N],
        f0: &[f64; N],
        tol: &Tolerance,
        span: f64,
    ) -> f64 {
        let n = sys.dimension();
        let zero = [0.0; N];
        let d0 = error_norm(n, y, &zero, y, tol);
        let d1 = error_norm(n, f0, &zero, y, tol);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 }.min(span);
        let mut y1 = *y;
        for i in 0..n {
            y1[i] = y[i] + h0 * f0[i];
        }
        let mut f1 = [0.0; N];
        sys.rhs(t + h0, &y1, &mut f1);
        self.stats.rhs_evaluations = self.stats.rhs_evaluations.saturating_add(1);
        let mut df = [0.0; N];
        for i in 0..n {
            df[i] = f1[i] - f0[i];
        }
        let d2 = error_norm(n, &df, &zero, y, tol) / h0;
        let h1 = if d1.max(d2) <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            math::powf(0.01 / d1.max(d2), 0.2)
        };
        let h = (100.0 * h0).min(h1).min(span);
        // A derivative that overflows at the trial point gives h = 0; start
        // small instead and let the step control report what goes wrong.
        if h > 0.0 {
            h
        } else {
            h0
        }
    }

    /// Advances `y` from `t0` to exactly `t1`. On error `y` is unchanged.
    pub fn integrate<S: Ode<N>>(
        &mut self,
        sys: &S,
        t0: f64,
        y: &mut [f64; N],
        t1: f64,
        tol: &Tolerance,
    ) -> Result<(), IntegratorError> {
        let (mut t, mut yc) = (t0, *y);
        let mut steps = 0u64;
        while t < t1 {
            steps += 1;
            if steps > MAX_STEPS {
                return Err(IntegratorError::TooManySteps { t });
            }
            self.step(sys, &mut t, &mut yc, t1, tol)?;
        }
        *y = yc;
        Ok(())
    }

    /// Takes one accepted step from (`t`, `y`) at the step size the error
    /// control allows, but never past `t_limit` (landing on it exactly when
    /// it is within reach). Afterwards [`Dopri5::interpolate`] covers the
    /// step. On error `t` and `y` are unchanged.
    pub fn step<S: Ode<N>>(
        &mut self,
        sys: &S,
        t: &mut f64,
        y: &mut [f64; N],
        t_limit: f64,
        tol: &Tolerance,
    ) -> Result<(), IntegratorError> {
        let t0 = *t;
        let yc = *y;
        let k1 = match self.k1 {
            Some(k) => k,
            None => {
                let mut k = [0.0; N];
                sys.rhs(t0, &yc, &mut k);
                self.stats.rhs_evaluations = self.stats.rhs_evaluations.saturating_add(1);
                k
            }
        };
        if k1.iter().any(|v| !v.is_finite()) {
            return Err(IntegratorError::NonFinite { t: t0 });
        }
        if self.h <= 0.0 {
            self.h = self.initial_step(sys, t0, &yc, &k1, tol, t_limit - t0);
        }
        let (mut k2, mut k3, mut k4, mut k5, mut k6, mut k7) =
            ([0.0; N], [0.0; N], [0.0; N], [0.0; N], [0.0; N], [0.0; N]);
        // The constant trailing states ride along unchanged (derivative 0).
        let n = sys.dimension().min(N);
        // The states past `n` stay at their values: the stages work on the first n only
        // (the full car's length is the vector's, the half car uses 13 or 20 of its 30).
        let mut ys = yc;
        let mut y_new = yc;
        let mut err = [0.0; N];
        let mut rejected = 0u64;
        loop {
            if rejected > MAX_STEPS {
                return Err(IntegratorError::TooManySteps { t: t0 });
            }
            // Land exactly on t_limit; stretch a step by up to 1 % rather than leave a sliver.
            let remaining = t_limit - t0;
            let last = self.h * 1.01 >= remaining;
            let h = if last { remaining } else { self.h };
            if h <= 4.0 * f64::EPSILON * t0.abs().max(1.0) && !last {
                return Err(IntegratorError::StepSizeUnderflow { t: t0, h });
            }

            for i in 0..n {
                ys[i] = yc[i] + h * A21 * k1[i];
            }
            sys.rhs(t0 + C2 * h, &ys, &mut k2);
            for i in 0..n {
                ys[i] = yc[i] + h * (A31 * k1[i] + A32 * k2[i]);
            }
            sys.rhs(t0 + C3 * h, &ys, &mut k3);
            for i in 0..n {
                ys[i] = yc[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
            }
            sys.rhs(t0 + C4 * h, &ys, &mut k4);
            for i in 0..n {
                ys[i] = yc[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
            }
            sys.rhs(t0 + C5 * h, &ys, &mut k5);
            for i in 0..n {
                ys[i] = yc[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
            }
            let t_new = if last { t_limit } else { t0 + h };
            sys.rhs(t_new, &ys, &mut k6);
            for i in 0..n {
                y_new[i] = yc[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
            }
            sys.rhs(t_new, &y_new, &mut k7);
            self.stats.rhs_evaluations = self.stats.rhs_evaluations.saturating_add(6);
            for i in 0..n {
                err[i] = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            }
            let norm = error_norm(n, &err, &yc, &y_new, tol);

            if !norm.is_finite() {
                // Something blew up inside the step: retry much smaller.
                self.stats.rejected_steps = self.stats.rejected_steps.saturating_add(1);
                rejected += 1;
                self.h = h * MIN_FACTOR;
                if self.h <= 4.0 * f64::EPSILON * t0.abs().max(1.0) {
                    return Err(IntegratorError::NonFinite { t: t0 });
                }
                continue;
            }
            let factor = (SAFETY * math::powf(norm, -0.2)).clamp(MIN_FACTOR, MAX_FACTOR);
            if norm > 1.0 {
                self.stats.rejected_steps = self.stats.rejected_steps.saturating_add(1);
                rejected += 1;
                self.h = h * factor.min(1.0);
                if self.h <= 4.0 * f64::EPSILON * t0.abs().max(1.0) {
                    return Err(IntegratorError::StepSizeUnderflow { t: t0, h: self.h });
                }
                continue;
            }
            if y_new.iter().any(|v| !v.is_finite()) {
                return Err(IntegratorError::NonFinite { t: t_new });
            }
            self.stats.accepted_steps = self.stats.accepted_steps.saturating_add(1);
            // Filled in place: the interpolant is the largest thing the solver holds.
            self.dense
                .get_or_insert_with(DenseStep::empty)
                .fill(t0, h, n, &yc, &y_new, [&k1, &k3, &k4, &k5, &k6, &k7]);
            *t = t_new;
            *y = y_new;
            self.k1 = Some(k7);
            // A step shortened to land on t_limit says nothing about the
            // step size the dynamics allow: keep the unshortened one.
            let proposed = h * factor;
            self.h = if last { self.h.max(proposed) } else { proposed };
            return Ok(());
        }
    }

    /// Forget everything but the step size and counters: the integrator
    /// restarts from a given point.
    pub fn forget(&mut self) {
        self.k1 = None;
        self.dense = None;
    }

    /// The solution at `t` inside the last accepted step, from its
    /// continuous extension (4th order, error on the scale of the tolerance).
    /// None before the first step or outside the last step.
    pub fn interpolate(&self, t: f64) -> Option<[f64; N]> {
        let mut y = [0.0; N];
        self.interpolate_into::<N>(t, &mut y).then_some(y)
    }

    /// As [`Dopri5::interpolate`], into `y`; false (and `y` unchanged) where
    /// no step covers `t`. The states from `MOVING` on are constant
    /// (derivative 0, as Ode::dimension says): copied, not interpolated. A
    /// constant, so that both loops unroll.
    pub fn interpolate_into<const MOVING: usize>(&self, t: f64, y: &mut [f64; N]) -> bool {
        match self.dense.as_ref().filter(|d| d.covers(t)) {
            Some(d) => {
                d.at::<MOVING>(t, y);
                true
            }
            None => false,
        }
    }
}

/// Hairer's continuous extension of one DOPRI5 step (contd5 in DOPRI5.f):
/// y(t0 + θh) = r0 + θ(r1 + (1−θ)(r2 + θ(r3 + (1−θ)r4))).
#[derive(Debug, Clone, PartialEq)]
pub struct DenseStep<const N: usize> {
    t0: f64,
    h: f64,
    r: [[f64; N]; 5],
}

const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

impl<const N: usize> DenseStep<N> {
    fn empty() -> Self {
        Self {
            t0: 0.0,
            h: 1.0,
            r: [[0.0; N]; 5],
        }
    }

    /// From the step's start and end and its stages k1, k3, k4, k5, k6, k7.
    fn fill(&mut self, t0: f64, h: f64, n: usize, y0: &[f64; N], y1: &[f64; N], k: [&[f64; N]; 6]) {
        let [k1, k3, k4, k5, k6, k7] = k;
        (self.t0, self.h) = (t0, h);
        let r = &mut self.r;
        // The states past `n` do not move: their interpolant is their value.
        for i in n..N {
            r[0][i] = y0[i];
            for row in &mut r[1..] {
                row[i] = 0.0;
            }
        }
        for i in 0..n {
            let dy = y1[i] - y0[i];
            let bspl = h * k1[i] - dy;
            r[0][i] = y0[i];
            r[1][i] = dy;
            r[2][i] = bspl;
            r[3][i] = dy - h * k7[i] - bspl;
            r[4][i] = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
        }
    }

    fn covers(&self, t: f64) -> bool {
        // A few ulps of slack for communication points accumulated by importers.
        let slack = 4.0 * f64::EPSILON * t.abs().max(1.0);
        t >= self.t0 - slack && t <= self.t0 + self.h + slack
    }

    fn at<const MOVING: usize>(&self, t: f64, y: &mut [f64; N]) {
        let theta = (t - self.t0) / self.h;
        let theta1 = 1.0 - theta;
        let r = &self.r;
        for i in 0..MOVING.min(N) {
            y[i] = r[0][i] + theta * (r[1][i] + theta1 * (r[2][i] + theta * (r[3][i] + theta1 * r[4][i])));
        }
        // A constant state's r1..r4 are +0, so the formula above gives
        // r0 + 0.0 (which turns -0.0 into +0.0): the same, bit for bit.
        for i in MOVING.min(N)..N {
            y[i] = r[0][i] + 0.0;
        }
    }

    fn save(&self, out: &mut Vec<f64>) {
        out.extend([self.t0, self.h]);
        for r in &self.r {
            out.extend_from_slice(r);
        }
    }

    fn restore(values: &mut impl Iterator<Item = f64>) -> Option<Self> {
        let t0 = values.next().filter(|t| t.is_finite())?;
        let h = values.next().filter(|h| h.is_finite() && *h > 0.0)?;
        let mut r = [[0.0; N]; 5];
        for v in r.iter_mut().flatten() {
            *v = values.next().filter(|v| v.is_finite())?;
        }
        Some(Self { t0, h, r })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Undamped oscillator x'' = −ω²x, exact solution cos(ωt).
    struct Oscillator(f64);
    impl Ode<2> for Oscillator {
        fn rhs(&self, _t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
            dy[0] = y[1];
            dy[1] = -self.0 * self.0 * y[0];
        }
    }

    /// The error of y = (x, x') at `t` against the exact (cos ωt, −ω sin ωt),
    /// x' scaled by 1/ω.
    fn oscillator_error(w: f64, t: f64, y: &[f64; 2]) -> f64 {
        (y[0] - (w * t).cos()).abs().max((y[1] / w + (w * t).sin()).abs())
    }

    #[test]
    fn meets_the_tolerance_on_an_oscillator() {
        let w = 2.0 * std::f64::consts::PI * 5.0;
        let tol = Tolerance {
            relative: 1e-10,
            absolute: 1e-12,
        };
        let mut solver = Dopri5::default();
        let mut y = [1.0, 0.0];
        // 2.03 s = 10.15 periods: the end state is not the start state, so an
        // integrator that returns early (or not at all) cannot pass.
        let t1 = 2.03;
        assert_eq!(solver.integrate(&Oscillator(w), 0.0, &mut y, t1, &tol), Ok(()));
        let error = oscillator_error(w, t1, &y);
        // Measured 5.9e-10 (the global error of 10 periods at rtol 1e-10).
        assert!(error < 6e-9, "error {error:e}");
        assert!(solver.stats.accepted_steps > 100, "{:?}", solver.stats);
    }

    #[test]
    fn communication_points_do_not_change_the_answer() {
        let w = 2.0 * std::f64::consts::PI * 3.0;
        let tol = Tolerance {
            relative: 1e-10,
            absolute: 1e-12,
        };
        let (mut a, mut b) = (Dopri5::default(), Dopri5::default());
        let (mut ya, mut yb) = ([1.0, 0.0], [1.0, 0.0]);
        // 1.07 s = 3.21 periods, reached in one call and in 1070 calls of 1 ms.
        let t1 = 1.07;
        assert_eq!(a.integrate(&Oscillator(w), 0.0, &mut ya, t1, &tol), Ok(()));
        for n in 0..1070 {
            let (t0, t1) = (f64::from(n) * 1e-3, f64::from(n + 1) * 1e-3);
            assert_eq!(b.integrate(&Oscillator(w), t0, &mut yb, t1, &tol), Ok(()), "call {n}");
        }
        let (ea, eb) = (oscillator_error(w, t1, &ya), oscillator_error(w, t1, &yb));
        // Measured: 2.3e-10 (one call) and 1.3e-11 (1070 calls) from the exact solution.
        assert!(ea < 2.3e-9 && eb < 2.3e-9, "errors {ea:e} {eb:e}");
        // Measured 2.2e-10 (x' / ω) and 7.1e-11 (x) between the two.
        let apart = (ya[0] - yb[0]).abs().max((ya[1] - yb[1]).abs() / w);
        assert!(apart < 2.2e-9, "one call and 1070 calls differ by {apart:e}");
        // Short calls cost about one step each: at least 1070, measured 1082.
        assert!(b.stats.accepted_steps <= 1190, "{:?}", b.stats);
    }

    #[test]
    fn dense_output_is_accurate_inside_a_step() {
        let w = 2.0 * std::f64::consts::PI * 3.0;
        let tol = Tolerance {
            relative: 1e-10,
            absolute: 1e-12,
        };
        let mut solver = Dopri5::default();
        let (mut t, mut y) = (0.0, [1.0, 0.0]);
        let mut worst = 0.0_f64;
        while t < 1.0 {
            let t0 = t;
            assert_eq!(solver.step(&Oscillator(w), &mut t, &mut y, f64::INFINITY, &tol), Ok(()));
            for f in [0.25, 0.5, 0.75] {
                let ti = t0 + f * (t - t0);
                let yi = solver.interpolate(ti).unwrap_or([f64::NAN; 2]);
                worst = worst.max((yi[0] - (w * ti).cos()).abs());
            }
        }
        // Measured 2.3e-10.
        assert!(worst < 2.3e-9, "interpolation error {worst:e}");
        assert!(worst > 0.0);
        assert!(solver.interpolate(t + 1e-3).is_none(), "no extrapolation past the step");
    }

    /// An oscillator and two constant states (derivative +0), the first of them -0.0.
    struct OscillatorAndConstants;
    impl Ode<4> for OscillatorAndConstants {
        fn rhs(&self, _t: f64, y: &[f64; 4], dy: &mut [f64; 4]) {
            *dy = [y[1], -y[0], 0.0, 0.0];
        }
        fn dimension(&self) -> usize {
            2
        }
    }

    #[test]
    fn constant_states_copied_equal_the_full_interpolation_bit_for_bit() {
        let tol = Tolerance {
            relative: 1e-10,
            absolute: 1e-12,
        };
        let mut solver = Dopri5::default();
        let (mut t, mut y) = (0.0, [1.0, 0.0, -0.0, 2.5]);
        for _ in 0..5 {
            let t0 = t;
            assert_eq!(
                solver.step(&OscillatorAndConstants, &mut t, &mut y, f64::INFINITY, &tol),
                Ok(())
            );
            for f in [0.1, 0.5, 0.9] {
                let ti = t0 + f * (t - t0);
                let (mut full, mut moving) = ([f64::NAN; 4], [f64::NAN; 4]);
                assert!(solver.interpolate_into::<4>(ti, &mut full));
                assert!(solver.interpolate_into::<2>(ti, &mut moving));
                assert_eq!(full.map(f64::to_bits), moving.map(f64::to_bits), "at {ti}");
            }
        }
        // The formula turns the -0.0 constant into +0.0, and so does the copy.
        assert_eq!(solver.interpolate(t).map(|y| y[2].to_bits()), Some(0.0f64.to_bits()));
    }

    struct Blowup;
    impl Ode<1> for Blowup {
        fn rhs(&self, t: f64, _y: &[f64; 1], dy: &mut [f64; 1]) {
            dy[0] = if t > 0.5 { f64::NAN } else { 1.0 };
        }
    }

    #[test]
    fn a_non_finite_system_is_an_error_and_keeps_the_state() {
        let tol = Tolerance {
            relative: 1e-8,
            absolute: 1e-10,
        };
        let mut solver = Dopri5::default();
        let mut y = [0.0];
        let result = solver.integrate(&Blowup, 0.0, &mut y, 1.0, &tol);
        assert!(result.is_err());
        assert_eq!(y, [0.0]);
    }
}
