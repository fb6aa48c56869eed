//! The overdamped flow `dx/dt = F(x)` (unit mobility: every disk moves with its total force,
//! contacts, wall and external), integrated with error control to force balance: the
//! *inherent state* of the start state, where perfectly damped dynamics lands (no inertia, no
//! step that crosses a basin boundary unseen).
//!
//! Integrator: the variable-order (1–5), variable-step numerical differentiation formulas (NDF,
//! [`ndf`]) with scipy's `BDF` control — local error `‖e‖ ≤ 1` in the RMS norm with scale
//! `atol + rtol |y_c|` per coordinate (`y` the positions, units of D, origin at the arena's
//! centre), step factors in [0.2, 10], order changes after `q + 1` equal steps, a simplified
//! Newton iteration (at most 4 iterations, tolerance `max(10 ε/rtol, min(0.03, sqrt(rtol)))`)
//! on `(I − c J) Δ = …` solved by a sparse LU ([`newton`]). The Jacobian is analytic
//! ([`crate::contact::jacobian`], [`super::ExternalForce::add_jacobian`]) and evaluated afresh
//! at the predicted state whenever the matrix is factorised (an O(N) assembly, cheap beside the
//! LU); the LU is kept while the step and order stay the same and Newton converges.
//!
//! Chosen by measurement (docs/performance.md, "Overdamped reference"): at N = 700 and 6700 the
//! direct sparse LU of faer costs less per step than a preconditioned Krylov solve would at the
//! condition numbers `h λ_max` ≈ 1e4–1e6 of the late, long steps.
//!
//! Stopping: as every relaxer, by [`Criteria`] on the accepted steps (an iteration is an
//! accepted step, so `max_iterations` and the stagnation window count steps), the force
//! tolerance being FIRE's; plus [`Termination::StepTooSmall`] when the error control cannot
//! pass a discontinuity.
//!
//! External forces with state: the flow is integrated as a smooth function of the positions,
//! so an external force must not change between evaluations. The ring forcing of Eq. A1 is
//! integrated with its membership frozen at the start state ([`crate::forcing::EdgeRule::Frozen`];
//! the responses of this method require it): its switches would make `F` jump at
//! membership changes inside Newton's iterations and rejected trial steps.

mod ndf;
pub mod newton;

use super::convergence::{Algorithm, Criteria, Monitor, Observer, Relaxation, Termination};
use super::system::{Evaluation, ExternalForce, System};
use super::Relaxer;
use crate::contact::BlockJacobian;
use crate::geometry::Vec2;
use crate::{IsojamError, Result};
use ndf::{alpha, change_d, error_const, gamma, scaled_norm, MAX_ORDER};
use newton::NewtonMatrix;
use serde::Serialize;

/// Tolerances of the overdamped flow.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OverdampedParams {
    /// Relative tolerance of the local error, per coordinate.
    pub rtol: f64,
    /// Absolute tolerance of the local error, per coordinate (units of D).
    pub atol: f64,
    /// Whether a ring response relaxed by this method is relaxed again with `rtol` and `atol`
    /// divided by 10 and the two end states compared (the reference's own convergence,
    /// [`crate::forcing::response_spec`]); the relaxer itself ignores it.
    pub check_tightened: bool,
}

impl Default for OverdampedParams {
    /// `rtol = 1e-6`, `atol = 1e-9` D, the tightened check on.
    fn default() -> Self {
        OverdampedParams {
            rtol: 1e-6,
            atol: 1e-9,
            check_tightened: true,
        }
    }
}

impl OverdampedParams {
    /// The same with `rtol` and `atol` divided by 10 (and no check of its own).
    pub fn tightened(self) -> Self {
        OverdampedParams {
            rtol: self.rtol / 10.0,
            atol: self.atol / 10.0,
            check_tightened: false,
        }
    }

