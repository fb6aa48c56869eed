//! `lammps_inputs/` is what the generator writes today: every committed deck is regenerated
//! into a temporary folder from `reference/packing_700` and compared with the committed file
//! byte for byte, header aside (the header names the command and version). A failure names
//! the command that rewrites the folder.

use isojam::decks::reference::{committed_decks, DECKS_COMMAND};
use isojam::decks::strip_header;
use std::collections::BTreeSet;
use std::path::Path;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The command a developer runs to rewrite `lammps_inputs/` (printed on failure).
const REGENERATE: &str =
    "cargo run --release -- reference decks   (isojam reference decks: rewrites lammps_inputs/ from reference/packing_700, no LAMMPS run)";

fn files_in(dir: &Path) -> BTreeSet<String> {
    std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect()
}

#[test]
fn committed_decks_equal_the_generator() {
    let packing = isojam::packing::read_packing(&root().join("reference/packing_700")).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let decks = committed_decks(&packing, DECKS_COMMAND).unwrap();
    // every folder of lammps_inputs/ is a generated one
    let folders: BTreeSet<String> = files_in(&root().join("lammps_inputs"))
        .into_iter()
        .filter(|f| f != "README.md")
        .collect();
    let generated: BTreeSet<String> = decks
        .iter()
        .map(|(f, _)| f.trim_start_matches("lammps_inputs/").to_string())
        .collect();
    assert_eq!(
        folders, generated,
        "lammps_inputs/ holds folders the generator does not write (or misses one); regenerate with {REGENERATE}"
    );
    let mut stale = Vec::new();
    for (folder, deck) in &decks {
        let fresh = tmp.path().join(folder);
        deck.write(&fresh).unwrap();
        let committed = root().join(folder);
        let (have, want) = (files_in(&committed), files_in(&fresh));
        if have != want {
            stale.push(format!("{folder}: committed {have:?}, generated {want:?}"));
            continue;
        }
        for name in &want {
            let a = std::fs::read_to_string(committed.join(name)).unwrap();
            let b = std::fs::read_to_string(fresh.join(name)).unwrap();
            if strip_header(&a) != strip_header(&b) {
                let line = strip_header(&a)
                    .lines()
                    .zip(strip_header(&b).lines())
                    .position(|(x, y)| x != y)
                    .map_or("(lengths differ)".to_string(), |k| {
                        format!("first differing line {} after the header", k + 1)
                    });
                stale.push(format!("{folder}/{name}: {line}"));
            }
        }
    }
    assert!(
        stale.is_empty(),
        "committed decks differ from the generator:\n  {}\nregenerate with {REGENERATE}",
        stale.join("\n  ")
    );
}

/// The comparison can fail: a deck with one changed line is caught, header aside.
#[test]
fn a_changed_deck_line_is_caught_and_the_header_is_not() {
    let a = std::fs::read_to_string(root().join("lammps_inputs/static_700/in.static")).unwrap();
    // whichever command wrote it (`reference decks` or `reference regenerate`)
    let other_header = a.replacen("# command: isojam", "# command: isojam something else;", 1);
    assert_ne!(a, other_header);
    assert_eq!(strip_header(&a), strip_header(&other_header));
    let changed = a.replace("neighbor 0.2 bin", "neighbor 0.3 bin");
    assert_ne!(strip_header(&a), strip_header(&changed));
}

/// No generated file's header names an absolute path of the machine that wrote it.
#[test]
fn committed_headers_name_no_absolute_path() {
    for folder in files_in(&root().join("lammps_inputs")) {
        let dir = root().join("lammps_inputs").join(&folder);
        if !dir.is_dir() {
            continue;
        }
        for name in files_in(&dir) {
            let text = std::fs::read_to_string(dir.join(&name)).unwrap();
            let header = &text[..text.len() - strip_header(&text).len()];
            assert!(
                !header.is_empty(),
                "{folder}/{name} has no generated header"
            );
            for word in header.split_whitespace() {
                assert!(
                    !word.starts_with('/') && !word.contains(env!("CARGO_MANIFEST_DIR")),
                    "{folder}/{name}: header names the absolute path {word:?}; regenerate with {REGENERATE}"
                );
            }
        }
    }
}

/// The CLI writes no absolute path into a deck's header: a packing and an output folder given
/// as absolute paths outside the working folder appear as `…/NAME`.
#[test]
fn decks_cli_header_names_no_absolute_path() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("deck");
    // a working folder holding neither the packing nor the output (the temporary folder's
    // parent held the repository itself when it was cloned under /tmp: the packing then
    // appeared relative, `ci-clone/reference/packing_700`)
    let cwd = tempfile::tempdir().unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_isojam"))
        .current_dir(cwd.path())
        .args(["decks", "--packing"])
        .arg(root().join("reference/packing_700"))
        .args(["--r-in", "7", "--f2", "1e-5", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["in.relax", "data.packing"] {
        let text = std::fs::read_to_string(out.join(f)).unwrap();
        let header = &text[..text.len() - strip_header(&text).len()];
        assert!(header.contains("--packing …/packing_700"), "{header}");
        assert!(
            !header.contains(&*root().to_string_lossy())
                && !header.contains(&*tmp.path().to_string_lossy()),
            "{header}"
        );
    }
}

/// lammps_inputs/README.md names the commands that rewrite the folders, and the columns of
/// the relaxation decks' final dumps.
#[test]
fn lammps_inputs_readme_names_the_regenerating_commands() {
    let readme = std::fs::read_to_string(root().join("lammps_inputs/README.md")).unwrap();
    for needle in [
        "isojam reference decks",
        "isojam reference regenerate",
        "id type x y radius v_member",
        "respond --packing",
        "--from-lammps-dump",
    ] {
        assert!(readme.contains(needle), "README lacks {needle:?}");
    }
    for folder in files_in(&root().join("lammps_inputs")) {
        if folder != "README.md" {
            assert!(
                readme.contains(&format!("`{folder}/`")),
                "README lacks {folder}"
            );
        }
    }
}
