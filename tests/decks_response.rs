//! The ring experiment on LAMMPS against isojam (reference set (c), LAMMPS 29 Sep 2021, see
//! reference/PROVENANCE.json): the 700-disk reference packing, r_in = 7 (r_out/r_in ≈ 2),
//! dipolar and isotropic forcing of amplitude 1e-5 and 3e-5 of both signs, both engines' FIRE
//! stopped at max|F| < 1e-9 × the mean contact force, final states measured with the same
//! observables.
//!
//! Each pair is classified as `isojam crosscheck` classifies one: the same minimum when P_b and
//! S_b agree within 1e-3 relative or 1e-9 absolute ([`same_values`]), another minimum
//! otherwise. In a shared minimum both relaxations stop within ~1e-12 of force balance on a
//! response of ~1e-5, so the states agree far better than that (≤ 5e-6 relative, measured
//! 2026-12-21 and 2026-12-23). At 3e-5 this quenched packing rearranges (plastic events, the
//! issue's 2e-5–5e-5 onset), and there the two FIRE trajectories can end in different minima:
//! a different minimum is a finding, listed in [`DIFFERENT_MINIMA`] with what was measured, not
//! a tolerance to widen. The test fails when any pair changes class (a listed pair that now
//! agrees, or another that parts): compare with a fresh `isojam reference regenerate` and the
//! crosscheck before editing the list.

use isojam::decks::reference::{response_spec, response_sweep, RESPONSE_AMPLITUDES, RESPONSE_FTOL};
use isojam::decks::response::{lammps_response, ring_deck};
use isojam::experiments::crosscheck::same_values;
use isojam::experiments::response::respond;
use isojam::minimise::Relaxer;
use isojam::minimise::Tolerance;
use isojam::packing::Packing;
use std::path::Path;

mod common;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn reference_packing() -> Packing {
    isojam::packing::read_packing(&root().join("reference/packing_700")).unwrap()
}