    /// Checks ranges: `rtol` in [1e-12, 0.1], `atol` finite and > 0.
    pub fn validate(&self) -> Result<()> {
        if !(1e-12..=0.1).contains(&self.rtol) {
            return Err(IsojamError::invalid("rtol", self.rtol, "in [1e-12, 0.1]"));
        }
        if !(self.atol.is_finite() && self.atol > 0.0) {
            return Err(IsojamError::invalid("atol", self.atol, "finite and > 0"));
        }
        Ok(())
    }
}

/// What one overdamped relaxation cost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct OverdampedStats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps (error too large or Newton not converging).
    pub rejected: usize,
    /// Force evaluations.
    pub evaluations: usize,
    /// Numeric LU factorisations (each with a fresh Jacobian).
    pub factorisations: usize,
    /// Symbolic factorisations (one per neighbour list the matrix was built on).
    pub symbolic: usize,
}

/// A validated overdamped-flow relaxer.
#[derive(Debug, Clone, Copy)]
pub struct Overdamped {
    params: OverdampedParams,
    criteria: Criteria,
}

impl Overdamped {
    /// Builds the relaxer, validating parameters and criteria.
    pub fn new(params: OverdampedParams, criteria: Criteria) -> Result<Self> {
        params.validate()?;
        criteria.validate()?;
        Ok(Overdamped { params, criteria })
    }

    /// [`Relaxer::relax`] and what it cost.
    pub fn relax_counted(
        &self,
        sys: &mut System,
        external: &mut dyn ExternalForce,
        observer: &mut dyn Observer,
    ) -> (Relaxation, OverdampedStats) {
        let (mut monitor, mut e) =
            match Monitor::start(Algorithm::Overdamped, self.criteria, sys, external) {
                Ok(started) => started,
                Err(done) => return (done, OverdampedStats::default()),
            };
        let mut flow = Flow {
            sys,
            external,
            evaluations: 1,
        };
        let mut ndf = Integrator::start(self.params, &mut flow);
        let end = |flow: &Flow, ndf: &Integrator, t, iter, e: &Evaluation, m: &Monitor| {
            let stats = OverdampedStats {
                steps: iter,
                rejected: ndf.rejected,
                evaluations: flow.evaluations,
                factorisations: ndf.lu.numeric_count,
                symbolic: ndf.lu.symbolic_count,
            };
            (m.finish(Algorithm::Overdamped, t, iter, e), stats)
        };
        for iter in 1.. {
            if ndf.step(&mut flow).is_err() {
                // back to the last accepted state and its forces
                flow.sys.disks.pos.copy_from_slice(&ndf.d[0]);
                flow.evaluate_here();
                return end(
                    &flow,
                    &ndf,
                    Termination::StepTooSmall,
                    iter - 1,
                    &e,
                    &monitor,
                );
            }
            flow.sys.disks.pos.copy_from_slice(&ndf.d[0]);
            e = flow.evaluate_here();
            observer.observe(iter, &e, ndf.h);
            if let Some(t) = monitor.check_step(iter, &e, flow.external, &flow.sys.disks.pos) {
                return end(&flow, &ndf, t, iter, &e, &monitor);
            }
        }
        unreachable!("the iteration limit ends the loop")
    }
}

impl Relaxer for Overdamped {
    /// Integrates the overdamped flow of `sys` under `external` to force balance.
    fn relax(
        &self,
        sys: &mut System,
        external: &mut dyn ExternalForce,
        observer: &mut dyn Observer,
    ) -> Relaxation {
        self.relax_counted(sys, external, observer).0
    }
}

/// The right-hand side `F(y)` and its Jacobian.
struct Flow<'a> {
    sys: &'a mut System,
    external: &'a mut dyn ExternalForce,
    evaluations: usize,
}

