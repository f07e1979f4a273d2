//! The bounds report as text, as `resilient bounds` prints it.

use std::fmt::Write as _;

use resilient_anomaly::kinds::replay;
use resilient_text::listing::{Entry, Listing, left_out};
use resilient_text::number;

use crate::magnitude::Bound;
use crate::report::{BoundsReport, BoxSource};
use crate::variants::VariantBounds;

/// The components of one subsystem's vector, all of them.
fn components(values: &[f64]) -> String {
    values.iter().map(|v| number::significant(*v)).collect::<Vec<_>>().join(", ")
}

fn verdict(holds: Option<bool>) -> &'static str {
    match holds {
        Some(true) => "yes",
        Some(false) => "NO",
        None => "-",
    }
}

impl BoundsReport {
    /// The report as text: the constants, the Lipschitz estimates and their box, both theorems, the windows and the
    /// assumption checks (`resilient bounds`), with the per-subsystem listings of a large network shortened
    /// ([`Listing::Shortened`]; the JSON has every value).
    pub fn to_text(&self) -> String {
        self.to_text_with(Listing::default())
    }

    /// [`to_text`](Self::to_text) with the per-subsystem listings as `listing` says (`resilient bounds --all`: every
    /// one).
    pub fn to_text_with(&self, listing: Listing) -> String {
        let report = self;
        let listing = listing.for_network(report.inputs.subsystem_count());
        let list = |values: &[f64]| listing.numbers(values, number::significant);
        let mut text = String::new();
        // One line of the report (writing to a String cannot fail).
        macro_rules! out {
            () => { text.push('\n') };
            ($($arg:tt)*) => {{ writeln!(text, $($arg)*).expect("writing to a String") }};
        }
        let inputs = &report.inputs;
        match report.description.as_str() {
            "" => out!("{}", report.scenario),
            description => out!("{} — {description}", report.scenario),
        }
        out!("Resilience bounds: Theorem 1 (eq. 20–24) and Theorem 2 (eq. 91–92), as printed in the paper.");
        out!();
        out!("Constants");
        out!("  M   = {:<10} subsystems", inputs.subsystem_count());
        out!("  n_m = {:<10} max_i n_i", inputs.max_order());
        out!("  γ   = {:<10} min_i γ_i (γ_i = {})", number::significant(inputs.gain), list(&report.gains));
        out!(
            "  c_m = {:<10} max_i c_i,m, eq. 24 (c_i,m = {})",
            number::significant(inputs.c_max),
            list(&report.c_max_per_subsystem)
        );
        out!(
            "  b_m = {:<10} max_i b_i,m, eq. 23 (b_i,m = {})",
            number::significant(inputs.b_max),
            list(&report.b_max_per_subsystem)
        );
        out!(
            "  θ̄   = {:<10} λ̄ = {}   ϑ_i = {}",
            number::significant(inputs.theta_bar),
            number::significant(inputs.lambda_bar),
            list(&inputs.vartheta)
        );
        let z0: Vec<String> = inputs.initial_errors.iter().map(|z| format!("({})", components(z))).collect();
        out!("  z_i(0) = T_i x_i(0): {}", listing.line(&z0, ", ", "subsystems"));
        out!();
        out!("Lipschitz constants (eq. 22: L_* = max_i L_*i)");
        out!(
            "  {:<4} {:>10}  {:<30} {:>9}  {:<28} {:>8}",
            "",
            "value",
            "method",
            "subsystem",
            "per subsystem",
            "samples"
        );
        for (_, symbol, estimate) in report.lipschitz.named() {
            let per_subsystem = list(&estimate.subsystems.iter().map(|s| s.value).collect::<Vec<_>>());
            // The points sampled for the subsystem that attains the constant (the JSON's `subsystems[i].samples`).
            let samples = estimate
                .attained_by
                .and_then(|i| estimate.subsystems.get(i))
                .or(estimate.subsystems.first())
                .map_or("-".to_string(), |s| s.samples.to_string());
            out!(
                "  {:<4} {:>10}  {:<30} {:>9}  {:<28} {:>8}",
                symbol,
                number::significant(estimate.value),
                estimate.method_summary(),
                estimate.attained_by.map_or("-".to_string(), |i| (i + 1).to_string()),
                if estimate.given { "-".to_string() } else { per_subsystem },
                samples
            );
        }
        out!("  L_α, L_β, L_Ω: |f(x) − f(y)| ≤ L Σ_k |x_k − y_k|, L = sup ‖∇f‖_∞; L_β over all neighbour states x̄_i");
        out!(
            "  together (Assumption 1, eq. 35). L_π: ‖π(x) − π(y)‖₂ ≤ L ‖x − y‖₂, L = sup of the spectral norm of ∂π/∂x."
        );
        out!(
            "  L_α_i, L_π_i, L_Ω_i over subsystem i's box; L_β_i over the product of the boxes of its neighbours N_i."
        );
        if report.lipschitz.named().iter().any(|(_, _, e)| !e.given) {
            out!(
                "  samples: points sampled for the subsystem in the `subsystem` column (its box's centre, its 2^d corners"
            );
            out!("  up to d = 10, and the low-discrepancy sample), so they grow with the dimension d of that box.");
        }
        if report.lipschitz.named().iter().any(|(_, _, e)| !e.given) {
            out!(
                "  A sampled estimate is a lower estimate of the supremum over the box (low-discrepancy sample + compass"
            );
            out!("  refinement from the best points).");
        }
        match &report.state_box.source {
            BoxSource::Baseline { relative_margin, absolute_margin, divergence } => {
                out!(
                    "  Box: x(0) and the baseline run (no anomaly), each side grown by {}% of its width + {}{}:",
                    100.0 * relative_margin,
                    absolute_margin,
                    divergence.as_ref().map(|d| format!(" — the baseline run {d}")).unwrap_or_default()
                );
            }
            BoxSource::Given => out!("  Box (--box):"),
            BoxSource::Unused => out!("  Box: none (every constant was given)."),
        }
        listing.write_rows(&mut text, report.state_box.boxes.len(), "    ", |text, i| {
            writeln!(text, "    subsystem {}: {}", i + 1, report.state_box.boxes[i]).expect("writing to a String")
        });
        out!();
        let duration = &report.duration;
        out!("Theorem 1 (eq. 20–21)");
        out!("  w1 = {}", number::significant(duration.w1));
        out!("  w2 = {}", number::significant(duration.w2));
        out!(
            "  w3 = {}{}",
            number::significant(duration.w3),
            if duration.estimator_limit {
                " (c_m(λ̄L_Ω + θ̄L_π) = 0: the limit 1/(M n_m w2) of eq. 21)"
            } else {
                ""
            }
        );
        out!("  {}", duration.t_d_bound.equation("t_d*"));
        out!();
        let resting = &report.resting;
        out!("Theorem 2 (eq. 91–92)");
        out!(
            "  s_i = {}   (Σ s_i = {}, Σ √(2 n_i s_i) = {})",
            list(&resting.s),
            number::significant(resting.s_sum),
            number::significant(resting.root_sum)
        );
        out!("  ρ1  = {}", number::significant(resting.rho1));
        out!("  ρ2  = {}", number::significant(resting.rho2));
        out!("  κ   = {}", number::significant(resting.kappa));
        out!();
        if !report.variants.is_empty() {
            text.push_str(&report.variants_table());
            out!();
        }
        if report.windows.is_empty() {
            out!("No anomaly window.");
        } else {
            out!("Windows");
            out!(
                "  {:>3} {:>8} {:>8} {:>9} {:>8} {:>22} {:>9}",
                "h",
                "t_h",
                "t_d,h",
                "≤ t_d*",
                "t_r,h",
                "t_r* (eq. 91)",
                "≥ t_r*"
            );
            // A cell says what the bound is in a few words; a reason is printed once, below the table.
            let mut notes: Vec<String> = Vec::new();
            for (h, w) in report.windows.iter().enumerate() {
                let required = match (&report.not_applicable, &w.required_resting_time) {
                    (Some(_), _) if w.kind != replay::DESCRIPTOR.name => format!("not applicable ({})", w.kind),
                    (Some(_), _) => "not applicable".to_string(),
                    (None, bound) => noted_cell(bound, &mut notes),
                };
                out!(
                    "  {:>3} {:>8} {:>8} {:>9} {:>8} {:>22} {:>9}",
                    h + 1,
                    number::significant(w.start),
                    number::significant(w.duration),
                    verdict(w.duration_holds),
                    w.resting_time.map_or("last".to_string(), number::significant),
                    required,
                    verdict(w.resting_holds)
                );
            }
            for (k, note) in notes.iter().enumerate() {
                out!("  [{}] t_r*: {note}", k + 1);
            }
        }
        if let Some(reason) = &report.not_applicable {
            out!("  Not applicable: {reason}.");
        }
        out!();
        out!("Assumptions");
        for check in &report.checks {
            // A check on one line, each `; `-separated clause of its detail and of each subsystem's finding on a line
            // of its own, the findings listed as the other per-subsystem listings are.
            let mut parts = check.detail.split("; ");
            out!("  {:<10} {}: {}", check.status.keyword(), check.assumption, parts.next().unwrap_or_default());
            for part in parts {
                out!("  {:<10}   {part}", "");
            }
            for entry in listing.entries(check.subsystems.len()) {
                match entry {
                    Entry::Item(i) => {
                        for part in check.subsystems[i].split("; ") {
                            out!("  {:<10}   {part}", "");
                        }
                    }
                    Entry::Omitted(range) => out!("  {:<10}   {}", "", left_out(range.len(), "subsystems")),
                }
            }
        }
        text
    }
}

