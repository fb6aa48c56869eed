//! The ring response as an observable (Eqs. A2, A3, Eq. 1): a final state measured against the
//! initial one, with the arena's rigid rotation removed (the final state is turned back by the
//! best-fit angle, the applied forces and σ^l with it, so a rotated copy of a state gives the
//! same σ^b), P and S of both tensors in the eigenbasis of σ^l, σ^μ from disk–disk contacts
//! only ([`WallTerm::Exclude`]), and the displacement statistics of Fig. S9.

use super::network::conserved_contacts;
use super::rattlers::rattlers;
use super::ring_stress::{boundary_stress, decompose, eigenbasis, local_stress, PressureShear};
use super::rotation::{best_fit_angle, rotate};
use super::stress::{per_disk_stress, WallTerm};
use crate::contact::Contact;
use crate::geometry::{Disks, Vec2};
use crate::units::MEAN_DIAMETER;
use nalgebra::Matrix2;
use serde::{Deserialize, Serialize};

/// The stresses of one final state, measured against its initial state.
#[derive(Debug, Clone, PartialEq)]
pub struct Measurement {
    /// P, S of σ^l.
    pub local: PressureShear,
    /// P, S of σ^b in the eigenbasis of σ^l.
    pub boundary: PressureShear,
    /// The same at the second shell `r_res`, when asked for.
    pub boundary_res: Option<PressureShear>,
    /// The eigenbasis of σ^l ([`eigenbasis`]) P and S are taken in.
    pub basis: Matrix2<f64>,
    /// Disks in the measurement shell.
    pub n_b: usize,
    /// Best-fit rotation removed (rad).
    pub rotation: f64,
    /// `2 (conserved contacts)/N`.
    pub z_cons: f64,
    /// Fraction of initial contacts kept.
    pub kept_fraction: f64,
    /// Per-disk displacement with the rotation removed.
    pub displacement: Vec<Vec2>,
    /// Excess kurtosis of the non-rattlers' displacement components.
    pub displacement_kurtosis: f64,
    /// Tail shape of the same components.
    pub displacement_tails: Option<TailShape>,
}

/// The stresses of one response as the ring experiment reports them: P and S of σ^l and σ^b
/// (Eqs. A2, A3) in σ^l's eigenbasis (Eq. 1), σ^b's off-diagonal part, σ^b at the second shell,
/// and the disk counts they rest on. The same for every engine ([`StressResponse::of`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StressResponse {
    pub p_l: f64,
    pub s_l: f64,
    pub p_b: f64,
    pub s_b: f64,
    /// Off-diagonal weight of σ^b in the eigenbasis of σ^l.
    pub offdiag_ratio: f64,
    /// The signed off-diagonal part `Q_b` of σ^b in that basis.
    pub q_b: f64,
    /// `P_b`, `S_b` at the second shell `r_res`, when measured.
    pub p_b_res: Option<f64>,
    pub s_b_res: Option<f64>,
    /// Disks in the ring at the end.
    pub n_l: usize,
    /// Disks in the measurement shell.
    pub n_b: usize,
    /// `D N_l/A_l`, `A_l = 2π r_in D` the ring's area: the supplement's `S_l ≈ (k D N_l/A_l) f2`.
    pub dn_over_a: f64,
}

/// The stresses as `respond` prints them: P_l, S_l, P_b, S_b, the off-diagonal weight, then
/// on a second line N_l and D N_l/A_l.
impl std::fmt::Display for StressResponse {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "P_l = {:.4e}, S_l = {:.4e}, P_b = {:.4e}, S_b = {:.4e}, offdiag = {:.3}\n\
             N_l = {}, D N_l/A_l = {:.4}",
            self.p_l, self.s_l, self.p_b, self.s_b, self.offdiag_ratio, self.n_l, self.dn_over_a
        )
    }
}

