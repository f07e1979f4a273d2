//! A schedule in words (`6 replay windows of 0.63 s (τ = 0.18 s) on channels 1–3`) and on the time axis (the
//! intervals where some window is active).

use resilient_output::WindowSummary;
use resilient_text::number;

/// `1–3` for consecutive channels, `1, 3, 4` otherwise (1-based in, as written).
pub fn channels_text(channels: &[usize]) -> String {
    resilient_text::list::list(channels)
}

/// A kind's parameters in words: `τ = 0.18 s` for replay, `offset1 = 0.5, offset2 = 0` otherwise.
fn parameters_text(window: &WindowSummary) -> String {
    window
        .parameters
        .iter()
        .map(|(name, value)| match name.as_str() {
            "delay" => format!("τ = {} s", number::short(*value)),
            _ => format!("{name} = {}", number::short(*value)),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The schedule in a line: `6 replay windows (τ = 0.18 s) of 0.63 s on channels 1–3`.
pub fn schedule_text(windows: &[WindowSummary]) -> String {
    if windows.is_empty() {
        return "no anomaly".into();
    }
    let mut groups: Vec<(String, Vec<f64>, usize)> = Vec::new();
    for w in windows {
        let parameters = parameters_text(w);
        let parameters = if parameters.is_empty() { String::new() } else { format!(" ({parameters})") };
        let key =
            format!("{}{parameters} on channel{} {}", w.kind, plural(w.channels.len()), channels_text(&w.channels));
        match groups.iter_mut().find(|g| g.0 == key) {
            Some(group) => {
                group.1.push(w.duration);
                group.2 += 1;
            }
            None => groups.push((key, vec![w.duration], 1)),
        }
    }
    let parts: Vec<String> = groups
        .iter()
        .map(|(key, durations, count)| {
            let same = durations.iter().all(|d| (d - durations[0]).abs() < 1e-12);
            let (kind, rest) = key.split_once(' ').unwrap_or((key, ""));
            let length = if same {
                format!("of {} s", number::short(durations[0]))
            } else {
                format!("of {} s", durations.iter().map(|d| number::short(*d)).collect::<Vec<_>>().join(", "))
            };
            let windows = if *count == 1 { "window" } else { "windows" };
            format!("{count} {kind} {windows} {length} {rest}")
        })
        .collect();
    parts.join("; ")
}

fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}

/// The maximal intervals where at least one window is active, clipped to `[0, horizon]`.
pub fn active_intervals(windows: &[WindowSummary], horizon: f64) -> Vec<(f64, f64)> {
    let mut intervals: Vec<(f64, f64)> =
        windows.iter().map(|w| (w.start.max(0.0), w.end.min(horizon))).filter(|(a, b)| b > a).collect();
    intervals.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut merged: Vec<(f64, f64)> = Vec::new();
    for (a, b) in intervals {
        match merged.last_mut() {
            Some(last) if a <= last.1 => last.1 = last.1.max(b),
            _ => merged.push((a, b)),
        }
    }
    merged
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schedules_in_words_and_on_the_time_axis() {
        assert_eq!(channels_text(&[1, 2, 3]), "1–3");
        assert_eq!(channels_text(&[1, 3]), "1, 3");
        assert_eq!(channels_text(&[2]), "2");
        let window = |start: f64, duration: f64, channels: Vec<usize>| WindowSummary {
            start,
            duration,
            end: start + duration,
            kind: "replay".into(),
            parameters: [("delay".to_string(), 0.18)].into_iter().collect(),
            channels,
        };
        let windows = vec![window(0.72, 0.63, vec![1, 2, 3]), window(2.55, 0.63, vec![1, 2, 3])];
        assert_eq!(schedule_text(&windows), "2 replay windows of 0.63 s (τ = 0.18 s) on channels 1–3");
        assert_eq!(active_intervals(&windows, 15.0), vec![(0.72, 0.72 + 0.63), (2.55, 2.55 + 0.63)]);
        let overlapping = vec![window(1.0, 2.0, vec![1]), window(2.0, 2.0, vec![2]), window(14.0, 3.0, vec![1])];
        assert_eq!(active_intervals(&overlapping, 15.0), vec![(1.0, 4.0), (14.0, 15.0)]);
    }
}
