//! The overdamped reference against FIRE on the same start state, back to back: the cost of
//! one loaded ring relaxation each (Eq. A1, membership frozen at the start, the spec's force
//! tolerance) and how far apart their end states are.
//!
//! `cargo run --release --example overdamped_cost -- PACKING R_IN F2[,F2…] [tight]`
//!
//! Prints one markdown row per amplitude: FIRE's seconds and iterations; the overdamped
//! flow's seconds, accepted and rejected steps, force evaluations, numeric and symbolic LU
//! factorisations; their ratio; P_b and S_b of each; the largest distance between the two end
//! positions of a disk (over the initial non-rattlers, and over all); load-bearing contacts
//! (`isojam::observables::load_bearing`) in one end state and not the other. With `tight`, the same
//! for the overdamped flow at its default tolerances against rtol, atol ÷ 10.

use isojam::experiments::response::{initial_state, ResponseSpec};
use isojam::forcing::{EdgeRule, RingForcing};
use isojam::geometry::Vec2;
use isojam::minimise::{
    Criteria, Fire, Overdamped, OverdampedParams, OverdampedStats, Relaxation, Relaxer, System,
};
use isojam::observables::load_bearing;
use isojam::observables::ring_response::measure;
use isojam::packing::Packing;
use std::collections::BTreeSet;
use std::time::Instant;

/// The end state of one relaxation and what it cost.
struct End {
    sys: System,
    ring: RingForcing,
    relaxation: Relaxation,
    seconds: f64,
    stats: Option<OverdampedStats>,
}

fn run(packing: &Packing, spec: &ResponseSpec, od: Option<OverdampedParams>) -> End {
    let mut sys = System::new(packing.field(), packing.disks.clone());
    let mut ring = RingForcing::new(
        spec.r_in,
        spec.f0,
        spec.f2,
        EdgeRule::Frozen,
        &sys.disks.pos,
    )
    .unwrap();
    let criteria = Criteria {
        tolerance: spec.ftol,
        max_iterations: spec.max_iterations,
        stagnation_window: spec.stagnation_window,
        ..Criteria::default()
    };
    let start = Instant::now();
    let (relaxation, stats) = match od {
        None => {
            let fire = Fire::new(spec.fire, criteria).unwrap();
            (fire.relax(&mut sys, &mut ring, &mut ()), None)
        }
        Some(p) => {
            let (r, s) =
                Overdamped::new(p, criteria)
                    .unwrap()
                    .relax_counted(&mut sys, &mut ring, &mut ());
            (r, Some(s))
        }
    };
    End {
        sys,
        ring,
        relaxation,
        seconds: start.elapsed().as_secs_f64(),
        stats,
    }
}

/// `(P_b, S_b)` of an end state and its contacts.
fn measured(
    packing: &Packing,
    spec: &ResponseSpec,
    end: &mut End,
) -> ((f64, f64), BTreeSet<(usize, i64)>) {
    let init = initial_state(packing);
    let applied = end.ring.applied(&end.sys.disks.pos);
    let contacts = end.sys.contacts();
    let set = load_bearing(end.sys.disks.len(), &contacts, end.relaxation.threshold);
    let m = measure(
        &init,
        &end.sys.disks,
        contacts,
        &applied,
        &spec.shells(packing.arena.r_out()),
    );
    ((m.boundary.p, m.boundary.s), set)
}

/// Overlap of contact `(i, j)` in `sys` (negative: a gap), `j = -1` the wall.
fn overlap(sys: &System, (i, j): (usize, i64)) -> f64 {
    let d = &sys.disks;
    if j < 0 {
        d.pos[i].norm() + d.radius[i] - sys.field.arena.radius
    } else {
        let j = j as usize;
        d.radius[i] + d.radius[j] - (d.pos[i] - d.pos[j]).norm()
    }
}

fn row(packing: &Packing, spec: &ResponseSpec, a: &mut End, b: &mut End) {
    let (sa, ca) = measured(packing, spec, a);
    let (sb, cb) = measured(packing, spec, b);
    let rattler = initial_state(packing).rattler;
    let gaps: Vec<f64> = a
        .sys
        .disks
        .pos
        .iter()
        .zip(&b.sys.disks.pos)
        .map(|(x, y): (&Vec2, &Vec2)| (x - y).norm())
        .collect();
    let gap = gaps.iter().cloned().fold(0.0, f64::max);
    let gap_network = gaps
        .iter()
        .zip(&rattler)
        .filter(|(_, &r)| !r)
        .map(|(g, _)| *g)
        .fold(0.0, f64::max);
    for &c in ca.symmetric_difference(&cb).take(6) {
        eprintln!(
            "  contact {c:?}: overlap {:.3e} / {:.3e}, rattlers {} {}",
            overlap(&a.sys, c),
            overlap(&b.sys, c),
            rattler[c.0],
            c.1 >= 0 && rattler[c.1 as usize]
        );
    }
    let s = b.stats.unwrap_or_default();
    println!(
        "| {} | {:e} | {:.3} s, {} it ({}) | {:.2} s, {} steps ({} rejected), {} evals, {} LU, {} symbolic ({}) | {:.1}× | {:.4e} / {:.4e} | {:.4e} / {:.4e} | {:.1e} D ({:.1e} D) | {} | {:.1e}, {:.1e} |",
        packing.disks.len(),
        spec.f2,
        a.seconds,
        a.relaxation.iterations,
        a.relaxation.termination,
        b.seconds,
        s.steps,
        s.rejected,
        s.evaluations,
        s.factorisations,
        s.symbolic,
        b.relaxation.termination,
        b.seconds / a.seconds,
        sa.0,
        sb.0,
        sa.1,
        sb.1,
        gap_network,
        gap,
        ca.symmetric_difference(&cb).count(),
        (sa.0 - sb.0).abs() / sa.0.abs().max(sa.1.abs()),
        (sa.1 - sb.1).abs() / sa.0.abs().max(sa.1.abs()),
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 4 {
        eprintln!("usage: overdamped_cost PACKING R_IN F2[,F2…] [tight]");
        std::process::exit(2);
    }
    let packing = isojam::packing::read_packing(std::path::Path::new(&args[1])).unwrap();
    let r_in: f64 = args[2].parse().unwrap();
    let tight = args.get(4).is_some_and(|a| a == "tight");
    println!("| N | f2 | FIRE | overdamped | ratio | P_b (FIRE / OD) | S_b (FIRE / OD) | gap (non-rattlers; all) | contacts differing | ΔP_b, ΔS_b |");
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for f2 in args[3].split(',') {
        let spec = ResponseSpec::new(packing.meta.spec.law, r_in, 0.0, f2.parse().unwrap());
        let od = OverdampedParams::default();
        let mut first = if tight {
            run(&packing, &spec, Some(od))
        } else {
            run(&packing, &spec, None)
        };
        let second = if tight { od.tightened() } else { od };
        let mut b = run(&packing, &spec, Some(second));
        row(&packing, &spec, &mut first, &mut b);
    }
}