impl StressResponse {
    /// The stresses of measurement `m` of a ring of `n_l` forced disks at `r_in`.
    pub fn of(m: &Measurement, n_l: usize, r_in: f64) -> Self {
        StressResponse {
            p_l: m.local.p,
            s_l: m.local.s,
            p_b: m.boundary.p,
            s_b: m.boundary.s,
            offdiag_ratio: m.boundary.offdiag_ratio,
            q_b: m.boundary.q,
            p_b_res: m.boundary_res.map(|b| b.p),
            s_b_res: m.boundary_res.map(|b| b.s),
            n_l,
            n_b: m.n_b,
            dn_over_a: MEAN_DIAMETER * n_l as f64 / (std::f64::consts::TAU * r_in * MEAN_DIAMETER),
        }
    }
}

/// How the disks of a response moved and which contacts survived (Fig. S9).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DisplacementStats {
    /// `Z_cons = 2 (conserved contacts)/N`, contacts present initially and finally.
    pub z_cons: f64,
    /// Fraction of the initial contacts still present.
    pub kept_fraction: f64,
    /// Best-fit rigid rotation removed (rad).
    pub rotation: f64,
    /// Largest displacement of a disk (rotation removed).
    pub max_displacement: f64,
    /// Excess kurtosis of the displacement components of the initial non-rattlers (0 for a
    /// Gaussian, 3 for exponential tails).
    pub displacement_kurtosis: f64,
    /// Tail shape of the same components (Kolmogorov–Smirnov against Gaussian and Laplace).
    pub displacement_tails: Option<TailShape>,
}

impl DisplacementStats {
    /// The statistics of measurement `m`.
    pub fn of(m: &Measurement) -> Self {
        DisplacementStats {
            z_cons: m.z_cons,
            kept_fraction: m.kept_fraction,
            rotation: m.rotation,
            max_displacement: m.displacement.iter().map(|d| d.norm()).fold(0.0, f64::max),
            displacement_kurtosis: m.displacement_kurtosis,
            displacement_tails: m.displacement_tails,
        }
    }
}

/// Which law a displacement distribution's tails are nearer to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Tails {
    /// Nearer a Gaussian (Fig. S9's small forcing).
    #[serde(rename = "gaussian-like")]
    GaussianLike,
    /// Nearer a Laplace law (Fig. S9's "exponential tails").
    #[serde(rename = "exponential")]
    Exponential,
}

impl std::fmt::Display for Tails {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Tails::GaussianLike => "gaussian-like",
            Tails::Exponential => "exponential",
        })
    }
}

/// The shape of a displacement distribution's tails (Fig. S9: "Gaussian-like" at small
/// forcing, "exponential tails" beyond): the Kolmogorov–Smirnov distance of the sample to a
/// Gaussian and to a Laplace law (exponential tails) of the same mean and variance (statrs
/// distributions), and the nearer of the two.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TailShape {
    pub ks_gaussian: f64,
    pub ks_laplace: f64,
    /// The nearer of the two laws.
    pub verdict: Tails,
}

/// [`TailShape`] of a sample (`None` for fewer than 8 values or no spread).
pub fn tail_shape(v: &[f64]) -> Option<TailShape> {
    use statrs::distribution::{ContinuousCDF, Laplace, Normal};
    let n = v.len();
    if n < 8 {
        return None;
    }
    let mean = v.iter().sum::<f64>() / n as f64;
    let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
    if !(sd > 0.0 && sd.is_finite()) {
        return None;
    }
    let gauss = Normal::new(mean, sd).ok()?;
    // a Laplace law of scale b has variance 2 b²
    let laplace = Laplace::new(mean, sd / std::f64::consts::SQRT_2).ok()?;
    let mut sorted = v.to_vec();
    sorted.sort_by(|a, b| a.total_cmp(b));
    let ks = |cdf: &dyn Fn(f64) -> f64| {
        sorted
            .iter()
            .enumerate()
            .map(|(i, &x)| {
                let c = cdf(x);
                (c - i as f64 / n as f64)
                    .abs()
                    .max(((i + 1) as f64 / n as f64 - c).abs())
            })
            .fold(0.0, f64::max)
    };
    let ks_gaussian = ks(&|x| gauss.cdf(x));
    let ks_laplace = ks(&|x| laplace.cdf(x));
    Some(TailShape {
        ks_gaussian,
        ks_laplace,
        verdict: if ks_gaussian <= ks_laplace {
            Tails::GaussianLike
        } else {
            Tails::Exponential
        },
    })
}

