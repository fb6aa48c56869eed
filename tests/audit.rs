//! The audit report on small synthetic inputs: every claim gets a row and a verdict, the CSV
//! has the contract header, the HTML is self-contained with its figures inline, theory claims
//! are judged exactly (not inconclusive), and (when `chromium` is on PATH) a headless browser
//! renders every listed figure as an SVG.

use isojam::audit::{
    judge_all, measure_claims, parse_claims, record, report_from, write_report, AuditData,
    ClaimKind, ClaimTest, ForceChains, SceneId, Section, Variant, CLAIMS_TOML, FIGURES,
};
use isojam::contact::Law;
use isojam::experiments::response::{respond, ResponseSpec};
use isojam::experiments::run::{run_scene, Estimate, SceneResult};
use isojam::experiments::scaling::sweep;
use isojam::experiments::scene::Scene;
use isojam::experiments::speed_accuracy::{from_csv, REFERENCE_CSV};
use isojam::experiments::stability_map::{stability_map, MapSpec, StabilityMap};
use isojam::forcing::Ring;
use isojam::packing::{PackingSpec, Target};
use std::path::Path;
use std::process::Command;

mod common;
use common::MINI;

/// The MINI scene, a small scaling sweep and the force chains of the scene's packing under its
/// largest dipolar forcing; `dir` caches the packing.
fn mini_data(dir: &Path) -> AuditData {
    let scene = Scene::parse(MINI, "mini").unwrap();
    let fig3b = run_scene(&scene, false, dir, &|_, _| {}).unwrap();
    let scaling = sweep(
        &PackingSpec::new(120, Law::Hertz, Target::Dphi(0.02)),
        &[1, 2],
        &[0.01, 0.03, 0.1],
    )
    .unwrap();
    let first = std::fs::read_dir(dir.join("packings"))
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    let packing = isojam::packing::read_packing(&first).unwrap();
    let (r_in, f2) = (fig3b.fits[0].r_in, 2e-5);
    let (_, mut state) = respond(
        &packing,
        &ResponseSpec::new(packing.meta.spec.law, r_in, 0.0, f2),
    )
    .unwrap();
    let chains = ForceChains::new(&packing, &mut state.system, r_in, f2);
    let mut scenes = std::collections::BTreeMap::new();
    for id in [SceneId::S9, SceneId::S4S6, SceneId::S7] {
        scenes.insert(id, Ok(fig3b.clone()));
    }
    scenes.insert(SceneId::Fig4a, Ok(groups(&fig3b, false)));
    scenes.insert(SceneId::Fig4b, Ok(groups(&fig3b, true)));
    scenes.insert(SceneId::Fig3b, Ok(at_ratio(fig3b, 8.0)));
    AuditData {
        variant: Variant::Paper,
        edge: None,
        count: None,
        scaling,
        scaling_n: 120,
        sweep_moduli: Vec::new(),
        scenes,
        packings: vec![packing.meta.clone()],
        edge_rules: Vec::new(),
        stability_map: mini_stability_map(),
        speed_accuracy: from_csv(REFERENCE_CSV, "reference").unwrap(),
        fire_step: isojam::experiments::fire_step::from_csv(
            isojam::experiments::fire_step::REFERENCE_CSV,
            "reference",
        )
        .unwrap(),
        packing_cost: isojam::io::csv_rows(
            isojam::experiments::packing_cost::COST_CSV,
            "reference",
        )
        .unwrap(),
        fire_reference: isojam::io::csv_rows(
            isojam::experiments::fire_reference::REFERENCE_CSV,
            "reference",
        )
        .unwrap(),
        anneal_schedule: isojam::io::csv_rows(
            isojam::experiments::packing_cost::SCHEDULE_CSV,
            "reference",
        )
        .unwrap(),
        crosschecks: isojam::experiments::crosscheck::COMMITTED
            .iter()
            .map(|c| c.read().unwrap())
            .collect(),
        force_chains: Some(chains),
        own_moduli_alpha: None,
        failures: Vec::new(),
    }
}

/// The MINI scene's relaxations relabelled as measured at r_out/r_in = `ratio` (claims read
/// their ring exactly, and Fig. 3b's is 8).
fn at_ratio(mut s: SceneResult, ratio: f64) -> SceneResult {
    for r in &mut s.rows {
        r.ratio = ratio;
        r.ring = Ring::Ratio(ratio);
    }
    for f in &mut s.fits {
        f.ratio = ratio;
        f.key.ring = Ring::Ratio(ratio);
    }
    s
}

