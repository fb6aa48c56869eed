//! A corpus of bad input, as a skeptical user would try it: CLI values out of range, corrupt
//! packing folders and broken scene files. Every case must exit non-zero (2) without a panic,
//! name the parameter (or file) at fault on stderr, print one JSON object with `error` under
//! `--json`, and leave nothing half-written in its output folder.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

fn isojam(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_isojam"))
        .args(args)
        .output()
        .expect("run isojam")
}

/// A small valid packing every corrupt variant starts from (generated once).
fn good_packing() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("isojam-bad-inputs-{}", std::process::id()));
        let o = isojam(&[
            "pack",
            "--n",
            "120",
            "--dphi",
            "0.04",
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        dir
    })
}

/// A copy of the good packing with `edit` applied to it.
fn corrupt(name: &str, edit: impl Fn(&Path)) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("isojam-bad-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for f in ["disks.csv", "packing.json"] {
        std::fs::copy(good_packing().join(f), dir.join(f)).unwrap();
    }
    edit(&dir);
    dir
}

fn rewrite(path: &Path, f: impl Fn(String) -> String) {
    let text = std::fs::read_to_string(path).unwrap();
    std::fs::write(path, f(text)).unwrap();
}

/// Asserts the contract on one case; `out` is the case's output folder, if it has one.
fn rejects(args: &[&str], names: &[&str], out: Option<&Path>) {
    let o = isojam(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    for n in names {
        assert!(
            err.contains(n),
            "{args:?}: stderr {err:?} should name {n:?}"
        );
    }
    if let Some(out) = out {
        // nothing half-written: no temporary file, no partial output
        if out.exists() {
            for e in std::fs::read_dir(out).unwrap() {
                let name = e.unwrap().file_name().to_string_lossy().into_owned();
                assert!(
                    !name.contains(".tmp"),
                    "{args:?} left {name} in {}",
                    out.display()
                );
            }
        }
    }
    // the same under --json: one JSON object with the error on stdout
    let mut with_json: Vec<&str> = args.to_vec();
    with_json.push("--json");
    let o = isojam(&with_json);
    assert_eq!(o.status.code(), Some(2), "{with_json:?}");
    let v: serde_json::Value = serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("{with_json:?}: stdout is not JSON ({e})"));
    assert!(v["error"].is_string(), "{v}");
}

