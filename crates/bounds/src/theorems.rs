//! Theorem 1 (eq. 20–24) and Theorem 2 (eq. 91–92), exactly as printed, from a plain set of inputs.

use std::f64::consts::{LN_2, LN_10};

use crate::error::{BoundsError, input};
use crate::magnitude::{Bound, Magnitude, ln_difference};

/// The network-wide Lipschitz constants of eq. 22: `L_* = max_i L_*i`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LipschitzConstants {
    /// L_α: nominal dynamics, |α(x) − α(y)| ≤ L_α Σ_k |x_k − y_k| (Assumption 1).
    pub alpha: f64,
    /// L_β: interconnection, |β(x̄) − β(ȳ)| ≤ L_β Σ over all neighbour states |x_jk − y_jk| (Assumption 1, eq. 35).
    pub beta: f64,
    /// L_π: basis, ‖π(x) − π(y)‖₂ ≤ L_π ‖x − y‖₂ (Assumption 2).
    pub pi: f64,
    /// L_Ω: bounding function, |Ω(x) − Ω(y)| ≤ L_Ω Σ_k |x_k − y_k| (Assumption 4).
    pub omega: f64,
}

/// How one variant of the bounds reads the gains and the interconnection (docs/bounds.md): the printed theorems
/// are [`BoundInputs::paper_coupling`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coupling {
    /// γ where a larger γ makes a term grow: the γ_i of eq. 33, 68–70, 74 and 81, hence of w1, w2 (eq. 21), ρ1 and
    /// ρ2 (eq. 92). `max_i γ_i` bounds every one of them; the printed theorems have one common γ.
    pub gain_growth: f64,
    /// γ where a larger γ makes a term decay: the −γ_i Σ_k z_ik² of eq. 88–90 and 101–102, hence the 2γ Σ ϑ_i of
    /// eq. 91. `min_i γ_i` bounds every one of them.
    pub gain_decay: f64,
    /// D_β, the multiplier of `c_m e_h` in the interconnection term of eq. 83 (`M L_β` as printed): it enters w1,
    /// w2 (eq. 84) and ρ1, ρ2 (eq. 98).
    pub propagation: f64,
    /// The multiplier of `c_m e_h Σ_i z_i` in the interconnection term of eq. 88 (`M L_β` as printed): it enters
    /// w3 only, through the w2 of eq. 89–90.
    pub lyapunov: f64,
    /// ρ1 with `5θ̄L_π + 5λ̄L_Ω`, what eq. 83 and 97 give (docs/bounds.md), instead of the printed `4θ̄L_π + 4λ̄L_Ω`.
    pub mended_rho1: bool,
}

/// Everything Theorems 1 and 2 take.
///
/// `M` is the number of subsystems and `n_i` their orders: both are read from
/// [`initial_errors`](Self::initial_errors) (one vector `z_i(0)` of length `n_i` per subsystem), so they cannot
/// disagree.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundInputs {
    /// The common control gain γ (the theorems assume γ > 1; from a scenario, `min_i γ_i`).
    pub gain: f64,
    /// `c_m` (eq. 24).
    pub c_max: f64,
    /// `b_m` (eq. 23).
    pub b_max: f64,
    /// `L_α, L_β, L_π, L_Ω` (eq. 22).
    pub lipschitz: LipschitzConstants,
    /// θ̄: ‖θ*_i‖ < θ̄ and ‖θ̂_i‖ < θ̄ (Section II.C, after eq. 13).
    pub theta_bar: f64,
    /// λ̄: |λ*_i| < λ̄ and |λ̂_i| < λ̄.
    pub lambda_bar: f64,
    /// ϑ_i > 0, one per subsystem (eq. 92, 94: the size of the compact set S).
    pub vartheta: Vec<f64>,
    /// `z_i(0) = T_i x_i(0)`, one vector per subsystem (eq. 92).
    pub initial_errors: Vec<Vec<f64>>,
    /// The anomaly durations `t_d,h`, one per window (Theorem 2 uses each window's own).
    pub durations: Vec<f64>,
}

impl BoundInputs {
    /// `M`, the number of subsystems.
    pub fn subsystem_count(&self) -> usize {
        self.initial_errors.len()
    }

    /// `n_m = max_i n_i` (Theorem 1).
    pub fn max_order(&self) -> usize {
        self.initial_errors.iter().map(Vec::len).max().unwrap_or(0)
    }

