//! Crash and concurrency safety of the commands that fill an output folder (`audit`, `run`):
//! a run SIGKILLed at any point and rerun on the same folder ends with the result of an
//! uninterrupted run, trusting no partial file; a second run on a folder in use is refused; a
//! lock left by a killed run does not block the next; a write that fails (a full disk) names
//! the file and leaves the earlier output as it was.
//!
//! The kill test runs `isojam run` on a small annealed scene rather than `audit --quick`
//! (≈ 290 CPU-seconds, far beyond this suite's budget): the audit reads nothing back from its
//! folder but the packing cache (`packings/`, through the same `run_scenes` and packing cache
//! as `run`), and writes every other file once, atomically, at the end.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn isojam() -> Command {
    Command::new(env!("CARGO_BIN_EXE_isojam"))
}

/// Two annealed 400-disk packings (the audit's protocol), dipolar and isotropic sweeps: 12
/// relaxations, ≈ 2.5 s from an empty folder on an idle core.
const SCENE: &str = r#"
version = 2
name = "kill"
paper = "test"
description = "killed and resumed"
[packing]
n = [400]
dphi = [0.04]
protocol = "anneal"
seeds = [1, 2]
[ring]
ratio = [2.0]
[forcing]
dipolar = [1e-5, 2e-5]
isotropic = [1e-5]
"#;

