//! The docs checked against the code.
//!
//! - Every `isojam …` command line in a fenced code block of README.md or docs/*.md (also
//!   `target/release/isojam …` and `cargo run --release -- …`) is parsed by the binary's own
//!   clap parser (`ISOJAM_PARSE_ONLY=1`: parse, print, run nothing): a renamed or removed flag,
//!   a bad value or a missing required argument fails.
//! - Every `isojam SUBCOMMAND …` written inline (in backticks, often in usage form with
//!   placeholders) names a subcommand that exists, and each `--flag` in it is one that
//!   subcommand's `--help` lists.
//! - The files docs/cli.md says `audit --quick` writes (between `<!-- audit-writes -->` and
//!   `<!-- /audit-writes -->`) are the ones the audit's writers write.
//! - Every paragraph and table of docs/performance.md that quotes a figure carries its date
//!   (YYYY-MM-DD) or names the committed file it is generated from.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_isojam")
}

/// README.md and every docs/*.md, with their text.
fn docs() -> Vec<(PathBuf, String)> {
    let mut files = vec![root().join("README.md")];
    let mut pages: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .expect("docs/ exists")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    pages.sort();
    files.extend(pages);
    files
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        })
        .collect()
}

/// Lines of fenced code blocks, continuation lines (`\` at the end) joined, with their line
/// numbers.
fn fenced_lines(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut inside = false;
    let mut pending: Option<(usize, String)> = None;
    for (i, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            inside = !inside;
            continue;
        }
        if !inside {
            continue;
        }
        let (start, mut joined) = pending.take().unwrap_or((i + 1, String::new()));
        joined.push_str(line.trim_end());
        if joined.ends_with('\\') {
            joined.pop();
            joined.push(' ');
            pending = Some((start, joined));
        } else {
            out.push((start, joined));
        }
    }
    out
}

/// Shell words of one command (single and double quotes; no expansion).
fn words(cmd: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quote: Option<char> = None;
    let mut any = false;
    for c in cmd.chars() {
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => cur.push(c),
            None if c == '\'' || c == '"' => {
                quote = Some(c);
                any = true;
            }
            None if c.is_whitespace() => {
                if any || !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                    any = false;
                }
            }
            None => cur.push(c),
        }
    }
    if any || !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// The isojam invocations of one shell line: its arguments after `isojam`,
/// `target/release/isojam`, `./target/release/isojam` or `cargo run --release --`.
fn invocations(line: &str) -> Vec<Vec<String>> {
    let line = match line.find(" #") {
        Some(i) => &line[..i],
        None => line,
    };
    if line.trim_start().starts_with('#') {
        return Vec::new();
    }
    let line = line.trim_start().strip_prefix("$ ").unwrap_or(line);
    let mut out = Vec::new();
    for seg in line
        .split("&&")
        .flat_map(|s| s.split(';'))
        .flat_map(|s| s.split('|'))
    {
        // redirections end the command's arguments
        let seg = seg.split(['>', '<']).next().unwrap_or("");
        let mut w = words(seg);
        // environment assignments before the command (ISOJAM_LMP=lmp_mpi isojam …)
        while w.first().is_some_and(|t| {
            t.contains('=') && !t.starts_with('-') && t.chars().next().unwrap().is_uppercase()
        }) {
            w.remove(0);
        }
        let skip = match w.first().map(String::as_str) {
            Some("isojam" | "target/release/isojam" | "./target/release/isojam") => 1,
            Some("cargo")
                if w.len() >= 4 && w[1] == "run" && w[2] == "--release" && w[3] == "--" =>
            {
                4
            }
            _ => continue,
        };
        out.push(w[skip..].to_vec());
    }
    out
}

/// Runs the binary's parser on `args`: Ok or clap's message.
fn parse(args: &[String]) -> Result<(), String> {
    let out = Command::new(bin())
        .args(args)
        .env("ISOJAM_PARSE_ONLY", "1")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    if out.status.success() && stdout.starts_with("parsed: ") {
        Ok(())
    } else {
        Err(format!(
            "{}{}",
            String::from_utf8_lossy(&out.stderr).trim(),
            stdout.trim()
        ))
    }
}