    /// Checks every input; the error names the field.
    pub fn validate(&self) -> Result<(), BoundsError> {
        let finite = |field: &str, value: f64| {
            if value.is_finite() { Ok(()) } else { Err(input(field, format!("must be a finite number, got {value}"))) }
        };
        let non_negative = |field: &str, value: f64| {
            finite(field, value)?;
            if value < 0.0 { Err(input(field, format!("must be ≥ 0, got {value}"))) } else { Ok(()) }
        };
        finite("gamma", self.gain)?;
        if self.gain <= 0.0 {
            return Err(input("gamma", format!("must be > 0, got {}", self.gain)));
        }
        non_negative("c_m", self.c_max)?;
        non_negative("b_m", self.b_max)?;
        non_negative("L_alpha", self.lipschitz.alpha)?;
        non_negative("L_beta", self.lipschitz.beta)?;
        non_negative("L_pi", self.lipschitz.pi)?;
        non_negative("L_Omega", self.lipschitz.omega)?;
        non_negative("theta_bar", self.theta_bar)?;
        non_negative("lambda_bar", self.lambda_bar)?;
        if self.initial_errors.is_empty() {
            return Err(input("z0", "has no subsystem; give one vector z_i(0) per subsystem"));
        }
        for (i, z) in self.initial_errors.iter().enumerate() {
            if z.is_empty() {
                return Err(input("z0", format!("subsystem {} has order 0", i + 1)));
            }
            if let Some(bad) = z.iter().find(|v| !v.is_finite()) {
                return Err(input("z0", format!("subsystem {}: {bad} is not finite", i + 1)));
            }
        }
        if self.vartheta.len() != self.subsystem_count() {
            return Err(input(
                "vartheta",
                format!("has {} values for {} subsystems", self.vartheta.len(), self.subsystem_count()),
            ));
        }
        for &value in &self.vartheta {
            finite("vartheta", value)?;
            if value <= 0.0 {
                return Err(input("vartheta", format!("must be > 0 (a positive constant, eq. 92), got {value}")));
            }
        }
        for &value in &self.durations {
            non_negative("t_d", value)?;
        }
        Ok(())
    }

    /// `c_m (L_α + k θ̄ L_π + k λ̄ L_Ω)`.
    fn lipschitz_part(&self, k: f64) -> f64 {
        let l = &self.lipschitz;
        self.c_max * (l.alpha + k * self.theta_bar * l.pi + k * self.lambda_bar * l.omega)
    }

    /// The theorems as printed: one γ (`gain`) everywhere, `M L_β` in eq. 83 and eq. 88, ρ1 as printed.
    pub fn paper_coupling(&self) -> Coupling {
        let m_beta = self.subsystem_count() as f64 * self.lipschitz.beta;
        Coupling {
            gain_growth: self.gain,
            gain_decay: self.gain,
            propagation: m_beta,
            lyapunov: m_beta,
            mended_rho1: false,
        }
    }

    /// Theorem 1 (eq. 20–21) as printed: [`duration_bound_with`](Self::duration_bound_with) the
    /// [`paper_coupling`](Self::paper_coupling).
    pub fn duration_bound(&self) -> Result<DurationBound, BoundsError> {
        self.duration_bound_with(&self.paper_coupling())
    }

    /// Theorem 1 (eq. 20–21) under `coupling`: the constants w1, w2, w3 and the duration bound t_d*.
    ///
    /// `w1 = c_m(L_α + 3θ̄L_π + 3λ̄L_Ω + D_β) + 3γ⁺ + 4 + b_m`, `w2 = c_m(L_α + 3θ̄L_π + 3λ̄L_Ω + D_β) + γ⁺ + b_m`
    /// (γ⁺ = [`Coupling::gain_growth`], D_β = [`Coupling::propagation`]); w3 the positive root of eq. 90 with the
    /// w2 of eq. 89, whose interconnection multiplier is [`Coupling::lyapunov`].
    pub fn duration_bound_with(&self, coupling: &Coupling) -> Result<DurationBound, BoundsError> {
        self.validate()?;
        validate_coupling(coupling)?;
        let m = self.subsystem_count() as f64;
        let n_m = self.max_order() as f64;
        let gamma = coupling.gain_growth;
        let l = &self.lipschitz;
        // c_m (L_α + 3θ̄L_π + 3λ̄L_Ω + D_β), shared by w1 and w2.
        let shared = self.lipschitz_part(3.0) + self.c_max * coupling.propagation;
        let w1 = representable("w1", shared + 3.0 * gamma + 4.0 + self.b_max)?;
        let w2 = representable("w2", shared + gamma + self.b_max)?;
        // The coefficient of e_h Σ z_i in eq. 88–89: as w2, with the interconnection multiplier of eq. 88.
        let w2_eq89 = representable(
            "w2 (eq. 89)",
            self.lipschitz_part(3.0) + self.c_max * coupling.lyapunov + gamma + self.b_max,
        )?;
        // c_m (λ̄ L_Ω + θ̄ L_π): the estimators' part of eq. 21 and eq. 89.
        let estimator =
            representable("c_m(λ̄L_Ω + θ̄L_π)", self.c_max * (self.lambda_bar * l.omega + self.theta_bar * l.pi))?;
        // w3 = (√(w2² + 8E/(M n_m)) − w2) / (4E), E = c_m(λ̄L_Ω + θ̄L_π), is the positive root of
        // 2E w3² + w2 w3 = 1/(M n_m) (eq. 90). Multiplying by the conjugate gives the same number without the
        // cancellation of √(w2² + ε) − w2, and the limit 1/(M n_m w2) when E = 0, where the printed form is 0/0.
        let root = w2_eq89.hypot((8.0 * estimator / (m * n_m)).sqrt());
        let w3 = representable("w3", 2.0 / (m * n_m * (root + w2_eq89)))?;
        let t_d_bound = eq86(w1, w2, w3, 0.0);
        Ok(DurationBound { w1, w2, w2_eq89, w3, estimator_limit: estimator == 0.0, t_d_bound })
    }

