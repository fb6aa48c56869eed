//! `isojam theory …` subcommands: continuum α (Eq. 4, Appendix B) and the Hébraud–Lequeux
//! model with drift b (Eq. 6, supplement).

use anyhow::{bail, Result};
use clap::{Args, Subcommand, ValueEnum};
use isojam::contact::Law;
use isojam::theory::continuum::{self, PoissonMode, PowerLaw};
use isojam::theory::hebraud_lequeux::{closed_form, flow, time_solver};
use serde_json::json;
use std::path::{Path, PathBuf};

/// Theory subcommands (continuum α, Hébraud–Lequeux).
#[derive(Debug, Args)]
pub struct TheoryArgs {
    #[command(subcommand)]
    pub command: TheoryCommand,
}

/// Poisson's-ratio expression (Eq. B5).
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum NuArg {
    /// ν = (κ0 − μ0)/(κ0 + μ0).
    Exact,
    /// ν = 1 − 2(M/K)Δφ^{t−s}.
    Linearised,
}

impl NuArg {
    fn mode(self) -> PoissonMode {
        match self {
            NuArg::Exact => PoissonMode::Exact,
            NuArg::Linearised => PoissonMode::Linearised,
        }
    }
}

/// Hébraud–Lequeux branch.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum BranchArg {
    /// Fluid for a > a_c(b), jammed otherwise (the supplement's selection).
    Physical,
    /// Largest-Γ solution, connected to the γ̇ = 0 fluid state (a > a_c(b)).
    Fluid,
    /// Smallest-Γ solution, Γ → 0 and y → ψ(a) as γ̇ → 0⁺ (a < 1/2).
    Jammed,
}

fn branch_of(arg: BranchArg, a: f64, b: f64) -> Result<closed_form::Branch> {
    Ok(match arg {
        BranchArg::Physical => closed_form::Branch::physical(a, b)?,
        BranchArg::Fluid => closed_form::Branch::Fluid,
        BranchArg::Jammed => closed_form::Branch::Jammed,
    })
}