/// Excess kurtosis `m4/m2² − 3` of a sample (0 when it has no spread).
pub fn excess_kurtosis(v: &[f64]) -> f64 {
    let n = v.len() as f64;
    if n < 4.0 {
        return 0.0;
    }
    let mean = v.iter().sum::<f64>() / n;
    let m2 = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
    let m4 = v.iter().map(|x| (x - mean).powi(4)).sum::<f64>() / n;
    if m2 > 0.0 {
        m4 / (m2 * m2) - 3.0
    } else {
        0.0
    }
}

/// The unforced state a response is measured against: positions, contacts, the per-disk
/// stresses σ^{μ,init} of Eq. A3 (disk–disk contacts only) and its rattlers.
#[derive(Debug, Clone, PartialEq)]
pub struct InitialState {
    pub pos: Vec<Vec2>,
    pub contacts: Vec<Contact>,
    pub sigma: Vec<Matrix2<f64>>,
    /// Rattlers of the initial contact network ([`rattlers`]).
    pub rattler: Vec<bool>,
}

impl InitialState {
    /// The state of `disks` with their `contacts`.
    pub fn of(disks: &Disks, contacts: Vec<Contact>) -> Self {
        let sigma = per_disk_stress(disks, &contacts, WallTerm::Exclude);
        let rattler = rattlers(disks.len(), &contacts);
        InitialState {
            pos: disks.pos.clone(),
            contacts,
            sigma,
            rattler,
        }
    }
}

/// A final state turned back into the initial frame by the best-fit rotation, with its σ^b.
pub struct BackRotated {
    /// Best-fit rotation removed (rad).
    pub theta: f64,
    /// Positions in the initial frame.
    pub pos: Vec<Vec2>,
    /// Contacts of the final state.
    pub contacts: Vec<Contact>,
    /// Per-disk stresses in the initial frame.
    pub sigma: Vec<Matrix2<f64>>,
    /// σ^b (Eq. A3) in the initial frame, and the disks of its shell.
    pub sigma_b: Matrix2<f64>,
    pub n_b: usize,
}

impl BackRotated {
    /// Eq. A3's σ^b of the final disks `fin` with their `contacts` against `init` over the
    /// shell at `r_shell`, in the initial frame.
    pub fn of(
        init: &InitialState,
        fin: &Disks,
        contacts: Vec<Contact>,
        r_in: f64,
        r_shell: f64,
    ) -> Self {
        let sigma = per_disk_stress(fin, &contacts, WallTerm::Exclude);
        let theta = best_fit_angle(&init.pos, &fin.pos);
        let pos: Vec<Vec2> = fin.pos.iter().map(|&x| rotate(x, -theta)).collect();
        let (s, c) = (-theta).sin_cos();
        let r = Matrix2::new(c, -s, s, c);
        let sigma_back: Vec<Matrix2<f64>> = sigma.iter().map(|m| r * m * r.transpose()).collect();
        let (sigma_b, n_b) = boundary_stress(&sigma_back, &init.sigma, &pos, r_shell, r_in);
        BackRotated {
            theta,
            pos,
            contacts,
            sigma: sigma_back,
            sigma_b,
            n_b,
        }
    }

    /// σ^b over another shell `r_shell`.
    pub fn boundary_at(&self, init: &InitialState, r_shell: f64, r_in: f64) -> Matrix2<f64> {
        boundary_stress(&self.sigma, &init.sigma, &self.pos, r_shell, r_in).0
    }

    /// The largest distance of an initial non-rattler from its initial position, rotation
    /// removed (rattlers move freely and carry no stress): the residual displacement.
    pub fn farthest_from_home(&self, init: &InitialState) -> f64 {
        self.pos
            .iter()
            .zip(&init.pos)
            .zip(&init.rattler)
            .filter(|(_, &rattler)| !rattler)
            .map(|((a, b), _)| (a - b).norm())
            .fold(0.0, f64::max)
    }
}

/// Where a ring response is measured: the ring radius, the shell of σ^b (`r_out`), an optional
/// second shell `r_res` (Fig. S8), and the dipole's axis (rad) that picks σ^l's eigenbasis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shells {
    pub r_in: f64,
    pub r_shell: f64,
    pub r_res: Option<f64>,
    pub axis: f64,
}

