//! The wording of the experiment and bounds commands' messages: no `inf`/`NaN`, no claim the numbers do not
//! support, the cause of a failure named, counts in the singular when there is one.

use crate::util::*;

fn stdout_of(args: &[&str]) -> String {
    let out = resilient(args);
    assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
    text(&out.stdout)
}

fn json_of(args: &[&str]) -> serde_json::Value {
    let mut args = args.to_vec();
    args.push("--json");
    serde_json::from_str(&stdout_of(&args)).expect("JSON")
}

#[test]
fn an_unneeded_resting_time_is_unbounded_in_words_not_inf() {
    let args = ["threshold", "paper:sufficient-resting", "--vary", "resting", "--points", "4"];
    let stdout = stdout_of(&args);
    assert!(stdout.contains("theorem bound: t_r* ≈ 2.38 × 10^310 s (Theorem 2)"), "{stdout}");
    assert!(
        stdout.contains("ratio (bound / empirical): unbounded — the run converges at every resting time down to 0 s"),
        "{stdout}"
    );
    assert!(!stdout.contains("inf") && !stdout.contains("NaN") && !stdout.contains("= ≈"), "{stdout}");
    assert!(!stdout.contains("conservative by this factor"), "{stdout}");
    let json = json_of(&args);
    assert!(json["comparison"]["ratio_log10"].is_null());
    assert_eq!(json["comparison"]["relation"], "none");
    assert!(json["comparison"]["note"].as_str().unwrap().starts_with("unbounded: "));
}

#[test]
fn a_search_failing_at_its_benign_end_compares_nothing_and_says_why() {
    let args = [
        "threshold",
        "paper:bounded-duration",
        "--vary",
        "duration",
        "--window",
        "3",
        "--horizon",
        "10",
        "--points",
        "8",
    ];
    let stdout = stdout_of(&args);
    assert!(!stdout.contains("conservative"), "{stdout}");
    assert!(
        stdout.contains("ratio (empirical / bound): no comparison — the run fails already at the benign end"),
        "{stdout}"
    );
    // The other windows make the run diverge even with window 3 almost gone.
    assert!(stdout.contains("at the benign end (t_d = 0.001 s) the run diverges at t = "), "{stdout}");
    let json = json_of(&args);
    assert!(json["comparison"]["ratio_log10"].is_null());
    assert_eq!(json["benign_failure"]["outcome"], "diverged");
}

#[test]
fn a_short_horizon_is_named_as_the_cause_of_a_failing_benign_end() {
    let file = file("scenarios/examples/kind-bias.toml");
    let args = ["threshold", &file, "--vary", "bias", "--horizon", "8", "--points", "4"];
    let stdout = stdout_of(&args);
    assert!(stdout.contains("the run fails already at m = 0, the benign end"), "{stdout}");
    assert!(stdout.contains("at the benign end (m = 0) the run is bounded but not converged by T = 8 s"), "{stdout}");
    assert!(stdout.contains("above the tolerance 0.05"), "{stdout}");
    assert!(stdout.contains("hint: a longer --horizon (now 8 s)"), "{stdout}");
    let json = json_of(&args);
    let failure = &json["benign_failure"];
    assert_eq!(failure["outcome"], "not_converged");
    assert!(failure["tail_error"].as_f64().unwrap() > failure["tolerance"].as_f64().unwrap());
    assert!(failure["hint"].as_str().unwrap().contains("--horizon"));
}

#[test]
fn the_benign_end_of_a_scale_gain_is_one() {
    let scale = file("scenarios/examples/kind-scale.toml");
    let stdout =
        stdout_of(&["threshold", &scale, "--vary", "scale", "--points", "2", "--horizon", "4", "--dt", "0.005"]);
    assert!(
        stdout.contains(
            "searched: m from 1 (gain 1: no corruption) to 15 (the default: 10 × the scenario's gain of 1.5)"
        ),
        "{stdout}"
    );
    let json = json_of(&["threshold", &scale, "--vary", "scale", "--points", "2", "--horizon", "4", "--dt", "0.005"]);
    assert_eq!(json["range"]["low"], 1.0);
    assert_eq!(json["search"]["scan"][0]["value"], 1.0);
    // The other kinds' harmless magnitude is 0, named as what it is.
    for (kind, label) in [
        ("bias", "m from 0 (offset 0: no corruption)"),
        ("ramp", "m from 0 (rate 0: no corruption)"),
        ("noise", "m from 0 (deviation 0: no corruption)"),
        ("drop", "m from 0 (loss probability 0: no sample lost, though the channel is still sampled every"),
    ] {
        let path = file(&format!("scenarios/examples/kind-{kind}.toml"));
        let stdout =
            stdout_of(&["threshold", &path, "--vary", kind, "--points", "2", "--horizon", "4", "--dt", "0.005"]);
        assert!(stdout.contains(label), "{kind}: {stdout}");
    }
}