fn start_run(scene: &Path, out: &Path) -> Child {
    isojam()
        .arg("run")
        .arg(scene)
        .arg("--out")
        .arg(out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start isojam run")
}

fn finish(child: Child) {
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// relaxations.csv without its `seconds` column (wall time, the one field that differs
/// between two runs of the same plan).
fn rows_without_time(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let t = header.iter().position(|h| *h == "seconds").unwrap();
    text.lines()
        .map(|l| {
            let mut f: Vec<&str> = l.split(',').collect();
            f.remove(t);
            f.join(",")
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// summary.json without the keys that hold wall times.
fn summary_without_time(path: &Path) -> serde_json::Value {
    fn strip(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(m) => {
                m.retain(|k, _| !k.contains("seconds"));
                m.values_mut().for_each(strip);
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    let mut v = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    strip(&mut v);
    v
}

fn packing_dirs(out: &Path) -> Vec<PathBuf> {
    let mut d: Vec<PathBuf> = match std::fs::read_dir(out.join("packings")) {
        Ok(r) => r
            .map(|e| e.unwrap().path())
            .filter(|p| p.is_dir())
            .collect(),
        Err(_) => Vec::new(),
    };
    d.sort();
    d
}

/// Regression for an audit killed mid-run (SIGKILL, power loss): untested until issue 25. A
/// run killed after each of several delays spread over an uninterrupted run's duration (in
/// packing generation, in the relaxations, around the final writes) leaves no readable
/// packing that differs from the uninterrupted run's (a partial one is refused on reading and
/// made again), and the rerun on the same folder writes the uninterrupted run's
/// relaxations.csv and summary.json (wall times aside) and the same packings bit for bit.
#[test]
fn a_killed_run_resumes_to_the_uninterrupted_result() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("kill.toml");
    std::fs::write(&scene, SCENE).unwrap();
    let reference = dir.path().join("reference");
    let t0 = Instant::now();
    finish(start_run(&scene, &reference));
    let full = t0.elapsed();
    let ref_rows = rows_without_time(&reference.join("relaxations.csv"));
    let ref_summary = summary_without_time(&reference.join("summary.json"));
    let ref_disks: Vec<(String, Vec<u8>)> = packing_dirs(&reference)
        .iter()
        .map(|d| {
            (
                d.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(d.join("disks.csv")).unwrap(),
            )
        })
        .collect();
    assert_eq!(ref_disks.len(), 2);
    // fixed fractions of the uninterrupted run, and one drawn from the clock (printed, so a
    // failure can be replayed): the load of the machine moves each kill point anyway
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .subsec_nanos();
    let drawn = f64::from(nanos % 1000) / 1000.0;
    let fractions = [0.02, 0.15, 0.35, 0.6, 0.85, 1.0, drawn];
    println!("uninterrupted run {full:?}; kill fractions {fractions:?}");
    for (k, &q) in fractions.iter().enumerate() {
        let out = dir.path().join(format!("killed{k}"));
        let mut child = start_run(&scene, &out);
        std::thread::sleep(full.mul_f64(q));
        let _ = child.kill(); // SIGKILL; the run may have ended already
        let _ = child.wait();
        let left = packing_dirs(&out).len();
        // nothing partial is trusted: every packing the cache would serve is the reference's
        for d in packing_dirs(&out) {
            if isojam::packing::read_packing(&d).is_ok() {
                let name = d.file_name().unwrap().to_string_lossy().into_owned();
                let (_, bytes) = ref_disks.iter().find(|(n, _)| *n == name).unwrap();
                assert_eq!(
                    &std::fs::read(d.join("disks.csv")).unwrap(),
                    bytes,
                    "{name}"
                );
            }
        }
        for (f, same) in [
            (
                "relaxations.csv",
                Box::new(|p: &Path| rows_without_time(p) == ref_rows) as Box<dyn Fn(&Path) -> bool>,
            ),
            (
                "summary.json",
                Box::new(|p: &Path| summary_without_time(p) == ref_summary),
            ),
        ] {
            let p = out.join(f);
            assert!(!p.exists() || same(&p), "kill {k}: a partial {f} was left");
        }
        println!(
            "kill {k} after {:?}: {left} packing folders left",
            full.mul_f64(q)
        );
        finish(start_run(&scene, &out));
        assert_eq!(
            rows_without_time(&out.join("relaxations.csv")),
            ref_rows,
            "kill {k}"
        );
        assert_eq!(
            summary_without_time(&out.join("summary.json")),
            ref_summary,
            "kill {k}"
        );
        for (name, bytes) in &ref_disks {
            let d = out.join("packings").join(name);
            assert_eq!(
                &std::fs::read(d.join("disks.csv")).unwrap(),
                bytes,
                "{name}"
            );
        }
        assert_eq!(
            temporaries(&out),
            Vec::<PathBuf>::new(),
            "kill {k}: left behind"
        );
    }
}

/// The temporary files of `write_atomic` under `dir` (two levels down).
fn temporaries(dir: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    let mut stack = vec![(dir.to_path_buf(), 2)];
    while let Some((d, depth)) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = e.path();
            if p.is_dir() && depth > 0 {
                stack.push((p, depth - 1));
            } else if e.file_name().to_string_lossy().contains(".tmp") {
                found.push(p);
            }
        }
    }
    found
}

/// A temporary file a killed writer left (its pid no longer runs) is removed by the next run
/// that takes the folder; one of a live process (here this test's own pid, as a writer to a
/// shared packing cache would be) is kept.
#[test]
fn temporaries_of_killed_writers_are_removed() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("packings").join("p");
    std::fs::create_dir_all(&cache).unwrap();
    // a pid above the kernel's limit (pid_max <= 2^22) never runs
    let dead = cache.join("disks.csv.tmp4999999-0");
    let live = cache.join(format!("disks.csv.tmp{}-3", std::process::id()));
    let other = cache.join("notes.tmp-file");
    for f in [&dead, &live, &other] {
        std::fs::write(f, "half").unwrap();
    }
    assert_eq!(isojam::io::remove_stale_temporaries(dir.path()), 1);
    assert!(!dead.exists() && live.exists() && other.exists());
}

/// Waits until `out`'s lock file names `pid` (the holder writes its pid once it has the lock).
fn wait_for_lock(out: &Path, pid: u32) {
    let lock = out.join(isojam::io::LOCK_FILE);
    let t0 = Instant::now();
    while !std::fs::read_to_string(&lock)
        .unwrap_or_default()
        .contains(&format!("pid {pid} "))
    {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "pid {pid} never took the lock of {}",
            out.display()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Regression (two audits on one --out interleaved their files, untested until issue 25): a
/// second audit, run or report on a folder an audit is using is refused at once with an error
/// naming the folder and the holder's pid; once the holder is SIGKILLed its lock is gone (an
/// OS lock dies with its process), and the next audit takes the folder without waiting.
#[test]
fn a_second_audit_on_a_folder_in_use_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("audit");
    let o = out.to_str().unwrap();
    let audit = || {
        isojam()
            .args(["audit", "--quick", "--out", o])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap()
    };
    let mut first = audit();
    wait_for_lock(&out, first.id());
    let scene = dir.path().join("kill.toml");
    std::fs::write(&scene, SCENE).unwrap();
    for args in [
        vec!["audit", "--quick", "--out", o],
        vec!["run", scene.to_str().unwrap(), "--out", o],
    ] {
        let t0 = Instant::now();
        let second = isojam().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&second.stderr);
        assert_eq!(second.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(o)
                && err.contains("in use")
                && err.contains(&format!("pid {}", first.id())),
            "{args:?}: {err}"
        );
        assert!(t0.elapsed() < Duration::from_secs(10), "{args:?} waited");
    }
    first.kill().unwrap();
    first.wait().unwrap();
    // the lock file is still there, its lock gone with the process
    assert!(out.join(isojam::io::LOCK_FILE).exists());
    let mut third = audit();
    wait_for_lock(&out, third.id());
    third.kill().unwrap();
    third.wait().unwrap();
}

/// A write that fails half-way (here a file-size limit, `ulimit -f`, which fails the write as
/// a full disk does, with SIGXFSZ ignored so the write returns EFBIG) ends with an error naming
/// the file, and the file's earlier content is untouched, with no temporary file left beside
/// it.
#[test]
fn a_full_disk_names_the_file_and_keeps_the_earlier_output() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("p");
    let o = isojam()
        .args(["pack", "--n", "300", "--dphi", "0.04", "--out"])
        .arg(&p)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = dir.path().join("contacts.csv");
    std::fs::write(&table, "earlier output\n").unwrap();
    // 4 blocks of 512 bytes: the contact table of 300 disks (≈ 60 kB) does not fit
    let o = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "trap '' XFSZ; ulimit -f 4; exec \"$0\" contacts --packing '{}' --out '{}'",
            p.display(),
            table.display()
        ))
        .arg(env!("CARGO_BIN_EXE_isojam"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains(table.to_str().unwrap()) && err.contains("too large"),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(&table).unwrap(), "earlier output\n");
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.contains(".tmp")), "{names:?}");
}