impl Flow<'_> {
    /// The forces at the system's current positions.
    fn evaluate_here(&mut self) -> Evaluation {
        self.evaluations += 1;
        self.sys.evaluate(self.external)
    }

    /// `F(y)` into `out`, and whether every component is finite.
    fn force(&mut self, y: &[Vec2], out: &mut [Vec2]) -> bool {
        self.sys.disks.pos.copy_from_slice(y);
        self.evaluate_here();
        out.copy_from_slice(&self.sys.forces);
        out.iter().all(|f| f.x.is_finite() && f.y.is_finite())
    }

    /// The Jacobian at `y` (its pairs are the neighbour list's at `y`).
    fn jacobian(&mut self, y: &[Vec2], jac: &mut BlockJacobian) {
        let sys = &mut *self.sys;
        sys.disks.pos.copy_from_slice(y);
        sys.neighbours.ensure(&sys.disks, sys.field.arena.radius);
        sys.field
            .jacobian(&sys.disks, sys.neighbours.candidates(), jac);
        self.external.add_jacobian(y, &mut jac.diag);
    }
}

/// The error control could not go on: the step fell below 10 ulps of the time.
struct TooSmall;

/// Step-size factors and Newton's iteration limit (scipy's `BDF`).
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;
const NEWTON_MAXITER: usize = 4;

/// A held Newton matrix is reused for a step whose `c` differs from its own by at most this
/// fraction, for at most [`REUSE_STEPS`] accepted steps (CVODE's `DGMAX` and `MSBP`).
const REUSE_RATIO: f64 = 0.3;
const REUSE_STEPS: usize = 20;

/// The NDF state: differences, order, step, the Newton matrix and its Jacobian.
struct Integrator {
    p: OverdampedParams,
    /// `D^k y_n`, `k = 0 … MAX_ORDER + 2` (`d[0]` is the current state).
    d: Vec<Vec<Vec2>>,
    order: usize,
    h: f64,
    t: f64,
    equal_steps: usize,
    newton_tol: f64,
    lu: NewtonMatrix,
    /// `c` of the held factorisation and the steps accepted since it was made.
    lu_c: f64,
    lu_age: usize,
    jac: BlockJacobian,
    rejected: usize,
    // scratch
    f: Vec<Vec2>,
    dy: Vec<Vec2>,
}

