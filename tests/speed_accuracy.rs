//! Speed against accuracy: the Pareto marking on synthetic points with a known front, the CSV
//! round trip, a run's k-packing points against the k-packing settings run alone, the two
//! designs on the same packings, and the chart and report section drawn from the committed
//! `reference/speed_accuracy.csv`.

use isojam::audit::report::plots::speed_accuracy as chart;
use isojam::audit::report::speed::sentences;
use isojam::experiments::response::Method;
use isojam::experiments::run::Estimate;
use isojam::experiments::scene::Scene;
use isojam::experiments::speed_accuracy::{
    chosen_default, from_csv, judge, measure_run, pareto_front, reference, to_csv, Design, Point,
    Setting, CSV_HEADER, REFERENCE_CSV,
};

fn point(n: usize, ftol: f64, packings: usize, alpha: f64, stderr: f64, seconds: f64) -> Point {
    let e = |value: f64, stderr: f64| Some(Estimate { value, stderr });
    Point::fitted(
        Setting::isojam(n, ftol, packings, Method::Fire),
        e(alpha, stderr),
        e(0.5, 0.25),
        seconds,
    )
}

/// Cost/error pairs whose front is known by hand: (1, 10), (2, 5), (4, 1) are optimal;
/// (3, 6) is beaten by (2, 5), (5, 1) by (4, 1) (equal error, dearer), (2, 7) by (2, 5)
/// (equal cost, worse); a NaN pair is never optimal and beats nothing.
#[test]
fn pareto_front_on_known_points() {
    let pairs = [
        (1.0, 10.0),
        (2.0, 5.0),
        (3.0, 6.0),
        (4.0, 1.0),
        (5.0, 1.0),
        (2.0, 7.0),
        (0.5, f64::NAN),
    ];
    assert_eq!(
        pareto_front(&pairs),
        vec![true, true, false, true, false, false, false]
    );
    // a duplicate of an optimal pair does not knock it off the front
    assert_eq!(pareto_front(&[(1.0, 1.0), (1.0, 1.0)]), vec![true, true]);
}

/// `judge` measures errors against the largest-N, most-packings, tightest-tolerance point,
/// which always lies on the front (error 0); the chosen default is the cheapest front point
/// within the reference's stderr and as precise as the reference (the cheap N = 400 point is
/// on the front and within 100 of it, but its stderr 400 is above the reference's 100).
#[test]
fn judge_picks_reference_and_default() {
    let mut pts = vec![
        point(400, 1e-6, 1, 950.0, 400.0, 2.0),
        point(700, 1e-9, 3, 980.0, 100.0, 10.0),
        point(1700, 1e-12, 3, 1000.0, 100.0, 100.0),
        point(1700, 1e-9, 3, 990.0, 100.0, 90.0),
        point(1700, 1e-12, 1, 1300.0, 300.0, 30.0),
    ];
    judge(&mut pts);
    assert_eq!(reference(&pts), Some(2));
    let errors: Vec<f64> = pts.iter().map(|p| p.error).collect();
    assert_eq!(errors, vec![50.0, 20.0, 0.0, 10.0, 300.0]);
    let front: Vec<bool> = pts.iter().map(|p| p.pareto).collect();
    assert_eq!(front, vec![true, true, true, true, false]);
    let c = chosen_default(&pts).unwrap();
    assert_eq!(c.setting.n, 700, "cheapest front point with error ≤ 100");
}

#[test]
fn csv_round_trips() {
    let mut pts = vec![
        point(400, 1e-6, 1, 512.25, 41.5, 2.125),
        point(700, 1e-12, 6, -1688.0625, 700.0, 63.5),
    ];
    pts[1].setting.method = Method::parse("damped").unwrap();
    pts[1].setting.design = Design::PaperGrid;
    pts[0].b = f64::NAN;
    judge(&mut pts);
    let text = to_csv(&pts).unwrap();
    assert!(text.starts_with(&format!("{CSV_HEADER}\n")));
    let back = from_csv(&text, "test").unwrap();
    assert!(back[0].b.is_nan(), "a NaN B reads back as NaN");
    pts[0].b = 0.0;
    let mut back = back;
    back[0].b = 0.0;
    assert_eq!(back, pts);
    let e = from_csv("n,ftol\n1,2\n", "bad.csv")
        .unwrap_err()
        .to_string();
    assert!(e.contains("bad.csv") && e.contains("header"), "{e}");
    let e = from_csv(
        &format!("{CSV_HEADER}\n700,1e-9,3,verlet,dipolar,1,1,1,1,1,1,true\n"),
        "x",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("line 2") && e.contains("method"), "{e}");
}