/// One row of reference/lammps_response_700.csv: (kind, f0, f2, p_b, s_b, p_l, s_l).
fn reference_rows() -> Vec<(String, f64, f64, f64, f64, f64, f64)> {
    let mut rdr = csv::Reader::from_path(root().join("reference/lammps_response_700.csv")).unwrap();
    let h = rdr.headers().unwrap().clone();
    let col = |n: &str| h.iter().position(|x| x == n).unwrap();
    let (f0, f2, pl, sl, pb, sb) = (
        col("f0"),
        col("f2"),
        col("p_l"),
        col("s_l"),
        col("p_b"),
        col("s_b"),
    );
    rdr.records()
        .map(|r| {
            let r = r.unwrap();
            let v = |k: usize| r[k].parse::<f64>().unwrap();
            (r[0].to_string(), v(f0), v(f2), v(pb), v(sb), v(pl), v(sl))
        })
        .collect()
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The pairs of set (c) that end in different minima (kind, f0, f2), measured on the
/// reference packing regenerated 2026-12-23 (φ_J 0.831094): isotropic f0 = +3e-5, where
/// isojam's FIRE ends at P_b = 8.7e-6 and LAMMPS's at 2.45e-5 (the packing made on 2026-12-14
/// had both in one minimum).
const DIFFERENT_MINIMA: [(&str, f64, f64); 1] = [("isotropic", 3e-5, 0.0)];

#[test]
fn reference_ring_responses_match_lammps() {
    let p = reference_packing();
    let threshold = RESPONSE_FTOL * p.mean_contact_force();
    let rows = reference_rows();
    assert_eq!(rows.len(), response_sweep().len());
    let mut different = Vec::new();
    for (kind, f0, f2, pb, sb, pl, sl) in rows {
        let mut spec = response_spec(f0, f2);
        spec.ftol = Tolerance::Absolute(threshold);
        let (r, _) = respond(&p, &spec).unwrap();
        assert!(
            r.converged(),
            "{kind} f0 {f0:e} f2 {f2:e}: {:?}",
            r.relaxation
        );
        let (ep, es) = (relative(r.stress.p_b, pb), relative(r.stress.s_b, sb));
        let same = same_values(r.stress.p_b, pb) && same_values(r.stress.s_b, sb);
        println!(
            "{kind} f0 {f0:e} f2 {f2:e}: isojam P_b {:.4e} S_b {:.4e} | LAMMPS P_b {pb:.4e} S_b {sb:.4e} | rel. diff P_b {ep:.1e} S_b {es:.1e} | {}",
            r.stress.p_b,
            r.stress.s_b,
            if same { "same minimum" } else { "different minimum" }
        );
        assert!(
            RESPONSE_AMPLITUDES.contains(&(f0 + f2).abs()),
            "{kind} {f0:e} {f2:e}: not an amplitude of the sweep"
        );
        // the forcing side is the same function of the final positions, in any minimum
        assert!(relative(r.stress.p_l.max(r.stress.s_l.abs()), pl.max(sl.abs())) < 0.05);
        if !same {
            different.push((kind, f0, f2));
        }
    }
    let listed: Vec<(String, f64, f64)> = DIFFERENT_MINIMA
        .iter()
        .map(|&(k, f0, f2)| (k.to_string(), f0, f2))
        .collect();
    assert_eq!(different, listed, "the pairs in different minima");
}

#[test]
fn ring_deck_is_reviewed() {
    let p = reference_packing();
    let spec = response_spec(0.0, 1e-5);
    let deck = ring_deck(&p, &spec, 1e-12, "relax", "isojam decks (snapshot)").unwrap();
    insta::assert_snapshot!("lammps_ring_input", &deck.files[0].1);
}

/// Live: a fresh 300-disk packing, ratio ≈ 2, dipolar 1e-5, through a deck to LAMMPS and back.
#[test]
fn live_lammps_ring_response_agrees_on_a_fresh_packing() {
    if !common::live(&["lmp"]) {
        return;
    }
    let mut pspec = isojam::packing::PackingSpec::new(
        300,
        isojam::contact::Law::Hertz,
        isojam::packing::Target::Dphi(0.03),
    );
    pspec.seed = 11;
    let p = isojam::packing::generate(&pspec, &mut ()).unwrap();
    let r_in = (p.arena.r_out() / 2.0).max(2.0);
    let mut spec = response_spec(0.0, 1e-5);
    spec.r_in = r_in;
    let threshold = RESPONSE_FTOL * p.mean_contact_force();
    spec.ftol = Tolerance::Absolute(threshold);
    let dir = tempfile::tempdir().unwrap();
    let l = lammps_response(&p, &spec, threshold, 1, dir.path(), "relax").unwrap();
    let (r, _) = respond(&p, &spec).unwrap();
    println!("isojam {r:?}\nLAMMPS {l:?}");
    assert_eq!(l.stopping, "force tolerance");
    assert!(l.max_force < threshold * 1.0001);
    assert!(
        relative(r.stress.s_b, l.stress.s_b) < 0.01,
        "{} vs {}",
        r.stress.s_b,
        l.stress.s_b
    );
    assert!(
        relative(r.stress.s_l, l.stress.s_l) < 1e-6,
        "{} vs {}",
        r.stress.s_l,
        l.stress.s_l
    );
}

/// Live: LIGGGHTS's damped dynamics (`nve/sphere` + `viscous`, the wall as atom-style
/// `addforce`) follows isojam's step for step from the same perturbed start state. Named after
/// the bug it caught: isojam's first half-kick left out the drag of the previous step, which
/// LAMMPS/LIGGGHTS keep in the force array (4e-5 D apart after 10 steps).
#[test]
fn live_liggghts_damped_dynamics_follows_isojam() {
    use isojam::decks::bench::perturbed;
    use isojam::decks::lammps::{final_dump, RingDeck};
    use isojam::decks::liggghts::{damped_relax, DampedDeck};
    use isojam::decks::parse::read_dump;
    use isojam::decks::reference::RESPONSE_R_IN;
    use isojam::decks::runner::run_liggghts;
    use isojam::forcing::{EdgeRule, RingForcing};
    use isojam::minimise::{Criteria, DampedDynamics, DampedParams, NoExternal, System};
    if !common::live(&["liggghts"]) {
        return;
    }
    let p = perturbed(&reference_packing(), 0.002);
    let params = DampedParams::default();
    let ring = RingDeck::new(RESPONSE_R_IN, 0.0, 1e-5, EdgeRule::Dynamic).unwrap();
    for (steps, ring) in [(10, None), (100, None), (1000, None), (1000, Some(ring))] {
        let crit = Criteria {
            tolerance: Tolerance::Absolute(1e-300),
            max_iterations: steps,
            ..Criteria::default()
        };
        let mut sys = System::new(p.field(), p.disks.clone());
        let damped = DampedDynamics::new(params, crit).unwrap();
        match ring {
            None => damped.relax(&mut sys, &mut NoExternal, &mut ()),
            Some(g) => {
                let mut force =
                    RingForcing::new(g.r_in, g.f0, g.f2, g.edge(), &p.disks.pos).unwrap();
                damped.relax(&mut sys, &mut force, &mut ())
            }
        };
        let dir = tempfile::tempdir().unwrap();
        let deck = damped_relax(
            &p,
            &DampedDeck {
                params,
                steps,
                ring,
            },
            "damped",
            "test",
        )
        .unwrap();
        deck.write(dir.path()).unwrap();
        run_liggghts(dir.path(), deck.input()).unwrap();
        let t = read_dump(&dir.path().join(final_dump("damped"))).unwrap();
        let (x, y) = (t.column("x").unwrap(), t.column("y").unwrap());
        let d = t
            .rows
            .iter()
            .zip(&sys.disks.pos)
            .map(|(r, q)| ((r[x] - q.x).powi(2) + (r[y] - q.y).powi(2)).sqrt())
            .fold(0.0, f64::max);
        println!(
            "{steps} steps, ring {}: positions differ by at most {d:e}",
            ring.is_some()
        );
        // the same velocity-Verlet arithmetic in f64 (the wall and ring through LIGGGHTS's
        // variable parser): round-off, seen ≤ 6e-14 D over 1000 steps; 1e-10 leaves room
        assert!(d < 1e-10, "{steps} steps: {d:e}");
    }
}

/// Regression (LIGGGHTS 3.8 aborted in `read_data` with only an Open MPI message when the
/// command line, written into the data file's header, made a line longer than 255 bytes):
/// a damped-dynamics ring deck written by the CLI under a 340-character path runs to its end.
#[test]
fn live_liggghts_deck_under_a_long_path_runs() {
    if !common::live(&["liggghts"]) {
        return;
    }
    let base = tempfile::tempdir().unwrap();
    // a relative --out under the working folder goes into the header whole (an absolute one
    // outside it would be shortened to `…/NAME`), so the header's lines stay long
    let mut rel = std::path::PathBuf::new();
    for k in 0..14 {
        rel.push(format!("very_long_folder_name_{k}"));
    }
    let dir = base.path().join(&rel);
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_isojam"))
        .current_dir(base.path())
        .args(["decks", "--packing"])
        .arg(root().join("reference/packing_700"))
        .args([
            "--engine", "liggghts", "--r-in", "7", "--f2", "1e-5", "--steps", "100", "--out",
        ])
        .arg(&rel)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let data = std::fs::read_to_string(dir.join("data.packing")).unwrap();
    assert!(
        data.contains("very_long_folder_name_13"),
        "the long path is in the header"
    );
    let run = std::process::Command::new("liggghts")
        .args(["-in", "in.relax"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stdout)
    );
}