#[test]
fn bad_cli_values_name_the_parameter_and_range() {
    let out = std::env::temp_dir().join(format!("isojam-bad-out-{}", std::process::id()));
    let o = out.to_str().unwrap();
    let p = good_packing().to_str().unwrap().to_string();
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (
            vec!["pack", "--n", "1", "--out", o],
            vec!["`n`", "[2, 4000000]"],
        ),
        (
            vec!["pack", "--n", "18446744073709551615", "--out", o],
            vec!["`n`"],
        ),
        (
            vec!["pack", "--n", "1000000000", "--out", o],
            vec!["`n`", "4000000"],
        ),
        (vec!["pack", "--dphi", "0", "--out", o], vec!["`dphi`"]),
        (vec!["pack", "--dphi", "0.7", "--out", o], vec!["`dphi`"]),
        (vec!["pack", "--dphi", "nan", "--out", o], vec!["`dphi`"]),
        (
            vec!["pack", "--pressure", "-1", "--out", o],
            vec!["`pressure`"],
        ),
        (
            vec!["pack", "--pressure", "inf", "--out", o],
            vec!["`pressure`"],
        ),
        (
            vec!["pack", "--ftol", "1e10", "--out", o],
            vec!["`ftol`", "(0, 1)"],
        ),
        (vec!["pack", "--ftol", "-1", "--out", o], vec!["`ftol`"]),
        (vec!["pack", "--dt", "0", "--out", o], vec!["`dt`"]),
        (vec!["pack", "--law", "lj", "--out", o], vec!["`law`"]),
        (
            vec!["pack", "--protocol", "shake", "--out", o],
            vec!["`protocol`"],
        ),
        (vec!["pack", "--wall", "round", "--out", o], vec!["`wall`"]),
        (
            vec!["pack", "--law", "harmonic", "--dphi", "0.03", "--out", o],
            vec!["`dphi`", "Hertz"],
        ),
        (
            vec!["respond", "--packing", &p, "--r-in", "0.5"],
            vec!["`r_in`"],
        ),
        (
            vec!["respond", "--packing", &p, "--r-in", "1e9"],
            vec!["`r_in`"],
        ),
        (
            vec!["respond", "--packing", &p, "--r-in", "2", "--f2", "nan"],
            vec!["`f2`"],
        ),
        (
            vec!["respond", "--packing", &p, "--r-in", "2", "--f0", "inf"],
            vec!["`f0`"],
        ),
        (
            vec!["respond", "--packing", &p, "--r-in", "2", "--theta0", "inf"],
            vec!["`theta0`"],
        ),
        (
            vec![
                "respond",
                "--packing",
                &p,
                "--r-in",
                "2",
                "--forcing",
                "sticky",
            ],
            vec!["forcing"],
        ),
        (
            vec!["respond", "--packing", &p, "--r-in", "2", "--r-res", "1"],
            vec!["`r_res`"],
        ),
        (
            vec!["respond", "--packing", &p, "--r-in", "2", "--out", &p],
            vec!["`out`", "--packing"],
        ),
        (
            vec!["respond", "--packing", "/nonexistent/x", "--r-in", "2"],
            vec!["/nonexistent/x"],
        ),
        (
            vec!["theory", "alpha", "--dphi", "0", "--ratio", "2"],
            vec!["`dphi`"],
        ),
        (
            vec!["theory", "alpha", "--dphi", "0.03", "--ratio", "1"],
            vec!["ratio"],
        ),
        (
            vec!["theory", "hl", "--a", "-1", "--b", "1", "--gdot", "1e-3"],
            vec!["`a`"],
        ),
        (
            vec!["theory", "hl", "--a", "0.3", "--b", "-1", "--gdot", "1e-3"],
            vec!["`b`"],
        ),
        (vec!["run", "nosuchscene", "--out", o], vec!["nosuchscene"]),
        (
            vec!["moduli", "--packing", "/nonexistent/y"],
            vec!["/nonexistent/y"],
        ),
        // out-of-regime values that used to pass silently, and messages that named internals
        (
            vec!["pack", "--pressure", "1e6", "--out", o],
            vec!["`pressure`", "packing fraction"],
        ),
        (
            vec!["pack", "--ftol-abs", "1e10", "--out", o],
            vec!["`ftol-abs`", "target pressure"],
        ),
        (
            vec!["respond", "--packing", &p, "--r-in", "2", "--ftol-abs", "1"],
            vec!["`ftol-abs`", "mean contact force"],
        ),
        (
            vec!["theory", "alpha", "--dphi", "0.999", "--ratio", "8"],
            vec!["`dphi`", "cannot exceed 1"],
        ),
        (
            vec!["theory", "alpha", "--dphi", "1e-300", "--ratio", "8"],
            vec!["`dphi` = 1e-300", "Poisson"],
        ),
        (
            vec!["theory", "hl-time", "--a", "1", "--b", "1", "--gdot", "0"],
            vec!["`gdot`", "> 0"],
        ),
        (
            vec!["moduli", "--packing", &p, "--ratio", "0.5"],
            vec!["`ratio`"],
        ),
        (
            vec![
                "decks",
                "--packing",
                &p,
                "--engine",
                "lammps",
                "--f2",
                "1e-4",
                "--out",
                o,
            ],
            vec!["`r-in`", "--f2"],
        ),
        (
            vec!["audit", "--decide", "--shard", "1/2", "--out", o],
            vec!["`out`", "pilot"],
        ),
        (
            vec!["audit", "--quick", "--edge", "sticky", "--out", o],
            vec!["--edge", "dynamic-then-frozen"],
        ),
        (
            vec!["audit", "--decide", "--edge", "frozen", "--out", o],
            vec!["--edge", "--decide"],
        ),
        (
            vec![
                "decks",
                "--packing",
                &p,
                "--r-in",
                "2",
                "--f2",
                "1e-5",
                "--forcing",
                "dynamic-until-still",
                "--out",
                o,
            ],
            vec!["`forcing`", "dynamic-then-frozen[:N]", "deck"],
        ),
    ];
    for (args, names) in &cases {
        rejects(args, names, Some(&out));
    }
    assert!(cases.len() >= 30);
}

