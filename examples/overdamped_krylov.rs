//! The linear solve of the overdamped flow's implicit steps, direct against Krylov: on the
//! Newton matrices `A = I − c J` of one relaxation, faer's sparse LU (factorisation and one
//! solve) against restarted GMRES(50) with a block-Jacobi preconditioner (the 2×2 diagonal
//! blocks of `A` inverted), to a relative residual of 1e-8 (what the simplified Newton
//! iteration needs at rtol = 1e-6).
//!
//! `cargo run --release --example overdamped_krylov -- PACKING R_IN F2`
//!
//! Relaxes once (the ring frozen at the start) recording the step sizes, then at the final
//! state's Jacobian times `c = h/α_1` for the smallest, median and largest accepted step,
//! prints one row per `c`: LU seconds; GMRES iterations and seconds (or "no convergence" after
//! 2000 iterations).

use isojam::contact::{BlockJacobian, Mat2};
use isojam::experiments::response::ResponseSpec;
use isojam::forcing::{EdgeRule, RingForcing};
use isojam::geometry::Vec2;
use isojam::minimise::overdamped::newton::NewtonMatrix;
use isojam::minimise::{
    Criteria, Evaluation, ExternalForce, Observer, Overdamped, OverdampedParams, System,
};
use std::time::Instant;

struct Steps(Vec<f64>);

impl Observer for Steps {
    fn observe(&mut self, _iter: usize, _e: &Evaluation, dt: f64) {
        self.0.push(dt);
    }
}

/// `y = A x = x − c J x` on the blocks.
fn apply(jac: &BlockJacobian, pairs: &[(u32, u32)], c: f64, x: &[Vec2], y: &mut [Vec2]) {
    for ((y, x), d) in y.iter_mut().zip(x).zip(&jac.diag) {
        *y = x - (d * x) * c;
    }
    for (&(i, j), k) in pairs.iter().zip(&jac.pair) {
        let (i, j) = (i as usize, j as usize);
        // off-diagonal blocks of J are −K
        let (xi, xj) = (x[i], x[j]);
        y[i] += (k * xj) * c;
        y[j] += (k * xi) * c;
    }
}

fn dot(a: &[Vec2], b: &[Vec2]) -> f64 {
    a.iter().zip(b).map(|(p, q)| p.dot(q)).sum()
}

