//! How each figure of the report ([`FigureId`]) is drawn from the run's data. The match in
//! [`draw`] is exhaustive, so every figure a claim can link to has a drawing.
//!
//! Adding a figure: its drawing function (in [`super::plots`]), its [`FigureId`] and its arm
//! in [`draw`].

use super::plots::{self, PlotError};
use crate::audit::figure::FigureId;
use crate::audit::run::AuditData;

/// How a figure is drawn from the run's data.
pub type Draw = fn(&AuditData) -> Result<String, PlotError>;

/// The drawing of figure `id`.
pub fn draw(id: FigureId) -> Draw {
    match id {
        FigureId::PressureScaling => plots::pressure_scaling,
        FigureId::ContactScaling => plots::contact_scaling,
        FigureId::Fig3a => plots::fig3a,
        FigureId::Fig3b => plots::fig3b,
        FigureId::Fig3bRangeAlpha => plots::fig3b_range_alpha,
        FigureId::Fig3bRangeB => plots::fig3b_range_b,
        FigureId::Fig3c => plots::fig3c,
        FigureId::FigS4 => plots::fig_s4,
        FigureId::Fig4a => plots::fig4a,
        FigureId::Fig4b => plots::fig4b,
        FigureId::FigS9 => plots::fig_s9,
        FigureId::Fig5 => |_| plots::fig5(),
        FigureId::StabilityMap => |d| super::stability::plot(&d.stability_map),
        FigureId::SpeedAccuracy => |d| plots::speed_accuracy(&d.speed_accuracy),
        FigureId::FireReference => |d| plots::fire_reference(&d.fire_reference),
        FigureId::PackingCost => plots::packing_cost,
        FigureId::AnnealSchedule => plots::anneal_schedule,
        FigureId::CrosscheckOverdamped => {
            |d| committed_crosscheck(d, FigureId::CrosscheckOverdamped)
        }
        FigureId::CrosscheckLammps => |d| committed_crosscheck(d, FigureId::CrosscheckLammps),
        FigureId::CrosscheckLammpsQuick => {
            |d| committed_crosscheck(d, FigureId::CrosscheckLammpsQuick)
        }
        FigureId::CrosscheckOverdampedPaper => {
            |d| committed_crosscheck(d, FigureId::CrosscheckOverdampedPaper)
        }
        FigureId::FigS10a => |_| plots::fig_s10a(),
        FigureId::FigS10d => |_| plots::fig_s10d(),
        FigureId::HlFlow => |_| plots::hl_flow(),
    }
}

/// Every figure drawn from the run's data, or why it was not.
pub fn draw_all(d: &AuditData) -> Vec<(&'static str, Result<String, PlotError>)> {
    FigureId::ALL
        .iter()
        .map(|&f| (f.name(), draw(f)(d)))
        .collect()
}

/// The figure `figure` of a committed crosscheck: the one
/// [`crate::experiments::crosscheck::COMMITTED`] holds where
/// [`super::crosscheck::COMMITTED_FIGURES`] names `figure` (the one place that pairs them).
fn committed_crosscheck(d: &AuditData, figure: FigureId) -> Result<String, PlotError> {
    let k = super::crosscheck::COMMITTED_FIGURES
        .iter()
        .position(|&f| f == figure)
        .ok_or_else(|| {
            PlotError::NoData(format!(
                "{} is no committed crosscheck's figure",
                figure.name()
            ))
        })?;
    let c = &crate::experiments::crosscheck::COMMITTED[k];
    let pairs = d.crosschecks.get(k).map_or(&[][..], |p| &p[..]);
    plots::crosscheck_pair_differences(c.scene, c.against, pairs)
}

#[cfg(test)]
mod tests {
    use crate::audit::figure::FIGURES;

    /// Names are file names and anchors: unique, and safe in both.
    #[test]
    fn figure_names_are_unique_file_names() {
        for (k, name) in FIGURES.iter().enumerate() {
            assert!(
                !name.is_empty()
                    && name
                        .chars()
                        .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_'),
                "{name}"
            );
            assert!(!FIGURES[..k].contains(name), "{name} twice");
        }
    }
}
