//! SVG plots of the audit (plotters), each titled with the figure it reproduces.

use super::measure::AuditData;
use crate::theory::continuum::{alpha, PoissonMode, PowerLaw};
use plotters::prelude::*;

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// One plotted series: label, colour, points, drawn as a line (else as dots).
type Series = (String, RGBColor, Vec<(f64, f64)>, bool);

/// Log–log axes with points and lines.
fn loglog(title: &str, xlabel: &str, ylabel: &str, series: &[Series]) -> Result<String, String> {
    let all: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.2.iter().cloned())
        .filter(|(x, y)| *x > 0.0 && *y > 0.0 && x.is_finite() && y.is_finite())
        .collect();
    if all.is_empty() {
        return Err("nothing to plot".into());
    }
    let (x0, x1) = all
        .iter()
        .fold((f64::MAX, f64::MIN), |a, p| (a.0.min(p.0), a.1.max(p.0)));
    let (y0, y1) = all
        .iter()
        .fold((f64::MAX, f64::MIN), |a, p| (a.0.min(p.1), a.1.max(p.1)));
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (640, 440)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(
                (x0 / 1.3..x1 * 1.3).log_scale(),
                (y0 / 1.5..y1 * 1.5).log_scale(),
            )
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(xlabel)
            .y_desc(ylabel)
            .x_labels(6)
            .y_labels(6)
            .x_label_formatter(&|v| format!("{v:.0e}"))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()
            .map_err(err)?;
        for (label, colour, pts, line) in series {
            let c = *colour;
            let pts: Vec<(f64, f64)> = pts
                .iter()
                .cloned()
                .filter(|(x, y)| *x > 0.0 && *y > 0.0)
                .collect();
            if *line {
                chart
                    .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                    .map_err(err)?
                    .label(label.clone())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c));
            } else {
                chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 4, c.filled())))
                    .map_err(err)?
                    .label(label.clone())
                    .legend(move |(x, y)| Circle::new((x + 9, y), 4, c.filled()));
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

fn logspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| (a.ln() + (b.ln() - a.ln()) * i as f64 / (n - 1) as f64).exp())
        .collect()
}

/// Appendix A: initial pressure against Δφ with the paper's 0.27 Δφ^{3/2}.
pub fn pressure_scaling(d: &AuditData) -> Result<String, String> {
    let pts: Vec<(f64, f64)> = d.scaling.iter().map(|p| (p.dphi, p.pressure)).collect();
    let line: Vec<(f64, f64)> = logspace(2e-3, 0.15, 20)
        .into_iter()
        .map(|x| (x, 0.27 * x.powf(1.5)))
        .collect();
    loglog(
        "Appendix A: P_init against Δφ (paper: 0.27 Δφ^1.5)",
        "Δφ",
        "P_init / k",
        &[
            (format!("isojam, N = {}", d.scaling_n), BLUE, pts, false),
            ("paper: 0.27 Δφ^1.5".into(), RED, line, true),
        ],
    )
}

/// Appendix A: Z − 4 against Δφ with the paper's 3.3 √Δφ.
pub fn contact_scaling(d: &AuditData) -> Result<String, String> {
    let pts: Vec<(f64, f64)> = d
        .scaling
        .iter()
        .filter(|p| p.z_nonrattler > 4.0)
        .map(|p| (p.dphi, p.z_nonrattler - 4.0))
        .collect();
    let line: Vec<(f64, f64)> = logspace(2e-3, 0.15, 20)
        .into_iter()
        .map(|x| (x, 3.3 * x.sqrt()))
        .collect();
    loglog(
        "Appendix A: Z_init − 4 against Δφ (paper: 3.3 √Δφ)",
        "Δφ",
        "Z − 4 (non-rattlers)",
        &[
            (format!("isojam, N = {}", d.scaling_n), BLUE, pts, false),
            ("paper: 3.3 Δφ^0.5".into(), RED, line, true),
        ],
    )
}

/// Fig. 5: α of Eq. 4 against Δφ for several r_out/r_in (Hertz, exact ν).
pub fn fig5() -> Result<String, String> {
    let colours = [RED, BLUE, GREEN, MAGENTA, BLACK];
    let mut series = Vec::new();
    for (k, ratio) in [1.3f64, 2.0, 4.0, 8.0, 10.0].iter().enumerate() {
        let pts: Vec<(f64, f64)> = logspace(1e-3, 1e-1, 40)
            .into_iter()
            .filter_map(|x| {
                alpha(&PowerLaw::HERTZ, x, ratio * ratio, PoissonMode::Exact)
                    .ok()
                    .map(|a| (x, a.alpha))
            })
            .collect();
        series.push((format!("r_out/r_in = {ratio}"), colours[k], pts, true));
    }
    loglog(
        "Fig. 5: theoretical α against Δφ (Eq. 4, Hertz)",
        "Δφ",
        "α",
        &series,
    )
}

/// Fig. 3b: P_b and S_b against S_l (absolute values, log–log), with the fits.
pub fn fig3b(d: &AuditData) -> Result<String, String> {
    let rows: Vec<_> = d.fig3b.rows.iter().filter(|r| r.f2 != 0.0).collect();
    let pb: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.response.s_l.abs(), r.response.p_b.abs()))
        .collect();
    let sb: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.response.s_l.abs(), r.response.s_b.abs()))
        .collect();
    let mut series = vec![
        ("|P_b|".to_string(), RED, pb, false),
        ("|S_b|".to_string(), BLUE, sb, false),
    ];
    let xs = logspace(
        rows.iter()
            .map(|r| r.response.s_l.abs())
            .fold(f64::MAX, f64::min)
            .max(1e-9),
        rows.iter()
            .map(|r| r.response.s_l.abs())
            .fold(0.0, f64::max)
            .max(2e-9),
        20,
    );
    if let Some(f) = d.fig3b.fits.first() {
        if let Some(a) = f.alpha {
            series.push((
                format!("α S_l², α = {:.0}", a.value),
                RED,
                xs.iter().map(|&x| (x, a.value.abs() * x * x)).collect(),
                true,
            ));
        }
        if let Some(b) = f.b {
            series.push((
                format!("(1 + B) S_l, B = {:.2}", b.value),
                BLUE,
                xs.iter().map(|&x| (x, (1.0 + b.value) * x)).collect(),
                true,
            ));
        }
        series.push((
            "paper: 4400 S_l²".into(),
            BLACK,
            xs.iter().map(|&x| (x, 4400.0 * x * x)).collect(),
            true,
        ));
    }
    loglog(
        "Fig. 3b: boundary response to dipolar forcing",
        "|S_l|",
        "|P_b|, |S_b|",
        &series,
    )
}
