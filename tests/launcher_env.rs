//! The LAMMPS launcher follows `ISOJAM_LMP` and `ISOJAM_MPIRUN` (one test in its own binary:
//! it sets process environment variables, which no other test may see).

mod common;
use isojam::decks::lammps::static_contacts;
use isojam::decks::runner::{lammps_available, run_lammps_ranks, LMP_ENV, MPIRUN_ENV};
use std::path::Path;

#[test]
fn launcher_follows_the_environment() {
    let p = isojam::packing::read_packing(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("reference/packing_700"),
    )
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let deck = static_contacts(&p, "test");
    deck.write(dir.path()).unwrap();

    // a LAMMPS executable that does not exist is named in the error
    std::env::set_var(LMP_ENV, "lmp_not_installed_here");
    let e = run_lammps_ranks(dir.path(), deck.input(), 1)
        .unwrap_err()
        .to_string();
    assert!(e.contains("lmp_not_installed_here"), "{e}");
    // so is a launcher that does not exist (srun is not installed on the test machines; any
    // missing name serves)
    std::env::set_var(LMP_ENV, "lmp");
    std::env::set_var(MPIRUN_ENV, "mpirun_not_installed_here --mpi=pmix");
    if lammps_available() {
        let e = run_lammps_ranks(dir.path(), deck.input(), 2)
            .unwrap_err()
            .to_string();
        assert!(e.contains("mpirun_not_installed_here"), "{e}");
    }
    std::env::remove_var(MPIRUN_ENV);
    if !common::live(&["lmp", "mpirun"]) {
        return;
    }
    // an absolute path to LAMMPS, the default launcher on 2 ranks (root flags added when root)
    let lmp = std::env::split_paths(&std::env::var_os("PATH").unwrap())
        .map(|d| d.join("lmp"))
        .find(|p| p.is_file())
        .unwrap();
    std::env::set_var(LMP_ENV, &lmp);
    let log = run_lammps_ranks(dir.path(), deck.input(), 2).unwrap();
    assert!(
        log.contains("2 by 1 by 1 MPI processor grid") || log.contains("on 2 procs"),
        "{log}"
    );
    std::env::remove_var(LMP_ENV);
}
