//! Sums a contact law over neighbour pairs and the wall: forces, energy, virial.
//!
//! Conventions: the normal `n` of a disk–disk contact (i, j) points from i to j, and the force
//! on j is `+F n` (on i, `−F n`). For a wall contact `j = `[`WALL`], `n = x_i/|x_i|` points
//! outwards and the force on the disk is `−F n`.

use super::lanes::{blocks, LaneSums, LANES};
use super::law::{ContactLaw, Harmonic, Hertz, Law};
use crate::geometry::{Arena, Candidates, Disks, PairLayout, Vec2, VerletList};

/// The `j` of a disk–wall contact.
pub const WALL: i64 = -1;

/// One contact of the current state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// First disk.
    pub i: usize,
    /// Second disk, or [`WALL`].
    pub j: i64,
    /// Unit normal from i to j (outwards for the wall).
    pub normal: Vec2,
    /// Overlap δ > 0.
    pub overlap: f64,
    /// Force magnitude `F(δ)`.
    pub force: f64,
}

/// Totals of one force evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ForceSummary {
    /// Elastic energy `Σ U(δ)` (disk–disk and wall).
    pub energy: f64,
    /// Number of disk–disk contacts.
    pub n_contacts: usize,
    /// Number of disk–wall contacts.
    pub n_wall: usize,
    /// `Σ F` over disk–disk contacts.
    pub sum_contact_force: f64,
    /// `Σ F` over wall contacts.
    pub sum_wall_force: f64,
    /// Pair virial `Σ_{disk pairs} r_ij · f_ij` (enters the pressure).
    pub pair_virial: f64,
}

impl ForceSummary {
    /// Mean contact force: over disk–disk contacts, or over wall contacts when there are none,
    /// or zero for a contact-free state. The scale of relative force tolerances.
    pub fn mean_contact_force(&self) -> f64 {
        if self.n_contacts > 0 {
            self.sum_contact_force / self.n_contacts as f64
        } else if self.n_wall > 0 {
            self.sum_wall_force / self.n_wall as f64
        } else {
            0.0
        }
    }
}

/// A contact law in a circular arena.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceField {
    /// The contact law (disk–disk and disk–wall).
    pub law: Law,
    /// The arena.
    pub arena: Arena,
}

/// The totals of the lanes' sums, lanes added in lane order.
fn total(s: &LaneSums) -> ForceSummary {
    let mut out = ForceSummary::default();
    for l in 0..LANES {
        out.energy += s.energy[l];
        out.n_contacts += s.count[l] as usize;
        out.sum_contact_force += s.sum_f[l];
        out.pair_virial += s.virial[l];
    }
    out
}

/// One block of `LANES` pairs, of which the first `m` are real (a short last block is padded
/// with copies of its first pair, weighted 0 and not scattered). Branch-free: a pair out of
/// contact gets δ = 0, hence F = U = 0, and adds exact zeros (a mispredicted branch per pair
/// cost more than the arithmetic it skips).
#[inline(always)]
fn pair_block<L: ContactLaw>(
    law: &L,
    pos: &[Vec2],
    ids: &[(u32, u32); LANES],
    radii: &[[f64; 2]; LANES],
    m: usize,
    forces: &mut [Vec2],
    s: &mut LaneSums,
) {
    let (mut dx, mut dy) = ([0.0; LANES], [0.0; LANES]);
    for l in 0..LANES {
        let (i, j) = ids[l];
        // SAFETY: every id is below `layout.bound() <= pos.len()` (checked in scatter_pairs)
        let d = unsafe { pos.get_unchecked(j as usize) - pos.get_unchecked(i as usize) };
        dx[l] = d.x;
        dy[l] = d.y;
    }
    let mut g = [0.0; LANES];
    for l in 0..LANES {
        let [sr, re] = radii[l];
        let dist = (dx[l] * dx[l] + dy[l] * dy[l]).sqrt();
        let delta = (sr - dist).max(0.0);
        let f = law.force(delta, re);
        g[l] = f / dist;
        let w = if l < m { 1.0 } else { 0.0 };
        s.energy[l] += w * law.energy_from_force(f, delta);
        s.count[l] += if delta > 0.0 { w } else { 0.0 };
        s.sum_f[l] += w * f;
        s.virial[l] += w * f * dist;
    }
    for l in 0..m {
        let (i, j) = ids[l];
        let fv = Vec2::new(dx[l] * g[l], dy[l] * g[l]);
        // SAFETY: every id is below `layout.bound() <= forces.len()` (checked in scatter_pairs)
        unsafe {
            *forces.get_unchecked_mut(j as usize) += fv;
            *forces.get_unchecked_mut(i as usize) -= fv;
        }
    }
}

