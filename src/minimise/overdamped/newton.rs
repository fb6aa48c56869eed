//! The Newton matrix `A = I − c J` of the implicit steps, as faer's compressed sparse columns
//! over the unknowns `(x_0, y_0, x_1, y_1, …)`, and its sparse LU (partial pivoting: `J` is not
//! symmetric under the ring forcing).
//!
//! Sparsity: a 2×2 block per disk and two per candidate pair of the neighbour list, touching or
//! not (a superset of the contacts while the list is valid), so contacts that make or break
//! change values only. The pattern and its symbolic factorisation (COLAMD ordering, elimination
//! tree) are rebuilt when the list is; a numeric factorisation reuses them. Pinned disks'
//! rows of `J` are zero (their force is zero), so their rows of `A` are the identity's.

use crate::contact::{BlockJacobian, Mat2};
use crate::geometry::Vec2;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::lu::{
    factorize_symbolic_lu, LuRef, LuSymbolicParams, NumericLu, SymbolicLu,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, Par};

/// A singular Newton matrix (the caller shrinks the step).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Singular;

/// The sparsity of `A` for one pair list, where each block's values go, and the symbolic LU.
struct Pattern {
    /// The pairs the pattern is of.
    pairs: Vec<(u32, u32)>,
    matrix: SymbolicSparseColMat<usize>,
    /// Value index of entry (0, 0) of block (i, i), by disk.
    diag_at: Vec<usize>,
    /// Value index of entry (0, 0) of blocks (i, j) and (j, i), by pair.
    pair_at: Vec<(usize, usize)>,
    /// Entries per column of block column `b` (the offset from column `2b` to `2b + 1`).
    stride: Vec<usize>,
    symbolic: SymbolicLu<usize>,
    /// Workspace of the numeric factorisation and of a solve.
    factor_work: MemBuffer,
    solve_work: MemBuffer,
}

impl Pattern {
    fn new(n: usize, pairs: &[(u32, u32)]) -> Result<Self, Singular> {
        // row blocks of each block column, sorted: the disk and its neighbours
        let mut rows: Vec<Vec<u32>> = (0..n as u32).map(|b| vec![b]).collect();
        for &(i, j) in pairs {
            rows[i as usize].push(j);
            rows[j as usize].push(i);
        }
        rows.iter_mut().for_each(|r| r.sort_unstable());
        let mut col_ptr = Vec::with_capacity(2 * n + 1);
        let mut row_idx = Vec::new();
        let mut base = Vec::with_capacity(n);
        col_ptr.push(0usize);
        for r in &rows {
            base.push(row_idx.len());
            for _ in 0..2 {
                row_idx.extend(r.iter().flat_map(|&b| [2 * b as usize, 2 * b as usize + 1]));
                col_ptr.push(row_idx.len());
            }
        }
        let stride: Vec<usize> = rows.iter().map(|r| 2 * r.len()).collect();
        let at = |row: u32, col: usize| -> usize {
            let pos = rows[col].binary_search(&row).expect("block in the pattern");
            base[col] + 2 * pos
        };
        let diag_at = (0..n).map(|b| at(b as u32, b)).collect();
        let pair_at = pairs
            .iter()
            .map(|&(i, j)| (at(i, j as usize), at(j, i as usize)))
            .collect();
        let matrix = SymbolicSparseColMat::new_checked(2 * n, 2 * n, col_ptr, None, row_idx);
        let params = LuSymbolicParams {
            // supernodal always: faer's own choice by estimated flops per entry took the
            // simplicial LU at N = 700, 2.3 times slower there (0.46 s against 0.19 s for the
            // 32 factorisations of one relaxation, same machine back to back); at 6700 it
            // chose the supernodal one itself
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        };
        let symbolic = factorize_symbolic_lu(matrix.as_ref(), params).map_err(|_| Singular)?;
        let factor_work = MemBuffer::try_new(
            symbolic.factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default()),
        )
        .map_err(|_| Singular)?;
        let solve_work = MemBuffer::try_new(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq))
            .map_err(|_| Singular)?;
        Ok(Pattern {
            pairs: pairs.to_vec(),
            matrix,
            diag_at,
            pair_at,
            stride,
            symbolic,
            factor_work,
            solve_work,
        })
    }
}

/// `A = I − c J` of the last factorisation and its LU.
pub struct NewtonMatrix {
    pattern: Option<Pattern>,
    values: Vec<f64>,
    lu: NumericLu<usize, f64>,
    factored: bool,
    rhs: Vec<f64>,
    /// Symbolic and numeric factorisations so far.
    pub symbolic_count: usize,
    pub numeric_count: usize,
}

impl Default for NewtonMatrix {
    fn default() -> Self {
        NewtonMatrix {
            pattern: None,
            values: Vec::new(),
            lu: NumericLu::new(),
            factored: false,
            rhs: Vec::new(),
            symbolic_count: 0,
            numeric_count: 0,
        }
    }
}