/// True when every `(` and `[` of `line` closes on it.
fn balanced(line: &str) -> bool {
    [('(', ')'), ('[', ']')].iter().all(|&(open, close)| {
        line.chars()
            .try_fold(0i32, |depth, c| {
                let depth = depth + (c == open) as i32 - (c == close) as i32;
                (depth >= 0).then_some(depth)
            })
            .is_some_and(|depth| depth == 0)
    })
}

#[test]
fn a_divergence_in_the_assumptions_is_a_well_formed_clause() {
    let stdout = stdout_of(&["bounds", "paper:bounded-duration"]);
    let assumptions = stdout.split("\nAssumptions\n").nth(1).expect("an Assumptions section");
    for line in assumptions.lines() {
        assert!(balanced(line), "unbalanced: `{line}`");
    }
    assert!(
        assumptions.contains(
            "the run diverged at t = 2.9210 s (x2_2 became non-finite, largest state just before: x3_2 = 1.569e5)"
        ),
        "{assumptions}"
    );
}

#[test]
fn windows_without_a_bound_are_short_rows_explained_once() {
    let file = file("scenarios/examples/kind-bias.toml");
    let stdout = stdout_of(&["bounds", &file]);
    let windows = stdout.split("\nWindows\n").nth(1).expect("a Windows table");
    let row = windows.lines().nth(1).unwrap();
    assert!(row.contains("last") && row.contains("not applicable (bias)"), "{row}");
    assert!(row.chars().count() < 90, "a short row: `{row}`");
    let table = windows.split("\nAssumptions\n").next().unwrap();
    assert_eq!(table.matches("apply to replay anomalies only; this schedule has bias windows").count(), 1, "{table}");
    assert!(table.contains("Not applicable: Theorems 1–2 apply to replay anomalies only"), "{table}");
    // The variants side by side: short cells, the reason once below them.
    let variants = stdout.split("\nVariants").nth(1).unwrap().split("\nWindows\n").next().unwrap();
    let rows = variants.lines().filter(|l| l.contains("undefined"));
    assert!(rows.clone().count() == 3 && rows.clone().all(|l| l.chars().count() < 80), "short rows: {variants}");
    assert!(variants.contains("t_d* (eq. 20)") && variants.matches("undefined [1]").count() == 9, "{variants}");
    assert_eq!(variants.matches("apply to replay anomalies only").count(), 1, "{variants}");
}

#[test]
fn the_samples_column_counts_the_attaining_subsystem_as_the_json_does() {
    let stdout = stdout_of(&["bounds", "paper:bounded-duration"]);
    let json = json_of(&["bounds", "paper:bounded-duration"]);
    for (name, symbol) in [("L_alpha", "L_α"), ("L_beta", "L_β"), ("L_pi", "L_π"), ("L_Omega", "L_Ω")] {
        let constant = &json[name];
        let subsystem = constant["subsystem"].as_u64().unwrap() as usize;
        let samples = constant["subsystems"][subsystem - 1]["samples"].as_u64().unwrap();
        let row = stdout.lines().find(|l| l.trim_start().starts_with(symbol)).unwrap();
        assert!(row.ends_with(&format!(" {samples}")), "{name}: `{row}` vs {samples} in the JSON");
    }
    // L_β_2 lives on the neighbours' 4-dimensional box: 1 + 2⁴ + 4096 points, not subsystem 1's 1 + 2² + 4096.
    assert_eq!(json["L_beta"]["subsystem"], 2);
    assert_eq!(json["L_beta"]["subsystems"][1]["samples"], 4113);
    assert!(stdout.contains("samples: points sampled for the subsystem in the `subsystem` column"), "{stdout}");
}

fn sweep_file(dir: &TempDir, name: &str, seed: u64) -> String {
    let file = dir.join(name);
    std::fs::write(
        &file,
        format!(
            "base = \"paper:bounded-duration\"\nseed = {seed}\n\n[settings]\nhorizon = 0.5\ndt = 0.005\n\n[random]\n\
             runs = 3\ndelay = {{ uniform = [0.1, 0.2] }}\n"
        ),
    )
    .unwrap();
    path(&file).to_string()
}