#[test]
fn corrupt_packing_folders_are_refused() {
    let cases: Vec<(PathBuf, Vec<&str>)> = vec![
        (
            corrupt("cut", |d| {
                rewrite(&d.join("disks.csv"), |t| t[..t.len() - 3].to_string())
            }),
            vec!["disks.csv"],
        ),
        (
            corrupt("moved", |d| {
                rewrite(&d.join("disks.csv"), |t| {
                    let mut lines: Vec<String> = t.lines().map(String::from).collect();
                    let f: Vec<String> = lines[5].split(',').map(String::from).collect();
                    let x: f64 = f[1].parse().unwrap();
                    lines[5] = format!("{},{:?},{},{}", f[0], x + 0.3, f[2], f[3]);
                    lines.join("\n") + "\n"
                })
            }),
            vec!["checksum"],
        ),
        (
            corrupt("nohash", |d| {
                // a record without its checksum and a disk moved: the pressure gives it away
                rewrite(&d.join("packing.json"), |t| {
                    let mut v: serde_json::Value = serde_json::from_str(&t).unwrap();
                    v["disks_sha256"] = serde_json::Value::Null;
                    v["pressure"] = (v["pressure"].as_f64().unwrap() * 1.5).into();
                    v.to_string()
                })
            }),
            vec!["P ="],
        ),
        (
            corrupt("wrong_n", |d| {
                rewrite(&d.join("packing.json"), |t| {
                    t.replace("\"n\": 120", "\"n\": 121")
                })
            }),
            vec!["n = 121"],
        ),
        (
            corrupt("no_json", |d| {
                std::fs::remove_file(d.join("packing.json")).unwrap()
            }),
            vec!["packing.json"],
        ),
        (
            corrupt("bad_json", |d| {
                std::fs::write(d.join("packing.json"), "{").unwrap()
            }),
            vec!["packing.json"],
        ),
        (
            corrupt("header", |d| {
                rewrite(&d.join("disks.csv"), |t| {
                    t.replacen("id,x,y,radius", "id,x,y,r", 1)
                })
            }),
            vec!["radius"],
        ),
        (
            corrupt("negative_radius", |d| {
                rewrite(&d.join("disks.csv"), |t| {
                    let mut lines: Vec<String> = t.lines().map(String::from).collect();
                    let f: Vec<String> = lines[3].split(',').map(String::from).collect();
                    lines[3] = format!("{},{},{},-0.5", f[0], f[1], f[2]);
                    lines.join("\n") + "\n"
                })
            }),
            vec!["radius"],
        ),
        (
            corrupt("outside", |d| {
                rewrite(&d.join("disks.csv"), |t| {
                    let mut lines: Vec<String> = t.lines().map(String::from).collect();
                    let f: Vec<String> = lines[2].split(',').map(String::from).collect();
                    lines[2] = format!("{},1000.0,{},{}", f[0], f[2], f[3]);
                    lines.join("\n") + "\n"
                })
            }),
            vec!["disks.csv"],
        ),
    ];
    for (dir, names) in &cases {
        let d = dir.to_str().unwrap();
        rejects(&["respond", "--packing", d, "--r-in", "2"], names, None);
        rejects(
            &["contacts", "--packing", d, "--out", &format!("{d}/c.csv")],
            names,
            None,
        );
    }
}

#[test]
fn broken_scene_files_name_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let base = "version = 2\nname = \"t\"\npaper = \"t\"\ndescription = \"t\"\n[packing]\nn = [100]\ndphi = [0.04]\nseeds = [1]\n[ring]\nratio = [2.0]\n[forcing]\ndipolar = [1e-5]\n";
    let cases: Vec<(String, &str)> = vec![
        (base.replace("version = 2", "version = 1"), "version"),
        (base.replace("n = [100]", "n = [1]"), "packing.n"),
        (base.replace("n = [100]", "n = [99999999999]"), "packing.n"),
        (
            base.replace("seeds = [1]", "seeds = [1, 1]"),
            "packing.seeds",
        ),
        (base.replace("seeds = [1]", "seeds = []"), "packing.seeds"),
        (
            base.replace("dphi = [0.04]", "dphi = [-1.0]"),
            "packing.dphi",
        ),
        (base.replace("ratio = [2.0]", "ratio = [0.9]"), "ring.ratio"),
        (
            base.replace("dipolar = [1e-5]", "dipolar = [0.0]"),
            "forcing.dipolar",
        ),
        (format!("{base}orientations = []\n"), "forcing.orientations"),
        (format!("{base}edge = \"sticky\"\n"), "forcing.edge"),
        (format!("{base}[relax]\nftol = -1.0\n"), "relax.ftol"),
        (
            format!("{base}[relax]\nmax_iterations = 0\n"),
            "relax.max_iterations",
        ),
        (
            format!("{base}[relax]\nmethod = \"verlet\"\n"),
            "relax.method",
        ),
        (format!("{base}colour = 3\n"), "colour"),
        (
            base.replace("[packing]", "[packing]\ndphi_convention = \"contacts\""),
            "packing.dphi_convention",
        ),
    ];
    for (k, (text, key)) in cases.iter().enumerate() {
        let path = dir.path().join(format!("s{k}.toml"));
        std::fs::write(&path, text).unwrap();
        let out = dir.path().join(format!("out{k}"));
        rejects(
            &[
                "run",
                path.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ],
            &[key],
            Some(&out),
        );
        assert!(!out.join("relaxations.csv").exists());
    }
}

