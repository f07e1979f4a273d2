//! What [`analyse`](crate::analyse) reports, and its JSON form (fields named as the paper names them).

use serde_json::{Value, json};

use resilient_anomaly::{ScheduleParameter, Target};

use resilient_simulation::Divergence;

use crate::analysis::ParameterBounds;
use crate::lipschitz::StateBox;
use crate::magnitude::Bound;
use crate::theorem_bound::{Theorem, TheoremBound};
use crate::theorems::{BoundInputs, Coupling, DurationBound, RestingBound};
use crate::variants::VariantBounds;

/// How one subsystem's Lipschitz constant was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LipschitzMethod {
    /// Sampled maximum of the norm of the gradient (or Jacobian) the model, basis or bounding function provides.
    ExactGradient,
    /// Sampled maximum of the norm of a central-difference gradient (the model provides none).
    CentralDifferences,
    /// The function is constant: the subsystem has no neighbour (β_i = 0) or no basis function (π_i empty).
    Constant,
}

impl LipschitzMethod {
    /// A short description for tables and JSON.
    pub fn describe(self) -> &'static str {
        match self {
            LipschitzMethod::ExactGradient => "exact gradient, sampled",
            LipschitzMethod::CentralDifferences => "central differences, sampled",
            LipschitzMethod::Constant => "constant function",
        }
    }

    fn keyword(self) -> &'static str {
        match self {
            LipschitzMethod::ExactGradient => "exact_gradient",
            LipschitzMethod::CentralDifferences => "central_differences",
            LipschitzMethod::Constant => "constant",
        }
    }
}

/// One subsystem's estimate of a Lipschitz constant.
#[derive(Debug, Clone, PartialEq)]
pub struct SubsystemLipschitz {
    /// The estimate: the largest norm found (a lower estimate of the supremum over [`region`](Self::region)).
    pub value: f64,
    /// How it was obtained.
    pub method: LipschitzMethod,
    /// The box searched: the subsystem's own box (α, π, Ω) or the product of its neighbours' boxes (β).
    pub region: StateBox,
    /// Where the largest norm was found.
    pub point: Vec<f64>,
    /// Sampled points.
    pub samples: usize,
    /// Evaluations of the gradient, refinement included.
    pub evaluations: usize,
}

/// A network-wide Lipschitz constant `L_* = max_i L_*i` (eq. 22): given, or estimated per subsystem.
#[derive(Debug, Clone, PartialEq)]
pub struct LipschitzEstimate {
    /// L_*.
    pub value: f64,
    /// True when the user gave the value.
    pub given: bool,
    /// The per-subsystem estimates (empty when given).
    pub subsystems: Vec<SubsystemLipschitz>,
    /// The subsystem (0-based) whose estimate is the largest (the first of equals); `None` when given.
    pub attained_by: Option<usize>,
}

impl LipschitzEstimate {
    /// `given`, or the methods used (one, or several when subsystems differ).
    pub fn method_summary(&self) -> String {
        if self.given {
            return "given".into();
        }
        let mut methods: Vec<&str> = Vec::new();
        for s in &self.subsystems {
            let d = s.method.describe();
            if !methods.contains(&d) {
                methods.push(d);
            }
        }
        methods.join(" / ")
    }
}

/// The four constants of eq. 22.
#[derive(Debug, Clone, PartialEq)]
pub struct LipschitzReport {
    /// L_α.
    pub alpha: LipschitzEstimate,
    /// L_β.
    pub beta: LipschitzEstimate,
    /// L_π.
    pub pi: LipschitzEstimate,
    /// L_Ω.
    pub omega: LipschitzEstimate,
}

impl LipschitzReport {
    /// `(JSON name, symbol, estimate)` for each constant.
    pub fn named(&self) -> [(&'static str, &'static str, &LipschitzEstimate); 4] {
        [
            ("L_alpha", "L_α", &self.alpha),
            ("L_beta", "L_β", &self.beta),
            ("L_pi", "L_π", &self.pi),
            ("L_Omega", "L_Ω", &self.omega),
        ]
    }
}