/// Right-preconditioned GMRES(m): iterations to `‖b − A x‖ ≤ tol ‖b‖`, or `None`.
fn gmres(
    jac: &BlockJacobian,
    pairs: &[(u32, u32)],
    c: f64,
    b: &[Vec2],
    tol: f64,
    m: usize,
    max_iter: usize,
) -> Option<usize> {
    let n = b.len();
    let inv: Vec<Mat2> = jac
        .diag
        .iter()
        .map(|d| (Mat2::identity() - d * c).try_inverse().unwrap())
        .collect();
    let precond = |v: &[Vec2]| -> Vec<Vec2> { v.iter().zip(&inv).map(|(v, m)| m * v).collect() };
    let bnorm = dot(b, b).sqrt();
    let mut x = vec![Vec2::zeros(); n];
    let mut total = 0;
    let mut r = b.to_vec();
    let mut ax = vec![Vec2::zeros(); n];
    while total < max_iter {
        let beta = dot(&r, &r).sqrt();
        if beta <= tol * bnorm {
            return Some(total);
        }
        let mut v: Vec<Vec<Vec2>> = vec![r.iter().map(|e| e / beta).collect()];
        let mut z: Vec<Vec<Vec2>> = Vec::new();
        let mut h = vec![vec![0.0; m]; m + 1];
        let (mut cs, mut sn, mut g) = (vec![0.0; m], vec![0.0; m], vec![0.0; m + 1]);
        g[0] = beta;
        let mut k_used = 0;
        for k in 0..m {
            let zk = precond(&v[k]);
            let mut w = vec![Vec2::zeros(); n];
            apply(jac, pairs, c, &zk, &mut w);
            z.push(zk);
            for (i, vi) in v.iter().enumerate() {
                h[i][k] = dot(&w, vi);
                for (a, b) in w.iter_mut().zip(vi) {
                    *a -= b * h[i][k];
                }
            }
            h[k + 1][k] = dot(&w, &w).sqrt();
            for i in 0..k {
                let t = cs[i] * h[i][k] + sn[i] * h[i + 1][k];
                h[i + 1][k] = -sn[i] * h[i][k] + cs[i] * h[i + 1][k];
                h[i][k] = t;
            }
            let den = (h[k][k] * h[k][k] + h[k + 1][k] * h[k + 1][k]).sqrt();
            cs[k] = h[k][k] / den;
            sn[k] = h[k + 1][k] / den;
            h[k][k] = den;
            g[k + 1] = -sn[k] * g[k];
            g[k] *= cs[k];
            v.push(w.iter().map(|e| e / h[k + 1][k]).collect());
            k_used = k + 1;
            total += 1;
            if g[k + 1].abs() <= tol * bnorm {
                break;
            }
        }
        // back substitution and the update x += Z y
        let mut y = vec![0.0; k_used];
        for i in (0..k_used).rev() {
            y[i] = (g[i] - (i + 1..k_used).map(|j| h[i][j] * y[j]).sum::<f64>()) / h[i][i];
        }
        for (zi, yi) in z.iter().zip(&y) {
            for (a, b) in x.iter_mut().zip(zi) {
                *a += b * *yi;
            }
        }
        apply(jac, pairs, c, &x, &mut ax);
        r = b.iter().zip(&ax).map(|(b, a)| b - a).collect();
    }
    None
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let packing = isojam::packing::read_packing(std::path::Path::new(&args[1])).unwrap();
    let r_in: f64 = args[2].parse().unwrap();
    let f2: f64 = args[3].parse().unwrap();
    let spec = ResponseSpec::new(packing.meta.spec.law, r_in, 0.0, f2);
    let mut sys = System::new(packing.field(), packing.disks.clone());
    let mut ring = RingForcing::new(r_in, 0.0, f2, EdgeRule::Frozen, &sys.disks.pos).unwrap();
    let criteria = Criteria {
        tolerance: spec.ftol,
        ..Criteria::default()
    };
    let mut steps = Steps(Vec::new());
    let od = Overdamped::new(OverdampedParams::default(), criteria).unwrap();
    let (r, _) = od.relax_counted(&mut sys, &mut ring, &mut steps);
    eprintln!("{} steps, {}", r.iterations, r.termination);
    let mut h = steps.0.clone();
    h.sort_by(f64::total_cmp);
    let mut jac = BlockJacobian::default();
    sys.neighbours.ensure(&sys.disks, sys.field.arena.radius);
    sys.field
        .jacobian(&sys.disks, sys.neighbours.candidates(), &mut jac);
    ring.add_jacobian(&sys.disks.pos, &mut jac.diag);
    let pairs = sys.neighbours.candidates().pairs.clone();
    let b: Vec<Vec2> = sys
        .forces
        .iter()
        .map(|f| f * 1e9 + Vec2::new(1.0, -0.5))
        .collect();
    println!("| N | c | LU (factor + solve) | GMRES(50), block-Jacobi, 1e-8 |");
    println!("| --- | --- | --- | --- |");
    let negative = std::env::var("NEG_C").is_ok();
    for hh in [h[0], h[h.len() / 2], h[h.len() - 1]] {
        let c = if negative { -hh / 1.185 } else { hh / 1.185 };
        let t = Instant::now();
        let mut lu = NewtonMatrix::default();
        lu.factor(c, &jac, &pairs, None).unwrap();
        let symbolic_and_numeric = t.elapsed().as_secs_f64();
        let t = Instant::now();
        lu.factor(c, &jac, &pairs, None).unwrap();
        let mut x = b.clone();
        lu.solve(&mut x);
        let lu_seconds = t.elapsed().as_secs_f64();
        eprintln!("symbolic + numeric {symbolic_and_numeric:.4} s");
        let t = Instant::now();
        let it = gmres(&jac, &pairs, c, &b, 1e-8, 50, 2000);
        let gs = t.elapsed().as_secs_f64();
        println!(
            "| {} | {c:.2e} | {lu_seconds:.4} s | {} |",
            sys.disks.len(),
            match it {
                Some(k) => format!("{k} iterations, {gs:.3} s"),
                None => format!("no convergence in 2000 iterations, {gs:.3} s"),
            }
        );
    }
}
