//! The qualitative claims of Section V, judged on one reading's five runs.

use resilient_cases::paper::PaperScenario;

use super::explore::ScenarioOutcome;

/// A claim of Section V.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Claim {
    /// (a) The baseline (no anomaly) converges.
    BaselineConverges,
    /// (b) Long-duration replay is not stable (Table I, Fig. 3).
    LongDurationUnstable,
    /// (c) Bounded-duration replay converges (Table I, Fig. 4).
    BoundedDurationConverges,
    /// (d) (b) and (c) together: the contrast of 0.64 s against 0.63 s windows.
    DurationContrast,
    /// (e) Insufficient resting leaves the safety set (Table II, Fig. 5).
    InsufficientRestingEscapes,
    /// (f) Sufficient resting stays bounded (Table II, Fig. 6).
    SufficientRestingBounded,
    /// (g) (e) and (f) together: the contrast of the resting times.
    RestingContrast,
    /// (h) The MSE orders of Tables I and II: bounded-duration below long-duration and sufficient below
    /// insufficient resting, for every subsystem.
    TableOrders,
    /// (i) The 16 MSE values of Tables I and II, ours within a factor 2 of the paper's.
    TableValues,
}

impl Claim {
    /// All nine, in the order (a)–(i).
    pub const ALL: [Claim; 9] = [
        Claim::BaselineConverges,
        Claim::LongDurationUnstable,
        Claim::BoundedDurationConverges,
        Claim::DurationContrast,
        Claim::InsufficientRestingEscapes,
        Claim::SufficientRestingBounded,
        Claim::RestingContrast,
        Claim::TableOrders,
        Claim::TableValues,
    ];

    /// `a` … `i`.
    pub fn letter(self) -> char {
        (b'a' + Self::ALL.iter().position(|c| *c == self).expect("listed") as u8) as char
    }

    /// The column name in readings.csv: `a_baseline_converges`, …
    pub fn key(self) -> &'static str {
        match self {
            Claim::BaselineConverges => "a_baseline_converges",
            Claim::LongDurationUnstable => "b_long_duration_unstable",
            Claim::BoundedDurationConverges => "c_bounded_duration_converges",
            Claim::DurationContrast => "d_duration_contrast",
            Claim::InsufficientRestingEscapes => "e_insufficient_resting_escapes",
            Claim::SufficientRestingBounded => "f_sufficient_resting_bounded",
            Claim::RestingContrast => "g_resting_contrast",
            Claim::TableOrders => "h_table_orders",
            Claim::TableValues => "i_table_values",
        }
    }

    /// What the paper claims, in a few words.
    pub fn text(self) -> &'static str {
        match self {
            Claim::BaselineConverges => "the baseline converges",
            Claim::LongDurationUnstable => "long-duration replay is not stable",
            Claim::BoundedDurationConverges => "bounded-duration replay converges",
            Claim::DurationContrast => "(b) and (c) together: the 0.64 s / 0.63 s contrast",
            Claim::InsufficientRestingEscapes => "insufficient resting leaves the safety set",
            Claim::SufficientRestingBounded => "sufficient resting stays bounded",
            Claim::RestingContrast => "(e) and (f) together: the resting-time contrast",
            Claim::TableOrders => "the MSE orders of Tables I and II",
            Claim::TableValues => "the 16 MSE values within a factor 2",
        }
    }
}

/// Each claim held or not, in [`Claim::ALL`]'s order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ClaimResults(pub [bool; 9]);

impl ClaimResults {
    /// Whether `claim` holds.
    pub fn holds(&self, claim: Claim) -> bool {
        self.0[Claim::ALL.iter().position(|c| *c == claim).expect("listed")]
    }

    /// How many hold.
    pub fn count(&self) -> usize {
        self.0.iter().filter(|h| **h).count()
    }
}

/// `smaller` below `larger` by more than 1 % for every subsystem; a diverged `larger` against a bounded `smaller`
/// counts as in order, a diverged `smaller` as out of order (its MSE covers only the time before).
fn in_order(smaller: &ScenarioOutcome, larger: &ScenarioOutcome) -> bool {
    match (smaller.is_bounded(), larger.is_bounded()) {
        (false, _) => false,
        (true, false) => true,
        (true, true) => {
            smaller.mse.len() == larger.mse.len()
                && smaller.mse.iter().zip(&larger.mse).all(|(a, b)| *a < *b && (b - a) > 0.01 * a.abs().max(b.abs()))
        }
    }
}