/// The most windows whose per-window rows the variants table shows (the JSON has them all).
const TABLE_WINDOWS: usize = 12;

/// The widest a bound's cell is in the text tables; a longer one (a bound with its reason) is shortened by
/// [`noted_cell`].
const BOUND_CELL: usize = 22;

/// A bound's cell for a text table: as [`Bound::cell`] when it fits in [`BOUND_CELL`] characters, else `undefined
/// [k]` or `≤ 0 [k]` with its reason as note `k` of `notes` (each reason once), which the table prints below it.
fn noted_cell(bound: &Bound, notes: &mut Vec<String>) -> String {
    let text = bound.cell();
    match bound.reason() {
        Some(reason) if text.chars().count() > BOUND_CELL => {
            if !notes.iter().any(|n| n == reason) {
                notes.push(reason.to_string());
            }
            let k = notes.iter().position(|n| n == reason).expect("just pushed") + 1;
            let word = if matches!(bound, Bound::NotPositive { .. }) { "≤ 0" } else { "undefined" };
            format!("{word} [{k}]")
        }
        _ => text,
    }
}

impl BoundsReport {
    /// The rows of the variants' table, described once for `resilient bounds` and the paper report: each constant's
    /// label and its cell under each variant, then t_d* and t_r* per window for the first `windows` windows (`–`
    /// where a variant has no such window).
    pub fn variant_rows(&self, windows: usize) -> Vec<(String, Vec<String>)> {
        self.variant_rows_with(windows, &mut |bound| bound.cell())
    }

