//! The layering of `src/lib.rs` holds: no module of the library imports from its own layer or
//! from a layer above (a circle of imports needs one such edge, so there is none either). The
//! layers are read from the numbered list of lib.rs's doc comment; every `crate::` path of every
//! module's source (comment lines left out: a doc link is no import) is checked against it.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// Layer of every module from lib.rs's `//! K. [`a`], [`b`] …` lines (a module's first mention).
fn layers(lib: &str) -> BTreeMap<String, usize> {
    let mut out = BTreeMap::new();
    let mut current = None;
    for line in lib.lines() {
        let Some(doc) = line.strip_prefix("//!") else {
            continue;
        };
        let doc = doc.trim_start();
        let numbered = doc
            .split_once(". ")
            .and_then(|(k, _)| k.parse::<usize>().ok());
        if let Some(k) = numbered {
            current = Some(k);
        } else if !line.starts_with("//!    ") {
            // only a numbered item and its indented continuation name modules
            current = None;
        }
        if let Some(k) = current {
            let mut rest = doc;
            while let Some(i) = rest.find("[`") {
                rest = &rest[i + 2..];
                let end = rest.find('`').unwrap();
                out.entry(rest[..end].to_string()).or_insert(k);
            }
        }
    }
    out
}

/// Top-level modules named by the `crate::` paths of one line of code: `crate::a::…` and every
/// item of `crate::{a, b::c, …}` that is a module (root items such as `crate::Result` or
/// `crate::VERSION` are not capitalised the same way and belong to no layer).
fn imported(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = line;
    while let Some(i) = rest.find("crate::") {
        rest = &rest[i + "crate::".len()..];
        let names: Vec<&str> = if let Some(group) = rest.strip_prefix('{') {
            let end = group.find('}').unwrap_or(group.len());
            group[..end].split(',').collect()
        } else {
            vec![rest]
        };
        for name in names {
            let ident: String = name
                .trim()
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            if ident.starts_with(|c: char| c.is_ascii_lowercase()) {
                out.push(ident);
            }
        }
    }
    out
}

/// The `.rs` files of a module (a file or a folder).
fn files(module: &str) -> Vec<PathBuf> {
    let file = src().join(format!("{module}.rs"));
    if file.exists() {
        return vec![file];
    }
    let mut out = Vec::new();
    let mut dirs = vec![src().join(module)];
    while let Some(d) = dirs.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                dirs.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// Every import of `module` that runs into its own layer or up: `(file, line, imported)`.
fn violations(layer: &BTreeMap<String, usize>, module: &str) -> Vec<String> {
    let own = layer[module];
    let mut out = Vec::new();
    for f in files(module) {
        let text = std::fs::read_to_string(&f).unwrap();
        for (k, line) in text.lines().enumerate() {
            if line.trim_start().starts_with("//") {
                continue;
            }
            for m in imported(line) {
                let Some(&l) = layer.get(&m) else {
                    out.push(format!(
                        "{}:{}: crate::{m} is in no layer",
                        f.display(),
                        k + 1
                    ));
                    continue;
                };
                if m != module && l >= own {
                    out.push(format!(
                        "{}:{}: {module} (layer {own}) imports crate::{m} (layer {l})",
                        f.display(),
                        k + 1
                    ));
                }
            }
        }
    }
    out
}

#[test]
fn every_module_imports_only_from_layers_below() {
    let lib = std::fs::read_to_string(src().join("lib.rs")).unwrap();
    let layer = layers(&lib);
    // the list names every module of the library, each once
    let declared: Vec<String> = lib
        .lines()
        .filter_map(|l| l.strip_prefix("pub mod "))
        .map(|l| l.trim_end_matches(';').to_string())
        .collect();
    let mut listed: Vec<String> = layer.keys().cloned().collect();
    let mut sorted = declared.clone();
    sorted.sort();
    listed.sort();
    assert_eq!(
        listed, sorted,
        "lib.rs's layer list and its `pub mod`s differ"
    );
    let bad: Vec<String> = declared
        .iter()
        .flat_map(|m| violations(&layer, m))
        .collect();
    assert!(
        bad.is_empty(),
        "imports against the layers of lib.rs:\n{}",
        bad.join("\n")
    );
}

/// The reader finds what it must: a grouped import, a path in an expression, and no root item.
#[test]
fn import_reader_sees_grouped_and_inline_paths() {
    assert_eq!(
        imported("use crate::{io, packing::Packing, IsojamError, Result};"),
        ["io", "packing"]
    );
    assert_eq!(
        imported("let p = crate::experiments::run::rings(x, crate::VERSION);"),
        ["experiments"]
    );
    let layer = layers("//! 0. [`units`], [`error`]\n//! 1. [`io`] (helpers, see [`error`])\n//! 2. [`geometry`]\n//!    and [`contact`]\n//!\n//! Not a layer: [`audit`]\n");
    assert_eq!(layer["io"], 1);
    assert_eq!(layer["contact"], 2);
    assert_eq!(layer["error"], 0, "a later mention does not move a module");
    assert!(!layer.contains_key("audit"));
}
