//! The variants of the bounds side by side (docs/bounds.md): one column per variant (`paper`, `topology`,
//! `attacked`), one row per constant, and whether every assumption of Theorem 1 holds for that variant — the
//! condition under which the ratio of an empirical threshold to t_d* is a conservativeness and not just the
//! formula's value.

use resilient_bounds::{BoundsReport, VariantBounds};
use resilient_text::number;
use resilient_text::table::Table;
use serde_json::{Value, json};

/// The assumptions of Theorem 1 that fail for variant `v` of `b` ([`BoundsReport::failing_assumptions`]).
pub fn failing_assumptions(b: &BoundsReport, v: &VariantBounds) -> Vec<String> {
    b.failing_assumptions(v)
}

/// `empirical / t_d*` in words: a conservativeness where every assumption holds, otherwise the formula's value
/// with the assumptions that fail. `None` without an empirical threshold or a positive t_d*.
pub fn duration_ratio_text(b: &BoundsReport, v: &VariantBounds, empirical: Option<f64>) -> Option<String> {
    let ratio = ratio_of_logs(ratio_log10(v, empirical)?);
    let failing = failing_assumptions(b, v);
    Some(if failing.is_empty() {
        format!("conservativeness ≈ {ratio}")
    } else {
        format!("≈ {ratio}: the formula's value, not a guarantee ({} fails)", failing.join("; "))
    })
}

/// log10(empirical / t_d*), when both are positive.
fn ratio_log10(v: &VariantBounds, empirical: Option<f64>) -> Option<f64> {
    let (empirical, log10) = (empirical?, v.duration.t_d_bound.log10()?);
    (empirical.is_finite() && empirical > 0.0).then(|| empirical.log10() - log10)
}

/// A ratio given by its log10, as `3.4 × 10^5` or `10^420` beyond f64.
fn ratio_of_logs(log10: f64) -> String {
    if log10.abs() < 300.0 { number::paper(10f64.powf(log10)) } else { format!("10^{}", log10.round()) }
}

/// The most windows the table shows (the analyses in `bounds/` have them all).
const TABLE_WINDOWS: usize = 4;

/// The variants of `b` side by side; the last row compares `empirical` (the duration threshold of the same
/// schedule, when searched) with each t_d*.
pub fn variants_table(b: &BoundsReport, empirical: Option<f64>) -> Table {
    let mut header = vec!["constant"];
    header.extend(b.variants.iter().map(|v| v.variant.name()));
    let mut table = Table::new(&header);
    for (label, cells) in b.variant_rows(TABLE_WINDOWS) {
        let mut row = vec![label];
        row.extend(cells);
        table.push(row);
    }
    let mut row = |label: &str, cell: &dyn Fn(&VariantBounds) -> String| {
        let mut cells = vec![label.to_string()];
        cells.extend(b.variants.iter().map(cell));
        table.push(cells);
    };
    row("assumptions of Theorem 1", &|v| {
        let failing = failing_assumptions(b, v);
        if failing.is_empty() { "every checked one holds".into() } else { format!("fails: {}", failing.join("; ")) }
    });
    if empirical.is_some() {
        row("empirical duration threshold / t_d*", &|v| match ratio_log10(v, empirical) {
            None => "–".into(),
            Some(log10) if failing_assumptions(b, v).is_empty() => {
                format!("conservativeness ≈ {}", ratio_of_logs(log10))
            }
            Some(log10) => {
                format!("≈ {}: the formula's value, not a guarantee (the assumptions above fail)", ratio_of_logs(log10))
            }
        });
    }
    table
}

/// The variants of `b` for `report.json`: per variant its constants, t_d* and t_r* per window in log10, the
/// assumptions that fail, and the ratio of `empirical` to t_d* (`conservativeness` only where none fails).
pub fn variants_json(b: &BoundsReport, empirical: Option<f64>) -> Value {
    let finite = |value: f64| if value.is_finite() { json!(value) } else { Value::Null };
    let variants: serde_json::Map<String, Value> = b
        .variants
        .iter()
        .map(|v| {
            let failing = failing_assumptions(b, v);
            let ratio_log10 = ratio_log10(v, empirical);
            let holds = failing.is_empty();
            let value = json!({
                "D_beta": finite(v.coupling.propagation),
                "D_beta_eq88": finite(v.coupling.lyapunov),
                "w1": finite(v.duration.w1),
                "w2": finite(v.duration.w2),
                "w3": finite(v.duration.w3),
                "t_d_bound_log10": v.duration.t_d_bound.log10().map(finite),
                "rho1": finite(v.resting.rho1),
                "rho2": finite(v.resting.rho2),
                "kappa": finite(v.resting.kappa),
                "t_r_bound_log10": v.windows.iter().map(|w| w.required_resting_time.log10().map(finite)).collect::<Vec<_>>(),
                "assumptions_hold": holds,
                "failing_assumptions": failing,
                "empirical_over_t_d_bound_log10": ratio_log10.map(finite),
                "conservativeness_log10": ratio_log10.filter(|_| holds).map(finite),
            });
            (v.variant.name().to_string(), value)
        })
        .collect();
    Value::Object(variants)
}