/// The forces of every pair of `layout` added to its disks, and their sums.
#[inline(always)]
fn scatter_pairs<L: ContactLaw>(
    law: &L,
    pos: &[Vec2],
    layout: &PairLayout,
    forces: &mut [Vec2],
) -> ForceSummary {
    check_bound(pos, layout, forces);
    let (full, last) = blocks(layout);
    let mut s = LaneSums::default();
    for (ids, radii) in full {
        pair_block(law, pos, ids, radii, LANES, forces, &mut s);
    }
    if let Some(((ids, radii), m)) = last {
        pair_block(law, pos, &ids, &radii, m, forces, &mut s);
    }
    total(&s)
}

/// The Hertz pair loop: in AVX registers when the processor has AVX2 (the same bits, see
/// [`super::avx`]), else [`scatter_pairs`].
fn hertz_pairs(
    law: &Hertz,
    pos: &[Vec2],
    layout: &PairLayout,
    forces: &mut [Vec2],
) -> ForceSummary {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        check_bound(pos, layout, forces);
        // SAFETY: the processor has AVX2 and the ids are within both slices (checked above)
        return total(&unsafe { super::avx::hertz_pairs(pos, layout, forces) });
    }
    scatter_pairs(law, pos, layout, forces)
}

/// Every pair id indexes `pos` and `forces` (what makes the loops' unchecked indexing sound).
fn check_bound(pos: &[Vec2], layout: &PairLayout, forces: &[Vec2]) {
    assert!(
        layout.bound() <= pos.len() && layout.bound() <= forces.len(),
        "pair ids beyond the disks"
    );
}

impl ForceField {
    /// Overwrites `forces` with the contact and wall forces of the current positions, using the
    /// candidates `near` (every touching pair and wall contact must be among them).
    pub fn compute(&self, disks: &Disks, near: &Candidates, forces: &mut [Vec2]) -> ForceSummary {
        self.compute_with_layout(disks, near, &PairLayout::new(near, disks), forces)
    }

    /// [`ForceField::compute`] over a neighbour list and its [`PairLayout`] (the hot path of
    /// every relaxation).
    pub fn compute_listed(
        &self,
        disks: &Disks,
        list: &VerletList,
        forces: &mut [Vec2],
    ) -> ForceSummary {
        self.compute_with_layout(disks, list.candidates(), list.layout(), forces)
    }

    fn compute_with_layout(
        &self,
        disks: &Disks,
        near: &Candidates,
        layout: &PairLayout,
        forces: &mut [Vec2],
    ) -> ForceSummary {
        match self.law {
            Law::Hertz => self.compute_with(&Hertz, disks, near, layout, forces, hertz_pairs),
            Law::Harmonic => {
                self.compute_with(&Harmonic, disks, near, layout, forces, scatter_pairs)
            }
        }
    }

    fn compute_with<L: ContactLaw>(
        &self,
        law: &L,
        disks: &Disks,
        near: &Candidates,
        layout: &PairLayout,
        forces: &mut [Vec2],
        pairs: fn(&L, &[Vec2], &PairLayout, &mut [Vec2]) -> ForceSummary,
    ) -> ForceSummary {
        assert_eq!(
            layout.radii().len(),
            near.pairs.len(),
            "layout of another list"
        );
        forces.iter_mut().for_each(|f| *f = Vec2::zeros());
        let pos = &disks.pos;
        let mut s = pairs(law, pos, layout, forces);
        for &i in &near.wall {
            let i = i as usize;
            if let Some((delta, n)) = self.arena.wall_overlap(pos[i], disks.radius[i]) {
                let reff = self.arena.wall_reff(disks.radius[i]);
                let f = law.force(delta, reff);
                forces[i] -= n * f;
                s.energy += law.energy(delta, reff);
                s.n_wall += 1;
                s.sum_wall_force += f;
            }
        }
        s
    }

