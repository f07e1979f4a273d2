//! A threshold report as text for a terminal and as JSON.

use super::{ThresholdOutcome, ThresholdReport};
use resilient_anomaly::ScheduleParameter;
use resilient_text::list::count;
use resilient_text::number;

impl ThresholdReport {
    /// The report as text for a terminal.
    pub fn to_text(&self) -> String {
        let symbol = self.parameter.symbol();
        let unit = self.parameter.unit();
        let s = |v: f64| format!("{}{unit}", number::short(v));
        let mut out = String::new();
        let mut line = |text: String| {
            out.push_str(&text);
            out.push('\n');
        };
        line(format!("threshold search: {} — varying {}", self.scenario, self.description));
        let (benign, stressful, benign_reason, stressful_reason) = if !self.larger_is_worse {
            (self.range.high, self.range.low, &self.range.high_reason, &self.range.low_reason)
        } else {
            (self.range.low, self.range.high, &self.range.low_reason, &self.range.high_reason)
        };
        line(format!(
            "searched: {symbol} from {} ({benign_reason}) to {} ({stressful_reason})",
            s(benign),
            s(stressful)
        ));
        let scan = &self.search.scan;
        let step = (self.range.high - self.range.low) / (scan.len().max(2) - 1) as f64;
        let first_failure = scan.iter().position(|p| !p.converged);
        let scan_summary = match first_failure {
            None => "converges at every point".to_string(),
            Some(0) => format!("fails already at {}", s(scan[0].value)),
            Some(k) => format!("converges up to {}, first fails at {}", s(scan[k - 1].value), s(scan[k].value)),
        };
        line(format!("scan: {}, step {} — {scan_summary}", count(scan.len(), "run", "runs"), s(step)));
        if !self.search.bisection.is_empty() {
            line(format!(
                "bisection: {}, to a tolerance of {}",
                count(self.search.bisection.len(), "run", "runs"),
                s(self.tolerance)
            ));
        }
        line(format!("method: {}", self.method.text));
        let worse = if self.larger_is_worse { "up to" } else { "down to" };
        match self.search.outcome {
            ThresholdOutcome::Found { converges, fails } => {
                // The bracket's ends with as many digits as tell them apart (a tolerance finer than 4 digits).
                let (converging, failing) = number::apart(converges, fails);
                line(format!(
                    "empirical threshold: {symbol} = {converging}{unit} (converges at {converging}{unit}, fails at \
                     {failing}{unit})"
                ))
            }
            ThresholdOutcome::NeverFails { up_to } if self.search.confirmation.is_empty() => line(format!(
                "no threshold in the searched range: never fails {worse} {} (converges at all {} scanned points)",
                s(up_to),
                scan.len()
            )),
            ThresholdOutcome::NeverFails { up_to } => line(format!(
                "no threshold in the searched range: never fails {worse} {} (the confirming run at the stressful end \
                 converges)",
                s(up_to)
            )),
            ThresholdOutcome::FailsEverywhere { at } => {
                line(format!(
                    "no threshold in the searched range: the run fails already at {symbol} = {}, the benign end",
                    s(at)
                ));
                if let Some(failure) = &self.benign_failure {
                    line(format!("  {}", failure.explanation));
                    line(format!("  hint: {}", failure.hint));
                }
            }
        }
        if !self.search.converges_again_at.is_empty() {
            let values: Vec<String> = self.search.converges_again_at.iter().map(|v| number::short(*v)).collect();
            // A long list as its first and last values with their count (the JSON has them all).
            let listing = resilient_text::listing::Listing::Shortened;
            let again = if listing.shortens(values.len()) {
                format!("{}{unit} ({} points)", listing.items(&values, ", "), values.len())
            } else {
                format!("{}{unit}", values.join(", "))
            };
            line(format!(
                "warning: the outcome is not monotone in {symbol}: after the first failure the run converges again at \
                 {again}; the threshold above is the first failure"
            ));
        }
        match &self.comparison {
            None => line(match &self.bound_note {
                Some(note) => format!("theorem bound: none — {note}"),
                None => "theorem bound: (not computed)".to_string(),
            }),
            Some(c) => {
                line(format!("theorem bound: {}", c.bound));
                let what = if self.parameter == ScheduleParameter::Resting {
                    "bound / empirical"
                } else {
                    "empirical / bound"
                };
                match (c.ratio_log10, &c.note) {
                    (Some(ratio), _) => {
                        let verdict = if ratio >= 0.0 {
                            "the theorem is conservative by this factor"
                        } else {
                            "below 1: the run fails where the theorem guarantees resilience"
                        };
                        // A rounded power of ten is its own relation (`≈ 10^6`); beside `>` it is floored, so
                        // that the lower bound stays true (`> 10^6`, never `> ≈ 10^6`).
                        let value = number::ratio(ratio);
                        let stated = match (c.relation, value.starts_with('≈')) {
                            ("=", true) => value,
                            (relation, true) => format!("{relation} 10^{}", ratio.floor()),
                            (relation, false) => format!("{relation} {value}"),
                        };
                        line(format!("ratio ({what}) {stated} — {verdict}"));
                    }
                    // `unbounded — …`, `no comparison — …`: no number to claim conservativeness with.
                    (None, note) => {
                        line(format!("ratio ({what}): {}", note.as_deref().unwrap_or("none").replacen(": ", " — ", 1)))
                    }
                }
            }
        }
        line(format!("{} in {:.2} s", count(self.runs, "run", "runs"), self.wall_seconds));
        out
    }

    /// The report as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a report serializes") + "\n"
    }
}