/// Where the box of the Lipschitz estimates came from.
#[derive(Debug, Clone, PartialEq)]
pub enum BoxSource {
    /// The smallest box holding `x(0)` and the baseline run (the scenario without its anomaly windows), each side
    /// grown by `relative_margin` times its width plus `absolute_margin`.
    Baseline {
        /// Relative margin per side.
        relative_margin: f64,
        /// Absolute margin per side.
        absolute_margin: f64,
        /// Set when the baseline run diverged: the box then holds its path up to the divergence only.
        divergence: Option<Divergence>,
    },
    /// Stated by the user.
    Given,
    /// Every constant was given: no box is needed.
    Unused,
}

/// The box of the state space over which the constants were estimated: one per subsystem.
#[derive(Debug, Clone, PartialEq)]
pub struct BoxReport {
    /// Where it came from.
    pub source: BoxSource,
    /// One box per subsystem, over its own coordinates (empty when unused).
    pub boxes: Vec<StateBox>,
}

/// Where a run first left the box.
#[derive(Debug, Clone, PartialEq)]
pub struct BoxExit {
    /// The time of the first output sample outside the box (or of the divergence).
    pub time: f64,
    /// The state (`x3_1`, …).
    pub state: String,
    /// Its value (`None` when the run diverged to a non-finite value).
    pub value: Option<f64>,
    /// The box's range for that state.
    pub range: (f64, f64),
}

/// What the scenario's own run (its anomaly windows included) did, as far as the theorems' assumptions go.
#[derive(Debug, Clone, PartialEq)]
pub struct RunCheck {
    /// The divergence, if the run diverged.
    pub divergence: Option<Divergence>,
    /// Per subsystem, the smallest box holding the run's output samples.
    pub visited: Vec<StateBox>,
    /// The first exit from the box (`None` when it stayed inside, or when no box was used).
    pub left_box: Option<BoxExit>,
    /// max_t ‖θ̂_i(t)‖ per subsystem over the output samples.
    pub max_weight_norm: Vec<f64>,
    /// max_t |λ̂_i(t)| per subsystem over the output samples.
    pub max_bounding_parameter: Vec<f64>,
}

/// Whether an assumption of the theorems holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CheckStatus {
    /// It holds.
    Holds,
    /// It fails: the bounds are not backed by the theorems.
    Fails,
    /// It cannot be checked.
    Unverified,
}

impl CheckStatus {
    /// `holds`, `FAILS` or `unverified`.
    pub fn keyword(self) -> &'static str {
        match self {
            CheckStatus::Holds => "holds",
            CheckStatus::Fails => "FAILS",
            CheckStatus::Unverified => "unverified",
        }
    }
}

/// One assumption of the theorems and whether it holds for this scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct AssumptionCheck {
    /// The assumption, in the paper's terms.
    pub assumption: String,
    /// Whether it holds.
    pub status: CheckStatus,
    /// Why, for the network as a whole (the per-subsystem findings follow in `subsystems`).
    pub detail: String,
    /// The findings per subsystem that the check lists, each naming its subsystem (`subsystem 3: …`), in order.
    pub subsystems: Vec<String>,
}

impl AssumptionCheck {
    /// The whole explanation on one line: the detail, then each subsystem's finding, separated by `; ` (the JSON's
    /// `detail`).
    pub fn explanation(&self) -> String {
        std::iter::once(self.detail.as_str())
            .chain(self.subsystems.iter().map(String::as_str))
            .collect::<Vec<_>>()
            .join("; ")
    }
}

/// One anomaly window and the two theorems' verdicts on it.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowReport {
    /// `t_h` in seconds.
    pub start: f64,
    /// `t_d,h` in seconds.
    pub duration: f64,
    /// `t_r,h = t_h+1 − (t_h + t_d,h)`; `None` after the last window.
    pub resting_time: Option<f64>,
    /// The anomaly kind (`replay`, …).
    pub kind: String,
    /// Attacked channels, 0-based.
    pub channels: Vec<usize>,
    /// `t_d,h ≤ t_d*` (eq. 20); `None` when t_d* is undefined.
    pub duration_holds: Option<bool>,
    /// `t_r*` for this window's duration (eq. 91).
    pub required_resting_time: Bound,
    /// `t_r,h ≥ t_r*` (eq. 91); `None` after the last window or when t_r* is undefined.
    pub resting_holds: Option<bool>,
}

