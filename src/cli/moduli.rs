//! `isojam moduli`: this engine's κ0, μ0, κ1, μ1 and the α they predict (Eq. 4).

use clap::Args;
use isojam::experiments::moduli::{measure_moduli, ModuliSpec};
use isojam::theory::continuum::alpha_from_moduli;
use std::path::PathBuf;

/// Measure the bulk and shear moduli of a packing and their change under extra compression
/// (Eq. 3), by affine strains with a pinned boundary layer; print α of Eq. 4 from them.
#[derive(Debug, Args)]
pub struct ModuliArgs {
    /// Packing folder (disks.csv + packing.json).
    #[arg(long)]
    pub packing: PathBuf,
    /// Strain amplitude.
    #[arg(long, default_value_t = 1e-5, allow_hyphen_values = true)]
    pub strain: f64,
    /// Step δφ between the five compressions of the κ1, μ1 fit (k·step, k = −2…2).
    #[arg(long, default_value_t = 0.003, allow_hyphen_values = true)]
    pub dphi_step: f64,
    /// r_out/r_in at which to evaluate α.
    #[arg(long, default_value_t = 2.0, allow_hyphen_values = true)]
    pub ratio: f64,
}

/// Runs `isojam moduli`.
pub fn run(a: &ModuliArgs, json: bool) -> anyhow::Result<()> {
    // checked before the measurement, which takes minutes at paper size
    let rho = isojam::theory::continuum::rho_from_ratio(a.ratio)?;
    let p = isojam::packing::read_packing(&a.packing)?;
    let spec = ModuliSpec {
        strain: a.strain,
        dphi_step: a.dphi_step,
        ..ModuliSpec::default()
    };
    let measured = measure_moduli(&p, &spec)?;
    let m = measured.moduli;
    let alpha = alpha_from_moduli(m.kappa0, m.mu0, m.kappa1, m.mu1, rho)?;
    if json {
        let mut v = serde_json::to_value(measured)?;
        v["alpha"] = alpha.alpha.into();
        v["ratio"] = a.ratio.into();
        v["dphi"] = p.meta.jamming_reference()?.1.into();
        println!("{v}");
    } else {
        println!(
            "Δφ = {:.4}: κ0 = {:.4e}, μ0 = {:.4e}, κ1 = {:.3} ± {:.2}, μ1 = {:.3} ± {:.2}, ν = {:.4}; α(r_out/r_in = {}) = {:.4e}",
            p.meta.jamming_reference()?.1, m.kappa0, m.mu0, m.kappa1, measured.kappa1_stderr, m.mu1, measured.mu1_stderr, measured.nu, a.ratio, alpha.alpha
        );
    }
    Ok(())
}