    /// Theorem 2 (eq. 91–92) as printed: [`resting_bound_with`](Self::resting_bound_with) the
    /// [`paper_coupling`](Self::paper_coupling).
    pub fn resting_bound(&self) -> Result<RestingBound, BoundsError> {
        self.resting_bound_with(&self.paper_coupling())
    }

    /// Theorem 2 (eq. 91–92) under `coupling`: the constants s_i, ρ1, ρ2, κ and the resting-time bound for each
    /// duration of [`durations`](Self::durations). γ⁺ = [`Coupling::gain_growth`] in ρ1 and ρ2,
    /// γ⁻ = [`Coupling::gain_decay`] in the denominator of eq. 91, D_β = [`Coupling::propagation`] for `M L_β`.
    pub fn resting_bound_with(&self, coupling: &Coupling) -> Result<RestingBound, BoundsError> {
        self.validate()?;
        validate_coupling(coupling)?;
        let gamma = coupling.gain_growth;
        let estimator_factor = if coupling.mended_rho1 { 5.0 } else { 4.0 };
        let s: Vec<f64> = self
            .initial_errors
            .iter()
            .zip(&self.vartheta)
            .map(|(z, &vartheta)| (0.5 * z.iter().map(|v| v * v).sum::<f64>()).max(vartheta))
            .collect();
        // Σ_i √(2 n_i s_i), the bound on Σ_i z_i inside S (eq. 95).
        let root_sum = representable(
            "Σ√(2 n_i s_i)",
            self.initial_errors.iter().zip(&s).map(|(z, s)| (2.0 * z.len() as f64 * s).sqrt()).sum(),
        )?;
        let rho1 = representable(
            "rho1",
            self.lipschitz_part(estimator_factor) + self.c_max * coupling.propagation + 3.0 * gamma + self.b_max + 2.0,
        )?;
        let rho2 = representable(
            "rho2",
            root_sum * self.lipschitz_part(3.0) + root_sum * (gamma + self.b_max + coupling.propagation * self.c_max),
        )?;
        let kappa = representable("kappa", root_sum + rho2 / rho1)?;
        let mut bound = RestingBound {
            s_sum: s.iter().sum(),
            s,
            root_sum,
            rho1,
            rho2,
            kappa,
            gain: coupling.gain_decay,
            vartheta_sum: self.vartheta.iter().sum(),
            required: Vec::new(),
        };
        bound.required = self.durations.iter().map(|&t_d| bound.required_resting_time(t_d)).collect();
        Ok(bound)
    }
}

/// Every multiplier finite and ≥ 0, both gains finite and > 0.
fn validate_coupling(coupling: &Coupling) -> Result<(), BoundsError> {
    for (field, value) in [("gamma (growth)", coupling.gain_growth), ("gamma (decay)", coupling.gain_decay)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(input(field, format!("must be a finite number > 0, got {value}")));
        }
    }
    // Built from the Lipschitz constants and the graph: finite inputs near 10^308 overflow them.
    for (field, value) in [("D_beta", coupling.propagation), ("D_beta_eq88", coupling.lyapunov)] {
        representable(field, value)?;
        if value < 0.0 {
            return Err(input(field, format!("must be ≥ 0, got {value}")));
        }
    }
    Ok(())
}

