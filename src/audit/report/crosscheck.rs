//! The report section of `isojam crosscheck` ([`crate::experiments::crosscheck`]): the pairs
//! of each class by amplitude, α and B of Eq. 2 per engine (each counting its own, and on the
//! relaxations both count), the cost of the second engine's relaxation (LAMMPS's or the
//! overdamped flow's) against isojam's, and the figure.
//! `isojam crosscheck` writes it alone; the audit's report can include it as it is. The
//! audit's report draws each committed crosscheck ([`crate::experiments::crosscheck::COMMITTED`], [`reference_section`]) from
//! its `crosscheck.csv` alone.

use super::document::{code, heading, link, number, text, Block, Spans, Table, TableRow};
use super::plots::crosscheck_differences;
use crate::audit::figure::FigureId;
use crate::audit::rounding::sig;
use crate::experiments::crosscheck::{
    class_table as count, dipolar_fit, seconds_per_relaxation, Against, Class, Committed, Counts,
    Crosscheck, PairRecord, Pick, SAME_ABSOLUTE, SAME_RELATIVE,
};
use crate::experiments::fit::mean_se;
use crate::experiments::run::{Estimate, GroupFit, Kind};

/// The name of the section's figure (`crosscheck.svg`).
pub const FIGURE: &str = "crosscheck";

/// The section's blocks.
pub fn section(c: &Crosscheck) -> Vec<Block> {
    let packings: std::collections::BTreeSet<u64> = c.pairs.iter().map(|p| p.seed).collect();
    let other = c.against.label();
    let mut blocks = vec![
        heading(&format!(
            "Where the minimisers part: {} with isojam and {other}",
            c.scene
        )),
        Block::Paragraph(engines(c, packings.len())),
        Block::Table(class_table(c.against, &c.records())),
        Block::Table(fit_table(c)),
        Block::Paragraph(cost(c)),
    ];
    for (who, r) in [("isojam", &c.isojam), (other, &c.other)] {
        if let Some(f) = r.failed.first() {
            blocks.push(Block::Paragraph(vec![text(format!(
                "{} {who} relaxations could not be measured (the first, seed {} f0 = {:e} f2 = {:e}: {}).",
                r.failed.len(),
                f.seed,
                f.f0,
                f.f2,
                f.error
            ))]));
        }
    }
    blocks.push(Block::Figure {
        name: FIGURE.into(),
        svg: crosscheck_differences(c).map_err(|e| e.to_string()),
        anchor: true,
    });
    blocks
}

/// What the section compares: the pairs, the two engines and the classes.
fn engines(c: &Crosscheck, packings: usize) -> Spans {
    let mut spans = vec![text(format!(
        "Every relaxation of the scene{} ({} pairs on {} packing{}) from the same start state, ",
        if c.quick { "'s quick variant" } else { "" },
        c.pairs.len(),
        packings,
        if packings == 1 { "" } else { "s" }
    ))];
    match c.against {
        Against::Lammps { ranks } => {
            spans.push(text(
                "ring, amplitudes, edge rule and absolute force threshold, by isojam and by LAMMPS (",
            ));
            spans.push(code("min_style fire"));
            spans.push(text(format!(
                " on {ranks} MPI rank{}), each end state measured with isojam's observables.",
                if ranks == 1 { "" } else { "s" }
            )));
        }
        Against::Overdamped => spans.push(text(
            "ring and amplitudes, by isojam's FIRE and by the overdamped flow dx/dt = F(x) integrated with error control (the inherent state of the start state), both with the ring's membership frozen at the start state (the only edge rule the flow takes), so both minimise the same energy to the same relative force tolerance. The flow's end state is checked against a second relaxation with rtol and atol ÷ 10 (the tolerance_check_overdamped column of crosscheck.csv).",
        )),
    }
    spans.push(text(format!(
        " The amplitude is |f2| of a dipolar forcing, |f0| of an isotropic one. A relaxation counts when it converged with its ring intact (each engine by its own run); two that count end in the same minimum when P_b and S_b agree within {SAME_RELATIVE:e} relative or {SAME_ABSOLUTE:e} absolute."
    )));
    spans
}

/// Pairs of each class by kind and amplitude, and their total.
fn class_table(against: Against, pairs: &[PairRecord]) -> Table {
    let only = match against {
        Against::Lammps { .. } => "counted by LAMMPS only",
        Against::Overdamped => "counted by overdamped only",
    };
    let mut t = Table::new(&[
        "forcing",
        "amplitude",
        "pairs",
        "same minimum",
        "different minimum",
        "counted by isojam only",
        only,
        "counted by neither",
    ]);
    let mut total = [0usize; Class::ALL.len()];
    for (kind, a, counts) in count(pairs) {
        let mut cells = vec![kind_name(kind).to_string(), format!("{a:e}")];
        cells.push(counts.iter().sum::<usize>().to_string());
        cells.extend(counts.iter().map(|n| n.to_string()));
        total.iter_mut().zip(counts).for_each(|(t, n)| *t += n);
        t.row(cells);
    }
    let mut cells = vec!["all".to_string(), String::new()];
    cells.push(total.iter().sum::<usize>().to_string());
    cells.extend(total.iter().map(|n| n.to_string()));
    t.row(cells);
    t
}

