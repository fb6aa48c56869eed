//! CLI tests of `isojam theory …` against the built binary (JSON keys, CSV, errors).

use std::process::Command;

fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_isojam"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = run(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    assert!(!out.contains("NaN") && !out.contains("nan"));
    serde_json::from_str(out.trim()).unwrap()
}

fn has_numbers(v: &serde_json::Value, keys: &[&str]) {
    for k in keys {
        assert!(v[k].as_f64().is_some_and(f64::is_finite), "key {k} in {v}");
    }
}

#[test]
fn alpha_json_keys() {
    for extra in [
        &[][..],
        &["--asymptotic"][..],
        &["--law", "harmonic"][..],
        &["--nu", "linearised"][..],
    ] {
        let mut args = vec![
            "theory", "alpha", "--dphi", "0.01", "--ratio", "4", "--json",
        ];
        args.extend_from_slice(extra);
        let v = json(&args);
        has_numbers(
            &v,
            &[
                "alpha", "alpha1", "alpha2", "nu", "kappa0", "mu0", "kappa1", "mu1",
            ],
        );
    }
    let e = json(&[
        "theory", "alpha", "--dphi", "0.01", "--ratio", "4", "--json",
    ]);
    let a = json(&[
        "theory",
        "alpha",
        "--dphi",
        "0.01",
        "--ratio",
        "4",
        "--asymptotic",
        "--json",
    ]);
    assert_eq!(e["alpha_asymptotic"], a["alpha"]);
    assert_ne!(e["alpha"], a["alpha"]);
}

#[test]
fn alpha_table_csv_is_written_atomically() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("alpha.csv");
    let (code, stdout, err) = run(&[
        "theory",
        "alpha-table",
        "--ratios",
        "1.3,2,4,8,10",
        "--dphi-min",
        "1e-3",
        "--dphi-max",
        "1e-1",
        "--points",
        "25",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("wrote 125 rows"));
    let text = std::fs::read_to_string(&out).unwrap();
    let header = text.lines().next().unwrap();
    for col in ["ratio", "dphi", "alpha", "alpha_asymptotic", "local_slope"] {
        assert!(header.split(',').any(|c| c == col), "{header}");
    }
    assert_eq!(text.lines().count(), 126);
    // Only the output file remains (the temporary was renamed).
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn hl_json_keys_and_help_units() {
    let v = json(&[
        "theory", "hl", "--a", "0.3", "--b", "1", "--gdot", "0.01", "--json",
    ]);
    has_numbers(&v, &["gamma", "mean_stress", "x", "y"]);
    assert_eq!(v["branch"], "jammed");
    let v = json(&[
        "theory", "hl", "--a", "0.8", "--b", "0.5", "--gdot", "0.01", "--json",
    ]);
    assert_eq!(v["branch"], "fluid");
    let (_, help, _) = run(&["theory", "hl", "--help"]);
    assert!(
        help.contains("μ = 1") && help.contains("σ_c = 1") && help.contains("τ = 1"),
        "{help}"
    );
}

#[test]
fn hl_critical_json_keys() {
    let v = json(&["theory", "hl-critical", "--b", "1", "--json"]);
    has_numbers(&v, &["a_c", "sigma_y", "chi_tilde"]);
    let v = json(&["theory", "hl-critical", "--b", "0", "--json"]);
    assert_eq!(v["a_c"], 0.5);
    assert!(
        v["chi_tilde"].is_null(),
        "divergent chi_tilde at b = 0 is null, not NaN"
    );
}

#[test]
fn hl_flow_summary_has_exponent_and_window() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("flow.csv");
    let v = json(&[
        "theory",
        "hl-flow",
        "--a",
        "0.5",
        "--b",
        "0",
        "--gdot-min",
        "1e-10",
        "--gdot-max",
        "1e-8",
        "--points",
        "20",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    has_numbers(&v, &["exponent"]);
    assert_eq!(v["fit_window"].as_array().unwrap().len(), 2);
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.starts_with("gdot,gamma,mean_stress"));
    assert_eq!(text.lines().count(), 21);
}

#[test]
fn human_readable_output_without_json() {
    let (code, out, _) = run(&["theory", "hl-critical", "--b", "2"]);
    assert_eq!(code, 0);
    assert!(out.contains("a_c") && !out.trim_start().starts_with('{'));
}

#[test]
fn errors_name_parameter_and_range_exit_2() {
    for (args, name) in [
        (
            &["theory", "alpha", "--dphi", "0", "--ratio", "2"][..],
            "dphi",
        ),
        (
            &["theory", "alpha", "--dphi", "-0.1", "--ratio", "2"][..],
            "dphi",
        ),
        (
            &["theory", "alpha", "--dphi", "0.01", "--ratio", "1"][..],
            "ratio",
        ),
        (
            &["theory", "alpha", "--dphi", "NaN", "--ratio", "2"][..],
            "dphi",
        ),
        (
            &["theory", "hl", "--a", "0.3", "--b", "-1", "--gdot", "0.1"][..],
            "b",
        ),
        (
            &["theory", "hl", "--a", "0", "--b", "1", "--gdot", "0.1"][..],
            "a",
        ),
        (
            &["theory", "hl", "--a", "0.3", "--b", "1", "--gdot", "inf"][..],
            "gdot",
        ),
        (&["theory", "hl-critical", "--b", "1000"][..], "b"),
    ] {
        let (code, out, err) = run(args);
        assert_eq!(code, 2, "{args:?}");
        assert!(out.is_empty());
        assert!(
            err.contains(&format!("`{name}`")) && err.contains("allowed"),
            "{args:?}: {err}"
        );
    }
    let (code, _, err) = run(&[
        "theory", "hl", "--a", "0.3", "--b", "1", "--gdot", "0.1", "--branch", "fluid",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("a_c"), "{err}");
}
