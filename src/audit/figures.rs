//! The report's figures: one record each (its file name and how it is drawn), in report order.
//! [`FIGURES`] is the list of names derived from [`ALL`], so the two cannot drift apart; a
//! claim links to its figure by one of these records ([`super::table::Record::figure`]).
//!
//! Adding a figure: its drawing function (in [`super::plots`]), one `const` here and its place
//! in [`ALL`].

use super::data::AuditData;
use super::plots::{self, PlotError};

/// How a figure is drawn from the run's data.
pub type Draw = fn(&AuditData) -> Result<String, PlotError>;

/// One figure of the report (`NAME.svg` in the output folder, anchor `#NAME`).
#[derive(Clone, Copy)]
pub struct Figure {
    pub name: &'static str,
    pub draw: Draw,
}

impl std::fmt::Debug for Figure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Figure({})", self.name)
    }
}

const fn figure(name: &'static str, draw: Draw) -> Figure {
    Figure { name, draw }
}

pub const PRESSURE_SCALING: Figure = figure("pressure_scaling", plots::pressure_scaling);
pub const CONTACT_SCALING: Figure = figure("contact_scaling", plots::contact_scaling);
pub const FIG3A: Figure = figure("fig3a", plots::fig3a);
pub const FIG3B: Figure = figure("fig3b", plots::fig3b);
pub const FIG3B_RANGE_ALPHA: Figure = figure("fig3b_range_alpha", plots::fig3b_range_alpha);
pub const FIG3B_RANGE_B: Figure = figure("fig3b_range_b", plots::fig3b_range_b);
pub const FIG3C: Figure = figure("fig3c", plots::fig3c);
pub const FIG_S4: Figure = figure("fig_s4", plots::fig_s4);
pub const FIG4A: Figure = figure("fig4a", plots::fig4a);
pub const FIG4B: Figure = figure("fig4b", plots::fig4b);
pub const FIG_S9: Figure = figure("fig_s9", plots::fig_s9);
pub const FIG5: Figure = figure("fig5", |_| plots::fig5());
pub const STABILITY_MAP: Figure = figure("stability_map", |d| {
    super::stability::plot(&d.stability_map)
});
pub const SPEED_ACCURACY: Figure = figure("speed_accuracy", |d| {
    plots::speed_accuracy(&d.speed_accuracy)
});
pub const PACKING_COST: Figure = figure("packing_cost", plots::packing_cost);
pub const ANNEAL_SCHEDULE: Figure = figure("anneal_schedule", plots::anneal_schedule);
pub const FIG_S10A: Figure = figure("fig_s10a", |_| plots::fig_s10a());
pub const FIG_S10D: Figure = figure("fig_s10d", |_| plots::fig_s10d());
pub const HL_FLOW: Figure = figure("hl_flow", |_| plots::hl_flow());

/// Every figure, in report order.
pub const ALL: [Figure; 19] = [
    PRESSURE_SCALING,
    CONTACT_SCALING,
    FIG3A,
    FIG3B,
    FIG3B_RANGE_ALPHA,
    FIG3B_RANGE_B,
    FIG3C,
    FIG_S4,
    FIG4A,
    FIG4B,
    FIG_S9,
    FIG5,
    STABILITY_MAP,
    SPEED_ACCURACY,
    PACKING_COST,
    ANNEAL_SCHEDULE,
    FIG_S10A,
    FIG_S10D,
    HL_FLOW,
];

/// The report's figures by name, in order (each `NAME.svg` in the output folder).
pub const FIGURES: [&str; ALL.len()] = {
    let mut names = [""; ALL.len()];
    let mut k = 0;
    while k < ALL.len() {
        names[k] = ALL[k].name;
        k += 1;
    }
    names
};

/// Every figure drawn from the run's data, or why it was not.
pub fn draw_all(d: &AuditData) -> Vec<(&'static str, Result<String, String>)> {
    ALL.iter()
        .map(|f| (f.name, (f.draw)(d).map_err(|e| e.to_string())))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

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
