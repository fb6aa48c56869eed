//! Neighbour search in O(N): a cell grid builds a Verlet pair list with a skin.
//!
//! A pair (i, j), i < j, is listed when `|x_i − x_j| < r_i + r_j + skin`, and a disk is a wall
//! candidate when `|x_i| + r_i > r_a − skin`. The lists stay valid (contain every touching pair
//! and every disk touching the wall) while no disk has moved more than `skin/2` since the build
//! and the arena is unchanged, so [`VerletList::ensure`] rebuilds only then. Cells have side
//! ≥ `2 r_max + skin`, so both radii are handled by one grid. Order is deterministic (cells in
//! row-major order, wall candidates by id).

use super::candidates::Candidates;
use super::layout::PairLayout;
use super::{Disks, Vec2};

/// Verlet neighbour list built on a uniform cell grid.
#[derive(Debug, Clone)]
pub struct VerletList {
    /// The candidate lists (read with [`VerletList::candidates`]).
    candidates: Candidates,
    /// Their per-pair radii, rebuilt with them.
    layout: PairLayout,
    skin: f64,
    reference: Vec<Vec2>,
    wall_radius: f64,
    // scratch buffers of the cell grid, kept to avoid reallocation
    cell_of: Vec<u32>,
    cell_start: Vec<u32>,
    sorted: Vec<u32>,
}

impl VerletList {
    /// A list with the given skin (units of D); built on first [`VerletList::ensure`].
    pub fn new(skin: f64) -> Self {
        VerletList {
            candidates: Candidates::default(),
            layout: PairLayout::default(),
            skin,
            reference: Vec::new(),
            wall_radius: f64::NAN,
            cell_of: Vec::new(),
            cell_start: Vec::new(),
            sorted: Vec::new(),
        }
    }

    /// The candidate lists of the last build.
    pub fn candidates(&self) -> &Candidates {
        &self.candidates
    }

    /// The layout of those lists ([`PairLayout`]).
    pub fn layout(&self) -> &PairLayout {
        &self.layout
    }

    /// Default skin of 0.1 D: relaxations move disks by far less, so rebuilds stay rare while
    /// few non-touching pairs are listed (0.1 was 5 % faster per step than 0.3 at N = 700).
    pub fn with_default_skin() -> Self {
        Self::new(0.1)
    }

    /// Rebuilds the lists if any disk moved more than `skin/2` since the last build, the disk
    /// count changed or the wall radius `wall_radius` changed. Returns true when it rebuilt.
    pub fn ensure(&mut self, disks: &Disks, wall_radius: f64) -> bool {
        if self.reference.len() == disks.len() && self.wall_radius == wall_radius {
            let lim2 = 0.25 * self.skin * self.skin;
            let moved = disks
                .pos
                .iter()
                .zip(&self.reference)
                .any(|(p, q)| (p - q).norm_squared() > lim2);
            if !moved {
                return false;
            }
        }
        self.build(disks, wall_radius);
        true
    }

    /// Forces a rebuild from the current positions for a wall of radius `wall_radius`.
    pub fn build(&mut self, disks: &Disks, wall_radius: f64) {
        self.build_lists(disks, wall_radius);
        self.layout.rebuild(&self.candidates, disks);
    }

