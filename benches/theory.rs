//! Theory benchmarks: α (target ≤ 1 µs), a 200-point closed-form flow curve (≤ 10 ms), the
//! time-dependent solver to steady state at its default resolution (≤ 2 s per point).

use criterion::{criterion_group, criterion_main, Criterion};
use isojam::theory::continuum::{self, PoissonMode, PowerLaw};
use isojam::theory::hebraud_lequeux::{flow, time_solver};
use std::hint::black_box;
use std::time::Duration;

fn bench_alpha(c: &mut Criterion) {
    let law = PowerLaw::HERTZ;
    c.bench_function("alpha_hertz", |b| {
        b.iter(|| {
            continuum::alpha(
                black_box(&law),
                black_box(0.01),
                black_box(16.0),
                PoissonMode::Exact,
            )
            .unwrap()
        })
    });
}

fn bench_flow(c: &mut Criterion) {
    c.bench_function("hl_flow_curve_200", |b| {
        b.iter(|| {
            flow::flow_curve(black_box(0.3), black_box(1.0), 1e-8, 1.0, 200, None, None).unwrap()
        })
    });
}

fn bench_time_solver(c: &mut Criterion) {
    let mut g = c.benchmark_group("hl_time_solver");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(10))
        .warm_up_time(Duration::from_secs(1));
    let opts = time_solver::Options::default();
    g.bench_function("default_resolution_a0.3_b1_gdot0.01", |b| {
        b.iter(|| time_solver::solve_steady(0.3, 1.0, black_box(0.01), &opts, false).unwrap())
    });
    g.bench_function("default_resolution_a1_b0_gdot0.1", |b| {
        b.iter(|| time_solver::solve_steady(1.0, 0.0, black_box(0.1), &opts, false).unwrap())
    });
    g.finish();
}

criterion_group! {
    name = fast;
    config = Criterion::default().measurement_time(Duration::from_secs(2)).warm_up_time(Duration::from_millis(500));
    targets = bench_alpha, bench_flow
}
criterion_group!(slow, bench_time_solver);
criterion_main!(fast, slow);