    /// [`variant_rows`](Self::variant_rows) with each bound's cell made by `bound_cell`.
    fn variant_rows_with(
        &self,
        windows: usize,
        bound_cell: &mut dyn FnMut(&Bound) -> String,
    ) -> Vec<(String, Vec<String>)> {
        let variants = &self.variants;
        let mut rows: Vec<(String, Vec<String>)> = Vec::new();
        let mut row = |label: &str, cell: &mut dyn FnMut(&VariantBounds) -> String| {
            rows.push((label.to_string(), variants.iter().map(cell).collect()));
        };
        row("D_β (eq. 83; M L_β as printed)", &mut |v| number::significant(v.coupling.propagation));
        row("D_β in eq. 88", &mut |v| number::significant(v.coupling.lyapunov));
        row("γ⁺ (w1, w2, ρ1, ρ2)", &mut |v| number::significant(v.coupling.gain_growth));
        row("γ⁻ (eq. 91)", &mut |v| number::significant(v.coupling.gain_decay));
        row("w1", &mut |v| number::significant(v.duration.w1));
        row("w2", &mut |v| number::significant(v.duration.w2));
        row("w3", &mut |v| number::significant(v.duration.w3));
        row("t_d* (eq. 20)", &mut |v| bound_cell(&v.duration.t_d_bound));
        row("ρ1", &mut |v| number::significant(v.resting.rho1));
        row("ρ2", &mut |v| number::significant(v.resting.rho2));
        row("κ", &mut |v| number::significant(v.resting.kappa));
        let present = variants.iter().map(|v| v.windows.len()).max().unwrap_or(0);
        for h in 0..present.min(windows) {
            let mut cell = |bound: Option<&Bound>| bound.map_or("–".to_string(), &mut *bound_cell);
            row(&format!("window {}: t_d*", h + 1), &mut |v| cell(v.windows.get(h).map(|w| &w.duration.t_d_bound)));
            row(&format!("window {}: t_r*", h + 1), &mut |v| cell(v.windows.get(h).map(|w| &w.required_resting_time)));
        }
        rows
    }

