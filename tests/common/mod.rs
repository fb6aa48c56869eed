//! Shared test inputs and the live-test gate.

// each test crate includes this module and uses only part of it
#![allow(dead_code)]

/// A tiny scene: one 300-disk quenched packing, ratio 2, dipolar and isotropic sweeps.
pub const MINI: &str = r#"
version = 2
name = "mini"
paper = "test"
description = "tiny"
[packing]
n = [300]
dphi = [0.04]
protocol = "quench"
seeds = [1]
[ring]
ratio = [2.0]
[forcing]
dipolar = [1e-5, 2e-5]
isotropic = [1e-5, 2e-5]
"#;

/// The variable that turns a missing program of a live test into a failure (`.ci/run` sets
/// it to 1): a CI machine without LAMMPS must not pass while every cross-engine check skips.
pub const REQUIRE_LIVE: &str = "ISOJAM_REQUIRE_LIVE";

/// Whether a live test that runs `programs` can run here. Every program on PATH: true. One
/// missing: under `ISOJAM_REQUIRE_LIVE=1` the test fails naming the program; otherwise it
/// prints one visible `skipped: PROGRAM not found` line and the caller returns. The line is
/// written to the stderr handle itself, not through `eprintln!`, which the test harness
/// captures and shows only for failing tests.
///
/// Every live test starts with `if !common::live(&["lmp"]) { return; }`.
#[track_caller]
pub fn live(programs: &[&str]) -> bool {
    let Some(missing) = programs.iter().find(|p| !isojam::decks::runner::on_path(p)) else {
        return true;
    };
    let required = std::env::var(REQUIRE_LIVE).is_ok_and(|v| v == "1");
    assert!(
        !required,
        "{missing} not found on PATH, and {REQUIRE_LIVE}=1 requires every live test to run \
         (install it: apt-get install {})",
        package(missing)
    );
    use std::io::Write;
    let _ = writeln!(
        std::io::stderr(),
        "skipped: {missing} not found (set {REQUIRE_LIVE}=1 to make this a failure)"
    );
    false
}

/// The Debian package of a live test's program.
fn package(program: &str) -> &str {
    match program {
        "lmp" => "lammps",
        "mpirun" => "openmpi-bin",
        other => other,
    }
}

/// `v[key]`, failing when the key is missing or its value is JSON null (`v.get(key).is_some()`
/// passes on a null, so a field that stopped being computed went unnoticed).
#[track_caller]
pub fn non_null<'a>(v: &'a serde_json::Value, key: &str) -> &'a serde_json::Value {
    match v.get(key) {
        None => panic!("no key {key} in {v}"),
        Some(serde_json::Value::Null) => panic!("{key} is null in {v}"),
        Some(x) => x,
    }
}

/// Fails unless `v` holds `key` with the value null (a field of the contract that this input
/// leaves undefined).
#[track_caller]
pub fn null(v: &serde_json::Value, key: &str) {
    assert!(
        v.get(key).is_some_and(serde_json::Value::is_null),
        "{key} should be present and null in {v}"
    );
}

/// A folder holding the `run.json` of a paper-size (default) audit with `measurements` and no
/// findings, for `report --from`.
pub fn run_folder(measurements: Vec<isojam::audit::MeasurementRecord>) -> tempfile::TempDir {
    run_folder_of(isojam::audit::Variant::Paper, measurements)
}

/// [`run_folder`] of a run of `variant`.
pub fn run_folder_of(
    variant: isojam::audit::Variant,
    measurements: Vec<isojam::audit::MeasurementRecord>,
) -> tempfile::TempDir {
    let run = isojam::audit::RunRecord {
        version: isojam::VERSION.into(),
        variant: variant.label().into(),
        edge: None,
        count: None,
        seconds: 1.0,
        measurements,
        findings_md: String::new(),
        findings_html: String::new(),
    };
    let from = tempfile::tempdir().unwrap();
    std::fs::write(
        from.path().join("run.json"),
        serde_json::to_string(&run).unwrap(),
    )
    .unwrap();
    from
}

/// Pushes disk 0 towards x = 0 with a force of constant magnitude: a discontinuity at x = 0
/// that no force tolerance below the magnitude can meet.
pub struct SignForce;

impl isojam::minimise::ExternalForce for SignForce {
    fn add_forces(
        &mut self,
        pos: &[isojam::geometry::Vec2],
        forces: &mut [isojam::geometry::Vec2],
    ) {
        forces[0].x -= 1e-3 * pos[0].x.signum();
    }
}

/// One Hertz disk of radius 0.5 at x = 0.3 in an arena of radius 3: the start state of the
/// relaxations against [`SignForce`].
pub fn one_disk_system() -> isojam::minimise::System {
    use isojam::geometry::{Arena, Disks, Vec2};
    let d = Disks::new(vec![Vec2::new(0.3, 0.0)], vec![0.5]).unwrap();
    let arena = Arena::new(3.0, Default::default()).unwrap();
    isojam::minimise::System::new(
        isojam::contact::ForceField {
            law: isojam::contact::Law::Hertz,
            arena,
        },
        d,
    )
}