/// `dipolar`, `isotropic` or `combined`.
fn kind_name(kind: Kind) -> &'static str {
    match kind {
        Kind::Dipolar => "dipolar",
        Kind::Isotropic => "isotropic",
        Kind::Combined => "combined",
    }
}

/// The figure of each committed crosscheck ([`crate::experiments::crosscheck::COMMITTED`], in
/// its order).
pub const COMMITTED_FIGURES: [FigureId; 4] = [
    FigureId::CrosscheckOverdamped,
    FigureId::CrosscheckLammps,
    FigureId::CrosscheckLammpsQuick,
    FigureId::CrosscheckOverdampedPaper,
];

/// A committed crosscheck as a section: the pairs of each class by amplitude, against the
/// overdamped flow the share of FIRE's relaxations that reach the inherent state, and α and B of
/// Eq. 2 per engine (the figure is the report's `c.figure`); nothing when there are no pairs.
pub fn reference_section(c: &Committed, pairs: &[PairRecord], figure: FigureId) -> Vec<Block> {
    if pairs.is_empty() {
        return Vec::new();
    }
    let packings: std::collections::BTreeSet<u64> = pairs.iter().map(|p| p.seed).collect();
    let figure = figure.name();
    let mut blocks = vec![
        heading(c.title),
        Block::Paragraph(vec![
            text(format!(
                "The committed crosscheck {} ({} pairs on {} packing{}, ",
                c.file,
                pairs.len(),
                packings.len(),
                if packings.len() == 1 { "" } else { "s" }
            )),
            code(c.command),
            text(format!(
                "; reference/PROVENANCE.json): every relaxation by isojam's FIRE and by {}. A relaxation counts when it converged with its ring intact; two that count end in the same minimum when P_b and S_b agree within {SAME_RELATIVE:e} relative or {SAME_ABSOLUTE:e} absolute. Not remade by this run.",
                c.engines
            )),
        ]),
        Block::Table(class_table(c.against, pairs)),
    ];
    if c.against == Against::Overdamped {
        blocks.push(Block::Table(inherent_share(pairs)));
    }
    blocks.push(Block::Table(record_fits(c.against, pairs)));
    blocks.push(Block::Table(packing_fits(c.against, pairs)));
    blocks.push(Block::Paragraph(vec![
        text(format!(
            "How far the {} end state's P_b lies from isojam's FIRE's, pair by pair: figure ",
            c.against.label()
        )),
        link(figure, format!("#{figure}")),
        text("."),
    ]));
    blocks
}

/// By kind and amplitude: of the relaxations the overdamped flow counts, those FIRE ends in
/// the same minimum (the share of FIRE's relaxations that reach the inherent state).
fn inherent_share(pairs: &[PairRecord]) -> Table {
    let mut t = Table::new(&[
        "forcing",
        "amplitude",
        "counted by the flow",
        "FIRE in the inherent state",
        "share",
    ]);
    for (kind, a, n) in count(pairs) {
        let counted: usize = Class::ALL
            .iter()
            .zip(n)
            .filter(|(c, _)| c.other_counts())
            .map(|(_, k)| k)
            .sum();
        let share = if counted > 0 {
            sig(n[0] as f64 / counted as f64, 3).to_string()
        } else {
            "n/a".into()
        };
        t.row([
            kind_name(kind).to_string(),
            format!("{a:e}"),
            counted.to_string(),
            n[0].to_string(),
            share,
        ]);
    }
    t
}

/// The readings of a committed crosscheck: (engine, which relaxations, its side, whether it
/// counts): each engine over what it counts, over what both count and over every converged one
/// (the counting rule `converged`).
fn readings(against: Against) -> [(&'static str, &'static str, Pick, Counts); 6] {
    [
        (
            "isojam",
            "every one it counts",
            |p| p.isojam,
            |p| p.class.isojam_counts(),
        ),
        (
            against.label(),
            "every one it counts",
            |p| p.other,
            |p| p.class.other_counts(),
        ),
        (
            "isojam",
            "those both count",
            |p| p.isojam,
            |p| p.class.both_count(),
        ),
        (
            against.label(),
            "those both count",
            |p| p.other,
            |p| p.class.both_count(),
        ),
        (
            "isojam",
            "every converged one (--count converged; isojam's early stop ended some first)",
            |p| p.isojam,
            |p| p.converged.0,
        ),
        (
            against.label(),
            "every converged one (--count converged)",
            |p| p.other,
            |p| p.converged.1,
        ),
    ]
}

/// An estimate with its standard error, or `n/a`.
fn value(e: Option<Estimate>) -> Spans {
    e.map_or(vec![text("n/a")], |e| vec![number(e.value, e.stderr)])
}