/// Synthetic groups for the sweep figures: the MINI scene's fit repeated at three Δφ (or
/// three rings, `by_ring`), with coefficients that fall as Δφ^-2 (or as r_in grows).
fn groups(base: &SceneResult, by_ring: bool) -> SceneResult {
    let mut out = base.clone();
    let f = base.fits[0].clone();
    out.fits = (0..3)
        .map(|k| {
            let mut g = f.clone();
            let e = |v: f64| {
                Some(Estimate {
                    value: v,
                    stderr: 0.2 * v,
                })
            };
            if by_ring {
                g.ratio = [8.0, 4.0, 2.0][k];
                g.key.ring = Ring::Ratio(g.ratio);
                g.r_in = f.r_in * f.ratio / g.ratio;
            } else {
                g.dphi = [0.01, 0.03, 0.1][k];
                g.key.dphi_target = g.dphi;
            }
            let a = 1000.0 / (k as f64 + 1.0).powi(2);
            let c = &mut g.paper.coefficients;
            (c.alpha, c.beta, c.b) = (e(a), e(a / 9.0), e(0.1 * (k as f64 + 1.0)));
            g
        })
        .collect();
    out
}

/// Two points per scan (one each side of its limit) on a 150-disk packing.
fn mini_stability_map() -> StabilityMap {
    stability_map(&MapSpec {
        n: 150,
        fire_dt: vec![0.1, 10.0],
        damped_dt: vec![0.1, 5.0],
        hl_dt: vec![1e-5, 1e-3],
        unjam_dphi: vec![0.03, -1e-3],
        f2: vec![1e-6, 1e-3],
        alpha_ratio_excess: vec![1.0, 0.0],
        ..MapSpec::default()
    })
    .unwrap()
}

#[test]
fn report_has_every_claim_and_inline_figures() {
    let dir = tempfile::tempdir().unwrap();
    let data = mini_data(dir.path());
    let chains = data.force_chains.as_ref().unwrap();
    assert!(!chains.before.is_empty() && !chains.after.is_empty());
    let claims = parse_claims(CLAIMS_TOML).unwrap();
    let measurements = measure_claims(&claims, &data);
    let rows = judge_all(&claims, &measurements);
    assert_eq!(rows.len(), claims.len());
    for r in &rows {
        if r.claim.kind == ClaimKind::Formula {
            assert!(
                r.measured.is_some(),
                "{} must be computed exactly: {:?}",
                r.claim.id,
                r.verdict()
            );
        }
    }
    write_report(dir.path(), &rows, &measurements, &data, 1.0).unwrap();
    let csv = std::fs::read_to_string(dir.path().join("claims.csv")).unwrap();
    assert!(csv.starts_with(
        "id,source,paper_value,measured,uncertainty,tolerance,verdict,evidence,kind,test,paper_n,sigma_paper,interval_low,interval_high,packings_to_decide,measured_by,sigma_path\n"
    ));
    let parsed: Vec<csv::StringRecord> = csv::Reader::from_reader(csv.as_bytes())
        .records()
        .collect::<Result<_, _>>()
        .unwrap();
    assert_eq!(parsed.len(), claims.len());
    let html = std::fs::read_to_string(dir.path().join("report.html")).unwrap();
    for name in FIGURES {
        assert!(
            html.contains(&format!("<figure id=\"{name}\"><svg")),
            "{name} inline"
        );
    }
    // one SVG per figure, and Fig. 3b once more in the headline block
    assert_eq!(html.matches("<svg").count(), FIGURES.len() + 1);
    assert!(html.contains("<section id=\"headline\">") && html.contains("<nav id=\"contents\">"));
    assert!(!html.contains("NaN") && !html.contains("inf "));
    let md = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(md.contains("## Findings") && md.contains("## Headline"));
    assert!(md.contains("reproductions reproduced"), "split counts");
    assert!(!md.contains("not drawn"), "{md}");

    // report --from: the same claims give the same report, figures and claims.csv, without
    // the data; a tighter tolerance is judged again from the recorded measurements
    let again = tempfile::tempdir().unwrap();
    report_from(dir.path(), again.path(), &claims).unwrap();
    for f in ["report.md", "report.html", "claims.csv", "fig3b.svg"] {
        assert_eq!(
            std::fs::read_to_string(dir.path().join(f)).unwrap(),
            std::fs::read_to_string(again.path().join(f)).unwrap(),
            "{f}"
        );
    }
    // an exact claim that agrees, off the paper's value by more than its own 2σ
    let agreeing = rows
        .iter()
        .find(|r| {
            r.claim.test == ClaimTest::Exact
                && matches!(r.verdict(), isojam::audit::Verdict::Reproduced)
                && r.measured
                    .as_ref()
                    .is_some_and(|m| (m.value - r.claim.paper_value).abs() > 4.0 * m.uncertainty)
        })
        .expect("an agreeing exact claim in the mini audit");
    let mut strict = claims.clone();
    let c = strict
        .iter_mut()
        .find(|c| c.id == agreeing.claim.id)
        .unwrap();
    let m = agreeing.measured.as_ref().unwrap();
    // half the distance to the paper's value: beyond tolerance + 2σ now
    c.tolerance = 0.5 * ((m.value - c.paper_value).abs() - 2.0 * m.uncertainty);
    c.absolute = true;
    let rejudged = report_from(dir.path(), again.path(), &strict).unwrap();
    let r = rejudged
        .iter()
        .find(|r| r.claim.id == agreeing.claim.id)
        .unwrap();
    assert!(
        matches!(r.verdict(), isojam::audit::Verdict::NotReproduced),
        "{r:?}"
    );
}

