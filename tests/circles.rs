//! No circle of imports inside any folder of `src/`. `tests/layers.rs` orders the top-level
//! modules; this test looks inside every folder: its files and subfolders are the nodes (the
//! folder's own file, `mod.rs` or `NAME.rs` beside it, is one node too, "(face)"), and an edge
//! runs from one to another when code in the first names the second through `crate::…`,
//! `super::…`, `self::…` or a `use` of its own child. A name the face re-exports
//! (`pub use child::X`) or imports (`use child::X`, visible to its children) counts as the
//! child it comes from; a name the face defines counts as the face. The face's re-exports are
//! its door, not code of its own, so they are no edge. Comment lines and everything from
//! `#[cfg(test)]` on (the unit tests at the end of a file) are left out, as are glob imports.
//!
//! `ISOJAM_SRC=DIR cargo test --release --test circles` checks another tree (e.g. an older
//! checkout's `src/`).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A module path inside one crate, e.g. `["audit", "claims", "table"]`.
type ModPath = Vec<String>;

/// One source file: which crate (the library or the binary), its module path, its text.
struct SourceFile {
    bin: bool,
    module: ModPath,
    path: PathBuf,
    text: String,
}

fn src_root() -> PathBuf {
    std::env::var_os("ISOJAM_SRC")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("src"))
}

/// Every `.rs` file under `root` with its module path (`lib.rs` and `main.rs` are the roots;
/// `src/cli/` belongs to the binary, everything else to the library).
fn sources(root: &Path) -> Vec<SourceFile> {
    let mut out = Vec::new();
    let mut dirs = vec![root.to_path_buf()];
    while let Some(d) = dirs.pop() {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                dirs.push(p);
                continue;
            }
            if p.extension().is_none_or(|x| x != "rs") {
                continue;
            }
            let rel = p.strip_prefix(root).unwrap();
            let mut module: ModPath = rel
                .with_extension("")
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            if module.last().is_some_and(|l| l == "mod") {
                module.pop();
            }
            if module == ["lib"] || module == ["main"] {
                module.clear();
            }
            let bin = rel.starts_with("cli") || rel == Path::new("main.rs");
            out.push(SourceFile {
                bin,
                module,
                text: std::fs::read_to_string(&p).unwrap(),
                path: p,
            });
        }
    }
    out
}

/// The code lines of a file: no comment lines, nothing from its `#[cfg(test)]` on.
fn code_lines(text: &str) -> impl Iterator<Item = &str> {
    text.lines()
        .take_while(|l| !l.trim_start().starts_with("#[cfg(test)]"))
        .filter(|l| !l.trim_start().starts_with("//"))
}

/// The paths a line names from `crate::`, `super::` or `self::`, resolved against `module`
/// (each as its segments; a grouped import gives one path per member, globs none).
fn named_paths(line: &str, module: &ModPath) -> Vec<ModPath> {
    let mut out = Vec::new();
    let bytes = line.as_bytes();
    let mut i = 0;
    if let Some(relative) = relative_use(line) {
        for member in expand(relative) {
            let mut p = module.clone();
            p.extend(member);
            out.push(p);
        }
    }
    while i < line.len() {
        if !line.is_char_boundary(i) {
            i += 1;
            continue;
        }
        let rest = &line[i..];
        let starts = ["crate::", "super::", "self::"]
            .iter()
            .any(|p| rest.starts_with(p));
        let boundary = i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_');
        if !(starts && boundary) {
            i += 1;
            continue;
        }
        let (base, tail) = prefix(rest, module);
        let consumed = rest.len() - tail.len();
        for member in expand(tail) {
            let mut p = base.clone();
            p.extend(member);
            out.push(p);
        }
        i += consumed.max(1);
    }
    out
}