/// Measures Eqs. A2, A3 and Eq. 1 for the final disks `fin` with their `contacts` (the forces
/// `applied` at its positions) against `init`, in the frame of the final state turned back by
/// the best-fit rotation; σ^b over the shell at `shells.r_shell`, and over `r_res` too when
/// given; P and S in the eigenbasis of σ^l nearest the dipole's axis ([`eigenbasis`]).
pub fn measure(
    init: &InitialState,
    fin: &Disks,
    contacts: Vec<Contact>,
    applied: &[(usize, Vec2)],
    shells: &Shells,
) -> Measurement {
    let Shells {
        r_in,
        r_shell,
        r_res,
        axis,
    } = *shells;
    let (init_pos, init_contacts) = (&init.pos, &init.contacts);
    let back = BackRotated::of(init, fin, contacts, r_in, r_shell);
    let (theta, pos_back, sigma_b, n_b) = (back.theta, &back.pos, back.sigma_b, back.n_b);
    let applied_back: Vec<(usize, Vec2)> = applied
        .iter()
        .map(|&(i, f)| (i, rotate(f, -theta)))
        .collect();
    let sigma_l = local_stress(&applied_back, pos_back, r_in);
    let basis = eigenbasis(&sigma_l, axis);
    let (dd, w) = conserved_contacts(init_contacts, &back.contacts);
    let n = fin.len();
    let displacement: Vec<Vec2> = pos_back.iter().zip(init_pos).map(|(a, b)| a - b).collect();
    let components: Vec<f64> = (0..n)
        .filter(|&i| !init.rattler[i])
        .flat_map(|i| [displacement[i].x, displacement[i].y])
        .collect();
    Measurement {
        displacement_kurtosis: excess_kurtosis(&components),
        displacement_tails: tail_shape(&components),
        local: decompose(&sigma_l, &basis),
        boundary: decompose(&sigma_b, &basis),
        boundary_res: r_res.map(|r| decompose(&back.boundary_at(init, r, r_in), &basis)),
        basis,
        n_b,
        rotation: theta,
        z_cons: 2.0 * (dd + w) as f64 / n as f64,
        kept_fraction: (dd + w) as f64 / init_contacts.len().max(1) as f64,
        displacement,
    }
}

#[cfg(test)]
mod tests {
    use super::{excess_kurtosis, tail_shape};
    use statrs::distribution::{ContinuousCDF, Normal};

    /// Quantile samples of a Gaussian and of a Laplace (exponential tails) law: excess
    /// kurtosis 0 and 3 (the quantile grid truncates the tails slightly: ±0.1).
    #[test]
    fn kurtosis_tells_gaussian_from_exponential_tails() {
        let n = 20_000;
        let u: Vec<f64> = (0..n).map(|i| (i as f64 + 0.5) / n as f64).collect();
        let g = Normal::new(0.0, 1.0).unwrap();
        let gauss: Vec<f64> = u.iter().map(|&p| g.inverse_cdf(p)).collect();
        let laplace: Vec<f64> = u
            .iter()
            .map(|&p| {
                if p < 0.5 {
                    (2.0 * p).ln()
                } else {
                    -(2.0 - 2.0 * p).ln()
                }
            })
            .collect();
        assert!(
            excess_kurtosis(&gauss).abs() < 0.1,
            "{}",
            excess_kurtosis(&gauss)
        );
        assert!(
            (excess_kurtosis(&laplace) - 3.0).abs() < 0.1,
            "{}",
            excess_kurtosis(&laplace)
        );
        let (g, l) = (tail_shape(&gauss).unwrap(), tail_shape(&laplace).unwrap());
        assert_eq!(g.verdict, super::Tails::GaussianLike, "{g:?}");
        assert_eq!(l.verdict, super::Tails::Exponential, "{l:?}");
        // each sample is (nearly) exactly its own law: KS ≤ 1/n-ish; the other law is ~0.05 off
        assert!(g.ks_gaussian < 1e-3 && g.ks_laplace > 0.03, "{g:?}");
        assert!(l.ks_laplace < 1e-3 && l.ks_gaussian > 0.03, "{l:?}");
        assert!(tail_shape(&[1.0; 20]).is_none());
    }
}
