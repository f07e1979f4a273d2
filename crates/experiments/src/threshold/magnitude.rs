//! A magnitude search: the targeted windows' kinds, what their magnitudes are called, where each kind is harmless
//! (its descriptor's [`MagnitudeDescriptor`]) and so where the search starts, and the range's limits.

use std::sync::Arc;

use super::ThresholdProblem;
use super::range::Limits;
use crate::threshold::ThresholdError;
use resilient_anomaly::{AnomalyKind, MagnitudeDescriptor, ParameterShape};
use resilient_text::number;

/// The magnitude of a kind whose descriptor says nothing of it (a kind that reports a magnitude without declaring
/// one): harmless at 0, like most.
const UNDECLARED: MagnitudeDescriptor = MagnitudeDescriptor {
    key: "magnitude",
    noun: "magnitude",
    harmless: 0.0,
    harmless_effect: "no corruption",
    zero_effect: None,
};

/// A kind of the targeted windows: its name and its magnitude.
#[derive(Clone, Copy)]
struct MagnitudeKind {
    name: &'static str,
    magnitude: MagnitudeDescriptor,
    /// The magnitude is a probability (at most 1).
    probability: bool,
}

impl ThresholdProblem<'_> {
    /// The kinds of the targeted windows that have a magnitude, in start order.
    fn magnitude_windows(&self) -> Vec<&Arc<dyn AnomalyKind>> {
        let windows = self.base.schedule().windows().iter().enumerate();
        windows.filter(|(h, w)| self.selected(*h) && w.kind.magnitude().is_some()).map(|(_, w)| &w.kind).collect()
    }

    /// The kinds of the targeted windows with a magnitude, each once, in start order.
    fn magnitude_kinds(&self) -> Vec<MagnitudeKind> {
        let mut kinds: Vec<MagnitudeKind> = Vec::new();
        for kind in self.magnitude_windows() {
            let descriptor = kind.descriptor();
            if kinds.iter().any(|k| k.name == descriptor.name) {
                continue;
            }
            let magnitude = descriptor.magnitude.unwrap_or(UNDECLARED);
            let probability =
                descriptor.parameter(magnitude.key).is_some_and(|p| p.shape == ParameterShape::Probability);
            kinds.push(MagnitudeKind { name: descriptor.name, magnitude, probability });
        }
        kinds
    }

    /// The harmless magnitude when every targeted kind has the same one and it is not 0 (a scale's gain 1): the
    /// search then starts there and runs towards the scenario's side of it.
    pub(super) fn shared_harmless(&self) -> Option<f64> {
        let kinds = self.magnitude_kinds();
        let harmless = kinds.first()?.magnitude.harmless;
        (harmless != 0.0 && kinds.iter().all(|k| k.magnitude.harmless == harmless)).then_some(harmless)
    }

    /// The name of the magnitude (`offset`, `loss probability`, …), or `magnitude` when the targeted windows are of
    /// several kinds.
    pub(super) fn magnitude_word(&self) -> &'static str {
        match self.magnitude_kinds().as_slice() {
            [kind] => kind.magnitude.noun,
            _ => "magnitude",
        }
    }

    /// What the harmless magnitude leaves of the targeted windows of one kind: the descriptor's words, completed by
    /// the windows' detail when they all give the same.
    fn harmless_effect(&self, magnitude: &MagnitudeDescriptor) -> String {
        let details: Vec<Option<String>> = self.magnitude_windows().iter().map(|k| k.harmless_detail()).collect();
        match details.first() {
            Some(Some(detail)) if details.iter().all(|d| d.as_ref() == Some(detail)) => {
                format!("{} {detail}", magnitude.harmless_effect)
            }
            _ => magnitude.harmless_effect.to_string(),
        }
    }

    /// What a magnitude of 0 means for the targeted windows (`offset 0: no corruption`, …), when 0 is not the
    /// harmless magnitude of all of them.
    fn zero_magnitude_text(&self) -> String {
        let kinds = self.magnitude_kinds();
        let nouns = |harmless_at_zero: bool| -> Vec<&str> {
            let matching = kinds.iter().filter(|k| (k.magnitude.harmless == 0.0) == harmless_at_zero);
            matching.map(|k| k.magnitude.noun).collect()
        };
        match kinds.as_slice() {
            [kind] => format!("{} 0: {}", kind.magnitude.noun, self.harmless_effect(&kind.magnitude)),
            _ if kinds.iter().any(|k| k.magnitude.harmless != 0.0) => {
                let elsewhere: Vec<String> = kinds
                    .iter()
                    .filter(|k| k.magnitude.harmless != 0.0)
                    .map(|k| {
                        let m = &k.magnitude;
                        format!(
                            "the {} windows ({} 0: {}), whose harmless {} is {}",
                            k.name,
                            m.noun,
                            m.zero_effect.unwrap_or("not harmless"),
                            m.noun,
                            number::short(m.harmless)
                        )
                    })
                    .collect();
                let zero = nouns(true);
                let head = if zero.is_empty() {
                    "magnitude 0 is not harmless".to_string()
                } else {
                    format!("{} 0 is harmless, but not", zero.join(" and "))
                };
                format!("{head} for {}: vary them alone with --window K", elsewhere.join(" and "))
            }
            _ => format!("{} 0: no corruption", nouns(true).join(" and ")),
        }
    }

    /// The limits of a magnitude: ≥ 0, at most 1 for a probability; by default from the harmless magnitude to 10 ×
    /// the scenario's (or to 1 for a probability).
    pub(super) fn magnitude_limits(&self) -> Result<Limits, ThresholdError> {
        let kinds = self.magnitude_kinds();
        let current = self.current_value()?;
        let word = self.magnitude_word();
        let hard_high = match kinds.iter().find(|k| k.probability) {
            Some(kind) => (1.0, format!("a {} is at most 1", kind.magnitude.noun)),
            None => (f64::INFINITY, String::new()),
        };
        let hard_low = (0.0, "magnitudes are ≥ 0".to_string());
        if let Some(harmless) = self.shared_harmless() {
            // The harmless magnitude is the benign end; search from it towards the scenario's side of it.
            let (effect, zero) = match kinds.as_slice() {
                [kind] => (self.harmless_effect(&kind.magnitude), kind.magnitude.zero_effect),
                _ => ("no corruption".to_string(), None),
            };
            let benign = (harmless, format!("{word} {}: {effect}", number::short(harmless)));
            let (default_low, default_high) = if current < harmless {
                let low = match zero {
                    Some(zero) => format!("{word} 0: {zero}"),
                    None => format!("{word} 0"),
                };
                ((0.0, low), benign)
            } else if current > harmless {
                let high =
                    (10.0 * current, format!("the default: 10 × the scenario's {word} of {}", number::short(current)));
                (benign, high)
            } else {
                (benign, (10.0 * harmless, format!("the default: {word} {}", number::short(10.0 * harmless))))
            };
            return Ok(Limits { hard_low, low_is_open: false, hard_high, default_low, default_high });
        }
        let default_high = if hard_high.0.is_finite() {
            hard_high.clone()
        } else if current > 0.0 {
            (10.0 * current, format!("the default: 10 × the scenario's {word} of {}", number::short(current)))
        } else {
            (1.0, "the default: 1".to_string())
        };
        Ok(Limits {
            hard_low,
            low_is_open: false,
            hard_high,
            default_low: (0.0, self.zero_magnitude_text()),
            default_high,
        })
    }
}
