//! The three variants of the bounds (docs/bounds.md): `paper` as printed, `topology` with the interconnection
//! multiplier read from the neighbour graph, `attacked` with it read from the attacked channels of each window.
//!
//! The paper bounds the interconnection term of eq. 83, `Σ_i L_βi Σ_{j∈G_i} c_j,m e_j,h`, by `M L_β c_m e_h`.
//! Regrouped by the channel j whose replayed state the readers i see, it is at most `D_β c_m e_h` with
//! `D_β = max_j Σ_{i: j∈N_i} L_βi` (the largest sum of the readers' constants over a channel), and when the
//! attacked set B_h is known only its channels count. In eq. 88 the same term multiplies `z_i`, and since
//! `Σ_{j∈G_i} c_j,m e_j,h ≤ c_m e_h` for every i, its multiplier is `max_i L_βi` over the readers of an attacked
//! channel, with no factor of M or of a degree.

use crate::error::{BoundsError, input};
use crate::magnitude::Bound;
use crate::theorems::{BoundInputs, Coupling, DurationBound, RestingBound};

/// A variant of the bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Variant {
    /// Theorems 1–2 as printed (γ = min_i γ_i everywhere, `M L_β` in eq. 83 and 88).
    Paper,
    /// D_β from the neighbour graph and the readers' own L_βi (or `d_out,max L_β` when L_β is given), every channel
    /// possibly attacked; γ⁺ = max_i γ_i where γ makes a term grow; ρ1 mended.
    Topology,
    /// As `topology`, over the channels of B_h only: per window for both theorems, and over the union of every
    /// window's channels for the schedule as a whole.
    Attacked,
}

impl Variant {
    /// Every variant, in the order the reports show them.
    pub const ALL: [Variant; 3] = [Variant::Paper, Variant::Topology, Variant::Attacked];

    /// `paper`, `topology`, `attacked` (the JSON key and the `--variant` value).
    pub fn name(self) -> &'static str {
        match self {
            Variant::Paper => "paper",
            Variant::Topology => "topology",
            Variant::Attacked => "attacked",
        }
    }

    /// The variant named `name`.
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|v| v.name() == name)
    }
}

/// Who reads whose channel, and the readers' Lipschitz constants of β_i: what D_β is computed from.
#[derive(Debug, Clone, PartialEq)]
pub struct Interconnection {
    /// `readers[j]`: the subsystems i with j ∈ N_i.
    readers: Vec<Vec<usize>>,
    /// `has_neighbours[i]`: N_i ≠ ∅.
    has_neighbours: Vec<bool>,
    /// L_βi per reader i, or `None` when only the network-wide L_β is known (it was given).
    reader_constants: Option<Vec<f64>>,
    /// L_β = max_i L_βi (eq. 22).
    beta: f64,
}

impl Interconnection {
    /// From the neighbour lists N_i (0-based subsystem indices) and either every L_βi or the network-wide L_β.
    pub fn new(neighbours: &[Vec<usize>], reader_constants: Option<Vec<f64>>, beta: f64) -> Result<Self, BoundsError> {
        let m = neighbours.len();
        if !(beta.is_finite() && beta >= 0.0) {
            return Err(input("L_beta", format!("must be a finite number ≥ 0, got {beta}")));
        }
        if let Some(constants) = &reader_constants {
            if constants.len() != m {
                return Err(input(
                    "L_beta",
                    format!("has {} per-subsystem values for {m} subsystems", constants.len()),
                ));
            }
            if let Some(bad) = constants.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
                return Err(input("L_beta", format!("per-subsystem values must be finite numbers ≥ 0, got {bad}")));
            }
        }
        let mut readers = vec![Vec::new(); m];
        for (i, list) in neighbours.iter().enumerate() {
            for &j in list {
                if j >= m {
                    return Err(input(
                        "neighbours",
                        format!("subsystem {} reads subsystem {}, but there are {m}", i + 1, j + 1),
                    ));
                }
                readers[j].push(i);
            }
        }
        Ok(Self { readers, has_neighbours: neighbours.iter().map(|n| !n.is_empty()).collect(), reader_constants, beta })
    }

    /// The number of subsystems M.
    pub fn len(&self) -> usize {
        self.readers.len()
    }

    /// True without subsystems.
    pub fn is_empty(&self) -> bool {
        self.readers.is_empty()
    }

    /// The out-degree of channel j: how many controllers read x_j through their interconnection.
    pub fn out_degree(&self, j: usize) -> usize {
        self.readers[j].len()
    }

    /// The weight of channel j in eq. 83: `Σ_{i: j∈N_i} L_βi`, or `d_out(j) L_β` without per-reader constants.
    pub fn channel_weight(&self, j: usize) -> f64 {
        match &self.reader_constants {
            Some(constants) => self.readers[j].iter().map(|&i| constants[i]).sum(),
            None => self.out_degree(j) as f64 * self.beta,
        }
    }

    /// D_β over `channels` (every channel when `None`): the largest [`channel_weight`](Self::channel_weight); 0
    /// without a channel.
    pub fn propagation(&self, channels: Option<&[usize]>) -> f64 {
        match channels {
            None => (0..self.len()).map(|j| self.channel_weight(j)).fold(0.0, f64::max),
            Some(channels) => {
                channels.iter().filter(|&&j| j < self.len()).map(|&j| self.channel_weight(j)).fold(0.0, f64::max)
            }
        }
    }

    /// The multiplier of eq. 88 over `channels` (every channel when `None`): the largest L_βi over the readers i of
    /// an attacked channel (L_β without per-reader constants); 0 when no controller reads one.
    pub fn lyapunov(&self, channels: Option<&[usize]>) -> f64 {
        let constant = |i: usize| self.reader_constants.as_ref().map_or(self.beta, |c| c[i]);
        match channels {
            None => (0..self.len()).filter(|&i| self.has_neighbours[i]).map(constant).fold(0.0, f64::max),
            Some(channels) => channels
                .iter()
                .filter(|&&j| j < self.len())
                .flat_map(|&j| self.readers[j].iter().copied())
                .map(constant)
                .fold(0.0, f64::max),
        }
    }
}