    /// Total elastic energy of the current positions over the candidates `near`.
    pub fn energy(&self, disks: &Disks, near: &Candidates) -> f64 {
        self.contacts(disks, near)
            .iter()
            .map(|c| {
                let reff = self.contact_reff(disks, c);
                self.law.energy(c.overlap, reff)
            })
            .sum()
    }

    /// `R_eff` of a contact: `r_i r_j/(r_i + r_j)`, or the wall convention.
    pub fn contact_reff(&self, disks: &Disks, c: &Contact) -> f64 {
        if c.j == WALL {
            self.arena.wall_reff(disks.radius[c.i])
        } else {
            let (a, b) = (disks.radius[c.i], disks.radius[c.j as usize]);
            a * b / (a + b)
        }
    }

    /// Every contact of the current state: disk–disk pairs in candidate order, then the wall
    /// contacts in candidate order.
    pub fn contacts(&self, disks: &Disks, near: &Candidates) -> Vec<Contact> {
        let mut out = Vec::new();
        for &(i, j) in &near.pairs {
            let (i, j) = (i as usize, j as usize);
            let d = disks.pos[j] - disks.pos[i];
            let sum_r = disks.radius[i] + disks.radius[j];
            let dist = d.norm();
            if dist < sum_r {
                let delta = sum_r - dist;
                let reff = disks.radius[i] * disks.radius[j] / sum_r;
                out.push(Contact {
                    i,
                    j: j as i64,
                    normal: d / dist,
                    overlap: delta,
                    force: self.law.force(delta, reff),
                });
            }
        }
        for &i in &near.wall {
            let i = i as usize;
            if let Some((delta, n)) = self.arena.wall_overlap(disks.pos[i], disks.radius[i]) {
                out.push(Contact {
                    i,
                    j: WALL,
                    normal: n,
                    overlap: delta,
                    force: self.law.force(delta, self.arena.wall_reff(disks.radius[i])),
                });
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::brute_force_candidates;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use rstest::rstest;

    /// A dense random state of `n` bidisperse disks: many overlaps, some listed pairs apart.
    fn random_disks(n: usize, seed: u64) -> Disks {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let side = (n as f64).sqrt() * 0.8;
        let pos = (0..n)
            .map(|_| Vec2::new(rng.random::<f64>() * side, rng.random::<f64>() * side))
            .collect();
        let radius = (0..n)
            .map(|i| if i % 2 == 0 { 5.0 / 12.0 } else { 7.0 / 12.0 })
            .collect();
        Disks::new(pos, radius).unwrap()
    }

    /// The AVX Hertz loop gives the portable loop's bits: every force component and every
    /// sum, for pair counts of each residue mod 4 (full blocks and each padded last block).
    #[rstest]
    fn avx_hertz_pairs_are_the_portable_bits(#[values(1, 2, 3, 4, 5, 6)] seed: u64) {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        let disks = random_disks(40 + seed as usize, seed);
        let mut near = brute_force_candidates(&disks, 0.1);
        let mut residues = [false; LANES];
        while !near.pairs.is_empty() {
            let layout = PairLayout::new(&near, &disks);
            let mut portable = vec![Vec2::zeros(); disks.len()];
            let p = scatter_pairs(&Hertz, &disks.pos, &layout, &mut portable);
            let mut avx = vec![Vec2::zeros(); disks.len()];
            // SAFETY: AVX2 detected above; the layout's ids index these disks
            let a = unsafe { super::super::avx::hertz_pairs(&disks.pos, &layout, &mut avx) };
            let a = total(&a);
            let bits = |f: &[Vec2]| -> Vec<(u64, u64)> {
                f.iter().map(|v| (v.x.to_bits(), v.y.to_bits())).collect()
            };
            assert_eq!(bits(&portable), bits(&avx), "{} pairs", near.pairs.len());
            assert_eq!(p.n_contacts, a.n_contacts);
            for (x, y) in [
                (p.energy, a.energy),
                (p.sum_contact_force, a.sum_contact_force),
                (p.pair_virial, a.pair_virial),
            ] {
                assert_eq!(x.to_bits(), y.to_bits(), "{} pairs", near.pairs.len());
            }
            assert!(p.n_contacts > 0 || near.pairs.len() < 8);
            residues[near.pairs.len() % LANES] = true;
            near.pairs.pop();
        }
        assert_eq!(residues, [true; LANES]);
    }
}