/// Every MSE within a factor 2 of the paper's value (a diverged run's MSE covers the time before its divergence,
/// as the paper's own finite values for its unstable runs do).
fn within_factor_two(outcome: &ScenarioOutcome, paper: [f64; 4]) -> bool {
    outcome.mse.len() == paper.len()
        && outcome.mse.iter().zip(paper).all(|(ours, theirs)| (0.5 * theirs..=2.0 * theirs).contains(ours))
}

/// Claims (a)–(i) on the outcomes of the five scenarios, in [`PaperScenario::ALL`]'s order.
pub fn claims(outcomes: &[ScenarioOutcome; 5]) -> ClaimResults {
    let of = |scenario: PaperScenario| &outcomes[PaperScenario::ALL.iter().position(|s| *s == scenario).expect("all")];
    let baseline = of(PaperScenario::Baseline);
    let long = of(PaperScenario::LongDuration);
    let bounded = of(PaperScenario::BoundedDuration);
    let insufficient = of(PaperScenario::InsufficientResting);
    let sufficient = of(PaperScenario::SufficientResting);
    let b = !long.is_bounded();
    let c = bounded.converged;
    let e = !insufficient.is_bounded();
    let f = sufficient.is_bounded();
    let values = [long, bounded, insufficient, sufficient]
        .iter()
        .all(|outcome| outcome.scenario.paper_mse().is_some_and(|paper| within_factor_two(outcome, paper)));
    ClaimResults([
        baseline.converged,
        b,
        c,
        b && c,
        e,
        f,
        e && f,
        in_order(bounded, long) && in_order(sufficient, insufficient),
        values,
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outcome(scenario: PaperScenario, diverged_at: Option<f64>, mse: [f64; 4]) -> ScenarioOutcome {
        ScenarioOutcome {
            scenario,
            converged: diverged_at.is_none(),
            diverged_at,
            mse: mse.to_vec(),
            lambda_range: Some((1.0, 1.0)),
        }
    }

    /// The paper's own outcomes and Table I–II values hold every claim; a converging long-duration run breaks (b)
    /// and (d), one MSE of bounded-duration above long-duration's breaks (h), one value off by more than 2× breaks (i).
    #[test]
    fn the_paper_s_outcomes_hold_the_claims_and_each_change_breaks_its_own() {
        let paper = |s: PaperScenario| s.paper_mse().unwrap_or([0.1; 4]);
        let mut outcomes = [
            outcome(PaperScenario::Baseline, None, [0.1; 4]),
            outcome(PaperScenario::LongDuration, Some(9.0), paper(PaperScenario::LongDuration)),
            outcome(PaperScenario::BoundedDuration, None, paper(PaperScenario::BoundedDuration)),
            outcome(PaperScenario::InsufficientResting, Some(12.0), paper(PaperScenario::InsufficientResting)),
            outcome(PaperScenario::SufficientResting, None, paper(PaperScenario::SufficientResting)),
        ];
        let held = claims(&outcomes);
        assert!(Claim::ALL.iter().all(|c| held.holds(*c)), "{held:?}");
        assert_eq!(held.count(), 9);
        outcomes[4].mse[0] = 0.52 * 2.01;
        assert!(!claims(&outcomes).holds(Claim::TableValues));
        outcomes[4].mse[0] = 0.52 * 1.99;
        assert!(claims(&outcomes).holds(Claim::TableValues));
        outcomes[1] = outcome(PaperScenario::LongDuration, None, [2.0, 5.0, 3.0, 1.0]);
        let held = claims(&outcomes);
        assert!(!held.holds(Claim::LongDurationUnstable) && !held.holds(Claim::DurationContrast));
        assert!(held.holds(Claim::TableOrders), "0.92 < 2, 1.77 < 5, 1.13 < 3, 0.54 < 1");
        outcomes[2].mse[3] = 1.5;
        assert!(!claims(&outcomes).holds(Claim::TableOrders));
        assert_eq!(Claim::TableValues.letter(), 'i');
    }
}