#[derive(Debug, Subcommand)]
pub enum TheoryCommand {
    /// α of Eq. 4 for one Δφ and radius ratio (JSON keys: alpha, alpha1, alpha2, nu, kappa0,
    /// mu0, kappa1, mu1).
    #[command(allow_negative_numbers = true)]
    Alpha {
        /// Excess packing fraction Δφ, in (0, 1).
        #[arg(long)]
        dphi: f64,
        /// Radius ratio r_out/r_in, > 1 (ρ = ratio²).
        #[arg(long)]
        ratio: f64,
        /// Interaction law (Appendix B presets): hertz (K = 0.3, s = 0.5, M = 0.2, t = 1,
        /// φc = 0.84) or harmonic (K = 0.3, s = 0, M = 0.2, t = 0.5, φc = 0.84).
        #[arg(long, default_value = "hertz", value_parser = super::args::law)]
        law: Law,
        /// Report the asymptotic α⁽⁰⁾Δφ⁻² + α⁽¹⁾Δφ⁻³ᐟ² (Eq. B6) as `alpha`.
        #[arg(long)]
        asymptotic: bool,
        /// Poisson's ratio expression (Eq. B5).
        #[arg(long, value_enum, default_value = "exact")]
        nu: NuArg,
    },
    /// Table of α(Δφ) on log-spaced Δφ for several ratios (CSV: ratio, dphi, alpha,
    /// alpha_asymptotic, local_slope, nu, alpha1, alpha2).
    #[command(allow_negative_numbers = true)]
    AlphaTable {
        /// Comma-separated radius ratios r_out/r_in (> 1).
        #[arg(long, value_delimiter = ',', default_value = "1.3,2,4,8,10")]
        ratios: Vec<f64>,
        #[arg(long, default_value_t = 1e-3)]
        dphi_min: f64,
        #[arg(long, default_value_t = 1e-1)]
        dphi_max: f64,
        #[arg(long, default_value_t = 25)]
        points: usize,
        /// Interaction law (Appendix B presets): hertz (K = 0.3, s = 0.5, M = 0.2, t = 1,
        /// φc = 0.84) or harmonic (K = 0.3, s = 0, M = 0.2, t = 0.5, φc = 0.84).
        #[arg(long, default_value = "hertz", value_parser = super::args::law)]
        law: Law,
        #[arg(long, value_enum, default_value = "exact")]
        nu: NuArg,
        /// Output CSV file (written atomically).
        #[arg(long)]
        out: PathBuf,
    },
    /// Stationary Hébraud–Lequeux state (closed form). Units: μ = 1, σ_c = 1, τ = 1, so
    /// --gdot is μγ̇ in units of σ_c/τ. JSON keys: gamma, mean_stress, x, y, branch.
    #[command(allow_negative_numbers = true)]
    Hl {
        #[command(flatten)]
        ab: HlParams,
        /// Shear rate μγ̇ (μ = 1, σ_c = 1, τ = 1), in [0, 1e4].
        #[arg(long)]
        gdot: f64,
        #[arg(long, value_enum, default_value = "physical")]
        branch: BranchArg,
    },
    /// Critical point a_c(b) = tanh(b/2)/b, σ_Y(b), χ̃(b) = χ(b)/√(2b) (μ = σ_c = τ = 1).
    #[command(allow_negative_numbers = true)]
    HlCritical {
        /// Drift parameter b, in [0, 100] (χ̃ diverges at b = 0 and is reported as null).
        #[arg(long)]
        b: f64,
    },
    /// Closed-form flow curve ⟨σ⟩(γ̇) on log-spaced γ̇ and the fitted exponent n of
    /// ⟨σ⟩ − σ_ref ∝ γ̇ⁿ (μ = σ_c = τ = 1).
    #[command(allow_negative_numbers = true)]
    HlFlow {
        #[command(flatten)]
        ab: HlParams,
        #[arg(long)]
        gdot_min: f64,
        #[arg(long)]
        gdot_max: f64,
        #[arg(long, default_value_t = 200)]
        points: usize,
        #[arg(long, value_enum, default_value = "physical")]
        branch: BranchArg,
        /// Fit window lower end (default: gdot-min).
        #[arg(long)]
        fit_min: Option<f64>,
        /// Fit window upper end (default: gdot-max).
        #[arg(long)]
        fit_max: Option<f64>,
        /// Output CSV file (written atomically).
        #[arg(long)]
        out: PathBuf,
    },
    /// Time-dependent finite-volume solution of Eq. 6 to steady state, compared with the
    /// closed form (μ = σ_c = τ = 1).
    #[command(allow_negative_numbers = true)]
    HlTime {
        #[command(flatten)]
        ab: HlParams,
        #[arg(long)]
        gdot: f64,
        /// Nodes per unit stress on [−1, 1].
        #[arg(long, default_value_t = 1000)]
        n: usize,
        /// Richardson-extrapolate runs at n/2 and n.
        #[arg(long)]
        richardson: bool,
    },
}

/// The Hébraud–Lequeux model's two parameters (Eq. 6), shared by the `hl*` subcommands.
#[derive(Args, Debug)]
pub struct HlParams {
    /// Diffusion parameter a, in [1e-3, 1e3].
    #[arg(long)]
    a: f64,
    /// Drift parameter b, in [0, 100].
    #[arg(long)]
    b: f64,
}