/// A report whose data cannot be drawn says so instead of panicking.
#[test]
fn empty_data_is_not_drawn() {
    let dir = tempfile::tempdir().unwrap();
    let scene = Scene::parse(MINI, "mini").unwrap();
    let mut fig3b = run_scene(&scene, false, dir.path(), &|_, _| {}).unwrap();
    fig3b.rows.clear();
    fig3b.fits.clear();
    let mut scenes = std::collections::BTreeMap::new();
    scenes.insert(SceneId::Fig3b, Ok(fig3b));
    let why = std::sync::Arc::new(isojam::IsojamError::NonFinite {
        what: "a test".into(),
    });
    scenes.insert(SceneId::Fig4a, Err(why.clone()));
    let failed = isojam::IsojamError::SceneFailed {
        scene: "fig4a".into(),
        source: why,
    };
    let data = AuditData::of_scenes(Variant::Full, scenes, Vec::new(), vec![failed]);
    let claims = parse_claims(CLAIMS_TOML).unwrap();
    let measurements = measure_claims(&claims, &data);
    let rows = judge_all(&claims, &measurements);
    // a scene that could not run leaves its claims not measured, with the reason (a failed
    // measurement, not another run's); one not in the run names the command that runs it
    let slope = rows
        .iter()
        .find(|r| r.claim.id == "fig4a.alpha_slope")
        .unwrap();
    match slope.verdict() {
        isojam::audit::Verdict::NotMeasured { why, absence } => {
            assert!(why.contains("a test"), "{why}");
            assert_eq!(*absence, isojam::audit::Absence::Failed);
        }
        v => panic!("{v:?}"),
    }
    let s7 = rows.iter().find(|r| r.claim.id == "s7.alpha_n700").unwrap();
    assert!(
        matches!(
            s7.verdict(),
            isojam::audit::Verdict::NotMeasured {
                absence: isojam::audit::Absence::OtherRun(c),
                ..
            } if c == "isojam audit --full"
        ),
        "{:?}",
        s7.verdict()
    );
    write_report(dir.path(), &rows, &measurements, &data, 1.0).unwrap();
    let md = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(
        md.contains("**Not measured.** scene fig4a failed: non-finite value in a test."),
        "{md}"
    );
    let html = std::fs::read_to_string(dir.path().join("report.html")).unwrap();
    for name in [
        "fig3a",
        "fig3b",
        "fig3c",
        "fig_s4",
        "fig4a",
        "fig4b",
        "fig_s9",
        "stability_map",
        "speed_accuracy",
        "fire_reference",
        "packing_cost",
        "anneal_schedule",
        "crosscheck_overdamped",
        "crosscheck_lammps",
        "crosscheck_lammps_quick",
        "crosscheck_overdamped_paper",
    ] {
        assert!(
            md.contains(&format!("- {name}: not drawn (")),
            "{name}: {md}"
        );
        assert!(
            html.contains(&format!("<p id=\"{name}\">{name}: not drawn (")),
            "{name}"
        );
    }
}