#[cfg(test)]
mod tests {
    use super::*;
    use resilient_bounds::{AnalysisOptions, analyse};

    fn paper_case() -> BoundsReport {
        let scenario = resilient_cases::PaperScenario::BoundedDuration.scenario();
        analyse(&scenario, &AnalysisOptions::default()).expect("the paper's case is analysed")
    }

    /// Every cell of the table is the JSON of `resilient bounds --json` formatted: a cross-check of the two paths.
    #[test]
    fn the_table_shows_three_variants_with_the_values_of_the_bounds_json() {
        let b = paper_case();
        let json = b.to_json();
        let table = variants_table(&b, Some(0.7));
        assert_eq!(table.header, ["constant", "paper", "topology", "attacked"]);
        let row =
            |label: &str| -> Vec<String> { table.rows.iter().find(|r| r[0] == label).expect(label)[1..].to_vec() };
        for (label, key) in [("w1", "w1"), ("w2", "w2"), ("w3", "w3"), ("ρ1", "rho1"), ("ρ2", "rho2"), ("κ", "kappa")]
        {
            let expected: Vec<String> = ["paper", "topology", "attacked"]
                .iter()
                .map(|name| number::significant(json["variants"][name][key].as_f64().expect(key)))
                .collect();
            assert_eq!(row(label), expected, "{label}");
        }
        let d_beta: Vec<String> = ["paper", "topology", "attacked"]
            .iter()
            .map(|name| number::significant(json["variants"][name]["D_beta"].as_f64().expect("D_beta")))
            .collect();
        assert_eq!(row("D_β (eq. 83; M L_β as printed)"), d_beta);
        // The printed multiplier is M L_β; the topology one, a sum over at most two readers, is smaller.
        let m_l_beta = json["M"].as_f64().unwrap() * json["L_beta"]["value"].as_f64().unwrap();
        assert!((json["variants"]["paper"]["D_beta"].as_f64().unwrap() - m_l_beta).abs() < 1e-9 * m_l_beta);
        assert!(json["variants"]["topology"]["D_beta"].as_f64().unwrap() < m_l_beta);
        let log10 = |name: &str| json["variants"][name]["t_d_bound_log10"].as_f64().expect("a positive t_d*");
        assert!(log10("topology") >= log10("paper"));
        let t_d: Vec<String> = b.variants.iter().map(|v| v.duration.t_d_bound.cell()).collect();
        assert_eq!(row("t_d* (eq. 20)"), t_d);
    }

    /// The paper's gains differ (2, 1.5, 1.5, 2): the printed variant's min γ_i is a failing assumption of its
    /// own, so its ratio is never called a conservativeness; the JSON says the same.
    #[test]
    fn a_ratio_is_a_conservativeness_only_where_every_assumption_holds() {
        let b = paper_case();
        let paper = &b.variants[0];
        assert!(failing_assumptions(&b, paper).iter().any(|f| f.contains("min_i γ_i")));
        let text = duration_ratio_text(&b, paper, Some(0.7)).expect("a positive t_d*");
        assert!(text.contains("not a guarantee") && !text.contains("conservativeness"), "{text}");
        let json = variants_json(&b, Some(0.7));
        assert_eq!(json["paper"]["assumptions_hold"], json!(false));
        assert!(json["paper"]["conservativeness_log10"].is_null());
        for v in &b.variants {
            let holds = failing_assumptions(&b, v).is_empty();
            let text = duration_ratio_text(&b, v, Some(0.7)).expect("a positive t_d*");
            assert_eq!(text.starts_with("conservativeness"), holds, "{text}");
            let expected = 0.7f64.log10() - v.duration.t_d_bound.log10().unwrap();
            let ratio = json[v.variant.name()]["empirical_over_t_d_bound_log10"].as_f64().unwrap();
            assert!((ratio - expected).abs() < 1e-12);
            assert_eq!(json[v.variant.name()]["conservativeness_log10"].is_null(), !holds);
        }
    }
}
