//! Engine benchmarks: one force evaluation and a full FIRE relaxation after a perturbation,
//! at N = 700 and 6700, and one annealed packing at N = 1700 (Hertz, the paper's P_init for
//! Δφ = 0.03). Fixture packings are generated once and cached under target/bench-fixtures/.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use isojam::contact::Law;
use isojam::geometry::Vec2;
use isojam::minimise::Relaxer;
use isojam::minimise::{Criteria, Fire, FireParams, NoExternal, System, Tolerance};
use isojam::packing::{generate, Packing, PackingSpec, Target};
use std::hint::black_box;
use std::path::PathBuf;

fn fixture(n: usize) -> Packing {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("target/bench-fixtures/N{n}"));
    if let Ok(p) = isojam::packing::read_packing(&dir) {
        return p;
    }
    let p = generate(
        &PackingSpec::new(
            n,
            Law::Hertz,
            Target::Pressure(isojam::packing::dphi::pressure_for(Law::Hertz, 0.03).unwrap()),
        ),
        &mut (),
    )
    .unwrap();
    isojam::packing::write_packing(&dir, &p).unwrap();
    p
}

fn system(p: &Packing) -> System {
    System::new(p.field(), p.disks.clone())
}

/// Displaces every disk by 0.002 D in a deterministic direction.
fn perturb(sys: &mut System) {
    for (i, x) in sys.disks.pos.iter_mut().enumerate() {
        let a = i as f64 * 2.399963;
        *x += Vec2::new(a.cos(), a.sin()) * 0.002;
    }
}

fn benches(c: &mut Criterion) {
    for n in [700usize, 6700] {
        let p = fixture(n);
        let mut g = c.benchmark_group("forces");
        let mut sys = system(&p);
        g.bench_function(format!("N={n}"), |b| {
            b.iter(|| black_box(sys.evaluate(&mut NoExternal)))
        });
        g.finish();

        let fire = Fire::new(
            FireParams::default(),
            Criteria {
                tolerance: Tolerance::Absolute(1e-10),
                ..Criteria::default()
            },
        )
        .unwrap();
        let mut probe = system(&p);
        perturb(&mut probe);
        let t0 = std::time::Instant::now();
        let r = fire.relax(&mut probe, &mut NoExternal, &mut ());
        let secs = t0.elapsed().as_secs_f64();
        eprintln!(
            "fire_relax/N={n}: {:?} in {} iterations, {:.3} s, {:.1} ns per disk-step",
            r.termination,
            r.iterations,
            secs,
            1e9 * secs / (r.iterations as f64 * n as f64)
        );
        let mut g = c.benchmark_group("fire_relax");
        g.sample_size(10);
        g.bench_function(format!("N={n}"), |b| {
            b.iter_batched(
                || {
                    let mut s = system(&p);
                    perturb(&mut s);
                    s
                },
                |mut s| black_box(fire.relax(&mut s, &mut NoExternal, &mut ())),
                BatchSize::LargeInput,
            )
        });
        g.finish();
    }
}

/// The paper's protocol end to end: one annealed 1700-disk packing at the P_init of Δφ = 0.03
/// (`isojam pack-cost` times the larger sizes once each).
fn packing(c: &mut Criterion) {
    let mut spec = PackingSpec::new(
        1700,
        Law::Hertz,
        Target::Pressure(isojam::packing::dphi::pressure_for(Law::Hertz, 0.03).unwrap()),
    );
    spec.protocol = isojam::packing::Protocol::Anneal;
    let mut g = c.benchmark_group("pack");
    g.sample_size(10);
    g.bench_function("N=1700", |b| {
        b.iter(|| black_box(generate(&spec, &mut ()).unwrap()))
    });
    g.finish();
}

criterion_group!(engine, benches, packing);
criterion_main!(engine);
