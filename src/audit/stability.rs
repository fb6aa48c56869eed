//! The stability map in the report: one sentence per scan giving its measured limit, the
//! table of rows, and the "Stability map" figure (outcome against the scanned parameter).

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

/// The sentence of one scan's limit.
fn sentence(m: &StabilityMap, l: &Limit) -> String {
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
    format!(
        "**{}** ({}): {ok}; {fail}{estimate}.",
        s.method, s.parameter
    )
}

/// The sentences of every scan that has rows.
fn sentences(m: &StabilityMap) -> Vec<String> {
    m.limits()
        .iter()
        .filter(|l| l.last_ok.is_some() || l.first_failure.is_some())
        .map(|l| sentence(m, l))
        .collect()
}

fn preamble(m: &StabilityMap) -> String {
    format!(
        "Each method pushed past its limit on cheap inputs (N = {} Hertz packing, Δφ = {:.4}; {:.1} s). A row is *detected* unless the method reported success on a result an independent check finds broken; criteria in `experiments::stability_map`. {} of {} rows detected.",
        m.packing_n,
        m.packing_dphi,
        m.seconds,
        m.rows.iter().filter(|r| r.detected).count(),
        m.rows.len()
    )
}

/// The outcome with a typed error's text.
fn outcome_text(r: &MapRow) -> String {
    match &r.outcome {
        crate::experiments::stability_map::Outcome::Error(e) => format!("typed error: {e}"),
        o => o.label().to_string(),
    }
}

/// The `## Stability map` section of `report.md`.
pub fn markdown(m: &StabilityMap) -> String {
    let mut md = format!("\n## Stability map\n\n{}\n\n", preamble(m));
    for s in sentences(m) {
        md.push_str(&format!("- {s}\n"));
    }
    md.push_str("\n| method | parameter | value | outcome | detected | detail |\n|---|---|---|---|---|---|\n");
    for r in &m.rows {
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} |\n",
            r.method,
            r.parameter,
            value(r.value),
            outcome_text(r).replace('|', "/"),
            r.detected,
            r.detail.replace('|', "/")
        ));
    }
    md
}

/// The stability-map section of `report.html`.
pub fn html(m: &StabilityMap) -> String {
    let esc = |s: &str| {
        s.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
    };
    let mut h = format!("<h2>Stability map</h2><p>{}</p><ul>", esc(&preamble(m)));
    for s in sentences(m) {
        h.push_str(&format!("<li>{}</li>", esc(&s.replace("**", ""))));
    }
    h.push_str("</ul><table><tr><th>method</th><th>parameter</th><th>value</th><th>outcome</th><th>detected</th><th>detail</th></tr>\n");
    for r in &m.rows {
        h.push_str(&format!(
            "<tr class=\"{}\"><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            if r.detected { "reproduced" } else { "not" },
            r.method,
            esc(r.parameter),
            value(r.value),
            esc(&outcome_text(r)),
            r.detected,
            esc(&r.detail)
        ));
    }
    h.push_str("</table>\n");
    h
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
