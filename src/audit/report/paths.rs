//! The path noise of a scene's fits ([`crate::experiments::run::PathNoise`]): each packing's α
//! and B of Eq. 2 on each relaxation path, their mean (the packing's value in the fits), and how
//! the pooled uncertainty splits between the regression, the packings and the path.

use super::document::{code, strong, text, Block, Spans, Table};
use crate::audit::rounding::{pm, sig};
use crate::experiments::fit::mean_se;
use crate::experiments::run::{Coefficients, Estimate, GroupFit, PathSigma, SceneResult};

/// The blocks of `s`'s groups that sampled paths (none when no group did).
pub fn section(s: &SceneResult) -> Vec<Block> {
    s.fits
        .iter()
        .filter(|f| f.paper.paths.is_some())
        .flat_map(|f| group(s, f))
        .collect()
}

/// One coefficient of a packing on a path, to three digits (`n/a` when not fitted).
fn cell(c: &Coefficients, pick: fn(&Coefficients) -> Option<Estimate>) -> String {
    pick(c).map_or("n/a".into(), |e| sig(e.value, 3))
}

/// The mean of one coefficient over packings with its standard error (SD/√K), `n/a` unless
/// every packing has it and there are at least two.
fn over_packings<'a>(
    packings: impl Iterator<Item = &'a Coefficients>,
    pick: fn(&Coefficients) -> Option<Estimate>,
) -> String {
    let v: Option<Vec<f64>> = packings.map(|c| pick(c).map(|e| e.value)).collect();
    match v {
        Some(v) if v.len() >= 2 => {
            let (m, se) = mean_se(&v);
            pm(m, se)
        }
        _ => "n/a".into(),
    }
}

/// The lead and the table of one group.
fn group(s: &SceneResult, f: &GroupFit) -> Vec<Block> {
    let Some(noise) = &f.paper.paths else {
        return Vec::new();
    };
    let mut t = Table::new(&["packing", "coefficient", "on each path", "mean over paths"]);
    type Pick = fn(&Coefficients) -> Option<Estimate>;
    let picks: [(&str, Pick); 2] = [("α", |c| c.alpha), ("B", |c| c.b)];
    for (i, own) in f.paper.per_packing.iter().enumerate() {
        for (symbol, pick) in picks {
            let each: Vec<String> = noise
                .by_path
                .iter()
                .map(|p| cell(&p[i].coefficients, pick))
                .collect();
            t.row([
                own.seed.to_string(),
                symbol.to_string(),
                each.join(" / "),
                cell(&own.coefficients, pick),
            ]);
        }
    }
    // each path alone over the packings: what a run on that path only would report
    for (symbol, pick) in picks {
        let each: Vec<String> = noise
            .by_path
            .iter()
            .map(|p| over_packings(p.iter().map(|k| &k.coefficients), pick))
            .collect();
        t.row([
            "mean ± SE over packings".to_string(),
            symbol.to_string(),
            each.join(" / "),
            over_packings(f.paper.per_packing.iter().map(|k| &k.coefficients), pick),
        ]);
    }
    let split = |symbol: &str, pick: Pick, path: fn(&PathSigma) -> Option<f64>| -> String {
        match f.paper.sigma_split(pick, path) {
            Some(s) => format!(
                "{symbol}: σ = {} = max(regression {}, packings {}, path {})",
                sig(s.sigma, 2),
                sig(s.regression, 2),
                s.packings.map_or("n/a".into(), |v| sig(v, 2)),
                sig(s.path, 2)
            ),
            None => format!("{symbol}: no σ_path"),
        }
    };
    let lead: Spans = vec![
        strong(format!("Path noise ({}, N = {}, r_out/r_in = {:.0}).", s.scene, f.key.n, f.ratio)),
        text(format!(
            " {} of {} relaxations were still under dynamic ring membership at a variant's freeze count and ran again from there with the ring frozen (",
            noise.repeated, f.relaxations
        )),
        code("forcing.path_freezes"),
        text(format!(
            "); {} of them changed outcome (counted on one path only, or P_b or S_b apart by more than 1e-3). Each packing's coefficient is its mean over the {} paths ({}, in the table's order); the last rows give each path alone over the packings, what a run on that path only would report. {}; {}. σ_path is the path's part of the mean over the k packings, √(Σ_p Var_path / K) / k.",
            noise.changed,
            noise.paths.len(),
            noise.paths.join(", "),
            split("α", |c| c.alpha, |p| p.alpha),
            split("B", |c| c.b, |p| p.b),
        )),
    ];
    vec![Block::Paragraph(lead), Block::Table(t)]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn alpha(v: Option<f64>) -> Coefficients {
        Coefficients {
            alpha: v.map(|value| Estimate { value, stderr: 1.0 }),
            ..Coefficients::default()
        }
    }

    /// A path's row over the packings is the mean of their values with SD/√K, and `n/a`
    /// where a packing was not fitted on that path or there is one packing.
    #[test]
    fn a_path_over_packings_is_their_mean_with_its_standard_error() {
        let pick: fn(&Coefficients) -> Option<Estimate> = |c| c.alpha;
        let three = [
            alpha(Some(4000.0)),
            alpha(Some(5000.0)),
            alpha(Some(6000.0)),
        ];
        // SD 1000 over √3
        assert_eq!(
            over_packings(three.iter(), pick),
            pm(5000.0, 1000.0 / 3f64.sqrt())
        );
        let gap = [alpha(Some(4000.0)), alpha(None)];
        assert_eq!(over_packings(gap.iter(), pick), "n/a");
        assert_eq!(over_packings(three[..1].iter(), pick), "n/a");
    }
}