fn representable(quantity: &'static str, value: f64) -> Result<f64, BoundsError> {
    if value.is_finite() { Ok(value) } else { Err(BoundsError::NotRepresentable { quantity, value }) }
}

/// Theorem 1 (eq. 20–21).
#[derive(Debug, Clone, PartialEq)]
pub struct DurationBound {
    /// w1 = c_m(L_α + 3θ̄L_π + 3λ̄L_Ω + M L_β) + 3γ + 4 + b_m (eq. 21).
    pub w1: f64,
    /// w2 = c_m(L_α + 3θ̄L_π + 3λ̄L_Ω + M L_β) + γ + b_m (eq. 21).
    pub w2: f64,
    /// The coefficient of `e_h Σ_i z_i` in eq. 89, which defines w3 through eq. 90: w2 as printed, w2 with the
    /// interconnection multiplier of eq. 88 ([`Coupling::lyapunov`]) in the tightened variants.
    pub w2_eq89: f64,
    /// w3 = (√(w2² + 8c_m(λ̄L_Ω + θ̄L_π)/(M n_m)) − w2) / (4c_m(λ̄L_Ω + θ̄L_π)) (eq. 21), with w2 the
    /// [`w2_eq89`](Self::w2_eq89).
    pub w3: f64,
    /// True when c_m(λ̄L_Ω + θ̄L_π) = 0, where eq. 21 reads 0/0 and w3 is its limit 1/(M n_m w2).
    pub estimator_limit: bool,
    /// t_d* = ln((w1 w3 + w1)/(w2 w3 + w1)) / (w1 − w2) (eq. 20), in seconds.
    pub t_d_bound: Bound,
}

/// Eq. 86 for an anomaly that starts at the ratio `r0 = e_h(t_h)/Σ_i z_i(t_h)`: the longest t_d for which the
/// solution of eq. 84 from r0 stays ≤ w3, `ln[(1 + w3)(w1 + w2 r0) / ((w1 + w2 w3)(1 + r0))] / (w1 − w2)`. The paper
/// (eq. 85) takes r0 = 0, where this is eq. 20.
fn eq86(w1: f64, w2: f64, w3: f64, r0: f64) -> Bound {
    // w1 − w2 = 2γ + 4 > 0 for valid inputs, so the first two cases below are guards, not expected outcomes.
    if w1 == w2 {
        return Bound::Undefined { reason: "w1 = w2: eq. 20 divides by zero".into() };
    }
    let denominator = w2 * w3 + w1;
    let argument = (w1 * w3 + w1) / denominator;
    if denominator == 0.0 || argument.is_nan() || argument <= 0.0 {
        return Bound::Undefined { reason: format!("the argument of ln in eq. 20 is {argument}, not positive") };
    }
    // (1 + w3)(w1 + w2 r0) − (w1 + w2 w3)(1 + r0) = (w1 − w2)(w3 − r0): the logarithm is
    // ln(1 + (w1 − w2)(w3 − r0)/((w2 w3 + w1)(1 + r0))), without rounding the 1 away.
    let t_d = ((w1 - w2) * (w3 - r0) / (denominator * (1.0 + r0))).ln_1p() / (w1 - w2);
    if !t_d.is_finite() {
        Bound::Undefined { reason: format!("eq. 20 evaluates to {t_d}") }
    } else if t_d <= 0.0 {
        Bound::NotPositive { reason: "no anomaly duration is tolerated".into() }
    } else {
        Bound::Positive(Magnitude::from_value(t_d))
    }
}

impl DurationBound {
    /// Eq. 86 mended for an anomaly that starts at `r0 = e_h(t_h)/Σ_i z_i(t_h) ≥ 0` (eq. 85 takes r0 = 0;
    /// docs/bounds.md): `ln[(1 + w3)(w1 + w2 r0) / ((w1 + w2 w3)(1 + r0))] / (w1 − w2)`, not positive once
    /// r0 ≥ w3. At r0 = 0 it is [`t_d_bound`](Self::t_d_bound).
    pub fn t_d_bound_from_ratio(&self, r0: f64) -> Bound {
        if !(r0.is_finite() && r0 >= 0.0) {
            return Bound::Undefined { reason: format!("the initial ratio {r0} is not a finite number ≥ 0") };
        }
        eq86(self.w1, self.w2, self.w3, r0)
    }

    /// Whether a window of duration `t_d` satisfies eq. 20 (`None` when the bound is undefined).
    pub fn holds(&self, t_d: f64) -> Option<bool> {
        match &self.t_d_bound {
            Bound::Positive(m) => Some(match m.value() {
                Some(value) => t_d <= value,
                None => t_d.log10() <= m.log10(),
            }),
            Bound::NotPositive { .. } => Some(t_d <= 0.0),
            Bound::Undefined { .. } => None,
        }
    }
}

