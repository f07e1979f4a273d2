//! The verdict at a glance as a figure: the claims of Section V (rows) under each main reading (columns), each cell
//! the claim's verdict under that reading.

use resilient_plot::{CategoryMatrix, NO, RGBColor, YES};

use crate::claims::{Claim, Verdict};
use crate::reading::Reading;

/// The verdicts in the key's order, with their colours (dark green, and the Okabe–Ito yellow and vermillion, told
/// apart by lightness as well as hue).
const VERDICTS: [(Verdict, RGBColor); 4] = [
    (Verdict::Reproduces, YES),
    (Verdict::Partly, RGBColor(240, 228, 66)),
    (Verdict::DoesNotReproduce, RGBColor(213, 94, 0)),
    (Verdict::NotTested, NO),
];

/// The claims × readings matrix of `claims` checked under `readings` (a claim not checked under a reading shows
/// as not tested).
pub fn verdict_matrix(claims: &[Claim], readings: &[Reading]) -> CategoryMatrix {
    let index = |verdict: Verdict| VERDICTS.iter().position(|(v, _)| *v == verdict).expect("every verdict is listed");
    CategoryMatrix {
        title: "The paper's claims under each reading".into(),
        columns: readings.iter().map(|r| r.keyword().to_string()).collect(),
        column_key: readings.iter().map(|r| format!("{}: {}", r.keyword(), r.label())).collect(),
        row_labels: claims.iter().map(|c| c.label.clone()).collect(),
        categories: VERDICTS.iter().map(|(v, colour)| (v.text().to_string(), *colour)).collect(),
        cells: claims
            .iter()
            .map(|c| readings.iter().map(|&r| index(c.check(r).map_or(Verdict::NotTested, |k| k.verdict))).collect())
            .collect(),
        strips: vec![],
        notes: vec![],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::claims::ClaimCheck;

    fn claim(checks: &[(Reading, Verdict)]) -> Claim {
        Claim {
            id: "test",
            label: "a claim".into(),
            source: String::new(),
            statement: String::new(),
            paper: String::new(),
            checks: checks
                .iter()
                .map(|&(reading, verdict)| ClaimCheck { reading, verdict, evidence: String::new() })
                .collect(),
        }
    }

    #[test]
    fn each_cell_is_the_verdict_of_its_claim_under_its_reading() {
        let claims = [
            claim(&[(Reading::Defaults, Verdict::Reproduces), (Reading::SignLaw, Verdict::DoesNotReproduce)]),
            claim(&[(Reading::Defaults, Verdict::Partly)]),
        ];
        let matrix = verdict_matrix(&claims, &[Reading::Defaults, Reading::SignLaw]);
        let category = |r: usize, c: usize| matrix.categories[matrix.cells[r][c]].0.as_str();
        assert_eq!(category(0, 0), "reproduces");
        assert_eq!(category(0, 1), "does not reproduce");
        assert_eq!(category(1, 0), "partly");
        assert_eq!(category(1, 1), "not tested", "a reading under which the claim was not checked");
        assert_eq!(matrix.columns, ["default", "sign"]);
        assert_eq!(matrix.row_labels, ["a claim", "a claim"]);
    }
}