/// The path of a `use` without `crate::`, `super::` or `self::` (one into the file's own
/// child modules, or an outside crate's, which names no node).
fn relative_use(line: &str) -> Option<&str> {
    let t = line.trim_start();
    let t = t
        .strip_prefix("pub(crate) ")
        .or_else(|| t.strip_prefix("pub(super) "))
        .or_else(|| t.strip_prefix("pub "))
        .unwrap_or(t);
    let u = t.strip_prefix("use ")?;
    let absolute = ["crate::", "super::", "self::", "::"]
        .iter()
        .any(|p| u.starts_with(p));
    (!absolute).then_some(u)
}

/// A `pub use` (any visibility but private): a re-export.
fn is_reexport(line: &str) -> bool {
    let t = line.trim_start();
    t.starts_with("pub use ") || (t.starts_with("pub(") && t.contains(") use "))
}

/// The module a path's prefix (`crate::`, `super::super::`, `self::`) names, and the rest.
fn prefix<'a>(text: &'a str, module: &ModPath) -> (ModPath, &'a str) {
    if let Some(rest) = text.strip_prefix("crate::") {
        return (Vec::new(), rest);
    }
    let mut base = module.clone();
    let mut rest = text;
    if let Some(r) = rest.strip_prefix("self::") {
        return (base, r);
    }
    while let Some(r) = rest.strip_prefix("super::") {
        base.pop();
        rest = r;
    }
    (base, rest)
}

/// The member paths of `a::b::{c, d::e}` or `a::b::c` (segments up to the first non-path
/// character; `*` members and `self` dropped).
fn expand(text: &str) -> Vec<ModPath> {
    let mut segments = Vec::new();
    let mut rest = text;
    loop {
        if let Some(group) = rest.strip_prefix('{') {
            let end = matching_brace(group);
            let mut out = Vec::new();
            for member in split_top(&group[..end]) {
                for tail in expand(member.trim()) {
                    let mut p = segments.clone();
                    p.extend(tail);
                    out.push(p);
                }
            }
            return out;
        }
        let ident: String = rest
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        if ident.is_empty() {
            return if rest.starts_with('*') || segments.is_empty() {
                Vec::new()
            } else {
                vec![segments]
            };
        }
        rest = &rest[ident.len()..];
        if ident != "self" {
            segments.push(ident);
        }
        match rest.strip_prefix("::") {
            Some(r) => rest = r,
            None => return vec![segments],
        }
    }
}

fn matching_brace(text: &str) -> usize {
    let mut depth = 0;
    for (k, c) in text.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => return k,
            '}' => depth -= 1,
            _ => {}
        }
    }
    text.len()
}

fn split_top(text: &str) -> Vec<&str> {
    let (mut out, mut depth, mut start) = (Vec::new(), 0, 0);
    for (k, c) in text.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                out.push(&text[start..k]);
                start = k + 1;
            }
            _ => {}
        }
    }
    out.push(&text[start..]);
    out
}

/// The face's node.
const FACE: &str = "(face)";