/// Everything [`analyse`](crate::analyse) found: inputs, every constant, both bounds, the assumption checks.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundsReport {
    /// The scenario's name.
    pub scenario: String,
    /// The scenario's one-line description.
    pub description: String,
    /// γ_i per subsystem (γ = min γ_i).
    pub gains: Vec<f64>,
    /// c_i,m per subsystem (eq. 24).
    pub c_max_per_subsystem: Vec<f64>,
    /// b_i,m per subsystem (eq. 23).
    pub b_max_per_subsystem: Vec<f64>,
    /// The inputs of the theorems.
    pub inputs: BoundInputs,
    /// How each Lipschitz constant was obtained.
    pub lipschitz: LipschitzReport,
    /// The box of the estimates.
    pub state_box: BoxReport,
    /// The scenario's own run, when run.
    pub run: Option<RunCheck>,
    /// Theorem 1.
    pub duration: DurationBound,
    /// Theorem 2.
    pub resting: RestingBound,
    /// The windows, in start order.
    pub windows: Vec<WindowReport>,
    /// The assumptions and whether they hold.
    pub checks: Vec<AssumptionCheck>,
    /// Set when a window is not a replay: the theorems then do not apply and no bound is given.
    pub not_applicable: Option<String>,
    /// Where θ̄ and λ̄ came from.
    pub parameter_bounds: ParameterBounds,
    /// The variants computed (docs/bounds.md), in the order asked for.
    pub variants: Vec<VariantBounds>,
}

/// A finite number as JSON, `null` otherwise (JSON has no inf or NaN).
fn number(value: f64) -> Value {
    if value.is_finite() { json!(value) } else { Value::Null }
}

fn bound_json(bound: &Bound) -> (Value, Value, Value) {
    match bound {
        Bound::Positive(m) => (m.value().map_or(Value::Null, number), number(m.log10()), Value::Null),
        other => (Value::Null, Value::Null, json!(other.reason())),
    }
}

fn parameter_bounds_json(source: &ParameterBounds) -> Value {
    match source {
        ParameterBounds::Given => json!({ "source": "given" }),
        ParameterBounds::Projection => json!({ "source": "projection" }),
        ParameterBounds::BaselineRun { relative_margin, absolute_margin } => json!({
            "source": "baseline_run",
            "relative_margin": relative_margin,
            "absolute_margin": absolute_margin,
        }),
    }
}

/// The constants of one coupling and the bounds they give (a variant as a whole, or one of its windows).
fn coupling_json(
    coupling: &Coupling,
    duration: &DurationBound,
    resting: &RestingBound,
) -> serde_json::Map<String, Value> {
    let (t_d_bound, t_d_bound_log10, t_d_bound_note) = bound_json(&duration.t_d_bound);
    let value = json!({
        "D_beta": number(coupling.propagation),
        "D_beta_eq88": number(coupling.lyapunov),
        "gamma_growth": number(coupling.gain_growth),
        "gamma_decay": number(coupling.gain_decay),
        "rho1_mended": coupling.mended_rho1,
        "w1": number(duration.w1),
        "w2": number(duration.w2),
        "w2_eq89": number(duration.w2_eq89),
        "w3": number(duration.w3),
        "t_d_bound": t_d_bound,
        "t_d_bound_log10": t_d_bound_log10,
        "t_d_bound_note": t_d_bound_note,
        "rho1": number(resting.rho1),
        "rho2": number(resting.rho2),
        "kappa": number(resting.kappa),
    });
    match value {
        Value::Object(map) => map,
        _ => unreachable!("json! of an object literal is an object"),
    }
}