/// α (`P_b − P_l = α S_l²`) and B (`S_b = (1 + B) S_l`) of the paper's reading by regression
/// over the pooled dipolar pairs, per engine and reading ([`readings`]) (the regression's
/// standard error; the scatter between packings is [`packing_fits`]).
fn record_fits(against: Against, pairs: &[PairRecord]) -> Table {
    let mut t = Table::new(&["engine", "relaxations fitted", "dipolar pairs", "α", "B"]);
    let all: Vec<&PairRecord> = pairs.iter().collect();
    for (who, which, pick, counts) in readings(against) {
        let (alpha, b, n) = dipolar_fit(&all, pick, counts);
        t.rows.push(TableRow {
            class: None,
            cells: vec![
                vec![text(who)],
                vec![text(which)],
                vec![text(n.to_string())],
                value(alpha),
                value(b),
            ],
        });
    }
    t
}

/// α and B of one packing, when fitted.
type AlphaB = (Option<Estimate>, Option<Estimate>);

/// The same readings packing by packing: each packing's α and B, and their mean over the
/// packings with its standard error (SD/√K), the audit's estimate of a scene's coefficient
/// (its packings part).
fn packing_fits(against: Against, pairs: &[PairRecord]) -> Table {
    let seeds: std::collections::BTreeSet<u64> = pairs.iter().map(|p| p.seed).collect();
    let mut t = Table::new(&[
        "engine",
        "relaxations fitted",
        "α per packing",
        "α over packings",
        "B per packing",
        "B over packings",
    ]);
    for (who, which, pick, counts) in readings(against) {
        let per: Vec<AlphaB> = seeds
            .iter()
            .map(|&s| {
                let mine: Vec<&PairRecord> = pairs.iter().filter(|p| p.seed == s).collect();
                let (alpha, b, _) = dipolar_fit(&mine, pick, counts);
                (alpha, b)
            })
            .collect();
        let list = |k: fn(&AlphaB) -> Option<Estimate>| {
            per.iter()
                .map(|e| k(e).map_or("n/a".into(), |e| sig(e.value, 3).to_string()))
                .collect::<Vec<_>>()
                .join(", ")
        };
        t.rows.push(TableRow {
            class: None,
            cells: vec![
                vec![text(who)],
                vec![text(which)],
                vec![text(list(|e| e.0))],
                value(over_packings(per.iter().map(|e| e.0))),
                vec![text(list(|e| e.1))],
                value(over_packings(per.iter().map(|e| e.1))),
            ],
        });
    }
    t
}

/// The mean of per-packing values and its standard error ([`mean_se`]); none unless every
/// packing has a value and there are at least two.
fn over_packings(values: impl Iterator<Item = Option<Estimate>>) -> Option<Estimate> {
    let v: Vec<f64> = values.map(|e| e.map(|e| e.value)).collect::<Option<_>>()?;
    (v.len() >= 2).then(|| {
        let (value, stderr) = mean_se(&v);
        Estimate { value, stderr }
    })
}

/// α and B of the paper's reading per group: each engine over what it counts, and over what
/// both count.
fn fit_table(c: &Crosscheck) -> Table {
    let mut t = Table::new(&[
        "engine",
        "relaxations fitted",
        "group (N, r_out/r_in)",
        "fitted",
        "α",
        "B",
    ]);
    let mut rows = |who: &str, which: &str, fits: &[GroupFit]| {
        for f in fits {
            let k = &f.paper.coefficients;
            t.rows.push(TableRow {
                class: None,
                cells: vec![
                    vec![text(who)],
                    vec![text(which)],
                    vec![text(format!("{}, {}", f.key.n, sig(f.ratio, 3)))],
                    vec![text(format!("{} of {}", f.converged, f.relaxations))],
                    value(k.alpha),
                    value(k.b),
                ],
            });
        }
    };
    let other = c.against.label();
    rows("isojam", "every one it counts", &c.isojam.fits);
    rows(other, "every one it counts", &c.other.fits);
    rows("isojam", "those both count", &c.both_isojam);
    rows(other, "those both count", &c.both_other);
    t
}

/// The cost of the second engine's relaxation against isojam's.
fn cost(c: &Crosscheck) -> Spans {
    let per = seconds_per_relaxation;
    let how = match c.against {
        Against::Lammps { .. } => {
            "wall seconds of each relaxation with its unloading, LAMMPS's with writing its deck and starting the program"
        }
        Against::Overdamped => {
            "wall seconds of each relaxation with its unloading, the overdamped flow's with its tightened-tolerance check"
        }
    };
    let mut spans = vec![text(format!(
        "Cost: {} {} s per relaxation, isojam {} s{} ({how}; each engine's relaxations run side by side on the same cores, one engine after the other, so a load that changes between the two changes the ratio).",
        c.against.label(),
        sig(per(&c.other), 3),
        sig(per(&c.isojam), 3),
        c.cost_ratio()
            .map_or(String::new(), |r| format!(": {}×", sig(r, 3)))
    ))];
    if let Some(r) = c.cpu_ratio() {
        spans.push(text(format!(
            " In CPU seconds of the process while each engine ran (with the LAMMPS runs it waited for): {}× per relaxation.",
            sig(r, 3)
        )));
    }
    spans
}