/// Theorem 2 (eq. 91–92).
#[derive(Debug, Clone, PartialEq)]
pub struct RestingBound {
    /// s_i = max(½ Σ_k z_ik(0)², ϑ_i) (eq. 92).
    pub s: Vec<f64>,
    /// Σ_i s_i.
    pub s_sum: f64,
    /// Σ_i √(2 n_i s_i) (eq. 92, 95).
    pub root_sum: f64,
    /// ρ1 = c_m(L_α + 4θ̄L_π + 4λ̄L_Ω + M L_β) + 3γ + b_m + 2 (eq. 92).
    pub rho1: f64,
    /// ρ2 = c_m Σ√(2n_i s_i)(L_α + 3θ̄L_π + 3λ̄L_Ω) + Σ√(2n_i s_i)(γ + b_m + M L_β c_m) (eq. 92).
    pub rho2: f64,
    /// κ = Σ√(2n_i s_i) + ρ2/ρ1 (eq. 91).
    pub kappa: f64,
    /// γ.
    pub gain: f64,
    /// Σ_i ϑ_i.
    pub vartheta_sum: f64,
    /// The bound t_r* for each duration of [`BoundInputs::durations`], in seconds.
    pub required: Vec<Bound>,
}

impl RestingBound {
    /// t_r* ≥ (½(κ e^{ρ1 t_d} − ρ2/ρ1)² − Σ s_i) / (2γ Σ ϑ_i) (eq. 91), in log space: never overflows.
    ///
    /// With `X = κ e^{ρ1 t_d} − ρ2/ρ1`: `ln X = ln κ + ρ1 t_d + ln(1 − (ρ2/ρ1) e^{−ρ1 t_d}/κ)`, then
    /// `ln(½X² − Σs) = ln ½X² + ln(1 − Σs/½X²)`; each `ln(1 − r)` is `ln_1p(−r)` with `r < 1`. Since κ > ρ2/ρ1 the
    /// first difference is always positive; the second is not when `½X² ≤ Σ s_i`, and then every resting time
    /// satisfies eq. 91.
    pub fn required_resting_time(&self, t_d: f64) -> Bound {
        if !(t_d.is_finite() && t_d >= 0.0) {
            return Bound::Undefined { reason: format!("the duration {t_d} is not a finite number ≥ 0") };
        }
        let ratio = self.rho2 / self.rho1;
        let ln_scaled = self.kappa.ln() + self.rho1 * t_d;
        let ln_x = if ratio > 0.0 { ln_difference(ln_scaled, ratio.ln()) } else { ln_scaled };
        let ln_half_square = 2.0 * ln_x - LN_2;
        let ln_s_sum = self.s_sum.ln();
        if ln_s_sum >= ln_half_square {
            return Bound::NotPositive {
                reason: "½(κe^{ρ1 t_d} − ρ2/ρ1)² ≤ Σ s_i: any resting time satisfies eq. 91".into(),
            };
        }
        let ln_numerator = ln_difference(ln_half_square, ln_s_sum);
        let ln_t_r = ln_numerator - (2.0 * self.gain * self.vartheta_sum).ln();
        Bound::Positive(Magnitude::from_log10(ln_t_r / LN_10))
    }

    /// Eq. 91 evaluated directly in f64, `None` when an intermediate value overflows. For checking
    /// [`required_resting_time`](Self::required_resting_time) where both are finite.
    pub fn required_resting_time_direct(&self, t_d: f64) -> Option<f64> {
        let x = self.kappa * (self.rho1 * t_d).exp() - self.rho2 / self.rho1;
        let t_r = (0.5 * x * x - self.s_sum) / (2.0 * self.gain * self.vartheta_sum);
        t_r.is_finite().then_some(t_r)
    }

    /// Whether a resting time `t_r` satisfies eq. 91 after a window of duration `t_d`.
    pub fn holds(&self, t_d: f64, t_r: f64) -> Option<bool> {
        match self.required_resting_time(t_d) {
            Bound::Positive(m) => Some(match m.value() {
                Some(value) => t_r >= value,
                None => t_r > 0.0 && t_r.log10() >= m.log10(),
            }),
            // The bound is some number ≤ 0: every resting time ≥ 0 satisfies it. A negative resting time (windows
            // on different channels overlapping in time) is outside what the proof considers.
            Bound::NotPositive { .. } => (t_r >= 0.0).then_some(true),
            Bound::Undefined { .. } => None,
        }
    }
}
