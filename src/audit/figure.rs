//! The report's figures by name ([`FigureId`]): what a claim links to and what the report
//! draws ([`super::report::figures`] maps each to its drawing, so a figure without one does
//! not compile).

/// One figure of the report (`NAME.svg` in the output folder, anchor `#NAME`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FigureId {
    PressureScaling,
    ContactScaling,
    Fig3a,
    Fig3b,
    Fig3bRangeAlpha,
    Fig3bRangeB,
    Fig3c,
    FigS4,
    Fig4a,
    Fig4b,
    FigS9,
    Fig5,
    StabilityMap,
    SpeedAccuracy,
    FireReference,
    PackingCost,
    AnnealSchedule,
    CrosscheckOverdamped,
    CrosscheckLammps,
    CrosscheckLammpsQuick,
    CrosscheckOverdampedPaper,
    FigS10a,
    FigS10d,
    HlFlow,
}

impl FigureId {
    /// Every figure, in report order.
    pub const ALL: [FigureId; 24] = [
        FigureId::PressureScaling,
        FigureId::ContactScaling,
        FigureId::Fig3a,
        FigureId::Fig3b,
        FigureId::Fig3bRangeAlpha,
        FigureId::Fig3bRangeB,
        FigureId::Fig3c,
        FigureId::FigS4,
        FigureId::Fig4a,
        FigureId::Fig4b,
        FigureId::FigS9,
        FigureId::Fig5,
        FigureId::StabilityMap,
        FigureId::SpeedAccuracy,
        FigureId::FireReference,
        FigureId::PackingCost,
        FigureId::AnnealSchedule,
        FigureId::CrosscheckOverdamped,
        FigureId::CrosscheckLammps,
        FigureId::CrosscheckLammpsQuick,
        FigureId::CrosscheckOverdampedPaper,
        FigureId::FigS10a,
        FigureId::FigS10d,
        FigureId::HlFlow,
    ];

    /// The file name (without `.svg`) and anchor.
    pub const fn name(self) -> &'static str {
        match self {
            FigureId::PressureScaling => "pressure_scaling",
            FigureId::ContactScaling => "contact_scaling",
            FigureId::Fig3a => "fig3a",
            FigureId::Fig3b => "fig3b",
            FigureId::Fig3bRangeAlpha => "fig3b_range_alpha",
            FigureId::Fig3bRangeB => "fig3b_range_b",
            FigureId::Fig3c => "fig3c",
            FigureId::FigS4 => "fig_s4",
            FigureId::Fig4a => "fig4a",
            FigureId::Fig4b => "fig4b",
            FigureId::FigS9 => "fig_s9",
            FigureId::Fig5 => "fig5",
            FigureId::StabilityMap => "stability_map",
            FigureId::SpeedAccuracy => "speed_accuracy",
            FigureId::FireReference => "fire_reference",
            FigureId::PackingCost => "packing_cost",
            FigureId::AnnealSchedule => "anneal_schedule",
            FigureId::CrosscheckOverdamped => "crosscheck_overdamped",
            FigureId::CrosscheckLammps => "crosscheck_lammps",
            FigureId::CrosscheckLammpsQuick => "crosscheck_lammps_quick",
            FigureId::CrosscheckOverdampedPaper => "crosscheck_overdamped_paper",
            FigureId::FigS10a => "fig_s10a",
            FigureId::FigS10d => "fig_s10d",
            FigureId::HlFlow => "hl_flow",
        }
    }
}

/// The report's figures by name, in order (each `NAME.svg` in the output folder).
pub const FIGURES: [&str; FigureId::ALL.len()] = {
    let mut names = [""; FigureId::ALL.len()];
    let mut k = 0;
    while k < FigureId::ALL.len() {
        names[k] = FigureId::ALL[k].name();
        k += 1;
    }
    names
};