#[test]
fn out_of_regime_values_warn_and_still_run() {
    let p = good_packing().to_str().unwrap().to_string();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["theory", "alpha", "--dphi", "0.15", "--ratio", "8"],
            "--dphi",
        ),
        (
            vec![
                "theory",
                "alpha-table",
                "--dphi-min",
                "1e-5",
                "--out",
                "/dev/null",
            ],
            "--dphi-min",
        ),
        (
            vec!["respond", "--packing", &p, "--r-in", "2", "--f2", "0.5"],
            "--f2",
        ),
    ];
    for (args, flag) in cases {
        let o = isojam(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{args:?}: {err}");
        assert!(
            err.contains(&format!("warning: {flag}")),
            "{args:?}: stderr {err:?} should warn about {flag}"
        );
    }
}

#[test]
fn io_error_reason_printed_once() {
    let o = isojam(&["pack", "--n", "50", "--out", "/proc/no/such/dir"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.matches("os error").count(), 1, "{err}");
}

/// Like [`rejects`], and under `--json` the error's `parameter` is `parameter`.
fn rejects_parameter(args: &[&str], parameter: &str, names: &[&str]) {
    rejects(args, names, None);
    let mut with_json: Vec<&str> = args.to_vec();
    with_json.push("--json");
    let o = isojam(&with_json);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["parameter"], parameter, "{with_json:?}: {v}");
}

