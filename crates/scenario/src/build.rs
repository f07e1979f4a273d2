//! Validation of a scenario file into the engine's [`Scenario`]: every check, with the position of what fails.

use std::collections::HashMap;
use std::ops::Range;
use std::sync::Arc;

use resilient_anomaly::{
    AnomalyKind, AnomalySchedule, AnomalyWindow, Bias, ComponentValues, Hold, Noise, PacketDrop, Ramp, Replay,
    ReplayMode, Scale, ScheduleError,
};
use resilient_controller::{
    BasisChoice, BoundingChoice, CentreLayout, ControllerSettings, GaussianRbfSettings, Projection, StandardBound,
};
use resilient_model::NetworkBuilder;
use resilient_simulation::{
    ClosedLoopSystem, IntegratorChoice, ScenarioError, ScenarioParameters, Setting, SimulationSettings,
};
use toml::Spanned;

use crate::dynamics::{ExpressionBound, ExpressionSubsystem};
use crate::error::{ScenarioFileError, Source};
use crate::expression::{CONSTANTS, FUNCTIONS, FUNCTIONS2, parse};
use crate::expression::{Expression, Input, Resolved, Variable};
use crate::raw::{
    ChannelReference, Number, Numbers, Parameters, RawAnomaly, RawChannels, RawFile, RawInterconnection, RawSimulation,
    RawSubsystem,
};
use crate::suggest::closest;
use crate::{ScenarioFile, SubsystemExpressions};

/// The largest subsystem order a file may declare.
pub const MAX_ORDER: usize = 64;

/// The largest number of subsystems a file may declare.
pub const MAX_SUBSYSTEMS: usize = 100_000;

/// The largest number of windows a generator may produce, and a schedule may hold over all its blocks.
pub const MAX_GENERATED_WINDOWS: usize = 1_000_000;

/// The largest number of (window, attacked channel) pairs a schedule may hold, over all `[[anomaly]]` blocks: the
/// memory and the work of the channel layer grow with it.
pub const MAX_WINDOW_CHANNELS: usize = 10_000_000;

/// The largest seed of a random kind (2^53: every seed up to it is exact as an f64, as summaries record it).
pub const MAX_SEED: i64 = 1 << 53;

/// The anomaly kinds a window may name (`kind`, default `replay`).
pub const KINDS: &[&str] = &["replay", "hold", "drop", "bias", "ramp", "scale", "noise"];

/// Sampling period of `drop` and redraw period of `noise` when the file gives none, in seconds.
pub const DEFAULT_PACKET_PERIOD: f64 = 0.01;

type Result<T> = std::result::Result<T, ScenarioFileError>;

/// Reads `text` (named `file` in messages) into a validated scenario.
pub fn build(file: &str, text: &str) -> Result<ScenarioFile> {
    let source = Source { file, text };
    let raw: RawFile = toml::from_str(text).map_err(|e| source.toml_error(&e))?;
    Builder { source }.build(raw)
}

struct Builder<'a> {
    source: Source<'a>,
}

/// Which expression is being read: decides which names it may use.
#[derive(Clone, Copy, PartialEq)]
enum Field {
    Nominal,
    Uncertainty,
    Omega,
    /// An interconnection; `Some(j)` for the term χ_ij of one neighbour.
    Interconnection(Option<usize>),
}

impl Field {
    fn key(self) -> &'static str {
        match self {
            Field::Nominal => "nominal",
            Field::Uncertainty => "uncertainty",
            Field::Omega => "omega",
            Field::Interconnection(_) => "interconnection",
        }
    }
}

/// What the builder knows about a subsystem while reading the others' expressions.
struct Declared {
    name: String,
    order: usize,
}

/// The declared subsystems in file order, with an index by name: lookups stay O(1) per name, so loading is linear
/// in the number of subsystems (the list alone made every lookup a scan).
#[derive(Default)]
struct Declarations {
    list: Vec<Declared>,
    by_name: HashMap<String, usize>,
}

impl Declarations {
    fn push(&mut self, declared: Declared) {
        self.by_name.insert(declared.name.clone(), self.list.len());
        self.list.push(declared);
    }

    /// The index of the subsystem named `name`.
    fn position(&self, name: &str) -> Option<usize> {
        self.by_name.get(name).copied()
    }

    /// Every name, for "did you mean" on the error path.
    fn names(&self) -> Vec<&str> {
        self.list.iter().map(|d| d.name.as_str()).collect()
    }
}

impl std::ops::Deref for Declarations {
    type Target = [Declared];
    fn deref(&self) -> &[Declared] {
        &self.list
    }
}

/// A subsystem's merged settings: its own value, else the `[defaults]` one (flagged).
struct Merged<'a> {
    own: &'a RawSubsystem,
    defaults: Option<&'a RawSubsystem>,
}

impl<'a> Merged<'a> {
    fn get<T>(&self, field: impl Fn(&'a RawSubsystem) -> Option<&'a T>) -> Option<(&'a T, bool)> {
        field(self.own).map(|v| (v, false)).or_else(|| self.defaults.and_then(&field).map(|v| (v, true)))
    }
}

fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_alphabetic() || c == '_') && chars.all(|c| c.is_alphanumeric() || c == '_')
}

/// `x1`, `x2`, … → the 0-based component.
fn state_index(name: &str) -> Option<usize> {
    let digits = name.strip_prefix('x')?;
    if digits.is_empty() || !digits.chars().all(|c| c.is_ascii_digit()) {
        return None;
    }
    digits.parse::<usize>().ok()?.checked_sub(1)
}

fn state_names(order: usize) -> String {
    match order {
        1 => "x1".into(),
        2 => "x1, x2".into(),
        3 => "x1, x2, x3".into(),
        n => format!("x1 … x{n}"),
    }
}

fn span<T>(value: &Spanned<T>) -> Range<usize> {
    value.span()
}