/// Runs a theory subcommand.
pub fn run(args: &TheoryArgs, json: bool) -> Result<()> {
    match &args.command {
        TheoryCommand::Alpha {
            dphi,
            ratio,
            law,
            asymptotic,
            nu,
        } => alpha(*dphi, *ratio, *law, *asymptotic, nu.mode(), json),
        TheoryCommand::AlphaTable {
            ratios,
            dphi_min,
            dphi_max,
            points,
            law,
            nu,
            out,
        } => alpha_table(
            ratios,
            *dphi_min,
            *dphi_max,
            *points,
            *law,
            nu.mode(),
            out,
            json,
        ),
        TheoryCommand::Hl { ab, gdot, branch } => hl(ab.a, ab.b, *gdot, *branch, json),
        TheoryCommand::HlCritical { b } => hl_critical(*b, json),
        TheoryCommand::HlFlow {
            ab,
            gdot_min,
            gdot_max,
            points,
            branch,
            fit_min,
            fit_max,
            out,
        } => {
            let window = match (fit_min, fit_max) {
                (None, None) => None,
                (lo, hi) => Some((lo.unwrap_or(*gdot_min), hi.unwrap_or(*gdot_max))),
            };
            hl_flow(
                ab.a, ab.b, *gdot_min, *gdot_max, *points, *branch, window, out, json,
            )
        }
        TheoryCommand::HlTime {
            ab,
            gdot,
            n,
            richardson,
        } => hl_time(ab.a, ab.b, *gdot, *n, *richardson, json),
    }
}

fn law_json(law: Law) -> serde_json::Value {
    let p = PowerLaw::of(law);
    json!({"name": law.name(), "K": p.k, "s": p.s, "M": p.m, "t": p.t, "phi_c": p.phi_c})
}

/// Refuses to print non-finite numbers (JSON would turn them into null silently).
fn finite(name: &str, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        bail!("internal error: non-finite {name}")
    }
}

fn alpha(
    dphi: f64,
    ratio: f64,
    law: Law,
    asymptotic: bool,
    mode: PoissonMode,
    json_out: bool,
) -> Result<()> {
    let rho = continuum::rho_from_ratio(ratio)?;
    let p = PowerLaw::of(law);
    let r = continuum::alpha(&p, dphi, rho, mode)?;
    super::args::warn_dphi_regime("dphi", dphi);
    let asym = continuum::alpha_asymptotic(&p, dphi, rho)?;
    let (a0, a1) = continuum::alpha_asymptotic_coefficients(&p, rho)?;
    let shown = finite("alpha", if asymptotic { asym } else { r.alpha })?;
    if json_out {
        let v = json!({
            "alpha": shown,
            "alpha1": r.alpha1,
            "alpha2": r.alpha2,
            "nu": r.nu,
            "kappa0": r.moduli.kappa0,
            "mu0": r.moduli.mu0,
            "kappa1": r.moduli.kappa1,
            "mu1": r.moduli.mu1,
            "alpha_exact": r.alpha,
            "alpha_asymptotic": asym,
            "alpha0_coefficient": a0,
            "alpha1_coefficient": a1,
            "asymptotic": asymptotic,
            "rho": rho,
            "ratio": ratio,
            "dphi": dphi,
            "nu_mode": mode,
            "law": law_json(law),
        });
        println!("{v}");
    } else {
        println!(
            "alpha = {shown:.6e} ({}) at dphi = {dphi}, r_out/r_in = {ratio} (rho = {rho}), law = {law:?}",
            if asymptotic { "asymptotic, Eq. B6" } else { "Eq. 4" }
        );
        println!(
            "  alpha1 = {:.6e}, alpha2 = {:.6e}, nu = {:.6}",
            r.alpha1, r.alpha2, r.nu
        );
        println!(
            "  kappa0 = {:.6e}, mu0 = {:.6e}, kappa1 = {:.6}, mu1 = {:.6}",
            r.moduli.kappa0, r.moduli.mu0, r.moduli.kappa1, r.moduli.mu1
        );
        println!("  exact = {:.6e}, asymptotic = {asym:.6e}", r.alpha);
    }
    Ok(())
}

