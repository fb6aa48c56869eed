//! `isojam report --from DIR --claims FILE` judges a run's recorded measurements under an
//! edited claims file, the compiled-in reference/paper_claims.toml staying the default.

use isojam::audit::{
    parse_claims, ClaimKind, ClaimTest, Measured, MeasurementRecord, Variant, CLAIMS_TOML,
};
use std::path::Path;
use std::process::Command;

mod common;

fn report(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_isojam"))
        .arg("report")
        .args(args)
        .output()
        .unwrap()
}

/// The report.md that `isojam report --from FROM` writes.
fn report_md(from: &Path) -> String {
    let out = tempfile::tempdir().unwrap();
    let o = report(&[
        "--from",
        from.to_str().unwrap(),
        "--out",
        out.path().to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::read_to_string(out.path().join("report.md")).unwrap()
}

/// The verdict of claim `id` in DIR/claims.csv.
fn verdict(dir: &Path, id: &str) -> String {
    let mut rdr = csv::Reader::from_path(dir.join("claims.csv")).unwrap();
    let h = rdr.headers().unwrap().clone();
    let (ci, cv) = (
        h.iter().position(|x| x == "id").unwrap(),
        h.iter().position(|x| x == "verdict").unwrap(),
    );
    rdr.records()
        .map(|r| r.unwrap())
        .find(|r| &r[ci] == id)
        .map(|r| r[cv].to_string())
        .unwrap_or_else(|| panic!("{id} not in claims.csv"))
}

#[test]
fn report_judges_under_an_edited_claims_file() {
    let claims = parse_claims(CLAIMS_TOML).unwrap();
    let c = claims
        .iter()
        .find(|c| {
            c.test == ClaimTest::Exact
                && c.kind == ClaimKind::Reproduction
                && CLAIMS_TOML.contains(&format!("id = \"{}\"", c.id))
        })
        .expect("an exact reproduction claim");
    let tol = c.absolute_tolerance();
    // measured half a tolerance off the paper with σ = tol/20: reproduced under the file's
    // tolerance (|m − p| = tol/2 ≤ tol + 2σ and 2σ ≤ tol), not reproduced under tol/10
    // (tol/2 > tol/10 + 2σ = 0.2 tol)
    let from = common::run_folder(vec![MeasurementRecord {
        id: c.id.clone(),
        measured: Some(Measured {
            value: c.paper_value + 0.5 * tol,
            uncertainty: tol / 20.0,
            evidence: "tests/report_claims.rs".into(),
            spread: None,
            sigma_path: None,
        }),
        why_not: None,
        absence: None,
    }]);
    let from_s = from.path().to_str().unwrap();

    let default = tempfile::tempdir().unwrap();
    let o = report(&["--from", from_s, "--out", default.path().to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(verdict(default.path(), &c.id), "reproduced");

    // the same file with this claim's tolerance divided by ten
    let at = CLAIMS_TOML.find(&format!("id = \"{}\"", c.id)).unwrap();
    let line = at + CLAIMS_TOML[at..].find("\ntolerance = ").unwrap() + 1;
    let end = line + CLAIMS_TOML[line..].find('\n').unwrap();
    let old: f64 = CLAIMS_TOML[line + "tolerance = ".len()..end]
        .trim()
        .parse()
        .unwrap();
    let edited = format!(
        "{}tolerance = {:e}{}",
        &CLAIMS_TOML[..line],
        old / 10.0,
        &CLAIMS_TOML[end..]
    );
    let file = from.path().join("claims.toml");
    std::fs::write(&file, edited).unwrap();
    let strict = tempfile::tempdir().unwrap();
    let o = report(&[
        "--from",
        from_s,
        "--out",
        strict.path().to_str().unwrap(),
        "--claims",
        file.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(verdict(strict.path(), &c.id), "not reproduced");

    // a missing or malformed claims file is an error naming the parameter
    for bad in [
        "/nonexistent/claims.toml",
        from.path().join("run.json").to_str().unwrap(),
    ] {
        let o = report(&[
            "--from",
            from_s,
            "--out",
            strict.path().to_str().unwrap(),
            "--claims",
            bad,
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success());
        assert!(err.contains("`claims`") && err.contains(bad), "{err}");
    }
}

/// The headline block shows the headline claims the run's variant measures and names the
/// others: the default audit does not run Fig. 4a, so `fig4a.alpha_slope` is not a row of its
/// headline but a link to `--full`; a `--full` run has it as a row (issue 23: "the main job
/// must measure what it headlines").
#[test]
fn the_headline_shows_only_what_the_run_measured() {
    let headline = |variant: Variant| {
        let from = common::run_folder_of(variant, Vec::new());
        let md = report_md(from.path());
        let start = md.find("## Headline").unwrap();
        let end = start + md[start..].find("## Contents").unwrap();
        md[start..end].to_string()
    };
    let paper = headline(Variant::Paper);
    assert!(paper.contains("| `fig3b.alpha`"), "{paper}");
    assert!(!paper.contains("| `fig4a.alpha_slope`"), "{paper}");
    let line = paper
        .lines()
        .find(|l| l.starts_with("Not measured by this run"))
        .unwrap_or_else(|| panic!("{paper}"));
    assert!(
        line.contains("[fig4a.alpha_slope]") && line.contains("[fig4a.theory_worst]"),
        "{line}"
    );
    let full = headline(Variant::Full);
    assert!(full.contains("| `fig4a.alpha_slope`"), "{full}");
    assert!(!full.contains("Not measured by this run"), "{full}");
}

/// A run under `--edge` says so on the report's first line (the rule is in its run.json); a
/// run under the scenes' own rule says nothing of it.
#[test]
fn the_report_names_an_edge_rule_other_than_the_scenes_own() {
    let first_line = |edge: Option<&str>| {
        let from = common::run_folder(Vec::new());
        let path = from.path().join("run.json");
        let mut run: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        if let Some(e) = edge {
            run["edge"] = e.into();
        }
        std::fs::write(&path, run.to_string()).unwrap();
        report_md(from.path())
            .lines()
            .find(|l| l.starts_with("isojam "))
            .unwrap()
            .to_string()
    };
    let edged = first_line(Some("dynamic-then-frozen:3000"));
    assert!(
        edged.contains("ring edge dynamic-then-frozen:3000 (--edge"),
        "{edged}"
    );
    let own = first_line(None);
    assert!(!own.contains("ring edge"), "{own}");
}

/// The tally counts the unmeasured apart from the inconclusive, by the command that measures
/// them (issue 35), and the claims the paper fails on its own numbers apart from the
/// reproductions; `claims.csv` has a row per claim, the unmeasured with `not measured` and
/// their command in `measured_by`.
#[test]
fn the_tally_counts_the_unmeasured_apart_by_the_command_that_measures_them() {
    use isojam::audit::Absence;
    let claims = parse_claims(CLAIMS_TOML).unwrap();
    let absent = |id: &str, absence: Absence| MeasurementRecord {
        id: id.into(),
        measured: None,
        why_not: Some("a test".into()),
        absence: Some(absence),
    };
    // every claim measured at its paper value with σ = 0 (decided), but for three
    let unmeasured = [
        (
            "s7.alpha_n700",
            Absence::OtherRun("isojam audit --full".into()),
        ),
        (
            "fig4a.alpha_slope",
            Absence::OtherRun("isojam audit --full".into()),
        ),
        ("s9.z_cons_end", Absence::Protocol),
    ];
    let records: Vec<MeasurementRecord> = claims
        .iter()
        .map(|c| match unmeasured.iter().find(|(id, _)| *id == c.id) {
            Some((id, a)) => absent(id, a.clone()),
            None => MeasurementRecord {
                id: c.id.clone(),
                measured: Some(Measured {
                    value: c.paper_value,
                    uncertainty: 0.0,
                    evidence: "tests/report_claims.rs".into(),
                    spread: None,
                    sigma_path: Some(0.0),
                }),
                why_not: None,
                absence: None,
            },
        })
        .collect();
    let from = common::run_folder(records);
    let out = tempfile::tempdir().unwrap();
    let o = report(&[
        "--from",
        from.path().to_str().unwrap(),
        "--out",
        out.path().to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(out.path().join("report.md")).unwrap();
    assert!(
        md.contains("3 not measured by this run (2 by `isojam audit --full`, 1 that this run's protocol cannot measure)"),
        "{}",
        md.lines().find(|l| l.starts_with("isojam ")).unwrap_or_default()
    );
    let marked = claims
        .iter()
        .filter(|c| c.paper_inconsistent.is_some())
        .count();
    assert!(marked > 0);
    assert!(
        md.contains(&format!("; {marked} paper inconsistent")),
        "{md}"
    );
    let mut rdr = csv::Reader::from_path(out.path().join("claims.csv")).unwrap();
    let h = rdr.headers().unwrap().clone();
    assert_eq!(h.iter().next_back(), Some("sigma_path"));
    let col = |name: &str| h.iter().position(|x| x == name).unwrap();
    let rows: Vec<csv::StringRecord> = rdr.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), claims.len(), "one row per claim");
    // a measured claim's path part is written, an unmeasured one's is empty
    for r in &rows {
        let measured = unmeasured.iter().all(|(id, _)| *id != &r[col("id")]);
        assert_eq!(
            &r[col("sigma_path")],
            if measured { "0.0" } else { "" },
            "{:?}",
            r
        );
    }
    for (id, absence) in &unmeasured {
        let r = rows.iter().find(|r| &r[col("id")] == *id).unwrap();
        assert_eq!(&r[col("verdict")], "not measured", "{id}");
        let by = match absence {
            Absence::OtherRun(c) => c.as_str(),
            _ => "",
        };
        assert_eq!(&r[col("measured_by")], by, "{id}");
    }
    for c in claims.iter().filter(|c| c.paper_inconsistent.is_some()) {
        let r = rows.iter().find(|r| r[col("id")] == c.id).unwrap();
        assert_eq!(&r[col("verdict")], "paper inconsistent", "{}", c.id);
    }
}