impl Builder<'_> {
    fn error(&self, at: Range<usize>, context: impl Into<String>, message: impl Into<String>) -> ScenarioFileError {
        self.source.error(at, Some(context.into()), message)
    }

    fn finite(&self, value: &Number, context: &str) -> Result<f64> {
        let v = *value.get_ref();
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.error(span(value), context, format!("must be a finite number, got {v}")))
        }
    }

    fn positive(&self, value: &Number, context: &str) -> Result<f64> {
        let v = self.finite(value, context)?;
        if v > 0.0 { Ok(v) } else { Err(self.error(span(value), context, format!("must be > 0, got {v}"))) }
    }

    fn non_negative(&self, value: &Number, context: &str) -> Result<f64> {
        let v = self.finite(value, context)?;
        if v >= 0.0 { Ok(v) } else { Err(self.error(span(value), context, format!("must be ≥ 0, got {v}"))) }
    }

    fn keyword<'k>(&self, value: &Spanned<String>, context: &str, allowed: &[&'k str]) -> Result<&'k str> {
        let word = value.get_ref().as_str();
        if let Some(k) = allowed.iter().find(|k| **k == word) {
            return Ok(k);
        }
        let mut error = self.error(span(value), context, format!("unknown value `{word}`"));
        let list = allowed.iter().map(|a| format!("`{a}`")).collect::<Vec<_>>().join(", ");
        error = error.with_help(match closest(word, allowed) {
            Some(s) => format!("did you mean `{s}`? the values are {list}"),
            None => format!("the values are {list}"),
        });
        Err(error)
    }

    fn parameters(&self, parameters: &Parameters, context: &str, into: &mut Vec<(String, f64)>) -> Result<()> {
        for (name, value) in parameters {
            let key = name.get_ref();
            let here = format!("{context}, `{key}`");
            if !is_identifier(key) {
                return Err(self.error(
                    span(name),
                    &here,
                    format!("`{key}` cannot be used in expressions: a parameter name is letters, digits and `_`, not starting with a digit"),
                ));
            }
            let reserved = if key == "t" || state_index(key).is_some() {
                Some("a variable")
            } else if FUNCTIONS.iter().any(|(f, _)| f == key) || FUNCTIONS2.iter().any(|(f, _)| f == key) {
                Some("a function")
            } else if CONSTANTS.iter().any(|(c, _)| c == key) {
                Some("a constant")
            } else {
                None
            };
            if let Some(what) = reserved {
                return Err(self.error(
                    span(name),
                    &here,
                    format!("`{key}` is {what} in expressions; rename the parameter"),
                ));
            }
            let value = self.finite(value, &here)?;
            match into.iter_mut().find(|(n, _)| n == key) {
                Some(existing) => existing.1 = value,
                None => into.push((key.clone(), value)),
            }
        }
        Ok(())
    }

    fn build(&self, raw: RawFile) -> Result<ScenarioFile> {
        let mut global = Vec::new();
        self.parameters(&raw.parameters, "[parameters]", &mut global)?;
        let defaults = raw.defaults.as_ref().map(|d| d.get_ref());
        if let Some(d) = &raw.defaults {
            for (present, key) in [
                (d.get_ref().name.as_ref().map(span), "name"),
                (d.get_ref().interconnection.as_ref().map(span), "interconnection"),
            ] {
                if let Some(at) = present {
                    return Err(self.error(
                        at,
                        "[defaults]",
                        format!("`{key}` differs from subsystem to subsystem and has no default; set it in each [[subsystem]]"),
                    ));
                }
            }
        }
        if raw.subsystem.is_empty() {
            return Err(ScenarioFileError::whole_file(self.source.file, "the file defines no subsystem").with_help(
                "add a `[[subsystem]]` block for each subsystem, with name, order, initial_state, gain and nominal",
            ));
        }
        if raw.subsystem.len() > MAX_SUBSYSTEMS {
            return Err(ScenarioFileError::whole_file(
                self.source.file,
                format!("{} subsystems exceed the limit of {MAX_SUBSYSTEMS}", raw.subsystem.len()),
            ));
        }

        // Names and orders first: every expression may refer to every subsystem.
        let mut declared = Declarations::default();
        for (index, block) in raw.subsystem.iter().enumerate() {
            let table = format!("[[subsystem]] {}", index + 1);
            let own = block.get_ref();
            let merged = Merged { own, defaults };
            let name = own.name.as_ref().ok_or_else(|| self.error(span(block), &table, "missing key `name`"))?;
            let text = name.get_ref();
            if !is_identifier(text) {
                return Err(self.error(
                    span(name),
                    format!("{table}, `name`"),
                    format!("`{text}` cannot be used in expressions (`{text}.x1`): a name is letters, digits and `_`, not starting with a digit"),
                ));
            }
            if let Some(first) = declared.position(text) {
                return Err(self.error(
                    span(name),
                    format!("{table}, `name`"),
                    format!("`{text}` is already the name of [[subsystem]] {}", first + 1),
                ));
            }
            let table = format!("{table} (`{text}`)");
            let (order, from_defaults) = merged
                .get(|s| s.order.as_ref())
                .ok_or_else(|| self.error(span(block), &table, "missing key `order` (set it here or in [defaults])"))?;
            let context = field_context(&table, "order", from_defaults);
            let value = *order.get_ref();
            if value < 1 || value > MAX_ORDER as i64 {
                return Err(self.error(
                    span(order),
                    context,
                    format!("must be between 1 and {MAX_ORDER}, got {value}"),
                ));
            }
            declared.push(Declared { name: text.clone(), order: value as usize });
        }

        let mut network = NetworkBuilder::new();
        let mut controllers = Vec::with_capacity(declared.len());
        let mut initial_state = Vec::new();
        let mut expressions = Vec::with_capacity(declared.len());
        for (index, block) in raw.subsystem.iter().enumerate() {
            let own = block.get_ref();
            let merged = Merged { own, defaults };
            let table = format!("[[subsystem]] {} (`{}`)", index + 1, declared[index].name);
            let order = declared[index].order;
            let mut parameters = global.clone();
            if let Some(d) = defaults.and_then(|d| d.parameters.as_ref()) {
                self.parameters(d, "[defaults] parameters", &mut parameters)?;
            }
            if let Some(p) = own.parameters.as_ref() {
                self.parameters(p, &format!("{table} parameters"), &mut parameters)?;
            }
            let scope = Scope { builder: self, declared: &declared, index, parameters: &parameters };

            // x_i(0)
            let (state, from_defaults) = merged.get(|s| s.initial_state.as_ref()).ok_or_else(|| {
                self.error(span(block), &table, "missing key `initial_state` (set it here or in [defaults])")
            })?;
            let context = field_context(&table, "initial_state", from_defaults);
            if state.get_ref().len() != order {
                return Err(self.error(
                    span(state),
                    context,
                    format!("has {} values for a subsystem of order {order}", state.get_ref().len()),
                ));
            }
            for value in state.get_ref() {
                initial_state.push(self.finite(value, &context)?);
            }

            // α_i, η_i, β_i
            let (nominal, from_defaults) = merged.get(|s| s.nominal.as_ref()).ok_or_else(|| {
                self.error(
                    span(block),
                    &table,
                    "missing key `nominal` (the nominal dynamics α_i; write \"0\" for none)",
                )
            })?;
            let (nominal, _) = scope.expression(
                nominal,
                Field::Nominal,
                &field_context(&table, "nominal", from_defaults),
                &[],
                None,
            )?;
            let uncertainty = match merged.get(|s| s.uncertainty.as_ref()) {
                Some((text, from_defaults)) => {
                    let context = field_context(&table, "uncertainty", from_defaults);
                    scope.expression(text, Field::Uncertainty, &context, &[], None)?.0
                }
                None => constant_zero(),
            };
            let (neighbours, terms, per_neighbour) = match &own.interconnection {
                None => (Vec::new(), Vec::new(), false),
                Some(value) => scope.interconnection(value, &format!("{table}, `interconnection`"))?,
            };
            let neighbour_orders: Vec<usize> = neighbours.iter().map(|&j| declared[j].order).collect();
            let dynamics = Arc::new(ExpressionSubsystem::new(order, nominal, uncertainty, terms, &neighbour_orders));
            network.add_subsystem(declared[index].name.clone(), dynamics.clone(), neighbours);

            // The controller.
            let (settings, bound) = self.controller(&merged, &scope, &table, order, span(block))?;
            controllers.push(settings);
            expressions.push(SubsystemExpressions { dynamics, bound, per_neighbour });
        }
        let network = network.build().map_err(|e| ScenarioFileError::whole_file(self.source.file, e.to_string()))?;
        let system = ClosedLoopSystem::new(network, controllers, initial_state)
            .map_err(|e| ScenarioFileError::whole_file(self.source.file, e.to_string()))?;

        let (windows, origins) = self.windows(&raw.anomaly, &declared)?;
        let replay_mode = match &raw.replay {
            None => ReplayMode::Measurements,
            Some(value) => {
                if windows.is_empty() {
                    return Err(self
                        .error(span(value), "`replay`", "a replay mode is given but the file has no [[anomaly]] window")
                        .with_help("add an [[anomaly]] block, or remove `replay`"));
                }
                let keyword = self.keyword(value, "`replay`", &["measurements", "controller"])?;
                ReplayMode::from_keyword(keyword).expect("listed")
            }
        };
        let schedule = AnomalySchedule::new(windows, replay_mode, declared.len())
            .map_err(|e| self.schedule_error(e, &origins, &raw.anomaly, &declared))?;

        let settings = self.simulation(raw.simulation.as_ref(), raw.output.as_ref())?;
        if let Some(origin) = origins.iter().find(|o| o.start >= settings.horizon) {
            return Err(self.error(
                origin.at.clone(),
                describe_origin(origin, &raw.anomaly),
                format!(
                    "the window starts at {} s, at or after the horizon T = {} s: it would never act",
                    origin.start, settings.horizon
                ),
            )
            .with_help("remove the window or lengthen `horizon` in [simulation]; a window that ends after the horizon is cut there"));
        }
        let description = raw.description.map(|d| d.into_inner()).unwrap_or_default();
        let parameters =
            ScenarioParameters { name: self.source.file.to_string(), description, system, schedule, settings };
        let scenario = parameters.check().map_err(|e| self.scenario_error(e, raw.simulation.as_ref()))?;
        Ok(ScenarioFile { scenario, expressions })
    }

    /// A scenario that does not check, at the key of `[simulation]` it names (the whole file when the setting is a
    /// default), spelled as the file's keys.
    fn scenario_error(&self, error: ScenarioError, simulation: Option<&Spanned<RawSimulation>>) -> ScenarioFileError {
        let ScenarioError::Setting(setting) = &error else {
            return ScenarioFileError::whole_file(self.source.file, error.to_string());
        };
        let Some(raw) = simulation else {
            return ScenarioFileError::whole_file(self.source.file, error.to_string());
        };
        let values = raw.get_ref();
        let value = match setting.setting() {
            Setting::Dt => values.dt.as_ref(),
            Setting::Rtol => values.rtol.as_ref(),
            Setting::Atol => values.atol.as_ref(),
            Setting::Horizon => values.horizon.as_ref(),
            Setting::Sample => values.sample.as_ref(),
            Setting::MetricInterval => values.metric_interval.as_ref(),
            Setting::DivergenceThreshold => values.divergence_threshold.as_ref(),
            Setting::ConvergenceTolerance => values.convergence_tolerance.as_ref(),
            Setting::ConvergenceWindow => values.convergence_window.as_ref(),
            _ => None,
        };
        let key = |s: Setting| format!("`{}`", s.key());
        let at = value.map_or(span(raw), span);
        self.error(at, format!("[simulation], `{}`", setting.setting().key()), setting.describe(&key))
    }

    fn controller(
        &self,
        merged: &Merged<'_>,
        scope: &Scope<'_>,
        table: &str,
        order: usize,
        block: Range<usize>,
    ) -> Result<(ControllerSettings, Option<Arc<ExpressionBound>>)> {
        let (gain, from_defaults) = merged.get(|s| s.gain.as_ref()).ok_or_else(|| {
            self.error(block.clone(), table, "missing key `gain` (γ_i; set it here or in [defaults])")
        })?;
        let gain = self.positive(gain, &field_context(table, "gain", from_defaults))?;

        let mut basis = GaussianRbfSettings::default();
        // Field-wise: [defaults] basis first, then the subsystem's own keys.
        for (raw, from_defaults) in
            [(merged.defaults.and_then(|d| d.basis.as_ref()), true), (merged.own.basis.as_ref(), false)]
        {
            let Some(raw) = raw else { continue };
            let raw = raw.get_ref();
            let context = |key: &str| field_context(table, &format!("basis.{key}"), from_defaults);
            if let Some(count) = &raw.count {
                let value = *count.get_ref();
                if value < 0 {
                    return Err(self.error(span(count), context("count"), format!("must be ≥ 0, got {value}")));
                }
                basis.count = usize::try_from(value).unwrap_or(usize::MAX);
            }
            if let Some(width) = &raw.width {
                basis.width = self.positive(width, &context("width"))?;
            }
            if let Some(range) = &raw.range {
                let values = range.get_ref();
                if values.len() != 2 {
                    return Err(self.error(
                        span(range),
                        context("range"),
                        format!("give [low, high], got {} values", values.len()),
                    ));
                }
                let (low, high) =
                    (self.finite(&values[0], &context("range"))?, self.finite(&values[1], &context("range"))?);
                if high < low {
                    return Err(self.error(span(range), context("range"), format!("low {low} is above high {high}")));
                }
                basis.low = low;
                basis.high = high;
            }
            if let Some(layout) = &raw.layout {
                basis.layout = match self.keyword(layout, &context("layout"), &["diagonal", "grid"])? {
                    "grid" => CentreLayout::Grid,
                    _ => CentreLayout::Diagonal,
                };
            }
        }
        // The engine's own limit on the basis size (a `grid` grows as count^n), reported at the basis table.
        let probe = ControllerSettings { basis: BasisChoice::Gaussian(basis), ..ControllerSettings::paper(gain) };
        let weight_count = match probe.build(order) {
            Ok(controller) => controller.weight_count(),
            Err(e) => {
                let at = merged
                    .own
                    .basis
                    .as_ref()
                    .or(merged.defaults.and_then(|d| d.basis.as_ref()))
                    .map_or(block.clone(), span);
                return Err(self.error(at, format!("{table}, `basis`"), e.to_string()));
            }
        };
        let (bounding, bound) = match merged.get(|s| s.omega.as_ref()) {
            None => (BoundingChoice::Standard(StandardBound::EuclideanNorm), None),
            Some((text, from_defaults)) => match StandardBound::from_keyword(text.get_ref().trim()) {
                Some(standard) => (BoundingChoice::Standard(standard), None),
                None => {
                    let context = field_context(table, "omega", from_defaults);
                    let (expression, _) =
                        scope.expression(text, Field::Omega, &context, &["one", "norm", "norm1"], None)?;
                    let bound = Arc::new(ExpressionBound::new(expression));
                    (BoundingChoice::Custom(bound.clone()), Some(bound))
                }
            },
        };

        let vector = |key: &str,
                      numbers: Option<(&Spanned<Numbers>, bool)>,
                      default: f64,
                      non_negative: bool|
         -> Result<Vec<f64>> {
            let Some((numbers, from_defaults)) = numbers else { return Ok(vec![default]) };
            let context = field_context(table, key, from_defaults);
            let check =
                |n: &Number| if non_negative { self.non_negative(n, &context) } else { self.finite(n, &context) };
            match numbers.get_ref() {
                Numbers::Scalar(v) => {
                    let number = Spanned::new(span(numbers), *v);
                    Ok(vec![check(&number)?])
                }
                Numbers::Vector(values) => {
                    if values.len() != weight_count {
                        return Err(self.error(
                            span(numbers),
                            context.clone(),
                            format!(
                                "has {} values; give one number, or one per basis function ({weight_count})",
                                values.len()
                            ),
                        ));
                    }
                    values.iter().map(check).collect()
                }
            }
        };
        let initial_weights = vector("initial_weights", merged.get(|s| s.initial_weights.as_ref()), 1.0, false)?;
        let weight_adaptation_gain =
            vector("weight_adaptation_gain", merged.get(|s| s.weight_adaptation_gain.as_ref()), 1.0, true)?;
        let initial_bounding_parameter = match merged.get(|s| s.initial_bounding_parameter.as_ref()) {
            None => 1.0,
            Some((v, d)) => self.finite(v, &field_context(table, "initial_bounding_parameter", d))?,
        };
        let bounding_adaptation_gain = match merged.get(|s| s.bounding_adaptation_gain.as_ref()) {
            None => 1.0,
            Some((v, d)) => self.non_negative(v, &field_context(table, "bounding_adaptation_gain", d))?,
        };
        let projection = match merged.get(|s| s.projection.as_ref()) {
            None => None,
            Some((raw, d)) => {
                let get = |value: &Option<Number>, key: &str| -> Result<f64> {
                    let context = field_context(table, &format!("projection.{key}"), d);
                    match value {
                        Some(v) => self.positive(v, &context),
                        None => Err(self.error(span(raw), context, format!("missing key `{key}`"))),
                    }
                };
                Some(Projection {
                    weight_bound: get(&raw.get_ref().weight_bound, "weight_bound")?,
                    bounding_parameter_bound: get(&raw.get_ref().bounding_parameter_bound, "bounding_parameter_bound")?,
                })
            }
        };
        let settings = ControllerSettings {
            gain,
            basis: BasisChoice::Gaussian(basis),
            bounding,
            initial_weights,
            initial_bounding_parameter,
            weight_adaptation_gain,
            bounding_adaptation_gain,
            projection,
            ..ControllerSettings::paper(gain)
        };
        // Everything is checked above; the engine's own validation must agree.
        settings.build(order).map_err(|e| self.error(block, table, e.to_string()))?;
        Ok((settings, bound))
    }

    fn windows(
        &self,
        blocks: &[Spanned<RawAnomaly>],
        declared: &Declarations,
    ) -> Result<(Vec<AnomalyWindow>, Vec<Origin>)> {
        let mut windows = Vec::new();
        let mut origins = Vec::new();
        let mut pair_count = 0usize;
        for (block_index, block) in blocks.iter().enumerate() {
            let raw = block.get_ref();
            let table = format!("[[anomaly]] {}", block_index + 1);
            let here = |key: &str| format!("{table}, `{key}`");
            let kind_name = match &raw.kind {
                Some(kind) => self.keyword(kind, &here("kind"), KINDS)?,
                None => "replay",
            };
            let duration = raw
                .duration
                .as_ref()
                .ok_or_else(|| self.error(span(block), &table, "missing key `duration` (t_d,h in seconds)"))?;
            let duration = self.positive(duration, &here("duration"))?;
            let channels = raw.channels.as_ref().ok_or_else(|| {
                self.error(
                    span(block),
                    &table,
                    "missing key `channels` (subsystem names or 1-based numbers, or \"all\")",
                )
            })?;
            let channels = self.channels(channels, declared, &here("channels"))?;
            let orders: Vec<usize> = channels.iter().map(|&c| declared[c].order).collect();
            let kind = self.anomaly_kind(kind_name, raw, block, &table, &orders)?;

            let forms = [raw.start.is_some(), raw.starts.is_some(), raw.first_start.is_some()];
            if forms.iter().filter(|f| **f).count() != 1 {
                return Err(self.error(
                    span(block),
                    &table,
                    if forms.iter().any(|f| *f) {
                        "give only one of `start` (one window), `starts` (a list) and `first_start` (periodic)"
                    } else {
                        "missing the window's start: give `start` (one window), `starts` (a list) or `first_start` with `count` and `resting_time` (periodic)"
                    },
                ));
            }
            if raw.first_start.is_none() {
                for (value, key) in
                    [(raw.count.as_ref().map(span), "count"), (raw.resting_time.as_ref().map(span), "resting_time")]
                {
                    if let Some(at) = value {
                        return Err(self.error(
                            at,
                            here(key),
                            format!("`{key}` belongs to a periodic generator: give `first_start` too"),
                        ));
                    }
                }
            }
            let mut starts: Vec<(f64, Range<usize>)> = Vec::new();
            if let Some(start) = &raw.start {
                starts.push((self.non_negative(start, &here("start"))?, span(start)));
            }
            if let Some(list) = &raw.starts {
                if list.get_ref().is_empty() {
                    return Err(self.error(
                        span(list),
                        here("starts"),
                        "is empty: an anomaly block needs at least one window",
                    ));
                }
                for start in list.get_ref() {
                    starts.push((self.non_negative(start, &here("starts"))?, span(start)));
                }
            }
            if let Some(first) = &raw.first_start {
                let first_value = self.non_negative(first, &here("first_start"))?;
                let count = raw.count.as_ref().ok_or_else(|| {
                    self.error(span(block), &table, "missing key `count` (how many periodic windows)")
                })?;
                let n = *count.get_ref();
                if n < 1 || n as u64 > MAX_GENERATED_WINDOWS as u64 {
                    return Err(self.error(
                        span(count),
                        here("count"),
                        format!("must be between 1 and {MAX_GENERATED_WINDOWS}, got {n}"),
                    ));
                }
                let resting = raw.resting_time.as_ref().ok_or_else(|| {
                    self.error(span(block), &table, "missing key `resting_time` (t_r between windows, in seconds)")
                })?;
                let resting = self.non_negative(resting, &here("resting_time"))?;
                // Window k starts at first + k·(t_d + t_r): a product, never repeated addition.
                let period = duration + resting;
                for k in 0..n as usize {
                    starts.push((first_value + k as f64 * period, span(first)));
                }
            }
            let total = windows.len() + starts.len();
            if total > MAX_GENERATED_WINDOWS {
                return Err(self.error(
                    span(block),
                    &table,
                    format!(
                        "the schedule has {total} windows with this block's {}, more than the limit of \
                         {MAX_GENERATED_WINDOWS} windows in all",
                        starts.len()
                    ),
                ));
            }
            let pairs = pair_count + starts.len().saturating_mul(channels.len());
            if pairs > MAX_WINDOW_CHANNELS {
                return Err(self.error(
                    span(block),
                    &table,
                    format!(
                        "the schedule attacks {pairs} (window, channel) pairs with this block's {} windows on {} \
                         channels, more than the limit of {MAX_WINDOW_CHANNELS}",
                        starts.len(),
                        channels.len()
                    ),
                ));
            }
            pair_count = pairs;
            for (k, (start, at)) in starts.into_iter().enumerate() {
                windows.push(AnomalyWindow { start, duration, channels: channels.clone(), kind: kind.clone() });
                origins.push(Origin { block: block_index, index_in_block: k, start, at });
            }
        }
        Ok((windows, origins))
    }

    /// The window's kind and its parameters (keys that do not belong to the kind are refused).
    fn anomaly_kind(
        &self,
        kind: &str,
        raw: &RawAnomaly,
        block: &Spanned<RawAnomaly>,
        table: &str,
        orders: &[usize],
    ) -> Result<Arc<dyn AnomalyKind>> {
        let here = |key: &str| format!("{table}, `{key}`");
        let present: [(&str, Option<Range<usize>>); 8] = [
            ("delay", raw.delay.as_ref().map(span)),
            ("probability", raw.probability.as_ref().map(span)),
            ("period", raw.period.as_ref().map(span)),
            ("seed", raw.seed.as_ref().map(span)),
            ("offset", raw.offset.as_ref().map(span)),
            ("rate", raw.rate.as_ref().map(span)),
            ("gain", raw.gain.as_ref().map(span)),
            ("deviation", raw.deviation.as_ref().map(span)),
        ];
        let allowed: &[&str] = match kind {
            "replay" => &["delay"],
            "hold" => &[],
            "drop" => &["probability", "period", "seed"],
            "bias" => &["offset"],
            "ramp" => &["rate"],
            "scale" => &["gain"],
            _ => &["deviation", "period", "seed"],
        };
        for (key, at) in &present {
            if let Some(at) = at
                && !allowed.contains(key)
            {
                let expected = if allowed.is_empty() {
                    format!("kind `{kind}` takes no parameter")
                } else {
                    format!(
                        "kind `{kind}` takes {}",
                        allowed.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", ")
                    )
                };
                return Err(self.error(
                    at.clone(),
                    here(key),
                    format!("`{key}` does not apply to this window: {expected}"),
                ));
            }
        }
        let missing = |key: &str, what: &str| {
            self.error(span(block), table, format!("missing key `{key}` ({what}) for kind `{kind}`"))
        };
        let period = |default: f64| -> Result<f64> {
            raw.period.as_ref().map_or(Ok(default), |p| self.positive(p, &here("period")))
        };
        let seed = || -> Result<u64> {
            match &raw.seed {
                None => Ok(1),
                // Summaries and manifests record parameters as f64: seeds above 2^53 would print rounded.
                Some(seed) if (0..=MAX_SEED).contains(seed.get_ref()) => Ok(*seed.get_ref() as u64),
                Some(seed) if *seed.get_ref() > MAX_SEED => Err(self.error(
                    span(seed),
                    here("seed"),
                    format!("must be at most 2^53 = {MAX_SEED} (summaries record it exactly), got {}", seed.get_ref()),
                )),
                Some(seed) => Err(self.error(span(seed), here("seed"), format!("must be ≥ 0, got {}", seed.get_ref()))),
            }
        };
        let values = |value: &Option<Spanned<Numbers>>, key: &str, what: &str| -> Result<ComponentValues> {
            let value = value.as_ref().ok_or_else(|| missing(key, what))?;
            let numbers = match value.get_ref() {
                Numbers::Scalar(v) if v.is_finite() => vec![*v],
                Numbers::Scalar(v) => {
                    return Err(self.error(span(value), here(key), format!("must be a finite number, got {v}")));
                }
                Numbers::Vector(list) => list.iter().map(|n| self.finite(n, &here(key))).collect::<Result<Vec<_>>>()?,
            };
            if numbers.is_empty() {
                return Err(self.error(span(value), here(key), "is empty: give one value or one per state"));
            }
            if numbers.len() > 1
                && let Some(order) = orders.iter().find(|o| **o != numbers.len())
            {
                return Err(self.error(
                    span(value),
                    here(key),
                    format!(
                        "has {} values but an attacked channel has {order} states: give one value or one per state",
                        numbers.len()
                    ),
                ));
            }
            Ok(ComponentValues(numbers))
        };
        Ok(match kind {
            "replay" => {
                let delay = raw.delay.as_ref().ok_or_else(|| missing("delay", "the replay delay τ_h in seconds"))?;
                Arc::new(Replay { delay: self.positive(delay, &here("delay"))? })
            }
            "hold" => Arc::new(Hold),
            "drop" => {
                let probability = raw
                    .probability
                    .as_ref()
                    .ok_or_else(|| missing("probability", "the chance that a sample is lost"))?;
                let p = self.finite(probability, &here("probability"))?;
                if !(0.0..=1.0).contains(&p) {
                    return Err(self.error(
                        span(probability),
                        here("probability"),
                        format!("must be in [0, 1], got {p}"),
                    ));
                }
                Arc::new(PacketDrop { probability: p, period: period(DEFAULT_PACKET_PERIOD)?, seed: seed()? })
            }
            "bias" => Arc::new(Bias { offsets: values(&raw.offset, "offset", "the injected offset per state")? }),
            "ramp" => Arc::new(Ramp { rates: values(&raw.rate, "rate", "the offset's growth per second, per state")? }),
            "scale" => Arc::new(Scale { gains: values(&raw.gain, "gain", "the factor on each delivered state")? }),
            _ => {
                let deviations = values(&raw.deviation, "deviation", "the noise's standard deviation per state")?;
                if let Some(bad) = deviations.0.iter().find(|d| **d < 0.0) {
                    let at = raw.deviation.as_ref().map(span).unwrap_or_else(|| span(block));
                    return Err(self.error(at, here("deviation"), format!("must be ≥ 0, got {bad}")));
                }
                Arc::new(Noise { deviations, period: period(DEFAULT_PACKET_PERIOD)?, seed: seed()? })
            }
        })
    }

    fn channels(&self, channels: &Spanned<RawChannels>, declared: &Declarations, context: &str) -> Result<Vec<usize>> {
        let list = match channels.get_ref() {
            RawChannels::All => return Ok((0..declared.len()).collect()),
            RawChannels::List(list) => list,
        };
        if list.is_empty() {
            return Err(self.error(span(channels), context, "is empty: a window attacks at least one channel"));
        }
        let mut resolved: Vec<usize> = Vec::with_capacity(list.len());
        for channel in list {
            let index = match channel.get_ref() {
                ChannelReference::Name(name) => declared.position(name).ok_or_else(|| {
                    let mut error = self.error(span(channel), context, format!("no subsystem is named `{name}`"));
                    if let Some(s) = closest(name, &declared.names()) {
                        error = error.with_help(format!("did you mean `{s}`?"));
                    }
                    error
                })?,
                ChannelReference::Number(number) => {
                    if *number < 1 || *number as u64 > declared.len() as u64 {
                        return Err(self.error(
                            span(channel),
                            context,
                            format!(
                                "channel {number} does not exist: channels are the subsystems' numbers 1 … {} (or their names)",
                                declared.len()
                            ),
                        ));
                    }
                    *number as usize - 1
                }
            };
            if resolved.contains(&index) {
                return Err(self.error(
                    span(channel),
                    context,
                    format!("channel {} (`{}`) is listed twice", index + 1, declared[index].name),
                ));
            }
            resolved.push(index);
        }
        Ok(resolved)
    }

    fn schedule_error(
        &self,
        error: ScheduleError,
        origins: &[Origin],
        blocks: &[Spanned<RawAnomaly>],
        declared: &Declarations,
    ) -> ScenarioFileError {
        let describe = |o: &Origin| describe_origin(o, blocks);
        match error {
            ScheduleError::Overlap { channel, first, first_start, first_end, second, second_start, second_end } => {
                let (earlier, later) = (&origins[first - 1], &origins[second - 1]);
                self.error(
                    later.at.clone(),
                    describe(later),
                    format!(
                        "[{second_start} s, {second_end} s) overlaps {} [{first_start} s, {first_end} s) on channel {channel} (`{}`); windows on one channel must not overlap",
                        describe(earlier),
                        declared[channel - 1].name
                    ),
                )
            }
            other => {
                let window = match &other {
                    ScheduleError::NonFinite { window, .. }
                    | ScheduleError::NegativeStart { window, .. }
                    | ScheduleError::NonPositiveDuration { window, .. }
                    | ScheduleError::NonPositiveDelay { window, .. }
                    | ScheduleError::InvalidParameter { window, .. }
                    | ScheduleError::NoChannels { window }
                    | ScheduleError::UnknownChannel { window, .. }
                    | ScheduleError::DuplicateChannel { window, .. } => Some(*window),
                    ScheduleError::Overlap { .. } => None,
                };
                match window.and_then(|w| origins.get(w - 1)) {
                    Some(origin) => self.error(origin.at.clone(), describe(origin), other.to_string()),
                    None => ScenarioFileError::whole_file(self.source.file, other.to_string()),
                }
            }
        }
    }

    fn simulation(
        &self,
        raw: Option<&Spanned<RawSimulation>>,
        output: Option<&Spanned<crate::raw::RawOutput>>,
    ) -> Result<SimulationSettings> {
        let mut settings = SimulationSettings::default();
        if let Some(weights) = output.and_then(|o| o.get_ref().weights.as_ref()) {
            settings.record_weights = *weights.get_ref();
        }
        let Some(raw) = raw else {
            return Ok(settings);
        };
        let table = "[simulation]";
        let simulation = raw.get_ref();
        let here = |key: &str| format!("{table}, `{key}`");
        let integrator = match &simulation.integrator {
            None => "rk4",
            Some(value) => self.keyword(value, &here("integrator"), &["rk4", "dp5"])?,
        };
        let wrong = |value: &Option<Number>, key: &str, belongs: &str| -> Result<()> {
            match value {
                Some(v) => Err(self.error(
                    span(v),
                    here(key),
                    format!("`{key}` applies to the {belongs} integrator, but `integrator` is {integrator}"),
                )),
                None => Ok(()),
            }
        };
        settings.integrator = if integrator == "rk4" {
            wrong(&simulation.rtol, "rtol", "dp5")?;
            wrong(&simulation.atol, "atol", "dp5")?;
            let dt = match &simulation.dt {
                Some(v) => self.positive(v, &here("dt"))?,
                None => IntegratorChoice::DEFAULT_DT,
            };
            IntegratorChoice::Rk4 { dt }
        } else {
            wrong(&simulation.dt, "dt", "rk4")?;
            let rtol = simulation.rtol.as_ref().map(|v| self.positive(v, &here("rtol"))).transpose()?;
            let atol = simulation.atol.as_ref().map(|v| self.positive(v, &here("atol"))).transpose()?;
            IntegratorChoice::Dp5 {
                rtol: rtol.unwrap_or(IntegratorChoice::DEFAULT_RTOL),
                atol: atol.unwrap_or(IntegratorChoice::DEFAULT_ATOL),
            }
        };
        let fields: [(&str, &Option<Number>, &mut f64); 6] = [
            ("horizon", &simulation.horizon, &mut settings.horizon),
            ("sample", &simulation.sample, &mut settings.sample_interval),
            ("metric_interval", &simulation.metric_interval, &mut settings.metric_interval),
            ("divergence_threshold", &simulation.divergence_threshold, &mut settings.divergence_threshold),
            ("convergence_tolerance", &simulation.convergence_tolerance, &mut settings.convergence_tolerance),
            ("convergence_window", &simulation.convergence_window, &mut settings.convergence_window),
        ];
        for (key, value, target) in fields {
            if let Some(v) = value {
                *target = self.positive(v, &here(key))?;
            }
        }
        Ok(settings)
    }
}

