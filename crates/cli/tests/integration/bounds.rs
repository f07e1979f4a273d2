//! `resilient bounds`, driven through the real binary.

use crate::util::*;

fn json(args: &[&str]) -> serde_json::Value {
    let out = resilient(args);
    assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let lowercase = stdout.to_lowercase();
    assert!(!lowercase.contains("nan") && !lowercase.contains("inf"), "{stdout}");
    serde_json::from_str(&stdout).expect("valid JSON")
}

#[test]
fn the_table_shows_every_constant_and_both_theorems() {
    let out = resilient(&["bounds", "paper:bounded-duration"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    for fragment in [
        "M   = 4",
        "n_m = 2",
        "γ   = 1.500",
        "c_m = 3.000",
        "b_m = 4.000",
        "θ̄   = 1.000",
        "L_α",
        "L_β",
        "L_π",
        "L_Ω",
        "exact gradient, sampled",
        "lower estimate of the supremum",
        "Box: x(0) and the baseline run",
        "w1 = ",
        "w2 = ",
        "w3 = ",
        "t_d* ≈ ",
        "s_i = 36.50, 25.62, 25.62, 36.50",
        "ρ1  = ",
        "ρ2  = ",
        "κ   = ",
        "× 10^164 s",
        "FAILS      the run stays in the box",
        "holds      γ > 1",
    ] {
        assert!(stdout.contains(fragment), "missing `{fragment}` in\n{stdout}");
    }
    // Six windows, none within t_d*.
    assert_eq!(stdout.lines().filter(|l| l.contains("0.6300") && l.contains("NO")).count(), 6, "{stdout}");
    let lowercase = stdout.to_lowercase();
    assert!(!lowercase.contains("nan") && !lowercase.contains(" inf"), "{stdout}");
}

#[test]
fn json_names_the_constants_as_the_paper_does() {
    let report = json(&["bounds", "paper:bounded-duration", "--json"]);
    assert_eq!(report["scenario"], "paper:bounded-duration");
    assert_eq!(report["M"], 4);
    assert_eq!(report["n_m"], 2);
    assert_eq!(report["c_m"], 3.0);
    assert_eq!(report["b_m"], 4.0);
    assert_eq!(report["gamma"], 1.5);
    assert_eq!(report["s_i"], serde_json::json!([36.5, 25.625, 25.625, 36.5]));
    for field in ["w1", "w2", "w3", "t_d_bound", "t_d_bound_log10", "rho1", "rho2", "kappa"] {
        assert!(report[field].as_f64().unwrap().is_finite(), "{field}");
    }
    assert!(report["w1"].as_f64().unwrap() > report["w2"].as_f64().unwrap());
    assert_eq!(report["L_alpha"]["subsystem"], 3);
    assert_eq!(report["L_alpha"]["method"], "exact gradient, sampled");
    assert_eq!(report["L_alpha"]["subsystems"][0]["samples"], 4101);
    let windows = report["windows"].as_array().unwrap();
    assert_eq!(windows.len(), 6);
    assert_eq!(windows[0]["t_d_holds"], false);
    assert!(windows[0]["t_r_bound_log10"].as_f64().unwrap() > 150.0);
    assert!(windows[5]["t_r"].is_null());

    // The resting-time scenario: t_r* leaves f64 (10^310 and 10^477); the value is null beside its log10.
    let report = json(&["bounds", "paper:sufficient-resting", "--json"]);
    let windows = report["windows"].as_array().unwrap();
    assert!(windows[0]["t_r_bound"].is_null());
    assert!(windows[0]["t_r_bound_log10"].as_f64().unwrap() > 300.0);
    assert!(windows[1]["t_r_bound_log10"].as_f64().unwrap() > windows[0]["t_r_bound_log10"].as_f64().unwrap());
    assert!((windows[0]["t_r"].as_f64().unwrap() - 5.8).abs() < 1e-9);
    assert_eq!(windows[0]["t_r_holds"], false);
    let checks = report["assumptions"].as_array().unwrap();
    let in_box = checks.iter().find(|c| c["assumption"].as_str().unwrap().contains("box")).unwrap();
    assert_eq!(in_box["status"], "holds");
}

#[test]
fn given_constants_replace_the_estimates() {
    let report = json(&[
        "bounds",
        "paper:bounded-duration",
        "--lipschitz-alpha",
        "1",
        "--lipschitz-beta",
        "2",
        "--lipschitz-pi",
        "0.5",
        "--lipschitz-omega",
        "1",
        "--theta-bar",
        "2",
        "--lambda-bar",
        "1",
        "--vartheta",
        "1,2,3,4",
        "--json",
    ]);
    // c_m(L_α + 3θ̄L_π + 3λ̄L_Ω + M L_β) = 3 (1 + 3 + 3 + 8) = 45; w1 = 45 + 4.5 + 4 + 4, w2 = 45 + 1.5 + 4.
    assert_eq!(report["w1"], 57.5);
    assert_eq!(report["w2"], 50.5);
    assert_eq!(report["L_beta"]["given"], true);
    assert_eq!(report["L_beta"]["value"], 2.0);
    assert_eq!(report["box"]["source"], "unused");
    assert_eq!(report["vartheta_i"], serde_json::json!([1.0, 2.0, 3.0, 4.0]));
    assert_eq!(report["theta_bar"], 2.0);
}

#[test]
fn the_box_can_be_stated_three_ways() {
    let symmetric = json(&["bounds", "paper:baseline", "--box", "4", "--json"]);
    let ranges = json(&["bounds", "paper:baseline", "--box", "-4:4,-4:4", "--json"]);
    let groups = json(&["bounds", "paper:baseline", "--box=-4:4,-4:4;-4:4,-4:4;-4:4,-4:4;-4:4,-4:4", "--json"]);
    for report in [&symmetric, &ranges, &groups] {
        assert_eq!(report["box"]["source"], "given");
        assert_eq!(report["box"]["subsystems"][2], serde_json::json!([[-4.0, 4.0], [-4.0, 4.0]]));
        assert_eq!(report["L_beta"]["value"], symmetric["L_beta"]["value"]);
    }
    let narrow = json(&["bounds", "paper:baseline", "--box", "-1:3.5,-9:3", "--samples", "512", "--json"]);
    assert_eq!(narrow["box"]["subsystems"][0], serde_json::json!([[-1.0, 3.5], [-9.0, 3.0]]));
    assert_eq!(narrow["L_alpha"]["subsystems"][0]["samples"], 512 + 5);
    assert!(narrow["L_beta"]["value"].as_f64().unwrap() < symmetric["L_beta"]["value"].as_f64().unwrap());
}

#[test]
fn bad_input_exits_with_code_2_naming_the_flag() {
    for (args, fragment) in [
        (vec!["paper:bounded"], "unknown scenario"),
        (vec!["paper:baseline", "--theta-bar", "-1"], "--theta-bar must be"),
        (vec!["paper:baseline", "--lipschitz-pi", "nan"], "--lipschitz-pi must be"),
        (vec!["paper:baseline", "--vartheta", "1,2"], "--vartheta has 2 values"),
        (vec!["paper:baseline", "--vartheta", "0"], "--vartheta values must be"),
        (vec!["paper:baseline", "--samples", "0"], "--samples must be"),
        (vec!["paper:baseline", "--box", "wide"], "--box `wide`"),
        (vec!["paper:baseline", "--box", "-1:x,0:1"], "`x` in `-1:x` is not a number"),
        (vec!["paper:baseline", "--box", "1:0,0:1"], "lower end 1 is above upper end 0"),
        (vec!["paper:baseline", "--box", "-1:1"], "1 ranges; give one per state coordinate (2)"),
        (vec!["paper:baseline", "--box", "-1:1,-1:1;-1:1,-1:1"], "2 groups for 4 subsystems"),
        (vec!["paper:baseline", "--dt", "0"], "--dt must be"),
    ] {
        let mut full = vec!["bounds"];
        full.extend(args.iter());
        let out = resilient(&full);
        assert_eq!(out.status.code(), Some(2), "{full:?}: {}", text(&out.stdout));
        assert!(text(&out.stderr).contains(fragment), "{full:?}: {}", text(&out.stderr));
    }
}