impl Integrator {
    /// The first step as scipy's `select_initial_step` (order 1) chooses it, `D^1 = h F(y0)`;
    /// the system holds the forces of the start state.
    fn start(p: OverdampedParams, flow: &mut Flow) -> Self {
        let y0 = flow.sys.disks.pos.clone();
        let f0 = flow.sys.forces.clone();
        let n = y0.len();
        let norm = |x: &[Vec2]| scaled_norm(x, &y0, p.rtol, p.atol);
        let (d0, d1) = (norm(&y0), norm(&f0));
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        let y1: Vec<Vec2> = y0.iter().zip(&f0).map(|(y, f)| y + f * h0).collect();
        let mut f1 = vec![Vec2::zeros(); n];
        flow.force(&y1, &mut f1);
        let diff: Vec<Vec2> = f1.iter().zip(&f0).map(|(a, b)| a - b).collect();
        let d2 = norm(&diff) / h0;
        let h1 = if d1 <= 1e-15 && d2 <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d1.max(d2)).sqrt()
        };
        let h = (100.0 * h0).min(h1);
        let mut d = vec![vec![Vec2::zeros(); n]; MAX_ORDER + 3];
        d[1] = f0.iter().map(|f| f * h).collect();
        d[0] = y0;
        Integrator {
            p,
            d,
            order: 1,
            h,
            t: 0.0,
            equal_steps: 0,
            newton_tol: (10.0 * f64::EPSILON / p.rtol).max(0.03f64.min(p.rtol.sqrt())),
            lu: NewtonMatrix::default(),
            lu_c: f64::NAN,
            lu_age: 0,
            jac: BlockJacobian::default(),
            rejected: 0,
            f: vec![Vec2::zeros(); n],
            dy: vec![Vec2::zeros(); n],
        }
    }

    fn rescale(&mut self, factor: f64) {
        change_d(&mut self.d, self.order, factor);
        self.h *= factor;
        self.equal_steps = 0;
    }

    /// Factorises `I − c J` with a fresh Jacobian at `y`.
    fn factor(&mut self, flow: &mut Flow, y: &[Vec2], c: f64) -> bool {
        flow.jacobian(y, &mut self.jac);
        let pinned = flow.sys.pinned.as_deref();
        let pairs = &flow.sys.neighbours.candidates().pairs;
        self.lu_c = c;
        self.lu_age = 0;
        self.lu.factor(c, &self.jac, pairs, pinned).is_ok()
    }

    /// The simplified Newton iteration of one implicit step from `y_pred`: `(converged,
    /// iterations, y_new, d = y_new − y_pred)` as scipy's `solve_bdf_system`.
    fn newton(
        &mut self,
        flow: &mut Flow,
        y_pred: &[Vec2],
        psi: &[Vec2],
        c: f64,
    ) -> (bool, usize, Vec<Vec2>, Vec<Vec2>) {
        let (rtol, atol) = (self.p.rtol, self.p.atol);
        let mut y = y_pred.to_vec();
        let mut d = vec![Vec2::zeros(); y.len()];
        let mut old_norm: Option<f64> = None;
        for k in 0..NEWTON_MAXITER {
            let mut f = std::mem::take(&mut self.f);
            let finite = flow.force(&y, &mut f);
            self.f = f;
            if !finite {
                return (false, k + 1, y, d);
            }
            for (((dy, f), p), dd) in self.dy.iter_mut().zip(&self.f).zip(psi).zip(&d) {
                *dy = f * c - p - dd;
            }
            self.lu.solve(&mut self.dy);
            // a matrix of c' = lu_c for this c: the stiff modes' corrections come out c/c'
            // times too large, the others right; 2/(1 + c/c') splits the difference (CVODE)
            let ratio = c / self.lu_c;
            if ratio != 1.0 {
                let s = 2.0 / (1.0 + ratio);
                self.dy.iter_mut().for_each(|v| *v *= s);
            }
            let dy_norm = scaled_norm(&self.dy, y_pred, rtol, atol);
            let rate = old_norm.map(|o| dy_norm / o);
            if let Some(r) = rate {
                let left = (NEWTON_MAXITER - k) as i32;
                if r >= 1.0 || r.powi(left) / (1.0 - r) * dy_norm > self.newton_tol {
                    return (false, k + 1, y, d);
                }
            }
            for ((y, d), dy) in y.iter_mut().zip(d.iter_mut()).zip(&self.dy) {
                *y += dy;
                *d += dy;
            }
            if dy_norm == 0.0 || rate.is_some_and(|r| r / (1.0 - r) * dy_norm < self.newton_tol) {
                return (true, k + 1, y, d);
            }
            old_norm = Some(dy_norm);
        }
        (false, NEWTON_MAXITER, y, d)
    }

    /// One accepted step (rejected trials retried at smaller steps), then the order and step
    /// of the next one.
    fn step(&mut self, flow: &mut Flow) -> std::result::Result<(), TooSmall> {
        let q = self.order;
        let (d, safety, y_new) = loop {
            let min_step = 10.0 * (self.t.next_up() - self.t);
            if self.h < min_step {
                return Err(TooSmall);
            }
            let y_pred: Vec<Vec2> = (0..self.d[0].len())
                .map(|c| (0..=q).map(|k| self.d[k][c]).sum())
                .collect();
            let psi: Vec<Vec2> = (0..self.d[0].len())
                .map(|c| (1..=q).map(|k| self.d[k][c] * gamma(k)).sum::<Vec2>() / alpha(q))
                .collect();
            let c = self.h / alpha(q);
            // an LU held from an earlier step is tried first while its c is within
            // REUSE_RATIO of this one and it is younger than REUSE_STEPS; a fresh one when
            // Newton fails with it
            let fresh = !self.lu.is_factored()
                || (c / self.lu_c - 1.0).abs() > REUSE_RATIO
                || self.lu_age >= REUSE_STEPS;
            if fresh && !self.factor(flow, &y_pred, c) {
                self.reject(0.5);
                continue;
            }
            let (mut converged, mut n_iter, mut y_new, mut d) = self.newton(flow, &y_pred, &psi, c);
            if !converged && !fresh {
                if !self.factor(flow, &y_pred, c) {
                    self.reject(0.5);
                    continue;
                }
                (converged, n_iter, y_new, d) = self.newton(flow, &y_pred, &psi, c);
            }
            if !converged {
                self.reject(0.5);
                continue;
            }
            let safety =
                0.9 * (2 * NEWTON_MAXITER + 1) as f64 / (2 * NEWTON_MAXITER + n_iter) as f64;
            let err: Vec<Vec2> = d.iter().map(|v| v * error_const(q)).collect();
            let err_norm = scaled_norm(&err, &y_new, self.p.rtol, self.p.atol);
            if err_norm > 1.0 {
                let factor = MIN_FACTOR.max(safety * err_norm.powf(-1.0 / (q + 1) as f64));
                self.rejected += 1;
                self.rescale(factor);
                continue;
            }
            break (d, safety, y_new);
        };
        self.accept(d, safety, &y_new);
        Ok(())
    }

    /// A rejected trial (Newton failed or the matrix is singular): a smaller step, a new LU.
    fn reject(&mut self, factor: f64) {
        self.rejected += 1;
        self.rescale(factor);
        self.lu.forget();
    }

    /// Updates the differences with the accepted `d` and chooses the next order and step
    /// (scipy's rule: the order among q − 1, q, q + 1 allowing the largest step).
    fn accept(&mut self, d: Vec<Vec2>, safety: f64, y_new: &[Vec2]) {
        let q = self.order;
        self.t += self.h;
        self.equal_steps += 1;
        self.lu_age += 1;
        // D^{q+2} = d − D^{q+1}, D^{q+1} = d, D^k += D^{k+1} for k = q … 0
        let (low, high) = self.d.split_at_mut(q + 2);
        for ((top, next), dc) in high[0].iter_mut().zip(low[q + 1].iter_mut()).zip(&d) {
            *top = dc - *next;
            *next = *dc;
        }
        for k in (0..=q).rev() {
            let (lo, hi) = self.d.split_at_mut(k + 1);
            for (a, b) in lo[k].iter_mut().zip(&hi[0]) {
                *a += b;
            }
        }
        if self.equal_steps < q + 1 {
            return;
        }
        let (rtol, atol) = (self.p.rtol, self.p.atol);
        let norm_of = |k: usize, c: f64| -> f64 {
            let e: Vec<Vec2> = self.d[k].iter().map(|v| v * c).collect();
            scaled_norm(&e, y_new, rtol, atol)
        };
        let err_m = if q > 1 {
            norm_of(q, error_const(q - 1))
        } else {
            f64::INFINITY
        };
        let err = {
            let e: Vec<Vec2> = d.iter().map(|v| v * error_const(q)).collect();
            scaled_norm(&e, y_new, rtol, atol)
        };
        let err_p = if q < MAX_ORDER {
            norm_of(q + 2, error_const(q + 1))
        } else {
            f64::INFINITY
        };
        let factors = [
            err_m.powf(-1.0 / q as f64),
            err.powf(-1.0 / (q + 1) as f64),
            err_p.powf(-1.0 / (q + 2) as f64),
        ];
        let (best, &fmax) = factors
            .iter()
            .enumerate()
            .fold(
                (0, &f64::NEG_INFINITY),
                |acc, x| if *x.1 > *acc.1 { x } else { acc },
            );
        self.order = q + best - 1;
        let factor = MAX_FACTOR.min(safety * fmax);
        self.rescale(factor);
    }
}
