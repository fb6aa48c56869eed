const N: usize = 6700;
use isojam::contact::Law;
use isojam::minimise::*;
use isojam::packing::*;
struct Obs {
    n: usize,
    last_e: f64,
    last_f: f64,
}
impl Observer for Obs {
    fn observe(&mut self, _iter: usize, e: &Evaluation, _dt: f64) {
        self.n += 1;
        self.last_e = e.summary.energy;
        self.last_f = e.max_force / e.summary.mean_contact_force().max(1e-300);
    }
}
fn main() {
    let seed: u64 = std::env::args().nth(1).unwrap().parse().unwrap();
    let mut spec = PackingSpec::new(N, Law::Hertz, Target::Dphi(0.01));
    spec.seed = seed;
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(seed);
    let (d, a) = initial::random_state(N, 0.8, Default::default(), &mut rng).unwrap();
    let mut sys = System::new(
        isojam::contact::ForceField {
            law: Law::Hertz,
            arena: a,
        },
        d,
    );
    // replicate the search with printing
    let search = spec.search;
    let fire = Fire::new(
        spec.fire,
        Criteria {
            tolerance: Tolerance::Relative(search.probe_tolerance),
            energy_floor: Some(search.energy_floor),
            ..Criteria::default()
        },
    )
    .unwrap();
    let (mut lo, mut hi) = (None::<f64>, None::<f64>);
    let mut phi = 0.8;
    loop {
        set_packing_fraction(&mut sys, phi).unwrap();
        let mut o = Obs {
            n: 0,
            last_e: 0.0,
            last_f: 0.0,
        };
        let r = fire.relax(&mut sys, &mut NoExternal, &mut o);
        let jammed = r.termination == Termination::Converged && r.energy / N as f64 >= 1e-16;
        println!(
            "phi {phi:.6} {:?} iters {} E/N {:.3e} jammed {jammed}",
            r.termination,
            r.iterations,
            r.energy / N as f64
        );
        if jammed {
            hi = Some(phi)
        } else {
            lo = Some(phi)
        }
        phi = match (lo, hi) {
            (Some(l), Some(h)) if h - l < 1e-5 => break,
            (Some(l), Some(h)) => 0.5 * (l + h),
            (None, Some(h)) => h - 0.01,
            (Some(l), None) => l + 0.01,
            _ => unreachable!(),
        };
    }
}