/// A run's k-packing point is what the k-packing setting alone measures (α, B and their
/// stderrs bit for bit: the same relaxations of the same seeds), costed with a subset of the
/// run's seconds; the paper's grid reads α and B from the same dipolar relaxations, so on the
/// same packings it gives the dipolar design's α and B bit for bit.
#[test]
fn run_prefixes_and_designs_measure_what_their_settings_alone_do() {
    let base = Scene::load("fig3b").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let two = Setting::isojam(300, 1e-9, 2, Method::Fire);
    let run = measure_run(&base, &two, &[1, 2], dir.path()).unwrap();
    let one = measure_run(&base, &Setting { packings: 1, ..two }, &[1], dir.path()).unwrap();
    let bits = |p: &Point| [p.alpha, p.alpha_stderr, p.b, p.b_stderr].map(f64::to_bits);
    assert_eq!(run[0].setting.packings, 1);
    assert_eq!(bits(&run[0]), bits(&one[0]));
    assert!(
        run[0].alpha.is_finite() && run[1].alpha.is_finite(),
        "{run:?}"
    );
    assert!(run[0].seconds < run[1].seconds, "{run:?}");
    let grid = measure_run(&base, &two.with_design(Design::PaperGrid), &[2], dir.path()).unwrap();
    assert_eq!(bits(&grid[0]), bits(&run[1]));
}

/// The committed run parses, has its reference and front, and draws.
#[test]
fn chart_draws_from_committed_csv() {
    let pts = from_csv(REFERENCE_CSV, "reference/speed_accuracy.csv").unwrap();
    assert!(pts.len() >= 10, "{} points", pts.len());
    let r = reference(&pts).unwrap();
    assert_eq!(pts[r].error, 0.0);
    assert!(pts[r].pareto);
    let mut rejudged = pts.clone();
    judge(&mut rejudged);
    // Debug text compares NaN (a setting without a fit) equal to itself
    assert_eq!(
        format!("{rejudged:?}"),
        format!("{pts:?}"),
        "the committed errors and front are what judge computes"
    );
    let svg = chart(&pts).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("Speed against accuracy (α of Fig. 3b)"));
    assert!(svg.contains("Pareto front"));
    let text = sentences(&pts).join(" ");
    println!("{text}");
    assert!(text.contains("Chosen default"), "{text}");
    assert!(text.contains("fig3b ("), "{text}");
    assert!(text.contains("`audit --decide` relaxes N = 6700"), "{text}");
}

/// The committed FIRE time-step scan (`reference/fire_step.csv`, `isojam fire-step` on an
/// annealed 6700-disk packing at the paper's P_init): it parses, the reference row is the
/// default setting, and a cap within the measured plateau (dt_max ≤ 1.3) stays in the
/// default's minimum while dt_max ≥ 2 does not in the ring case.
#[test]
fn committed_fire_step_scan_supports_the_default_step() {
    use isojam::experiments::fire_step::{from_csv, params, REFERENCE_CSV};
    use isojam::minimise::FireParams;
    let rows = from_csv(REFERENCE_CSV, "reference/fire_step.csv").unwrap();
    assert_eq!(rows.len(), 18);
    let default = FireParams::default();
    assert_eq!((rows[0].dt, rows[0].dt_max), (default.dt, default.dt_max));
    assert_eq!(params(default.dt, default.dt_max), default);
    for r in &rows {
        if r.dt_max <= 1.3 {
            assert!(r.same_minimum, "{r:?}");
        }
        if r.case == "ring" && r.dt_max >= 2.0 {
            assert!(!r.same_minimum, "{r:?}");
        }
    }
}

/// The committed packing-cost scan and schedule comparison parse; the cost grows faster than N
/// (the relaxations lengthen with the system) but slower than N²; the default schedule is one
/// of those compared.
#[test]
fn committed_packing_cost_and_schedules_parse() {
    use isojam::experiments::packing_cost::{
        n_slope, schedules, CostRow, ScheduleRow, COST_CSV, SCHEDULE_CSV,
    };
    let cost: Vec<CostRow> = isojam::io::csv_rows(COST_CSV, "packing_cost.csv").unwrap();
    assert!(cost.len() >= 5);
    let k = n_slope(&cost).unwrap();
    assert!(k > 1.0 && k < 2.0, "seconds ∝ N^{k}");
    let rows: Vec<ScheduleRow> = isojam::io::csv_rows(SCHEDULE_CSV, "anneal_schedule.csv").unwrap();
    assert_eq!(rows.len(), schedules().len());
    let d = isojam::packing::anneal::AnnealParams::default();
    assert!(rows
        .iter()
        .any(|r| (r.cycles, r.hold_steps, r.cool_steps) == (d.cycles, d.hold_steps, d.cool_steps)));
}
