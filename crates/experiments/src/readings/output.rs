//! A search's results as a table (readings.csv), a document (readings.json) and a figure (readings × claims).

use resilient_cases::paper::PaperScenario;
use resilient_plot::{RGBColor, Strip, YesNoMatrix};
use resilient_text::number;

use super::claims::Claim;
use super::explore::{ReadingResult, ScenarioOutcome};
use super::{OMEGA_CHOICES, REPLAY_CHOICES, ROBUST_CHOICES};

fn outcome_word(outcome: &ScenarioOutcome) -> &'static str {
    match (outcome.diverged_at, outcome.converged) {
        (Some(_), _) => "diverged",
        (None, true) => "converged",
        (None, false) => "bounded",
    }
}

/// readings.csv: one row per reading — its choices, the number of claims held, each claim, and per scenario the
/// outcome, divergence time, MSE of x_11 … x_41 and the range of λ̂.
pub fn to_csv(results: &[ReadingResult]) -> String {
    let mut header: Vec<String> = ["omega", "replay", "robust", "sigma", "centres", "projection", "claims_held"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    header.extend(Claim::ALL.iter().map(|c| c.key().to_string()));
    for scenario in PaperScenario::ALL {
        let name = scenario.short_name().replace('-', "_");
        header.push(format!("{name}_outcome"));
        header.push(format!("{name}_diverged_at"));
        header.extend((1..=4).map(|i| format!("{name}_mse_x{i}_1")));
        header.push(format!("{name}_lambda_min"));
        header.push(format!("{name}_lambda_max"));
    }
    let mut out = header.join(",") + "\n";
    for result in results {
        let mut row: Vec<String> = result.reading.choices().into_iter().map(|(_, v)| v).collect();
        row.push(result.claims.count().to_string());
        row.extend(Claim::ALL.iter().map(|c| result.claims.holds(*c).to_string()));
        for outcome in &result.outcomes {
            row.push(outcome_word(outcome).to_string());
            row.push(outcome.diverged_at.map_or(String::new(), number::exact));
            row.extend((0..4).map(|i| outcome.mse.get(i).map_or(String::new(), |v| number::exact(*v))));
            let (low, high) = outcome
                .lambda_range
                .map_or((String::new(), String::new()), |(l, h)| (number::exact(l), number::exact(h)));
            row.push(low);
            row.push(high);
        }
        out += &row.join(",");
        out.push('\n');
    }
    out
}

/// readings.json: the counts per claim, then every reading with its choices, claims and outcomes.
pub fn to_json(results: &[ReadingResult], horizon: f64) -> serde_json::Value {
    let counts: serde_json::Map<String, serde_json::Value> = Claim::ALL
        .iter()
        .map(|c| (c.key().to_string(), results.iter().filter(|r| r.claims.holds(*c)).count().into()))
        .collect();
    let readings: Vec<serde_json::Value> = results
        .iter()
        .map(|r| {
            let choices: serde_json::Map<String, serde_json::Value> =
                r.reading.choices().into_iter().map(|(k, v)| (k.to_string(), v.into())).collect();
            let claims: serde_json::Map<String, serde_json::Value> =
                Claim::ALL.iter().map(|c| (c.key().to_string(), r.claims.holds(*c).into())).collect();
            let scenarios: serde_json::Map<String, serde_json::Value> = r
                .outcomes
                .iter()
                .map(|o| {
                    (
                        o.scenario.short_name().to_string(),
                        serde_json::json!({
                            "outcome": outcome_word(o),
                            "diverged_at": o.diverged_at,
                            "mse": o.mse,
                            "lambda_min": o.lambda_range.map(|r| r.0),
                            "lambda_max": o.lambda_range.map(|r| r.1),
                        }),
                    )
                })
                .collect();
            serde_json::json!({
                "label": r.reading.label(),
                "choices": choices,
                "claims_held": r.claims.count(),
                "claims": claims,
                "scenarios": scenarios,
            })
        })
        .collect();
    serde_json::json!({
        "readings_count": results.len(),
        "horizon": horizon,
        "claims": Claim::ALL.iter().map(|c| serde_json::json!({"key": c.key(), "text": c.text()})).collect::<Vec<_>>(),
        "readings_holding": counts,
        "readings": readings,
    })
}

/// The results sorted by claims held (most first), the enumeration order kept among equals.
pub fn ranked(results: &[ReadingResult]) -> Vec<&ReadingResult> {
    let mut sorted: Vec<&ReadingResult> = results.iter().collect();
    sorted.sort_by_key(|r| std::cmp::Reverse(r.claims.count()));
    sorted
}

const ROBUST_COLOURS: [RGBColor; 3] = [RGBColor(213, 94, 0), RGBColor(0, 114, 178), RGBColor(86, 180, 233)];
const REPLAY_COLOURS: [RGBColor; 2] = [RGBColor(120, 120, 120), RGBColor(40, 40, 40)];
const OMEGA_COLOURS: [RGBColor; 3] = [RGBColor(204, 121, 167), RGBColor(230, 159, 0), RGBColor(0, 158, 115)];

/// The readings × claims figure, rows sorted by claims held, with strips for the robust law, the replay mode and Ω.
pub fn figure(results: &[ReadingResult], horizon: f64) -> YesNoMatrix {
    let sorted = ranked(results);
    let strip = |name: &str, labels: Vec<String>, colours: &[RGBColor], of: &dyn Fn(&ReadingResult) -> usize| Strip {
        name: name.to_string(),
        categories: labels.into_iter().zip(colours.iter().copied()).collect(),
        rows: sorted.iter().map(|r| of(r)).collect(),
    };
    let robust = strip(
        "robust",
        ROBUST_CHOICES.iter().map(resilient_controller::RobustLaw::describe).collect(),
        &ROBUST_COLOURS,
        &|r| ROBUST_CHOICES.iter().position(|c| *c == r.reading.robust).unwrap_or(0),
    );
    let replay =
        strip("replay", REPLAY_CHOICES.iter().map(|c| c.keyword().to_string()).collect(), &REPLAY_COLOURS, &|r| {
            REPLAY_CHOICES.iter().position(|c| *c == r.reading.replay).unwrap_or(0)
        });
    let omega = strip("Ω", OMEGA_CHOICES.iter().map(|c| c.keyword().to_string()).collect(), &OMEGA_COLOURS, &|r| {
        OMEGA_CHOICES.iter().position(|c| *c == r.reading.omega).unwrap_or(0)
    });
    let holding = |claim: Claim| results.iter().filter(|r| r.claims.holds(claim)).count();
    let best = sorted.first().map_or(0, |r| r.claims.count());
    YesNoMatrix {
        title: format!("Section V's claims under {} readings (rows, sorted by claims held)", results.len()),
        columns: Claim::ALL.iter().map(|c| c.letter().to_string()).collect(),
        column_key: Claim::ALL
            .iter()
            .map(|c| format!("({}) {} — {} of {}", c.letter(), c.text(), holding(*c), results.len()))
            .collect(),
        rows: sorted.iter().map(|r| r.claims.0.to_vec()).collect(),
        strips: vec![robust, replay, omega],
        notes: vec![
            format!(
                "Each row is one reading (Ω, replay, robust law, σ, centres, projection) run on the five scenarios, \
                 T = {} s; the best reading holds {best} of 9 claims.",
                number::exact(horizon)
            ),
            "Colour strips: each row's robust law, replay mode and Ω. readings.csv has every row with its values."
                .to_string(),
        ],
    }
}
