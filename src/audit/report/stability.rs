//! The stability map in the report: one sentence per scan giving its measured limit, the
//! table of rows, and the "Stability map" figure (outcome against the scanned parameter).

use super::document::{code, emph, strong, subheading, text, Block, Spans, Table, TableRow};
use super::plots::PlotError;
use crate::experiments::stability_map::{Limit, MapRow, Scan, StabilityMap, SCANS};
use plotters::prelude::*;

/// A scanned value, compactly (`0`, `2.9`, `7e-5`).
fn value(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if (0.01..1e3).contains(&v.abs()) {
        format!("{}", (v * 1e4).round() / 1e4)
    } else {
        format!("{v:.0e}")
    }
}

/// The sentence of one scan's limit: the method in bold, then its limit.
fn sentence(m: &StabilityMap, l: &Limit) -> Spans {
    let s = l.scan;
    let side = if s.fails_above { "up to" } else { "down to" };
    let ok = l
        .last_ok
        .as_ref()
        .map_or("no healthy value scanned".into(), |r| {
            format!(
                "{} {side} {} = {}",
                r.outcome.label(),
                s.parameter,
                value(r.value)
            )
        });
    let fail = l
        .first_failure
        .as_ref()
        .map_or("no failure within the scanned range".into(), |r| {
            format!(
                "{} at {} = {}{}",
                r.outcome.label(),
                s.parameter,
                value(r.value),
                if r.detected { "" } else { " (NOT detected)" }
            )
        });
    let estimate = match (s.method, m.harmonic, m.hl_bound) {
        ("fire" | "damped", Some(h), _) => format!(
            "; harmonic estimates 2/ω_max: Gershgorin bound {:.3}, stiffest pair {:.3}",
            h.gershgorin, h.pair
        ),
        ("hebraud_lequeux", _, Some(b)) => {
            format!("; forward-Euler positivity bound {b:.2e}")
        }
        _ => String::new(),
    };
    vec![
        strong(s.method),
        text(format!(" ({}): {ok}; {fail}{estimate}.", s.parameter)),
    ]
}

/// The sentences of every scan that has rows.
fn sentences(m: &StabilityMap) -> Vec<Spans> {
    m.limits()
        .iter()
        .filter(|l| l.last_ok.is_some() || l.first_failure.is_some())
        .map(|l| sentence(m, l))
        .collect()
}

fn preamble(m: &StabilityMap) -> Spans {
    vec![
        text(format!(
            "Each method pushed past its limit on cheap inputs (N = {} Hertz packing, Δφ = {:.4}; {:.1} s). A row is ",
            m.packing_n, m.packing_dphi, m.seconds
        )),
        emph("detected"),
        text(" unless the method reported success on a result an independent check finds broken; criteria in "),
        code("experiments::stability_map"),
        text(format!(
            ". {} of {} rows detected.",
            m.rows.iter().filter(|r| r.detected).count(),
            m.rows.len()
        )),
    ]
}

/// The outcome with a typed error's text.
fn outcome_text(r: &MapRow) -> String {
    match &r.outcome {
        crate::experiments::stability_map::Outcome::Error(e) => format!("typed error: {e}"),
        o => o.label().to_string(),
    }
}

/// The "Stability map" section of the report's findings: the preamble, one sentence per scan
/// and the table of rows (a detected row coloured as reproduced, an undetected one as not).
pub fn section(m: &StabilityMap) -> Vec<Block> {
    let mut t = Table::new(&[
        "method",
        "parameter",
        "value",
        "outcome",
        "detected",
        "detail",
    ]);
    for r in &m.rows {
        t.rows.push(TableRow {
            class: Some(if r.detected { "reproduced" } else { "not" }),
            cells: [
                r.method.to_string(),
                r.parameter.to_string(),
                value(r.value),
                outcome_text(r),
                r.detected.to_string(),
                r.detail.clone(),
            ]
            .into_iter()
            .map(|c| vec![text(c)])
            .collect(),
        });
    }
    vec![
        subheading("Stability map"),
        Block::Paragraph(preamble(m)),
        Block::List(sentences(m)),
        Block::Table(t),
    ]
}

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Draws one scan in `area`: x = the scanned values in order (labelled), y = the outcomes
/// seen; green healthy, orange a detected failure, red an undetected one.
fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    scan: Scan,
    rows: &[&MapRow],
) -> Result<(), PlotError> {
    let mut labels: Vec<&'static str> = rows.iter().map(|r| r.outcome.label()).collect();
    labels.sort();
    labels.dedup();
    let mut sorted: Vec<&&MapRow> = rows.iter().collect();
    sorted.sort_by(|a, b| a.value.total_cmp(&b.value));
    let xs: Vec<String> = sorted.iter().map(|r| value(r.value)).collect();
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!("{} — {}", scan.method, scan.parameter),
            ("sans-serif", 14),
        )
        .margin(6)
        .x_label_area_size(28)
        .y_label_area_size(100)
        .build_cartesian_2d(
            -0.5..(xs.len() as f64 - 0.5),
            -0.5..(labels.len() as f64 - 0.5),
        )
        .map_err(err)?;
    let at = |v: f64, n: usize| {
        let k = v.round();
        ((v - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < n).then_some(k as usize)
    };
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(xs.len().max(2))
        .y_labels(labels.len().max(2))
        .x_label_formatter(&|v| at(*v, xs.len()).map_or(String::new(), |k| xs[k].clone()))
        .y_label_formatter(&|v| at(*v, labels.len()).map_or(String::new(), |k| labels[k].into()))
        .draw()
        .map_err(err)?;
    chart
        .draw_series(sorted.iter().enumerate().map(|(k, r)| {
            let y = labels
                .iter()
                .position(|l| *l == r.outcome.label())
                .unwrap_or(0);
            let colour = match (r.outcome.is_failure(), r.detected) {
                (_, false) => RED,
                (true, true) => RGBColor(230, 140, 0),
                (false, true) => RGBColor(0, 150, 0),
            };
            Circle::new((k as f64, y as f64), 5, colour.filled())
        }))
        .map_err(err)?;
    Ok(())
}

/// The "Stability map" figure: one panel per scan with rows.
pub fn plot(m: &StabilityMap) -> Result<String, PlotError> {
    let scans: Vec<(Scan, Vec<&MapRow>)> = SCANS
        .iter()
        .map(|&s| (s, m.rows_of(s)))
        .filter(|(_, rows)| !rows.is_empty())
        .collect();
    if scans.is_empty() {
        return Err("nothing to plot".into());
    }
    let n_rows = scans.len().div_ceil(2);
    let mut svg = String::new();
    {
        let root =
            SVGBackend::with_string(&mut svg, (960, 40 + 220 * n_rows as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let root = root
            .titled("Stability map", ("sans-serif", 20))
            .map_err(err)?;
        for ((s, rows), area) in scans.iter().zip(root.split_evenly((n_rows, 2))) {
            panel(&area, *s, rows)?;
        }
        root.present().map_err(err)?;
    }
    Ok(svg)
}