    /// The variants side by side (docs/bounds.md): one column per variant, one row per constant, then t_d* and t_r*
    /// per window (up to 12 windows). Empty when no variant was computed.
    pub fn variants_table(&self) -> String {
        let variants = &self.variants;
        if variants.is_empty() {
            return String::new();
        }
        let mut notes: Vec<String> = Vec::new();
        let rows = self.variant_rows_with(TABLE_WINDOWS, &mut |bound| noted_cell(bound, &mut notes));
        let windows = variants.iter().map(|v| v.windows.len()).max().unwrap_or(0);
        let label_width = rows.iter().map(|(label, _)| label.chars().count()).max().unwrap_or(0);
        let width = rows
            .iter()
            .flat_map(|(_, cells)| cells.iter().map(|c| c.chars().count()))
            .chain(variants.iter().map(|v| v.variant.name().len()))
            .max()
            .unwrap_or(0);
        let pad =
            |text: &str, width: usize| format!("{}{text}", " ".repeat(width.saturating_sub(text.chars().count())));
        let mut text = String::new();
        let _ =
            writeln!(text, "Variants (docs/bounds.md: paper as printed; topology and attacked tightened and mended)");
        let header: Vec<String> = variants.iter().map(|v| pad(v.variant.name(), width)).collect();
        let _ = writeln!(text, "  {}  {}", " ".repeat(label_width), header.join("  "));
        for (label, cells) in &rows {
            let cells: Vec<String> = cells.iter().map(|c| pad(c, width)).collect();
            let label_pad = " ".repeat(label_width - label.chars().count());
            let _ = writeln!(text, "  {label}{label_pad}  {}", cells.join("  "));
        }
        for (k, note) in notes.iter().enumerate() {
            let _ = writeln!(text, "  [{}] {note}", k + 1);
        }
        if windows > TABLE_WINDOWS {
            let _ = writeln!(text, "  (windows {}–{windows}: see --json)", TABLE_WINDOWS + 1);
        }
        if variants.iter().any(|v| v.variant == crate::Variant::Attacked) {
            let _ = writeln!(
                text,
                "  attacked: the rows above the windows read the union of all windows' channels; a window row, its own B_h."
            );
        }
        text
    }
}