#[test]
fn every_fenced_command_line_parses() {
    let mut checked = 0;
    let mut failures = Vec::new();
    for (path, text) in docs() {
        for (line_no, line) in fenced_lines(&text) {
            for args in invocations(&line) {
                checked += 1;
                if let Err(e) = parse(&args) {
                    failures.push(format!(
                        "{}:{line_no}: `isojam {}`\n    {}",
                        path.strip_prefix(root()).unwrap().display(),
                        args.join(" "),
                        e.replace('\n', "\n    ")
                    ));
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {checked} documented command lines are rejected by isojam's parser:\n{}",
        failures.len(),
        failures.join("\n")
    );
    // the two set-up commands and the cluster recipe at least
    assert!(checked >= 10, "only {checked} command lines found");
}

/// The parse-only mode itself rejects what the real parser rejects (so the test above can fail).
#[test]
fn parse_only_mode_rejects_a_renamed_flag() {
    let ok = ["audit", "--quick", "--out", "x"].map(String::from);
    assert!(parse(&ok).is_ok());
    let bad = ["audit", "--quik", "--out", "x"].map(String::from);
    let e = parse(&bad).unwrap_err();
    assert!(e.contains("--quik"), "{e}");
    // and nothing ran: no output folder
    assert!(!Path::new("x").exists());
}

/// `--help` text of a subcommand path, or None when it does not exist.
fn help(path: &[String]) -> Option<String> {
    let out = Command::new(bin())
        .args(path)
        .arg("--help")
        .output()
        .unwrap();
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).into_owned())
}

/// Inline code spans of a markdown text outside fenced blocks (a span may wrap a line), with the
/// line each starts on.
fn inline_spans(text: &str) -> Vec<(usize, String)> {
    let mut prose = String::new();
    let mut inside = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            inside = !inside;
        } else if !inside {
            prose.push_str(line);
        }
        prose.push('\n');
    }
    let mut out = Vec::new();
    let mut line = 1;
    let parts: Vec<&str> = prose.split('`').collect();
    for (k, part) in parts.iter().enumerate() {
        if k % 2 == 1 && k + 1 < parts.len() {
            out.push((line, part.replace('\n', " ")));
        }
        line += part.matches('\n').count();
    }
    out
}