/// One variant: its constants for the schedule as a whole and, per window, its own and the bounds there.
fn variant_json(v: &VariantBounds) -> Value {
    let mut object = coupling_json(&v.coupling, &v.duration, &v.resting);
    let windows: Vec<Value> = v
        .windows
        .iter()
        .enumerate()
        .map(|(h, w)| {
            let mut window = coupling_json(&w.coupling, &w.duration, &w.resting);
            let (t_r_bound, t_r_bound_log10, t_r_bound_note) = bound_json(&w.required_resting_time);
            window.insert("h".into(), json!(h + 1));
            window.insert("t_d_holds".into(), json!(w.duration_holds));
            window.insert("t_r_bound".into(), t_r_bound);
            window.insert("t_r_bound_log10".into(), t_r_bound_log10);
            window.insert("t_r_bound_note".into(), t_r_bound_note);
            window.insert("t_r_holds".into(), json!(w.resting_holds));
            Value::Object(window)
        })
        .collect();
    object.insert("windows".into(), Value::Array(windows));
    Value::Object(object)
}

fn box_json(b: &StateBox) -> Value {
    json!(b.lower().iter().zip(b.upper()).map(|(l, u)| [*l, *u]).collect::<Vec<_>>())
}

impl BoundsReport {
    /// The theorem's bound on `parameter` changed on `target` (what a threshold search of it is compared with), or
    /// why there is none: Theorem 1's t_d* for durations; Theorem 2's t_r* after window K for the resting time
    /// after window K, and the largest t_r* of all windows for every resting time at once. The theorems bound no
    /// other parameter, and nothing when a window is not a replay.
    pub fn bound_for(&self, parameter: ScheduleParameter, target: Target) -> Result<TheoremBound, String> {
        let theorem = Theorem::bounding(parameter)?;
        if let Some(reason) = &self.not_applicable {
            return Err(reason.clone());
        }
        match theorem {
            Theorem::Duration => self.duration.t_d_bound.of_theorem(Theorem::Duration),
            Theorem::Resting => match target {
                Target::Window(k) => self.windows.get(k.wrapping_sub(1)).map_or_else(
                    || Err(format!("no window {k}")),
                    |w| w.required_resting_time.of_theorem(Theorem::Resting),
                ),
                Target::All => self
                    .windows
                    .iter()
                    .filter_map(|w| w.required_resting_time.of_theorem(Theorem::Resting).ok())
                    .max_by(|a, b| a.log10().total_cmp(&b.log10()))
                    .ok_or_else(|| "Theorem 2 gives no positive t_r* for these windows".to_string()),
            },
        }
    }