/// Writes `contents` to `path` atomically: a temporary file in the same directory, then rename.
#[allow(clippy::too_many_arguments)]
fn alpha_table(
    ratios: &[f64],
    dphi_min: f64,
    dphi_max: f64,
    points: usize,
    law: Law,
    mode: PoissonMode,
    out: &Path,
    json_out: bool,
) -> Result<()> {
    let p = PowerLaw::of(law);
    let rows = continuum::alpha_table(&p, ratios, dphi_min, dphi_max, points, mode)?;
    super::args::warn_dphi_regime("dphi-min", dphi_min);
    super::args::warn_dphi_regime("dphi-max", dphi_max);
    isojam::io::write_atomic(out, isojam::io::csv_string(&rows)?.as_bytes())?;
    let mut summary = Vec::new();
    for &ratio in ratios {
        let rho = continuum::rho_from_ratio(ratio)?;
        let slopes: Vec<f64> = rows
            .iter()
            .filter(|r| r.ratio == ratio)
            .map(|r| r.local_slope)
            .collect();
        summary.push(json!({
            "ratio": ratio,
            "window_slope": continuum::window_slope(&p, dphi_min, dphi_max, rho, mode)?,
            "local_slope_at_dphi_min": slopes.first(),
            "local_slope_at_dphi_max": slopes.last(),
        }));
    }
    if json_out {
        println!(
            "{}",
            json!({"out": out.display().to_string(), "rows": rows.len(), "law": law_json(law), "nu_mode": mode, "slopes": summary})
        );
    } else {
        println!("wrote {} rows to {}", rows.len(), out.display());
        for s in &summary {
            println!(
                "  ratio {}: slope over window {:.4}, local slope {:.4} .. {:.4}",
                s["ratio"],
                s["window_slope"].as_f64().unwrap_or(0.0),
                s["local_slope_at_dphi_min"].as_f64().unwrap_or(0.0),
                s["local_slope_at_dphi_max"].as_f64().unwrap_or(0.0)
            );
        }
    }
    Ok(())
}

fn hl(a: f64, b: f64, gdot: f64, branch: BranchArg, json_out: bool) -> Result<()> {
    let br = branch_of(branch, a, b)?;
    let s = closed_form::solve(a, b, gdot, br)?;
    let ac = closed_form::a_c(b)?;
    if json_out {
        println!(
            "{}",
            json!({
                "gamma": finite("gamma", s.gamma)?,
                "mean_stress": finite("mean_stress", s.mean_stress)?,
                "x": s.x,
                "y": finite("y", s.y)?,
                "branch": br.name(),
                "n_roots": s.n_roots,
                "a": a, "b": b, "gdot": gdot, "a_c": ac,
                "units": {"mu": 1.0, "sigma_c": 1.0, "tau": 1.0},
            })
        );
    } else {
        println!(
            "Hebraud-Lequeux (mu = sigma_c = tau = 1), a = {a}, b = {b}, gdot = {gdot}: {} branch ({} root(s); a_c(b) = {ac:.6})",
            br.name(),
            s.n_roots
        );
        println!(
            "  Gamma = {:.10e}, <sigma> = {:.10e}, x = {:.6e}, y = {:.6e}",
            s.gamma, s.mean_stress, s.x, s.y
        );
    }
    Ok(())
}