#[test]
fn a_shard_of_another_sweep_is_named_not_reported_as_missing_shards() {
    let dir = TempDir::created("foreign-shard");
    let (a, b) = (sweep_file(&dir, "a.toml", 1), sweep_file(&dir, "b.toml", 2));
    for (file, out) in [(&a, "a1"), (&b, "b1")] {
        stdout_of(&["sweep", file, "--out", path(&dir.join(out)), "--shard", "1/3"]);
    }
    let out = resilient(&["merge", path(&dir.join("a1")), path(&dir.join("b1")), "--out", path(&dir.join("merged"))]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(!stderr.contains("missing"), "{stderr}");
    assert!(stderr.contains("are not shards of the same sweep: fingerprint"), "{stderr}");
    for file in ["a1/sweep.json", "b1/sweep.json", "a.toml", "b.toml"] {
        assert!(stderr.contains(file), "{file} not named: {stderr}");
    }
}

#[test]
fn one_of_a_thing_is_said_in_the_singular() {
    let dir = TempDir::created("singular");
    let file = sweep_file(&dir, "s.toml", 1);
    stdout_of(&["sweep", &file, "--out", path(&dir.join("whole"))]);
    let stdout = stdout_of(&["merge", path(&dir.join("whole")), "--out", path(&dir.join("merged"))]);
    assert!(stdout.starts_with("merged 1 shard: 3 runs ("), "{stdout}");
    // A one-window schedule has `window 1`, not `windows 1–1`.
    let bias = crate::util::file("scenarios/examples/kind-bias.toml");
    let out = resilient(&["threshold", &bias, "--vary", "duration", "--window", "2"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("window 2 does not exist (the schedule has 1 window)"), "{}", text(&out.stderr));
    let out = resilient(&["threshold", "paper:sufficient-resting", "--vary", "resting", "--window", "2"]);
    assert!(text(&out.stderr).contains("(a resting time follows window 1 only)"), "{}", text(&out.stderr));
    // A scan step of 0.05 s bisected to 0.03 s: one bisection step, `1 run`.
    let stdout = stdout_of(&[
        "threshold",
        "paper:bounded-duration",
        "--vary",
        "duration",
        "--points",
        "4",
        "--min",
        "0.15",
        "--max",
        "0.3",
        "--tol",
        "0.03",
    ]);
    assert!(stdout.contains("bisection: 1 run, to a tolerance of 0.03 s"), "{stdout}");
}

#[test]
fn a_benchmark_of_one_repeat_is_flagged_as_noisy() {
    let stdout = stdout_of(&["bench-sweep", "--runs", "2", "--repeats", "1", "--horizon", "0.5"]);
    assert!(stdout.contains("(medians of 1 repeat)"), "{stdout}");
    // (The note may also name a superlinear efficiency first: that clause depends on the machine's load.)
    let note = stdout.lines().find(|l| l.starts_with("note: noisy: ")).unwrap_or_else(|| panic!("{stdout}"));
    assert!(note.contains("with 1 repeat the median is unreliable; use --repeats ≥ 5"), "{note}");
}

/// A long list of scan points where the run converges again after the first failure: its first and last values and
/// their count in the text, every value in the JSON.
#[test]
fn a_long_list_of_points_that_converge_again_is_shortened() {
    let file = file("scenarios/examples/kind-mixed.toml");
    let args = ["threshold", &file, "--vary", "duration"];
    let stdout = stdout_of(&args);
    let warning = stdout.lines().find(|l| l.starts_with("warning: the outcome is not monotone")).expect("the warning");
    let json = json_of(&args);
    let points = json["search"]["converges_again_at"].as_array().expect("the points");
    assert!(points.len() > 12, "{points:?}");
    assert!(warning.contains(&format!("…, 3.581, 3.7 s ({} points)", points.len())), "{warning}");
    assert!(warning.chars().count() < 250, "{warning}");
}

/// A threshold's bracket whose ends agree to four digits is written with the digits that tell them apart.
#[test]
fn the_ends_of_a_threshold_bracket_are_written_apart() {
    let file = file("scenarios/examples/kind-noise.toml");
    let stdout = stdout_of(&["threshold", &file, "--vary", "duration", "--points", "6"]);
    let line = stdout.lines().find(|l| l.starts_with("empirical threshold")).unwrap_or_else(|| panic!("{stdout}"));
    let ends: Vec<&str> = ["converges at ", "fails at "]
        .iter()
        .map(|word| line.split(word).nth(1).and_then(|rest| rest.split(' ').next()).unwrap_or_else(|| panic!("{line}")))
        .collect();
    assert_ne!(ends[0], ends[1], "{line}");
}