#[test]
fn every_inline_command_names_real_flags() {
    let mut helps: std::collections::BTreeMap<Vec<String>, Option<String>> = Default::default();
    let mut failures = Vec::new();
    let mut checked = 0;
    for (path, text) in docs() {
        let name = path.strip_prefix(root()).unwrap().display().to_string();
        for (line_no, span) in inline_spans(&text) {
            for args in invocations(&span) {
                // the subcommand path: one word, two for `reference` and `theory`
                let mut sub: Vec<String> = Vec::new();
                for w in args.iter().take(2) {
                    if w.starts_with('-') || !w.chars().all(|c| c.is_ascii_lowercase() || c == '-')
                    {
                        break;
                    }
                    sub.push(w.clone());
                    if !matches!(sub[0].as_str(), "reference" | "theory") {
                        break;
                    }
                }
                if sub.is_empty() {
                    continue;
                }
                checked += 1;
                let h = helps.entry(sub.clone()).or_insert_with(|| help(&sub));
                let Some(h) = h else {
                    failures.push(format!(
                        "{name}:{line_no}: `isojam {}`: no subcommand `{}`",
                        span,
                        sub.join(" ")
                    ));
                    continue;
                };
                for w in &args {
                    for flag in w
                        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '-'))
                        .filter(|f| f.starts_with("--") && f.len() > 2)
                    {
                        let listed = h
                            .split(|c: char| !(c.is_ascii_alphanumeric() || c == '-'))
                            .any(|t| t == flag);
                        if !listed {
                            failures.push(format!(
                                "{name}:{line_no}: `{span}`: `isojam {} --help` lists no {flag}",
                                sub.join(" ")
                            ));
                        }
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(checked >= 10, "only {checked} inline commands found");
}

#[test]
fn files_the_docs_say_the_quick_audit_writes_are_written() {
    let cli = std::fs::read_to_string(root().join("docs/cli.md")).unwrap();
    let start = cli
        .find("<!-- audit-writes -->")
        .expect("docs/cli.md marks the audit's files with <!-- audit-writes -->");
    let end = cli.find("<!-- /audit-writes -->").expect("closing marker");
    let listed: Vec<String> = inline_spans(&cli[start..end])
        .into_iter()
        .map(|(_, s)| s)
        .filter(|s| s.starts_with("DIR/"))
        .collect();
    assert!(!listed.is_empty());
    // report --from redraws with the same writer the audit uses (compose): run it on a run.json
    // of the --quick variant with no measurements
    let dir = tempfile::tempdir().unwrap();
    let from = dir.path().join("from");
    std::fs::create_dir_all(&from).unwrap();
    let run = isojam::audit::RunRecord {
        version: isojam::VERSION.into(),
        variant: isojam::audit::Variant::Quick.label().into(),
        edge: None,
        count: None,
        seconds: 1.0,
        measurements: Vec::new(),
        findings_md: String::new(),
        findings_html: String::new(),
    };
    std::fs::write(from.join("run.json"), serde_json::to_string(&run).unwrap()).unwrap();
    let out = dir.path().join("out");
    let status = Command::new(bin())
        .args(["report", "--from"])
        .arg(&from)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let report_src = std::fs::read_to_string(root().join("src/audit/report/write.rs")).unwrap();
    let data_src = std::fs::read_to_string(root().join("src/audit/run/data.rs")).unwrap();
    let scenes = Command::new(bin())
        .args(["scenes", "--json"])
        .output()
        .unwrap();
    let scenes = String::from_utf8_lossy(&scenes.stdout).into_owned();
    for f in &listed {
        let f = &f["DIR/".len()..];
        let ok = match f {
            "claims.csv" | "report.md" | "report.html" => out.join(f).is_file(),
            "run.json" => report_src.contains("dir.join(\"run.json\")"),
            "NAME.svg" => !isojam::audit::FIGURES.is_empty(),
            "packings/" => data_src.contains("out.join(\"packings\")"),
            "SCENE/relaxations.csv" => {
                data_src.contains("join(&sc.name).join(\"relaxations.csv\")")
                    && ["fig3b", "s4-s6", "fig4b", "s9"]
                        .iter()
                        .all(|s| scenes.contains(s))
            }
            other => {
                let svg = other.strip_suffix(".svg");
                svg.is_some_and(|n| isojam::audit::FIGURES.contains(&n))
            }
        };
        assert!(
            ok,
            "docs/cli.md says `audit --quick` writes DIR/{f}; it does not"
        );
    }
}

/// A date 2026-12-21 style or a committed file under reference/ in a block of text.
fn dated_or_sourced(block: &str) -> bool {
    let b = block.as_bytes();
    let dated = (0..b.len().saturating_sub(9)).any(|i| {
        b[i..i + 10].iter().enumerate().all(|(k, c)| {
            if k == 4 || k == 7 {
                *c == b'-'
            } else {
                c.is_ascii_digit()
            }
        })
    });
    dated || block.contains("reference/") && block.contains(".csv")
}

#[test]
fn every_measured_figure_of_the_performance_page_is_dated_or_sourced() {
    let text = std::fs::read_to_string(root().join("docs/performance.md")).unwrap();
    // sections: a heading and what follows it; each must be dated or name its data file
    let mut failures = Vec::new();
    for section in text.split("\n## ").skip(1) {
        let quotes_numbers = section
            .lines()
            .skip(1)
            .any(|l| l.starts_with('|') && l.chars().any(|c| c.is_ascii_digit()));
        if quotes_numbers && !dated_or_sourced(section) {
            failures.push(section.lines().next().unwrap_or("").to_string());
        }
    }
    assert!(
        failures.is_empty(),
        "sections of docs/performance.md with measured tables but no date or data file: {failures:?}"
    );
}
