//! Internal units of isojam, stated once (lumol's convention: convert only at the edges).
//!
//! * **Length**: the mean disk diameter `D = 1`. The two species (50:50) have diameters
//!   `d_s = 2/(1 + 1.4)` and `d_l = 1.4 d_s`, so that `(d_s + d_l)/2 = 1` exactly.
//! * **Stiffness / stress**: the contact stiffness `k = 1`. Forces are in units of `k D^2` for the
//!   Hertz law (`F = k sqrt(R_eff) δ^{3/2}`) and `k D` for the harmonic law (`F = k δ`);
//!   2D stresses (force per length) are in units of `k` (Hertz) — the paper's "stress in units of
//!   the disk stiffness".
//! * **Mass**: areal density 1, so a disk of radius `r` has mass `m = π r²` (LAMMPS
//!   `atom_modify`/`set density/disc 1`).
//! * **Time**: `sqrt(m/k)` built from the units above (a disk of unit mass against unit
//!   stiffness); FIRE and damped dynamics time steps are in these units, as are LAMMPS `units lj`
//!   time steps for the same scene.
//! * **Area fraction**: `φ = Σ π r_i² / (π r_a²)` with `r_a` the arena radius.

/// Contact stiffness `k` (unit of stress).
pub const STIFFNESS: f64 = 1.0;
/// Mean disk diameter `D` (unit of length).
pub const MEAN_DIAMETER: f64 = 1.0;
/// Ratio of the large to the small diameter (Appendix A: "a diameter ratio of 1.4").
pub const DIAMETER_RATIO: f64 = 1.4;
/// Areal mass density: `m = AREAL_DENSITY · π r²`.
pub const AREAL_DENSITY: f64 = 1.0;

/// Radius of the small species, `r_s = D / (1 + 1.4)`.
pub fn small_radius() -> f64 {
    MEAN_DIAMETER / (1.0 + DIAMETER_RATIO)
}

/// Radius of the large species, `r_l = 1.4 r_s`.
pub fn large_radius() -> f64 {
    DIAMETER_RATIO * small_radius()
}

/// Mass of a disk of radius `r`: `m = ρ_A π r²`.
pub fn disk_mass(radius: f64) -> f64 {
    AREAL_DENSITY * std::f64::consts::PI * radius * radius
}

/// An angle in degrees, as scenes (`forcing.orientations`) and `relaxations.csv` (`theta0`)
/// write it; the forcing takes radians ([`Degrees::to_radians`], at that edge). Serialised as
/// the bare number.
#[derive(
    Debug, Clone, Copy, PartialEq, PartialOrd, Default, serde::Serialize, serde::Deserialize,
)]
#[serde(transparent)]
pub struct Degrees(pub f64);

impl Degrees {
    /// The angle in radians, `θ π/180`.
    pub fn to_radians(self) -> f64 {
        self.0.to_radians()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn species_have_mean_diameter_one_and_ratio_1_4() {
        let mean = small_radius() + large_radius();
        assert!((mean - MEAN_DIAMETER).abs() < 1e-15);
        assert!((large_radius() / small_radius() - DIAMETER_RATIO).abs() < 1e-15);
    }
}