impl NewtonMatrix {
    /// Factorises `I − c J` for the Jacobian `jac` (contact blocks over `pairs`, the external
    /// force's blocks already in `jac.diag`), rows of `pinned` disks zeroed in `J`.
    pub fn factor(
        &mut self,
        c: f64,
        jac: &BlockJacobian,
        pairs: &[(u32, u32)],
        pinned: Option<&[bool]>,
    ) -> Result<(), Singular> {
        let n = jac.diag.len();
        if self.pattern.as_ref().is_none_or(|p| p.pairs != pairs) {
            self.factored = false;
            self.pattern = Some(Pattern::new(n, pairs)?);
            self.symbolic_count += 1;
        }
        let p = self.pattern.as_mut().expect("pattern built");
        self.values.clear();
        self.values.resize(p.matrix.row_idx().len(), 0.0);
        let free = |i: usize| pinned.is_none_or(|m| !m[i]);
        let mut put = |at: usize, stride: usize, m: Mat2| {
            for col in 0..2 {
                for row in 0..2 {
                    self.values[at + col * stride + row] += m[(row, col)];
                }
            }
        };
        for (b, d) in jac.diag.iter().enumerate() {
            let j = if free(b) { *d } else { Mat2::zeros() };
            put(p.diag_at[b], p.stride[b], Mat2::identity() - j * c);
        }
        // off-diagonal blocks of J are −K: A's are +c K (a pinned disk's row block zero)
        for ((&(i, j), k), &(ij, ji)) in pairs.iter().zip(&jac.pair).zip(&p.pair_at) {
            let (i, j) = (i as usize, j as usize);
            if free(i) {
                put(ij, p.stride[j], k * c);
            }
            if free(j) {
                put(ji, p.stride[i], k * c);
            }
        }
        let a = SparseColMatRef::new(p.matrix.as_ref(), &self.values);
        self.factored = false;
        p.symbolic
            .factorize_numeric_lu(
                &mut self.lu,
                a,
                Par::Seq,
                MemStack::new(&mut p.factor_work),
                Default::default(),
            )
            .map_err(|_| Singular)?;
        self.numeric_count += 1;
        self.factored = true;
        Ok(())
    }

    /// Solves `A z = b` in place in `b` with the last factorisation.
    pub fn solve(&mut self, b: &mut [Vec2]) {
        assert!(self.factored, "solve after a factorisation");
        let p = self.pattern.as_mut().expect("pattern built");
        self.rhs.clear();
        self.rhs.extend(b.iter().flat_map(|v| [v.x, v.y]));
        let n = self.rhs.len();
        // `lu` was factorised from `p.symbolic` (a new pattern clears `factored`)
        let lu = LuRef::new_unchecked(&p.symbolic, &self.lu);
        lu.solve_in_place_with_conj(
            Conj::No,
            faer::MatMut::from_column_major_slice_mut(&mut self.rhs, n, 1),
            Par::Seq,
            MemStack::new(&mut p.solve_work),
        );
        for (v, z) in b.iter_mut().zip(self.rhs.chunks_exact(2)) {
            *v = Vec2::new(z[0], z[1]);
        }
    }

    /// Whether a factorisation is held (cleared by [`NewtonMatrix::forget`]).
    pub fn is_factored(&self) -> bool {
        self.factored
    }

    /// Drops the factorisation (the step size changed).
    pub fn forget(&mut self) {
        self.factored = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A solve with the sparse LU inverts `I − c J` as the dense matrix of the same blocks
    /// does: a three-disk chain with a non-symmetric diagonal block and a pinned disk.
    #[test]
    fn sparse_lu_solves_the_block_system() {
        let k = |a: f64, b: f64, c: f64| Mat2::new(a, b, b, c);
        let jac = BlockJacobian {
            diag: vec![
                k(-1.0, 0.2, -0.5) + Mat2::new(0.0, 0.3, -0.1, 0.0),
                k(-2.0, 0.1, -1.0),
                k(-1.5, -0.3, -0.7),
            ],
            pair: vec![k(-0.8, 0.1, -0.3), k(-0.6, -0.2, -0.4)],
        };
        let pairs = [(0, 1), (1, 2)];
        let pinned = [false, false, true];
        let c = 3.0;
        let mut m = NewtonMatrix::default();
        m.factor(c, &jac, &pairs, Some(&pinned)).unwrap();
        let mut dense = nalgebra::DMatrix::<f64>::identity(6, 6);
        let mut add = |bi: usize, bj: usize, b: Mat2| {
            if !pinned[bi] {
                for r in 0..2 {
                    for s in 0..2 {
                        dense[(2 * bi + r, 2 * bj + s)] -= c * b[(r, s)];
                    }
                }
            }
        };
        for (i, d) in jac.diag.iter().enumerate() {
            add(i, i, *d);
        }
        for (&(i, j), kk) in pairs.iter().zip(&jac.pair) {
            add(i as usize, j as usize, -kk);
            add(j as usize, i as usize, -kk);
        }
        let b = [
            Vec2::new(1.0, -2.0),
            Vec2::new(0.5, 0.25),
            Vec2::new(-1.0, 3.0),
        ];
        let mut z = b;
        m.solve(&mut z);
        let zv = nalgebra::DVector::from_iterator(6, z.iter().flat_map(|v| [v.x, v.y]));
        let bv = nalgebra::DVector::from_iterator(6, b.iter().flat_map(|v| [v.x, v.y]));
        // a well-conditioned 6×6 system: residual at rounding level
        assert!((dense * zv - bv).norm() < 1e-12);
        assert_eq!((m.symbolic_count, m.numeric_count), (1, 1));
        m.factor(2.0 * c, &jac, &pairs, None).unwrap();
        assert_eq!(m.symbolic_count, 1, "the same list keeps its symbolic LU");
    }
}