/// Where a generated window came from.
struct Origin {
    block: usize,
    index_in_block: usize,
    start: f64,
    at: Range<usize>,
}

/// `[[anomaly]] 2`, or `[[anomaly]] 2 window 3` for a generated window.
fn describe_origin(origin: &Origin, blocks: &[Spanned<RawAnomaly>]) -> String {
    match blocks[origin.block].get_ref().start {
        Some(_) => format!("[[anomaly]] {}", origin.block + 1),
        None => format!("[[anomaly]] {} window {}", origin.block + 1, origin.index_in_block + 1),
    }
}

fn field_context(table: &str, key: &str, from_defaults: bool) -> String {
    if from_defaults { format!("{table}, `{key}` (from [defaults])") } else { format!("{table}, `{key}`") }
}

fn constant_zero() -> Expression {
    let parsed = parse("0", &|_| Err(String::new())).expect("`0` parses");
    Expression::compile("0", &parsed, |_| Input::Time).expect("`0` compiles")
}

/// The names an expression of one subsystem may use.
struct Scope<'a> {
    builder: &'a Builder<'a>,
    declared: &'a Declarations,
    index: usize,
    parameters: &'a [(String, f64)],
}

impl Scope<'_> {
    fn own_order(&self) -> usize {
        self.declared[self.index].order
    }

    fn allowed(&self, field: Field) -> String {
        let mut parts = Vec::new();
        match field {
            Field::Interconnection(Some(j)) => {
                parts.push(format!(
                    "{0}.x1 … {0}.x{1} (the neighbour's states)",
                    self.declared[j].name, self.declared[j].order
                ));
            }
            Field::Interconnection(None) => parts.push("<neighbour>.x1, … (the neighbours' states)".into()),
            _ => parts.push(format!("{} (own states)", state_names(self.own_order()))),
        }
        if field == Field::Uncertainty {
            parts.push("t (time)".into());
        }
        if !self.parameters.is_empty() {
            parts.push(format!(
                "parameters {}",
                self.parameters.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>().join(", ")
            ));
        }
        parts.push("pi".into());
        parts.join("; ")
    }

    fn resolve(&self, name: &str, field: Field) -> std::result::Result<Resolved, String> {
        let own = &self.declared[self.index];
        if let Some((subsystem, state)) = name.split_once('.') {
            let Field::Interconnection(only) = field else {
                return Err(match field {
                    Field::Nominal => format!(
                        "`{name}`: the nominal dynamics α_i(x_i) read the subsystem's own states only (eq. 1); neighbour states belong in `interconnection`"
                    ),
                    Field::Uncertainty => format!(
                        "`{name}`: the uncertainty η_i(x_i, t) reads the subsystem's own states and t only (eq. 1); neighbour states belong in `interconnection`"
                    ),
                    _ => format!("`{name}`: Ω_i(x_i) reads the subsystem's own states only"),
                });
            };
            let Some(j) = self.declared.position(subsystem) else {
                let hint = closest(subsystem, &self.declared.names())
                    .map(|s| format!(" (did you mean `{s}`?)"))
                    .unwrap_or_default();
                return Err(format!("no subsystem is named `{subsystem}`{hint}"));
            };
            if j == self.index {
                return Err(format!(
                    "`{name}` is the subsystem's own state: a subsystem is not its own neighbour (eq. 2 sums over j ≠ i); self-interconnections belong in `nominal`, as `{state}`"
                ));
            }
            if let Some(only) = only
                && only != j
            {
                return Err(format!(
                    "the term for neighbour `{}` reads `{subsystem}`'s state: χ_ij reads x_j only (eq. 2); give a term per neighbour, or one expression for β_i",
                    self.declared[only].name
                ));
            }
            let order = self.declared[j].order;
            return match state_index(state) {
                Some(k) if k < order => Ok(Resolved::Variable(Variable::NeighbourState { subsystem: j, component: k })),
                _ => Err(format!("`{subsystem}` has order {order}: its states are {}", {
                    let names = state_names(order);
                    names.split(", ").map(|s| format!("{subsystem}.{s}")).collect::<Vec<_>>().join(", ")
                })),
            };
        }
        if let Some(k) = state_index(name) {
            if let Field::Interconnection(only) = field {
                let example = only.map_or_else(|| "<neighbour>".to_string(), |j| self.declared[j].name.clone());
                return Err(format!(
                    "`{name}`: the interconnection β_i reads the neighbours' states only (eq. 2): write `{example}.{name}`; terms in the subsystem's own state belong in `nominal`"
                ));
            }
            return if k < own.order {
                Ok(Resolved::Variable(Variable::State(k)))
            } else {
                Err(format!(
                    "`{name}`: the subsystem has order {}, its states are {}",
                    own.order,
                    state_names(own.order)
                ))
            };
        }
        if name == "t" {
            return if field == Field::Uncertainty {
                Ok(Resolved::Variable(Variable::Time))
            } else {
                Err(format!(
                    "`t`: {} does not depend on time; only the uncertainty η_i(x_i, t) does (eq. 1)",
                    match field {
                        Field::Nominal => "the nominal dynamics α_i(x_i)",
                        Field::Omega => "Ω_i(x_i)",
                        _ => "the interconnection β_i(x̄_i)",
                    }
                ))
            };
        }
        if let Some((_, value)) = self.parameters.iter().find(|(n, _)| n == name) {
            return Ok(Resolved::Constant(*value));
        }
        if let Some((_, value)) = CONSTANTS.iter().find(|(n, _)| *n == name) {
            return Ok(Resolved::Constant(*value));
        }
        let mut candidates: Vec<String> = self.parameters.iter().map(|(n, _)| n.clone()).collect();
        match field {
            Field::Interconnection(Some(j)) => {
                candidates.extend((1..=self.declared[j].order).map(|k| format!("{}.x{k}", self.declared[j].name)));
            }
            Field::Interconnection(None) => {}
            _ => candidates.extend((1..=own.order).map(|k| format!("x{k}"))),
        }
        if field == Field::Uncertainty {
            candidates.push("t".into());
        }
        let candidates: Vec<&str> = candidates.iter().map(String::as_str).collect();
        let hint = closest(name, &candidates).map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default();
        Err(format!("unknown name `{name}`{hint}"))
    }

    /// Parses and compiles one expression, reporting errors at their position in the file. Neighbour states are
    /// read by position in the neighbour list: `position` for a term of one neighbour, otherwise the neighbours the
    /// expression reads, in network order (returned).
    fn expression(
        &self,
        text: &Spanned<String>,
        field: Field,
        context: &str,
        keywords: &[&str],
        position: Option<u32>,
    ) -> Result<(Expression, Vec<usize>)> {
        let value = text.get_ref();
        let parsed = parse(value, &|name| self.resolve(name, field)).map_err(|e| {
            let builder = self.builder;
            let exact = builder.source.string_range(span(text), value, e.span.start..e.span.end);
            let mut error = match exact {
                Some(at) => builder.source.error(at, Some(context.to_string()), e.message.clone()),
                None => builder.source.error(
                    span(text),
                    Some(context.to_string()),
                    format!(
                        "{} (at character {} of the expression)",
                        e.message,
                        value[..e.span.start].chars().count() + 1
                    ),
                ),
            };
            let word = value.trim();
            let token = &value[e.span.start..e.span.end];
            let is_name = !token.is_empty() && token.split('.').all(is_identifier);
            if !keywords.is_empty() && is_identifier(word) {
                let list = keywords.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", ");
                error.message = format!("unknown bounding function `{word}`");
                error.help = Some(match closest(word, keywords) {
                    Some(s) => format!(
                        "did you mean `{s}`? omega is {list} or an expression in {}",
                        state_names(self.own_order())
                    ),
                    None => format!("omega is {list} or an expression in {}", state_names(self.own_order())),
                });
            } else if is_name && e.message.starts_with("unknown name") {
                error.help = Some(format!("the names allowed in `{}` are {}", field.key(), self.allowed(field)));
            }
            error
        })?;
        let neighbours = self.neighbours_of(&parsed.variables);
        let expression = Expression::compile(value, &parsed, |variable| match variable {
            Variable::State(k) => Input::State(k as u32),
            Variable::Time => Input::Time,
            Variable::NeighbourState { subsystem, component } => Input::NeighbourState {
                neighbour: position
                    .unwrap_or_else(|| neighbours.iter().position(|&j| j == subsystem).expect("listed") as u32),
                component: component as u32,
            },
        })
        .map_err(|message| self.builder.error(span(text), context, message))?;
        Ok((expression, neighbours))
    }

    fn neighbours_of(&self, variables: &[Variable]) -> Vec<usize> {
        let mut neighbours: Vec<usize> = variables
            .iter()
            .filter_map(|v| match v {
                Variable::NeighbourState { subsystem, .. } => Some(*subsystem),
                _ => None,
            })
            .collect();
        neighbours.sort_unstable();
        neighbours.dedup();
        neighbours
    }

    /// β_i: the neighbour list N_i and the terms. One expression reads its neighbours in network order; a table
    /// lists them in the file's order, one term each. The flag says which form was used.
    fn interconnection(
        &self,
        value: &Spanned<RawInterconnection>,
        context: &str,
    ) -> Result<(Vec<usize>, Vec<Expression>, bool)> {
        match value.get_ref() {
            RawInterconnection::One(text) => {
                let spanned = Spanned::new(span(value), text.clone());
                let (expression, neighbours) =
                    self.expression(&spanned, Field::Interconnection(None), context, &[], None)?;
                Ok((neighbours, vec![expression], false))
            }
            RawInterconnection::PerNeighbour(terms) => {
                let mut neighbours = Vec::with_capacity(terms.len());
                let mut expressions = Vec::with_capacity(terms.len());
                for (key, text) in terms {
                    let name = key.get_ref();
                    let here = format!("{context}.{name}");
                    let Some(j) = self.declared.position(name) else {
                        let mut error = self.builder.error(span(key), &here, format!("no subsystem is named `{name}`"));
                        if let Some(s) = closest(name, &self.declared.names()) {
                            error = error.with_help(format!(
                                "did you mean `{s}`? the keys of `interconnection` are neighbour names"
                            ));
                        }
                        return Err(error);
                    };
                    if j == self.index {
                        return Err(self.builder.error(
                            span(key),
                            &here,
                            "a subsystem is not its own neighbour (eq. 2 sums over j ≠ i); self-interconnections belong in `nominal`",
                        ));
                    }
                    let position = neighbours.len() as u32;
                    let (expression, _) =
                        self.expression(text, Field::Interconnection(Some(j)), &here, &[], Some(position))?;
                    neighbours.push(j);
                    expressions.push(expression);
                }
                Ok((neighbours, expressions, true))
            }
        }
    }
}
