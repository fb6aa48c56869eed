//! The bench states of `benches/engine.rs` and `isojam bench --vs lammps`, relaxed once each
//! with a fingerprint of the result: a short run to profile (`valgrind --tool=callgrind`,
//! whose instruction counts do not depend on the machine's load) and to check that a change
//! of the force loop keeps the bits.
//!
//! `cargo run --release --example fire_profile -- [N] [perturb|ring|both]` (default 6700,
//! perturb). The packing is the bench's fixture under `target/bench-fixtures/N{N}`, made on
//! first use. Prints, per relaxation: iterations, termination, energy, pressure and max|F| (as
//! `{:e}` and as bits) and an FNV-1a hash of every final position's bits.

use isojam::contact::Law;
use isojam::experiments::response::{respond, ResponseSpec};
use isojam::geometry::Vec2;
use isojam::minimise::{Criteria, Fire, FireParams, NoExternal, Relaxer, System, Tolerance};
use isojam::packing::{generate, Packing, PackingSpec, Target};
use std::path::PathBuf;

fn fixture(n: usize) -> Packing {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("target/bench-fixtures/N{n}"));
    if let Ok(p) = isojam::packing::read_packing(&dir) {
        return p;
    }
    let target = isojam::packing::dphi::pressure_for(Law::Hertz, 0.03).unwrap();
    let p = generate(
        &PackingSpec::new(n, Law::Hertz, Target::Pressure(target)),
        &mut (),
    )
    .unwrap();
    isojam::packing::write_packing(&dir, &p).unwrap();
    p
}

/// FNV-1a over the bits of every coordinate.
fn hash(pos: &[Vec2]) -> u64 {
    let mut h = 0xcbf29ce484222325u64;
    for b in pos
        .iter()
        .flat_map(|p| [p.x, p.y])
        .flat_map(|v| v.to_bits().to_le_bytes())
    {
        h = (h ^ b as u64).wrapping_mul(0x100000001b3);
    }
    h
}

/// CPU time of this thread in seconds (`/proc/thread-self/schedstat`, Linux), which a loaded
/// machine distorts far less than wall time; `None` elsewhere.
fn cpu_seconds() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    Some(s.split_whitespace().next()?.parse::<f64>().ok()? * 1e-9)
}

fn report(what: &str, iterations: usize, termination: &str, sys: &mut System) {
    let e = sys.evaluate(&mut NoExternal);
    let pressure = e.summary.pair_virial / (2.0 * sys.field.arena.area());
    println!(
        "{what}: {iterations} iterations ({termination}), energy {:e} ({:#x}), pressure {:e} \
         ({:#x}), max|F| (unforced) {:e} ({:#x}), positions {:#018x}",
        e.summary.energy,
        e.summary.energy.to_bits(),
        pressure,
        pressure.to_bits(),
        e.max_force,
        e.max_force.to_bits(),
        hash(&sys.disks.pos)
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n = args.get(1).map_or(6700, |s| s.parse().expect("N"));
    let mode = args.get(2).map_or("perturb", String::as_str);
    let p = fixture(n);
    if mode == "perturb" || mode == "both" {
        // the state of benches/engine.rs's fire_relax
        let mut sys = System::new(p.field(), p.disks.clone());
        for (i, x) in sys.disks.pos.iter_mut().enumerate() {
            let a = i as f64 * 2.399963;
            *x += Vec2::new(a.cos(), a.sin()) * 0.002;
        }
        let criteria = Criteria {
            tolerance: Tolerance::Absolute(1e-10),
            ..Criteria::default()
        };
        let fire = Fire::new(FireParams::default(), criteria).unwrap();
        let (t0, c0) = (std::time::Instant::now(), cpu_seconds());
        let r = fire.relax(&mut sys, &mut NoExternal, &mut ());
        let secs = t0.elapsed().as_secs_f64();
        let cpu = cpu_seconds().zip(c0).map(|(c1, c0)| c1 - c0);
        report("perturb", r.iterations, r.termination.name(), &mut sys);
        let ns = |s: f64| 1e9 * s / (r.iterations as f64 * n as f64);
        println!(
            "perturb: {secs:.3} s, {:.1} ns per disk-step; CPU {:.1} ns per disk-step",
            ns(secs),
            cpu.map_or(f64::NAN, ns)
        );
    }
    if mode == "ring" || mode == "both" {
        // the ring relaxation of `isojam bench --vs lammps`
        let mut spec = ResponseSpec::new(p.meta.spec.law, p.arena.r_out() / 2.0, 0.0, 1e-5);
        spec.unload = false;
        let (r, mut state) = respond(&p, &spec).unwrap();
        println!(
            "ring: sigma_l {:?}",
            serde_json::to_string(&r.stress).unwrap()
        );
        let t = state.relaxation.termination.name();
        report("ring", r.relaxation.iterations, t, &mut state.system);
    }
}