    /// The report as JSON, fields named as the paper names them (`w1`, `t_d_bound`, `rho1`, `kappa`, `s_i`,
    /// `t_r_bound_log10`, …). Every number is finite; a value f64 cannot hold is `null` beside its `…_log10`.
    pub fn to_json(&self) -> Value {
        let inputs = &self.inputs;
        let lipschitz: serde_json::Map<String, Value> = self
            .lipschitz
            .named()
            .iter()
            .map(|(name, _, estimate)| {
                let subsystems: Vec<Value> = estimate
                    .subsystems
                    .iter()
                    .map(|s| {
                        json!({
                            "value": number(s.value),
                            "method": s.method.keyword(),
                            "box": box_json(&s.region),
                            "point": s.point,
                            "samples": s.samples,
                            "evaluations": s.evaluations,
                        })
                    })
                    .collect();
                (
                    name.to_string(),
                    json!({
                        "value": number(estimate.value),
                        "given": estimate.given,
                        "method": estimate.method_summary(),
                        "subsystem": estimate.attained_by.map(|i| i + 1),
                        "lower_estimate_of_supremum": !estimate.given,
                        "subsystems": subsystems,
                    }),
                )
            })
            .collect();
        let (t_d_bound, t_d_bound_log10, t_d_bound_note) = bound_json(&self.duration.t_d_bound);
        let windows: Vec<Value> = self
            .windows
            .iter()
            .enumerate()
            .map(|(h, w)| {
                let (t_r_bound, t_r_bound_log10, t_r_bound_note) = bound_json(&w.required_resting_time);
                json!({
                    "h": h + 1,
                    "t_h": w.start,
                    "t_d": w.duration,
                    "t_r": w.resting_time,
                    "kind": w.kind,
                    "channels": w.channels.iter().map(|c| c + 1).collect::<Vec<_>>(),
                    "t_d_holds": w.duration_holds,
                    "t_r_bound": t_r_bound,
                    "t_r_bound_log10": t_r_bound_log10,
                    "t_r_bound_note": t_r_bound_note,
                    "t_r_holds": w.resting_holds,
                })
            })
            .collect();
        let state_box = match &self.state_box.source {
            BoxSource::Baseline { relative_margin, absolute_margin, divergence } => json!({
                "source": "baseline",
                "relative_margin": relative_margin,
                "absolute_margin": absolute_margin,
                "baseline_diverged_at": divergence.as_ref().map(|d| d.time),
                "subsystems": self.state_box.boxes.iter().map(box_json).collect::<Vec<_>>(),
            }),
            BoxSource::Given => json!({
                "source": "given",
                "subsystems": self.state_box.boxes.iter().map(box_json).collect::<Vec<_>>(),
            }),
            BoxSource::Unused => json!({ "source": "unused", "subsystems": [] }),
        };
        let run = self.run.as_ref().map(|run| {
            json!({
                "diverged_at": run.divergence.as_ref().map(|d| d.time),
                "left_box": run.left_box.as_ref().map(|exit| json!({
                    "t": exit.time,
                    "state": exit.state,
                    "value": exit.value.map_or(Value::Null, number),
                    "range": [exit.range.0, exit.range.1],
                })),
                "visited": run.visited.iter().map(box_json).collect::<Vec<_>>(),
                "max_theta_hat_norm": run.max_weight_norm.iter().map(|v| number(*v)).collect::<Vec<_>>(),
                "max_lambda_hat": run.max_bounding_parameter.iter().map(|v| number(*v)).collect::<Vec<_>>(),
            })
        });
        let checks: Vec<Value> = self
            .checks
            .iter()
            .map(|c| json!({ "assumption": c.assumption, "status": c.status.keyword().to_lowercase(), "detail": c.explanation() }))
            .collect();
        let mut report = json!({
            "scenario": self.scenario,
            "M": inputs.subsystem_count(),
            "n_m": inputs.max_order(),
            "n_i": inputs.initial_errors.iter().map(Vec::len).collect::<Vec<_>>(),
            "gamma": inputs.gain,
            "gamma_i": self.gains,
            "c_m": inputs.c_max,
            "c_i_m": self.c_max_per_subsystem,
            "b_m": inputs.b_max,
            "b_i_m": self.b_max_per_subsystem,
            "theta_bar": inputs.theta_bar,
            "lambda_bar": inputs.lambda_bar,
            "vartheta_i": inputs.vartheta,
            "z_i_0": inputs.initial_errors,
            "w1": self.duration.w1,
            "w2": self.duration.w2,
            "w3": self.duration.w3,
            "t_d_bound": t_d_bound,
            "t_d_bound_log10": t_d_bound_log10,
            "t_d_bound_note": t_d_bound_note,
            "s_i": self.resting.s,
            "rho1": self.resting.rho1,
            "rho2": self.resting.rho2,
            "kappa": self.resting.kappa,
            "windows": windows,
            "box": state_box,
            "run": run,
            "assumptions": checks,
            "not_applicable": self.not_applicable,
            "theta_bar_source": parameter_bounds_json(&self.parameter_bounds),
            "variants": self
                .variants
                .iter()
                .map(|v| (v.variant.name().to_string(), variant_json(v)))
                .collect::<serde_json::Map<String, Value>>(),
        });
        let object = report.as_object_mut().expect("an object");
        for (name, value) in lipschitz {
            object.insert(name, value);
        }
        report
    }
}