    fn build_lists(&mut self, disks: &Disks, wall_radius: f64) {
        self.reference.clear();
        self.reference.extend_from_slice(&disks.pos);
        self.wall_radius = wall_radius;
        let skin = self.skin;
        self.candidates.wall = (0..disks.len())
            .filter(|&i| disks.pos[i].norm() + disks.radius[i] > wall_radius - skin)
            .map(|i| i as u32)
            .collect();
        let pairs = &mut self.candidates.pairs;
        pairs.clear();
        let n = disks.len();
        if n < 2 {
            return;
        }
        let (mut xmin, mut xmax, mut ymin, mut ymax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for p in &disks.pos {
            xmin = xmin.min(p.x);
            xmax = xmax.max(p.x);
            ymin = ymin.min(p.y);
            ymax = ymax.max(p.y);
        }
        let rmax = disks.max_radius();
        // cells of at least 2 r_max + skin; at most ~2 sqrt(N) per side, so that a diverging
        // state (disks flung far away) cannot make the grid allocate without bound
        let max_side = 2 * ((n as f64).sqrt() as usize) + 1;
        let extent = (xmax - xmin).max(ymax - ymin);
        let mut cell = (2.0 * rmax + self.skin).max(extent / max_side as f64);
        if !cell.is_finite() || cell <= 0.0 {
            cell = f64::MAX;
        }
        let nx = (((xmax - xmin) / cell).floor() as usize + 1).max(1);
        let ny = (((ymax - ymin) / cell).floor() as usize + 1).max(1);
        // counting sort of disks into cells
        self.cell_of.clear();
        self.cell_start.clear();
        self.cell_start.resize(nx * ny + 1, 0);
        for p in &disks.pos {
            let cx = (((p.x - xmin) / cell) as usize).min(nx - 1);
            let cy = (((p.y - ymin) / cell) as usize).min(ny - 1);
            let c = (cy * nx + cx) as u32;
            self.cell_of.push(c);
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..nx * ny {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.sorted.clear();
        self.sorted.resize(n, 0);
        let mut fill = self.cell_start.clone();
        for (i, &c) in self.cell_of.iter().enumerate() {
            self.sorted[fill[c as usize] as usize] = i as u32;
            fill[c as usize] += 1;
        }
        let near = |i: usize, j: usize| {
            let cut = disks.radius[i] + disks.radius[j] + skin;
            (disks.pos[i] - disks.pos[j]).norm_squared() < cut * cut
        };
        // half stencil: same cell, then E, NW, N, NE
        const STENCIL: [(isize, isize); 4] = [(1, 0), (-1, 1), (0, 1), (1, 1)];
        for cy in 0..ny {
            for cx in 0..nx {
                let c = cy * nx + cx;
                let here =
                    &self.sorted[self.cell_start[c] as usize..self.cell_start[c + 1] as usize];
                for (a, &i) in here.iter().enumerate() {
                    for &j in &here[a + 1..] {
                        if near(i as usize, j as usize) {
                            pairs.push((i.min(j), i.max(j)));
                        }
                    }
                }
                for (dx, dy) in STENCIL {
                    let (ox, oy) = (cx as isize + dx, cy as isize + dy);
                    if ox < 0 || oy < 0 || ox >= nx as isize || oy >= ny as isize {
                        continue;
                    }
                    let o = oy as usize * nx + ox as usize;
                    let there =
                        &self.sorted[self.cell_start[o] as usize..self.cell_start[o + 1] as usize];
                    for &i in here {
                        for &j in there {
                            if near(i as usize, j as usize) {
                                pairs.push((i.min(j), i.max(j)));
                            }
                        }
                    }
                }
            }
        }
    }
}

/// Every pair `(i, j)`, `i < j`, closer than `r_i + r_j + skin` (O(N²) double loop, the
/// reference the cell grid is tested against), and every disk as a wall candidate.
pub fn brute_force_candidates(disks: &Disks, skin: f64) -> Candidates {
    Candidates {
        pairs: brute_force_pairs(disks, skin),
        wall: (0..disks.len() as u32).collect(),
    }
}

/// Every pair `(i, j)`, `i < j`, closer than `r_i + r_j + skin`, by the O(N²) double loop.
pub fn brute_force_pairs(disks: &Disks, skin: f64) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    for i in 0..disks.len() {
        for j in i + 1..disks.len() {
            let cut = disks.radius[i] + disks.radius[j] + skin;
            if (disks.pos[i] - disks.pos[j]).norm_squared() < cut * cut {
                out.push((i as u32, j as u32));
            }
        }
    }
    out
}