/// One anomaly window as the variants read it.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantWindowInput {
    /// B_h, 0-based channels.
    pub channels: Vec<usize>,
    /// t_d,h.
    pub duration: f64,
    /// t_r,h (`None` for the last window).
    pub resting_time: Option<f64>,
}

/// The constants and bounds of one variant for one window.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantWindow {
    /// The coupling this window's bounds use (the attacked variant: B_h's own).
    pub coupling: Coupling,
    /// Theorem 1 for this window.
    pub duration: DurationBound,
    /// Theorem 2 for this window (`required` holds this window's t_r* alone).
    pub resting: RestingBound,
    /// t_r* after this window (eq. 91).
    pub required_resting_time: Bound,
    /// t_d,h ≤ t_d* (`None` when undefined).
    pub duration_holds: Option<bool>,
    /// t_r,h ≥ t_r* (`None` for the last window or when undefined).
    pub resting_holds: Option<bool>,
}

/// Theorems 1–2 under one variant.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantBounds {
    /// Which.
    pub variant: Variant,
    /// The coupling of the schedule as a whole (the attacked variant: the union of every window's channels).
    pub coupling: Coupling,
    /// Theorem 1 for the schedule as a whole.
    pub duration: DurationBound,
    /// Theorem 2 for the schedule as a whole (`required`: per window, with this coupling).
    pub resting: RestingBound,
    /// Per window.
    pub windows: Vec<VariantWindow>,
}

/// The gains of the subsystems as the variants read them: `(min_i γ_i, max_i γ_i)`.
fn gain_range(gains: &[f64]) -> (f64, f64) {
    gains.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), &g| (low.min(g), high.max(g)))
}

/// The coupling of `variant` over `channels` (`None`: every channel may be attacked).
pub fn coupling(
    variant: Variant,
    inputs: &BoundInputs,
    gains: &[f64],
    interconnection: &Interconnection,
    channels: Option<&[usize]>,
) -> Coupling {
    let (gain_decay, gain_growth) = gain_range(gains);
    match variant {
        Variant::Paper => inputs.paper_coupling(),
        Variant::Topology => Coupling {
            gain_growth,
            gain_decay,
            propagation: interconnection.propagation(None),
            lyapunov: interconnection.lyapunov(None),
            mended_rho1: true,
        },
        Variant::Attacked => Coupling {
            gain_growth,
            gain_decay,
            propagation: interconnection.propagation(channels),
            lyapunov: interconnection.lyapunov(channels),
            mended_rho1: true,
        },
    }
}

/// Both theorems under `variant`, for the schedule as a whole and per window. `not_applicable` (the schedule has
/// windows other than replay) makes every bound undefined with that reason.
pub fn variant_bounds(
    variant: Variant,
    inputs: &BoundInputs,
    gains: &[f64],
    interconnection: &Interconnection,
    windows: &[VariantWindowInput],
    not_applicable: Option<&str>,
) -> Result<VariantBounds, BoundsError> {
    if gains.len() != inputs.subsystem_count() || interconnection.len() != inputs.subsystem_count() {
        return Err(input(
            "gamma_i",
            format!(
                "{} gains and {} subsystems in the graph for {} subsystems",
                gains.len(),
                interconnection.len(),
                inputs.subsystem_count()
            ),
        ));
    }
    let undefined = |bound: &mut Bound| {
        if let Some(reason) = not_applicable {
            *bound = Bound::Undefined { reason: reason.to_string() };
        }
    };
    let union: Vec<usize> = {
        let mut all: Vec<usize> = windows.iter().flat_map(|w| w.channels.iter().copied()).collect();
        all.sort_unstable();
        all.dedup();
        all
    };
    let whole = coupling(variant, inputs, gains, interconnection, Some(&union));
    let mut duration = inputs.duration_bound_with(&whole)?;
    let mut resting = inputs.resting_bound_with(&whole)?;
    undefined(&mut duration.t_d_bound);
    resting.required.iter_mut().for_each(undefined);
    let windows = windows
        .iter()
        .map(|w| {
            let own = coupling(variant, inputs, gains, interconnection, Some(&w.channels));
            let window_inputs = BoundInputs { durations: vec![w.duration], ..inputs.clone() };
            let mut duration = window_inputs.duration_bound_with(&own)?;
            let mut resting = window_inputs.resting_bound_with(&own)?;
            undefined(&mut duration.t_d_bound);
            resting.required.iter_mut().for_each(undefined);
            let required_resting_time = resting.required[0].clone();
            let duration_holds = duration.holds(w.duration);
            let resting_holds = match (not_applicable, w.resting_time) {
                (None, Some(t_r)) => resting.holds(w.duration, t_r),
                _ => None,
            };
            Ok(VariantWindow { coupling: own, duration, resting, required_resting_time, duration_holds, resting_holds })
        })
        .collect::<Result<Vec<_>, BoundsError>>()?;
    Ok(VariantBounds { variant, coupling: whole, duration, resting, windows })
}