/// Headless Chromium with no network, first-run or sync activity, profile in `profile`.
fn chromium(profile: &Path) -> Command {
    let mut c = Command::new("chromium");
    c.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
    ])
    .arg(format!("--user-data-dir={}", profile.display()));
    c
}

#[test]
fn chromium_renders_every_figure() {
    if !common::live(&["chromium"]) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let data = mini_data(dir.path());
    let claims = parse_claims(CLAIMS_TOML).unwrap();
    let measurements = measure_claims(&claims, &data);
    let rows = judge_all(&claims, &measurements);
    write_report(dir.path(), &rows, &measurements, &data, 1.0).unwrap();
    let url = format!("file://{}", dir.path().join("report.html").display());
    let profile = tempfile::tempdir().unwrap();
    let out = chromium(profile.path())
        .args(["--dump-dom", &url])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let dom = String::from_utf8_lossy(&out.stdout);
    assert!(!dom.contains("not drawn"));
    assert!(dom.contains("id=\"headline\"") && dom.contains("id=\"contents\""));
    let md = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(!md.contains("not drawn"), "{md}");
    let figures = &md[md.find("\n## Figures").expect("a figures section")..];
    let listed: Vec<&str> = figures
        .lines()
        .filter_map(|l| l.strip_prefix("![")?.split(']').next())
        .collect();
    assert_eq!(listed, FIGURES);
    for name in listed {
        let at = dom
            .find(&format!("<figure id=\"{name}\">"))
            .unwrap_or_else(|| panic!("{name} missing from the rendered DOM"));
        let rest = &dom[at..];
        let end = rest.find("</figure>").expect("figure closed");
        assert!(
            rest[..end].contains("<svg"),
            "{name} has no <svg> in the DOM"
        );
    }
    let png = dir.path().join("report.png");
    let shot = chromium(profile.path())
        .arg(format!("--screenshot={}", png.display()))
        .args(["--window-size=1200,6000", "--hide-scrollbars", &url])
        .output()
        .unwrap();
    assert!(
        shot.status.success(),
        "{}",
        String::from_utf8_lossy(&shot.stderr)
    );
    let bytes = std::fs::metadata(&png).unwrap().len();
    assert!(bytes > 100_000, "screenshot of {bytes} bytes");
    // ISOJAM_KEEP_RENDER=DIR keeps the report, its SVGs and the screenshot for a look.
    if let Some(keep) = std::env::var_os("ISOJAM_KEEP_RENDER") {
        std::fs::create_dir_all(&keep).unwrap();
        for e in std::fs::read_dir(dir.path()).unwrap() {
            let p = e.unwrap().path();
            if p.is_file() {
                std::fs::copy(&p, Path::new(&keep).join(p.file_name().unwrap())).unwrap();
            }
        }
    }
}

/// Every claim of the shipped file is shown in the section of its record: a row of that
/// section's table and an evidence line under its heading, in the rendered report.md; and a
/// claim of an edited claims file that the table lacks still gets a section.
#[test]
fn every_claim_is_shown_in_its_section() {
    let mut claims = parse_claims(CLAIMS_TOML).unwrap();
    assert!(claims.len() >= 60, "{} claims", claims.len());
    let mut extra = claims[0].clone();
    extra.id = "added.after_the_build".into();
    claims.push(extra);
    let from = common::run_folder(Vec::new());
    let out = tempfile::tempdir().unwrap();
    report_from(from.path(), out.path(), &claims).unwrap();
    let md = std::fs::read_to_string(out.path().join("report.md")).unwrap();
    // the body of each "## heading" up to the next one
    let body = |title: &str| -> &str {
        let at = md
            .find(&format!("\n## {title}\n"))
            .unwrap_or_else(|| panic!("no section `{title}` in report.md"));
        let rest = &md[at + title.len() + 4..];
        &rest[..rest.find("\n## ").unwrap_or(rest.len())]
    };
    for c in &claims {
        let title = record(&c.id).map_or("Claims without a record in the claim table", |r| {
            r.section.title()
        });
        let section = body(title);
        assert!(
            section.contains(&format!("| `{}` ", c.id))
                && section.contains(&format!("- `{}`: ", c.id)),
            "`{}` is not shown in its section `{title}`",
            c.id
        );
    }
    let shown: Vec<&str> = Section::ALL.iter().map(|s| s.title()).collect();
    assert!(
        shown.iter().all(|t| md.contains(&format!("- [{t}](#"))),
        "contents"
    );
}