/// The circles inside every folder of one crate's `files`: for each, the folder and the nodes
/// of one strongly connected set of more than one node, with an edge of it as evidence.
fn circles(files: &[&SourceFile]) -> Vec<String> {
    let modules: BTreeSet<&ModPath> = files.iter().map(|f| &f.module).collect();
    let folders: BTreeSet<ModPath> = modules
        .iter()
        .filter(|m| {
            modules
                .iter()
                .any(|n| n.len() > m.len() && n.starts_with(m))
        })
        .map(|m| (*m).clone())
        .collect();
    let mut out = Vec::new();
    for folder in &folders {
        let children: BTreeSet<String> = modules
            .iter()
            .filter(|m| m.len() > folder.len() && m.starts_with(folder))
            .map(|m| m[folder.len()].clone())
            .collect();
        let face = files.iter().find(|f| &f.module == folder);
        // names the face takes from its children (re-exported or imported)
        let mut from_child: BTreeMap<String, String> = BTreeMap::new();
        if let Some(face) = face {
            for line in code_lines(&face.text) {
                let (base, tail) = match relative_use(line) {
                    Some(u) => (face.module.clone(), u),
                    None => match line.trim_start().split_once("use ") {
                        Some((before, u)) if before.is_empty() || before.starts_with("pub") => {
                            prefix(u, &face.module)
                        }
                        _ => continue,
                    },
                };
                for member in expand(tail) {
                    let mut p = base.clone();
                    p.extend(member);
                    if p.len() > folder.len() + 1
                        && p.starts_with(folder)
                        && children.contains(&p[folder.len()])
                    {
                        let alias = p.last().unwrap().clone();
                        let alias = line
                            .split(" as ")
                            .nth(1)
                            .map(|a| a.trim_end_matches([';', '}', ' ']).to_string())
                            .filter(|_| !line.contains('{'))
                            .unwrap_or(alias);
                        from_child.insert(alias, p[folder.len()].clone());
                    }
                }
            }
        }
        let node_of = |p: &ModPath| -> Option<String> {
            if !p.starts_with(folder) || p.len() <= folder.len() {
                return None;
            }
            let next = &p[folder.len()];
            if children.contains(next) {
                Some(next.clone())
            } else {
                Some(
                    from_child
                        .get(next)
                        .cloned()
                        .unwrap_or_else(|| FACE.to_string()),
                )
            }
        };
        let mut edges: BTreeMap<String, BTreeMap<String, String>> = BTreeMap::new();
        for f in files
            .iter()
            .filter(|f| f.module.starts_with(folder) && f.module.len() >= folder.len())
        {
            let from = if f.module.len() == folder.len() {
                FACE.to_string()
            } else {
                f.module[folder.len()].clone()
            };
            for (k, line) in code_lines(&f.text).enumerate() {
                if from == FACE && is_reexport(line) {
                    // the folder's door: what it shows of its children, not code of its own
                    continue;
                }
                for p in named_paths(line, &f.module) {
                    if let Some(to) = node_of(&p) {
                        if to != from {
                            edges.entry(from.clone()).or_default().insert(
                                to,
                                format!("{}:{} names {}", f.path.display(), k + 1, p.join("::")),
                            );
                        }
                    }
                }
            }
        }
        for scc in strongly_connected(&edges) {
            let evidence: Vec<String> = scc
                .iter()
                .flat_map(|a| {
                    edges[a]
                        .iter()
                        .filter(|(b, _)| scc.contains(*b))
                        .map(move |(b, why)| format!("    {a} -> {b}: {why}"))
                })
                .collect();
            out.push(format!(
                "circle in src/{}: {}\n{}",
                folder.join("/"),
                scc.iter().cloned().collect::<Vec<_>>().join(", "),
                evidence.join("\n")
            ));
        }
    }
    out
}

/// The strongly connected sets of more than one node (Tarjan's algorithm, iterative enough
/// for the few dozen nodes of a folder).
fn strongly_connected(edges: &BTreeMap<String, BTreeMap<String, String>>) -> Vec<BTreeSet<String>> {
    struct State<'a> {
        edges: &'a BTreeMap<String, BTreeMap<String, String>>,
        index: BTreeMap<String, usize>,
        low: BTreeMap<String, usize>,
        stack: Vec<String>,
        on_stack: BTreeSet<String>,
        out: Vec<BTreeSet<String>>,
    }
    fn visit(s: &mut State, v: &str) {
        let k = s.index.len();
        s.index.insert(v.to_string(), k);
        s.low.insert(v.to_string(), k);
        s.stack.push(v.to_string());
        s.on_stack.insert(v.to_string());
        let next: Vec<String> = s
            .edges
            .get(v)
            .map(|m| m.keys().cloned().collect())
            .unwrap_or_default();
        for w in next {
            if !s.index.contains_key(&w) {
                visit(s, &w);
                let lw = s.low[&w];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(lw);
            } else if s.on_stack.contains(&w) {
                let iw = s.index[&w];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(iw);
            }
        }
        if s.low[v] == s.index[v] {
            let mut set = BTreeSet::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack.remove(&w);
                let done = w == v;
                set.insert(w);
                if done {
                    break;
                }
            }
            if set.len() > 1 {
                s.out.push(set);
            }
        }
    }
    let mut s = State {
        edges,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        out: Vec::new(),
    };
    let nodes: Vec<String> = edges.keys().cloned().collect();
    for v in nodes {
        if !s.index.contains_key(&v) {
            visit(&mut s, &v);
        }
    }
    s.out
}