fn hl_critical(b: f64, json_out: bool) -> Result<()> {
    let c = closed_form::critical(b)?;
    if json_out {
        println!(
            "{}",
            json!({"a_c": c.a_c, "sigma_y": c.sigma_y, "chi_tilde": c.chi_tilde, "b": b,
                   "note": if c.chi_tilde.is_none() { "chi_tilde diverges as b -> 0+" } else { "" }})
        );
    } else {
        match c.chi_tilde {
            Some(ct) => println!(
                "b = {b}: a_c = {:.10}, sigma_Y = {:.10}, chi_tilde = {ct:.10}",
                c.a_c, c.sigma_y
            ),
            None => println!(
                "b = {b}: a_c = {:.10}, sigma_Y = {:.10}, chi_tilde diverges (b -> 0+)",
                c.a_c, c.sigma_y
            ),
        }
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn hl_flow(
    a: f64,
    b: f64,
    gdot_min: f64,
    gdot_max: f64,
    points: usize,
    branch: BranchArg,
    window: Option<(f64, f64)>,
    out: &Path,
    json_out: bool,
) -> Result<()> {
    let br = branch_of(branch, a, b)?;
    let c = flow::flow_curve(a, b, gdot_min, gdot_max, points, Some(br), window)?;
    isojam::io::write_atomic(out, isojam::io::csv_string(&c.points)?.as_bytes())?;
    let first = c.points.first().map(|p| p.local_exponent);
    if json_out {
        println!(
            "{}",
            json!({
                "exponent": c.fit.exponent,
                "exponent_stderr": c.fit.exponent_stderr,
                "prefactor": c.fit.prefactor,
                "fit_window": [c.fit.x_min, c.fit.x_max],
                "fit_points": c.fit.points,
                "local_exponent_at_gdot_min": first,
                "sigma_ref": c.sigma_ref,
                "branch": br.name(),
                "a": a, "b": b, "points": c.points.len(),
                "out": out.display().to_string(),
                "units": {"mu": 1.0, "sigma_c": 1.0, "tau": 1.0},
            })
        );
    } else {
        println!(
            "wrote {} points to {} ({} branch, sigma_ref = {:.6e})",
            c.points.len(),
            out.display(),
            br.name(),
            c.sigma_ref
        );
        println!(
            "  <sigma> - sigma_ref ~ gdot^n: n = {:.5} +- {:.1e} over gdot in [{:.3e}, {:.3e}]; local n at gdot_min = {:.5}",
            c.fit.exponent,
            c.fit.exponent_stderr,
            c.fit.x_min,
            c.fit.x_max,
            first.unwrap_or(0.0)
        );
    }
    Ok(())
}

fn hl_time(a: f64, b: f64, gdot: f64, n: usize, richardson: bool, json_out: bool) -> Result<()> {
    let mut opts = time_solver::Options::default();
    opts.grid.n_per_unit = if richardson { n / 2 } else { n };
    let t0 = std::time::Instant::now();
    let (gamma, mean, run) = if richardson {
        time_solver::solve_steady_richardson(a, b, gdot, &opts)?
    } else {
        let s = time_solver::solve_steady(a, b, gdot, &opts, false)?;
        (s.gamma, s.mean_stress, s)
    };
    let secs = t0.elapsed().as_secs_f64();
    let closed = closed_form::solve_physical(a, b, gdot).ok();
    let rel = |num: f64, refv: f64| (num - refv).abs() / refv.abs().max(1e-300);
    if json_out {
        println!(
            "{}",
            json!({
                "gamma": finite("gamma", gamma)?,
                "mean_stress": finite("mean_stress", mean)?,
                "closed_gamma": closed.map(|c| c.gamma),
                "closed_mean_stress": closed.map(|c| c.mean_stress),
                "rel_err_gamma": closed.map(|c| rel(gamma, c.gamma)),
                "rel_err_mean_stress": closed.map(|c| rel(mean, c.mean_stress)),
                "t_final": run.t, "steps": run.steps, "rejected": run.rejected, "nodes": run.nodes,
                "richardson": richardson, "seconds": secs,
            })
        );
    } else {
        println!("time solver: Gamma = {gamma:.10e}, <sigma> = {mean:.10e} ({} steps, {} nodes, {secs:.2} s)", run.steps, run.nodes);
        if let Some(c) = closed {
            println!(
                "  closed form: Gamma = {:.10e}, <sigma> = {:.10e}; relative differences {:.2e}, {:.2e}",
                c.gamma,
                c.mean_stress,
                rel(gamma, c.gamma),
                rel(mean, c.mean_stress)
            );
        }
    }
    Ok(())
}