/// One estimand per quantity: Fig. 4b's rings 8 and 2 are Fig. 3b's and Fig. S4's fits (the
/// same relaxations), so the α behind `fig4b.theory_ratio8` is `fig3b.alpha`'s, to the bit. The
/// bug it pins: the report quoted α = 4180 ± 950 at ratio 8 in Fig. 3b and 2140 ± 790 in
/// Fig. 4b from the same packings, Fig. 4b fitting only four of Fig. 3b's eight amplitudes.
#[test]
fn fig4b_reads_the_fig3b_and_s4_fits_at_their_rings() {
    let dir = tempfile::tempdir().unwrap();
    let data = mini_data(dir.path());
    let rings = data.fig4b_rings();
    let ratios: Vec<f64> = rings.iter().map(|(_, f)| f.ratio).collect();
    assert_eq!(ratios, vec![2.0, 4.0, 8.0]);
    let fig3b = data.scene(SceneId::Fig3b).unwrap();
    let (_, at8) = rings.iter().find(|(_, f)| f.ratio == 8.0).unwrap();
    assert_eq!(*at8, &fig3b.fits[0]);
    let claims = parse_claims(CLAIMS_TOML).unwrap();
    let measure = |id: &str| {
        isojam::audit::claims::record::measure(record(id).unwrap(), &data, &claims).unwrap()
    };
    let (ratio8, alpha) = (measure("fig4b.theory_ratio8"), measure("fig3b.alpha"));
    let theory = at8.alpha_theory.unwrap();
    // the same α: (α/t)·t returns α to rounding
    assert!(
        ((ratio8.value * theory) / alpha.value - 1.0).abs() < 1e-12,
        "{ratio8:?} against {alpha:?}"
    );
}

/// One estimand per quantity: Fig. 4a's point at Fig. S4's Δφ is Fig. S4's fit (the same
/// packings and ring), replacing a Fig. 4a group at that target Δφ, and only when the N and
/// ring agree. The bug it pins: `--full` quoted α = 1305 ± 505 at Δφ = 0.03 in Fig. 4a and
/// 1570 ± 140 in Fig. S4 from the same three packings.
#[test]
fn fig4a_reads_the_s4_fit_at_its_dphi() {
    let dir = tempfile::tempdir().unwrap();
    let mut data = mini_data(dir.path());
    let s4 = data.scene(SceneId::S4S6).unwrap().fits[0].clone();
    let series = |d: &AuditData| -> Vec<(f64, f64)> {
        d.fig4a_series()
            .unwrap()
            .iter()
            .map(|f| (f.key.dphi_target, f.dphi))
            .collect()
    };
    // three Fig. 4a groups at 0.01, 0.03, 0.1 and Fig. S4's at its own Δφ, by Δφ
    let got = series(&data);
    assert_eq!(got.len(), 4, "{got:?}");
    assert!(got.windows(2).all(|w| w[0].1 <= w[1].1), "{got:?}");
    assert!(data.fig4a_series().unwrap().contains(&&s4));
    let claims = parse_claims(CLAIMS_TOML).unwrap();
    let slope =
        isojam::audit::claims::record::measure(record("fig4a.b_flat").unwrap(), &data, &claims)
            .unwrap();
    assert!(slope.evidence.contains("from s4-s6"), "{}", slope.evidence);
    // a Fig. 4a group at S4's target Δφ is replaced by S4's
    if let Some(Ok(f4a)) = data.scenes.get_mut(&SceneId::Fig4a) {
        f4a.fits[1].key.dphi_target = s4.key.dphi_target;
    }
    let got = series(&data);
    assert_eq!(got.len(), 3, "{got:?}");
    assert!(data.fig4a_series().unwrap().contains(&&s4));
    // another N: not the same packings, so not merged
    if let Some(Ok(f4a)) = data.scenes.get_mut(&SceneId::Fig4a) {
        for f in &mut f4a.fits {
            f.key.n += 1;
        }
    }
    assert_eq!(series(&data).len(), 3);
    assert!(!data.fig4a_series().unwrap().contains(&&s4));
}
