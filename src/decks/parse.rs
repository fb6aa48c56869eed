//! Parsers of LAMMPS outputs: dump tables (`dump local`, `dump custom`) and the version line
//! of a log.

use crate::{IsojamError, Result};
use std::path::Path;

/// The last snapshot of a LAMMPS dump: column names and rows.
#[derive(Debug, Clone, PartialEq)]
pub struct DumpTable {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl DumpTable {
    /// Index of a column by name.
    pub fn column(&self, name: &str) -> Result<usize> {
        self.columns
            .iter()
            .position(|c| c == name)
            .ok_or_else(|| IsojamError::BadInput {
                path: name.into(),
                message: format!("dump has no column `{name}` (has {:?})", self.columns),
            })
    }
}

/// Parses the last `ITEM: ENTRIES`/`ITEM: ATOMS` block of a dump file.
pub fn read_dump(path: &Path) -> Result<DumpTable> {
    let text = std::fs::read_to_string(path).map_err(|source| IsojamError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let bad = |m: String| IsojamError::BadInput {
        path: path.to_path_buf(),
        message: m,
    };
    let mut table = None;
    let mut lines = text.lines().peekable();
    while let Some(line) = lines.next() {
        let head = line
            .strip_prefix("ITEM: ENTRIES")
            .or_else(|| line.strip_prefix("ITEM: ATOMS"));
        let Some(head) = head else { continue };
        let columns: Vec<String> = head.split_whitespace().map(String::from).collect();
        let mut rows = Vec::new();
        while let Some(l) = lines.peek() {
            if l.starts_with("ITEM:") {
                break;
            }
            let l = lines.next().unwrap_or_default();
            if l.trim().is_empty() {
                continue;
            }
            let row: Vec<f64> = l
                .split_whitespace()
                .map(|v| {
                    v.parse::<f64>()
                        .map_err(|_| bad(format!("not a number: {v:?}")))
                })
                .collect::<Result<_>>()?;
            if row.len() != columns.len() {
                return Err(bad(format!(
                    "row {:?} has {} values for {} columns",
                    l,
                    row.len(),
                    columns.len()
                )));
            }
            rows.push(row);
        }
        table = Some(DumpTable { columns, rows });
    }
    table.ok_or_else(|| bad("no ITEM: ENTRIES or ITEM: ATOMS block".into()))
}

/// The `LAMMPS (…)` version line of a log.
pub fn lammps_version(log: &str) -> Option<String> {
    log.lines()
        .find(|l| l.starts_with("LAMMPS ("))
        .map(|l| l.trim().to_string())
}

/// `(seconds, steps)` summed over every `Loop time of T on P procs for N steps` line of a
/// LAMMPS or LIGGGHTS log.
pub fn loop_time(log: &str) -> Option<(f64, usize)> {
    let mut total: Option<(f64, usize)> = None;
    for l in log.lines().filter(|l| l.starts_with("Loop time of ")) {
        let w: Vec<&str> = l.split_whitespace().collect();
        let t: f64 = w.get(3)?.parse().ok()?;
        let n: usize = w.get(8)?.parse().ok()?;
        let acc = total.get_or_insert((0.0, 0));
        acc.0 += t;
        acc.1 += n;
    }
    total
}

/// What a LAMMPS `minimize` reported.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MinimizeLog {
    /// `Stopping criterion = …`.
    pub stopping: String,
    /// Iterations.
    pub iterations: usize,
    /// Wall seconds of the minimisation loop (`Loop time of …`).
    pub loop_seconds: f64,
    /// MPI ranks (`on N procs`).
    pub procs: usize,
    /// Final max force component (`Force max component initial, final`).
    pub final_max_force: f64,
    /// Average seconds in fixes (`Modify` of the timing breakdown): here the atom-style
    /// variable wall, which LAMMPS evaluates through its variable parser every step.
    pub modify_seconds: Option<f64>,
}

/// Parses the minimisation summaries of a LAMMPS log: one `minimize` or several in a row
/// (a ring deck freezing its membership runs two), combined as one relaxation — iterations and
/// times summed, the last stopping criterion and final force.
pub fn minimize_log(log: &str) -> Option<MinimizeLog> {
    let mut runs = log.split("\nminimize ").skip(1).map(single_minimize_log);
    let mut total = runs.next()??;
    for run in runs {
        let run = run?;
        total.iterations += run.iterations;
        total.loop_seconds += run.loop_seconds;
        total.modify_seconds = total
            .modify_seconds
            .zip(run.modify_seconds)
            .map(|(a, b)| a + b);
        total.stopping = run.stopping;
        total.final_max_force = run.final_max_force;
    }
    Some(total)
}

/// The summary of one `minimize` (the log from its command on).
fn single_minimize_log(log: &str) -> Option<MinimizeLog> {
    let stopping = log
        .lines()
        .find_map(|l| l.trim().strip_prefix("Stopping criterion = "))?
        .to_string();
    let iterations = log
        .lines()
        .find_map(|l| l.trim().strip_prefix("Iterations, force evaluations = "))?
        .split_whitespace()
        .next()?
        .parse()
        .ok()?;
    let loop_line = log.lines().find(|l| l.starts_with("Loop time of "))?;
    let words: Vec<&str> = loop_line.split_whitespace().collect();
    let loop_seconds = words.get(3)?.parse().ok()?;
    let procs = words.get(5)?.parse().ok()?;
    let final_max_force = log
        .lines()
        .find_map(|l| {
            l.trim()
                .strip_prefix("Force max component initial, final = ")
        })?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()?;
    let modify_seconds = log
        .lines()
        .find(|l| l.starts_with("Modify "))
        .and_then(|l| l.split('|').nth(2))
        .and_then(|v| v.trim().parse().ok());
    Some(MinimizeLog {
        stopping,
        iterations,
        loop_seconds,
        procs,
        final_max_force,
        modify_seconds,
    })
}

#[cfg(test)]
mod tests {
    use super::minimize_log;

    /// Two `minimize` runs in one log (a ring deck freezing its membership) combine: iterations
    /// and times add up, the last criterion and final force win.
    #[test]
    fn two_minimisations_combine() {
        let one = |it: usize, t: f64, f: &str, stop: &str| {
            format!(
                "minimize 0.0 1e-12 20000 20000\n  Stopping criterion = {stop}\n  Force max component initial, final = 1e-5 {f}\n  Iterations, force evaluations = {it} {it}\nLoop time of {t} on 1 procs for {it} steps with 700 atoms\nModify  | 0.5 | 0.5 | 0.5 | 0.0 | 40.00\n"
            )
        };
        let log = format!(
            "LAMMPS (29 Sep 2021)\n{}{}",
            one(1000, 1.5, "3e-11", "max iterations"),
            one(200, 0.25, "7e-13", "force tolerance")
        );
        let m = minimize_log(&log).unwrap();
        assert_eq!(m.iterations, 1200);
        assert!((m.loop_seconds - 1.75).abs() < 1e-12);
        assert_eq!(m.stopping, "force tolerance");
        assert_eq!(m.final_max_force, 7e-13);
        assert_eq!(m.modify_seconds, Some(1.0));
        assert_eq!(minimize_log(&one(5, 0.1, "1e-13", "force tolerance")), None);
    }
}
