//! The audit report on small synthetic inputs: every claim gets a row and a verdict, the CSV
//! has the contract header, the HTML is self-contained with its figures inline, and theory
//! claims are judged exactly (not inconclusive).

use isojam::audit::{audit_rows, parse_claims, write_report, AuditData, CLAIMS_TOML};
use isojam::contact::Law;
use isojam::experiments::run::run_scene;
use isojam::experiments::scaling::sweep;
use isojam::experiments::scene::Scene;
use isojam::packing::{PackingSpec, Target};

mod common;
use common::MINI;

#[test]
fn report_has_every_claim_and_inline_figures() {
    let dir = tempfile::tempdir().unwrap();
    let scene = Scene::parse(MINI, "mini").unwrap();
    let fig3b = run_scene(&scene, false, dir.path(), &|_, _| {}).unwrap();
    let scaling = sweep(
        &PackingSpec::new(120, Law::Hertz, Target::Dphi(0.02)),
        &[1, 2],
        &[0.01, 0.03, 0.1],
    )
    .unwrap();
    let data = AuditData {
        scaling,
        scaling_n: 120,
        fig3b,
        full: false,
        edge_rules: Vec::new(),
        stability_map: Default::default(),
    };
    let claims = parse_claims(CLAIMS_TOML).unwrap();
    let rows = audit_rows(&claims, &data);
    assert_eq!(rows.len(), claims.len());
    for r in &rows {
        if r.claim.kind == "theory"
            || r.claim.id.starts_with("theory.")
            || r.claim.id.starts_with("hl.")
        {
            assert!(
                r.measured.is_some(),
                "{} must be computed exactly: {:?}",
                r.claim.id,
                r.verdict
            );
        }
    }
    write_report(dir.path(), &rows, &data, 1.0).unwrap();
    let csv = std::fs::read_to_string(dir.path().join("claims.csv")).unwrap();
    assert!(
        csv.starts_with("id,source,paper_value,measured,uncertainty,tolerance,verdict,evidence\n")
    );
    assert_eq!(csv.lines().count(), 1 + claims.len());
    let html = std::fs::read_to_string(dir.path().join("report.html")).unwrap();
    assert_eq!(html.matches("<svg").count(), 4, "four inline figures");
    assert!(!html.contains("NaN") && !html.contains("inf "));
    let md = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(md.contains("Findings the paper does not state"));
}