/// Regression (`isojam contacts --packing P --out P/disks.csv` replaced the packing's disks
/// with its contact table and exited 0: the packing was lost): an output path that is an input
/// of the same command, or a file an input folder is read from, is refused before anything is
/// read, whatever the spelling (trailing `/`, `.`, a symbolic link to the folder, a hard link
/// to the file), and the input is left byte for byte as it was.
#[test]
fn outputs_that_are_inputs_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let p = corrupt("over-input", |_| {});
    let ps = p.to_str().unwrap().to_string();
    let before: Vec<Vec<u8>> = ["disks.csv", "packing.json"]
        .iter()
        .map(|f| std::fs::read(p.join(f)).unwrap())
        .collect();
    let link = dir.path().join("link");
    std::os::unix::fs::symlink(&p, &link).unwrap();
    let hard = dir.path().join("hard.csv");
    std::fs::hard_link(p.join("disks.csv"), &hard).unwrap();
    let (link, hard) = (link.to_str().unwrap(), hard.to_str().unwrap());
    let disks = format!("{ps}/disks.csv");
    let json = format!("{ps}/packing.json");
    let slash = format!("{ps}/");
    let dot = format!("{ps}/.");
    let linked_disks = format!("{link}/disks.csv");
    let cases: Vec<Vec<&str>> = vec![
        vec!["contacts", "--packing", &ps, "--out", &disks],
        vec!["contacts", "--packing", &ps, "--out", &json],
        vec!["contacts", "--packing", link, "--out", &disks],
        vec!["contacts", "--packing", &ps, "--out", &linked_disks],
        vec!["contacts", "--packing", &ps, "--out", hard],
        vec!["respond", "--packing", &ps, "--r-in", "2", "--out", &slash],
        vec!["respond", "--packing", &ps, "--r-in", "2", "--out", link],
        vec![
            "export",
            "--packing",
            &ps,
            "--format",
            "extxyz",
            "--out",
            &disks,
        ],
        vec!["fire-step", "--packing", &ps, "--out", &json],
        vec![
            "decks",
            "--packing",
            &ps,
            "--engine",
            "lammps",
            "--out",
            &dot,
        ],
        vec!["bench", "--packing", &ps, "--out", &ps],
        vec![
            "import",
            "--lammps-dump",
            &disks,
            "--arena-radius",
            "9",
            "--out",
            &ps,
        ],
    ];
    for args in &cases {
        rejects_parameter(args, "out", &["`out`", "--", "destroy"]);
    }
    for (f, b) in ["disks.csv", "packing.json"].iter().zip(&before) {
        assert_eq!(&std::fs::read(p.join(f)).unwrap(), b, "{f} changed");
    }
    // beside the packing's own files is fine: a contact table in the packing folder
    let o = isojam(&[
        "contacts",
        "--packing",
        &ps,
        "--out",
        &format!("{ps}/c.csv"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// `report --out` equal to `--from` (the default used to be exactly that) would write the
/// redrawn claims.csv and report over the run's own; refused, and the default is FROM/report.
#[test]
fn report_out_equal_to_from_is_refused() {
    let from = tempfile::tempdir().unwrap();
    std::fs::write(from.path().join("run.json"), "{}").unwrap();
    std::fs::write(from.path().join("claims.csv"), "the run's own\n").unwrap();
    let f = from.path().to_str().unwrap();
    let slash = format!("{f}/");
    for out in [f, slash.as_str()] {
        rejects_parameter(
            &["report", "--from", f, "--out", out],
            "out",
            &["`out`", "--from"],
        );
    }
    // the default --out is not --from: it fails on the (empty) run.json, not on the folder
    let o = isojam(&["report", "--from", f]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("run.json") && !err.contains("`out`"), "{err}");
    assert_eq!(
        std::fs::read_to_string(from.path().join("claims.csv")).unwrap(),
        "the run's own\n"
    );
}

/// Regression (a scene with `[ring] r_in = [500.0]` on a 300-disk packing ran "0 relaxations
/// in -0.0 s" and exited 0): a plan with a ring no packing can hold is refused before any
/// packing is made, naming `ring.r_in` (or `ring.ratio`) and the reason; a ring that passes
/// that bound but misses the actual packings (r_in = 8.5 against r_out − D = 7.9) ends with
/// an error saying no relaxation ran, and writes no result.
#[test]
fn a_scene_that_runs_no_relaxation_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let scene = |ring: &str, n: usize| {
        format!(
            "version = 2\nname = \"far\"\npaper = \"t\"\ndescription = \"t\"\n[packing]\nn = [{n}]\n\
             dphi = [0.04]\nprotocol = \"quench\"\nseeds = [1]\n[ring]\n{ring}\n[forcing]\ndipolar = [1e-5]\n"
        )
    };
    let cases = [
        (
            scene("r_in = [500.0]", 300),
            "ring.r_in",
            "beyond the arena",
        ),
        (scene("r_in = [3.0, 500.0]", 300), "ring.r_in", "N = 300"),
        (
            scene("ratio = [2.0]", 4),
            "ring.ratio",
            "cannot lie D inside",
        ),
    ];
    for (k, (text, key, why)) in cases.iter().enumerate() {
        let path = dir.path().join(format!("far{k}.toml"));
        std::fs::write(&path, text).unwrap();
        let out = dir.path().join(format!("out{k}"));
        let t0 = std::time::Instant::now();
        rejects_parameter(
            &[
                "run",
                path.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ],
            key,
            &[key, why],
        );
        // found before any packing is made: nothing at all under --out
        assert!(!out.exists(), "{k}: {} was created", out.display());
        assert!(
            t0.elapsed().as_secs_f64() < 10.0,
            "{k}: not refused at once"
        );
    }
    let path = dir.path().join("near.toml");
    std::fs::write(&path, scene("r_in = [8.5]", 300)).unwrap();
    let out = dir.path().join("near");
    rejects(
        &[
            "run",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &["ran no relaxation", "`r_in` = 8.5"],
        Some(&out),
    );
    assert!(!out.join("relaxations.csv").exists());
    assert!(!out.join("summary.json").exists());
}

/// Regression (`isojam run NAME` with an unknown name said only "I/O error on NAME: No such
/// file or directory"): the error names the parameter and every embedded scene.
#[test]
fn an_unknown_scene_names_the_embedded_scenes() {
    let out = tempfile::tempdir().unwrap();
    let mut names = vec!["nosuchscene", "`scene`"];
    names.extend(isojam::experiments::scene::EMBEDDED.iter().map(|(n, _)| *n));
    rejects_parameter(
        &["run", "nosuchscene", "--out", out.path().to_str().unwrap()],
        "scene",
        &names,
    );
}

/// Regression (`audit --quick --out /proc/forbidden` computed silently for minutes before
/// failing to write): an output folder that cannot be written is refused at once, naming it.
#[test]
fn an_unwritable_out_is_refused_before_any_work() {
    let file = tempfile::NamedTempFile::new().unwrap();
    let under_a_file = file.path().join("sub");
    for out in [Path::new("/proc/forbidden"), under_a_file.as_path()] {
        let o = out.to_str().unwrap();
        let t0 = std::time::Instant::now();
        rejects(&["audit", "--quick", "--out", o], &[o, "--out"], None);
        assert!(
            t0.elapsed().as_secs_f64() < 10.0,
            "{o}: refused only after {:?}",
            t0.elapsed()
        );
        rejects(
            &["run", "fig3b", "--quick", "--out", o],
            &[o, "--out"],
            None,
        );
    }
}