fn circles_in(root: &Path) -> Vec<String> {
    let all = sources(root);
    let lib: Vec<&SourceFile> = all.iter().filter(|f| !f.bin).collect();
    let bin: Vec<&SourceFile> = all.iter().filter(|f| f.bin).collect();
    let mut out = circles(&lib);
    out.extend(circles(&bin));
    out
}

#[test]
fn no_folder_of_src_holds_a_circle_of_imports() {
    let found = circles_in(&src_root());
    assert!(found.is_empty(), "{}", found.join("\n"));
}

/// Writes `files` (path, text) under a fresh folder and returns it.
fn tree(files: &[(&str, &str)]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for (path, text) in files {
        let p = dir.path().join(path);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    }
    dir
}

/// The reader finds the circles it must: two files naming each other through `super::`, a
/// child naming a name its face re-exports from a sibling, and a path inside an expression;
/// and none in unit tests, comments or a downward import.
#[test]
fn the_reader_sees_the_circles_it_must() {
    let found = circles_in(
        tree(&[
            ("lib.rs", "pub mod a;\n"),
            ("a/mod.rs", "pub mod b;\npub mod c;\npub use c::Thing;\n"),
            ("a/b.rs", "use super::Thing;\n"),
            (
                "a/c.rs",
                "pub struct Thing;\nfn f() { crate::a::b::g(); }\n",
            ),
        ])
        .path(),
    );
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(
        found[0].starts_with("circle in src/a: b, c"),
        "{}",
        found[0]
    );
    let none = circles_in(
        tree(&[
            ("lib.rs", "pub mod a;\n"),
            ("a/mod.rs", "pub mod b;\npub mod c;\n"),
            ("a/b.rs", "use super::c::{Thing, Other as O};\n"),
            (
                "a/c.rs",
                "// super::b::x\npub struct Thing;\n#[cfg(test)]\nmod tests { use super::super::b::y; }\n",
            ),
        ])
        .path(),
    );
    assert!(none.is_empty(), "{none:?}");
    let face = circles_in(
        tree(&[
            ("lib.rs", "pub mod p;\n"),
            ("p.rs", "mod q;\nuse q::draw;\npub fn helper() { draw() }\n"),
            ("p/q.rs", "use super::helper;\npub fn draw() {}\n"),
        ])
        .path(),
    );
    assert_eq!(face.len(), 1, "the face and its child: {face:?}");
    let door = circles_in(
        tree(&[
            ("lib.rs", "pub mod p;\n"),
            ("p.rs", "mod q;\npub use q::draw;\npub fn helper() {}\n"),
            ("p/q.rs", "use super::helper;\npub fn draw() {}\n"),
        ])
        .path(),
    );
    assert!(door.is_empty(), "a re-export is no edge: {door:?}");
}

#[test]
fn paths_resolve_against_their_module() {
    let m: ModPath = vec!["audit".into(), "claims".into(), "table".into()];
    assert_eq!(
        named_paths("use super::{estimand::{At, Reading}, record::Record};", &m),
        [
            vec!["audit", "claims", "estimand", "At"],
            vec!["audit", "claims", "estimand", "Reading"],
            vec!["audit", "claims", "record", "Record"],
        ]
    );
    assert_eq!(
        named_paths("let x = super::super::run::SceneId::Fig3b;", &m),
        [vec!["audit", "run", "SceneId", "Fig3b"]]
    );
    assert!(named_paths("use super::*;", &m).is_empty());
}
