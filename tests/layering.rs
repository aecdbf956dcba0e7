//! The layering ARCHITECTURE.md states, held against the code.
//!
//! * `src/`: ARCHITECTURE.md's "Dependency order" names every top-level
//!   module of the crate, lowest first; a path `crate::X` in a module's code
//!   (comments aside) may name only `X` below it. A module the order does
//!   not name, or a path that points up the order, fails with its file and
//!   line.
//! * `python/src/`: the binding's files import each other without a circle.
//! * No Rust file over 800 lines, and the Python package's `__init__.py`
//!   under 300.
//!
//! The checker itself is tested on made-up sources first, so that a
//! deliberately added upward `use` is seen to fail (`upward_use_fails`).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The `.rs` files under `dir`, as `(path relative to dir, text)`, sorted.
fn sources(dir: &Path) -> Vec<(String, String)> {
    fn walk(base: &Path, dir: &Path, out: &mut Vec<(String, String)>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir)
            .unwrap_or_else(|e| panic!("read {}: {e}", dir.display()))
            .filter_map(|e| e.ok().map(|e| e.path()))
            .collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(base, &p, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let rel = p.strip_prefix(base).unwrap().to_string_lossy().into_owned();
                let text = std::fs::read_to_string(&p).unwrap();
                out.push((rel, text));
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out
}

/// Every `crate::NAME` of `text`'s code (comments, doc comments included,
/// left out), as `(NAME, line number)`.
fn crate_paths(text: &str) -> Vec<(String, usize)> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let code = line.split("//").next().unwrap_or("");
        let mut rest = code;
        while let Some(at) = rest.find("crate::") {
            let before = rest[..at].chars().last();
            rest = &rest[at + "crate::".len()..];
            // `tiresweep_crate::` or `$crate::` are not this crate's root.
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '$') {
                continue;
            }
            let name: String = rest
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            if !name.is_empty() {
                out.push((name, i + 1));
            }
        }
    }
    out
}

/// The top-level module of a file of `src/` (`model/exact/mod.rs` is
/// `model`, `problem.rs` is `problem`); `None` for the crate roots.
fn top_module(rel: &str) -> Option<String> {
    let first = rel.split('/').next()?;
    let name = first.strip_suffix(".rs").unwrap_or(first);
    (!matches!(name, "lib" | "main")).then(|| name.to_string())
}

/// The dependency order of ARCHITECTURE.md: the first fenced block under
/// the heading `### Dependency order`, module names separated by `→`.
fn stated_order(architecture: &str) -> Vec<String> {
    let section = architecture
        .split("### Dependency order")
        .nth(1)
        .expect("ARCHITECTURE.md has a `### Dependency order` section");
    let block = section
        .split("```")
        .nth(1)
        .expect("the dependency order is a fenced block");
    block
        .split(['→', '\n'])
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty() && !s.starts_with("text"))
        .collect()
}

/// Each use that breaks the order, in words (`file:line: a uses b, which
/// lies above it`), and each module the order does not name.
fn violations(order: &[String], files: &[(String, String)]) -> Vec<String> {
    let rank: BTreeMap<&str, usize> = order
        .iter()
        .enumerate()
        .map(|(i, m)| (m.as_str(), i))
        .collect();
    let mut out = Vec::new();
    for (rel, text) in files {
        let Some(top) = top_module(rel) else { continue };
        let Some(&mine) = rank.get(top.as_str()) else {
            out.push(format!(
                "src/{rel}: module `{top}` is not named in ARCHITECTURE.md's dependency order"
            ));
            continue;
        };
        for (used, line) in crate_paths(text) {
            if used == top {
                continue;
            }
            match rank.get(used.as_str()) {
                None => out.push(format!(
                    "src/{rel}:{line}: `crate::{used}` is not a module of the dependency order"
                )),
                Some(&theirs) if theirs > mine => out.push(format!(
                    "src/{rel}:{line}: `{top}` uses `crate::{used}`, which lies above it in the dependency order"
                )),
                Some(_) => {}
            }
        }
    }
    out
}

/// A circle among the files of a flat crate (`a.rs` naming `crate::b`),
/// as the files round it, if there is one.
fn file_circle(files: &[(String, String)]) -> Option<Vec<String>> {
    let names: BTreeSet<String> = files
        .iter()
        .filter_map(|(rel, _)| rel.strip_suffix(".rs").map(str::to_string))
        .collect();
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (rel, text) in files {
        let Some(me) = rel.strip_suffix(".rs") else {
            continue;
        };
        for (used, _) in crate_paths(text) {
            if used != me && names.contains(&used) {
                edges.entry(me.to_string()).or_default().insert(used);
            }
        }
    }
    // Depth-first search with the path on a stack.
    fn visit(
        n: &str,
        edges: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(n.to_string(), 1);
        path.push(n.to_string());
        for m in edges.get(n).into_iter().flatten() {
            match state.get(m.as_str()).copied().unwrap_or(0) {
                1 => {
                    let from = path.iter().position(|p| p == m).unwrap();
                    let mut circle = path[from..].to_vec();
                    circle.push(m.clone());
                    return Some(circle);
                }
                0 => {
                    if let Some(c) = visit(m, edges, state, path) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        path.pop();
        state.insert(n.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for n in &names {
        if state.get(n.as_str()).copied().unwrap_or(0) == 0 {
            if let Some(c) = visit(n, &edges, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

fn strings(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

fn file(rel: &str, text: &str) -> (String, String) {
    (rel.to_string(), text.to_string())
}

#[test]
fn upward_use_fails() {
    let order = strings(&["error", "model", "cli"]);
    let ok = vec![
        file("error.rs", "pub struct E;\n"),
        file(
            "model/mod.rs",
            "use crate::error::E;\n// crate::cli in a comment\n",
        ),
        file("cli/mod.rs", "use crate::model;\nuse crate::error::E;\n"),
        file("lib.rs", "pub mod cli;\n"),
    ];
    assert_eq!(violations(&order, &ok), Vec::<String>::new());
    let mut up = ok.clone();
    up[1].1.push_str("use crate::cli::run;\n");
    let v = violations(&order, &up);
    assert_eq!(v.len(), 1, "{v:?}");
    assert!(
        v[0].starts_with("src/model/mod.rs:3: `model` uses `crate::cli`"),
        "{v:?}"
    );
    // A path inside an expression counts as a use.
    let mut inline = ok.clone();
    inline[0].1.push_str("fn f() { crate::model::g() }\n");
    assert_eq!(violations(&order, &inline).len(), 1);
    // A module the order does not name fails too.
    let mut unnamed = ok;
    unnamed.push(file("extra.rs", "use crate::error::E;\n"));
    assert_eq!(violations(&order, &unnamed).len(), 1);
}

#[test]
fn file_circles_are_found() {
    let flat = vec![
        file("a.rs", "use crate::b::x;\n"),
        file("b.rs", "use crate::c::y;\n"),
        file("c.rs", "pub fn y() {}\n"),
    ];
    assert_eq!(file_circle(&flat), None);
    let mut round = flat;
    round[2].1.push_str("use crate::a::z;\n");
    assert_eq!(file_circle(&round), Some(strings(&["a", "b", "c", "a"])));
}

#[test]
fn architecture_names_the_order() {
    let text = std::fs::read_to_string(root().join("ARCHITECTURE.md")).unwrap();
    let order = stated_order(&text);
    assert!(order.len() >= 10, "{order:?}");
    assert_eq!(order.first().map(String::as_str), Some("error"));
    assert_eq!(order.last().map(String::as_str), Some("cli"));
}

#[test]
fn src_uses_point_down_the_stated_order() {
    let text = std::fs::read_to_string(root().join("ARCHITECTURE.md")).unwrap();
    let order = stated_order(&text);
    let files = sources(&root().join("src"));
    let v = violations(&order, &files);
    assert!(
        v.is_empty(),
        "{} uses against ARCHITECTURE.md's dependency order {order:?}:\n{}",
        v.len(),
        v.join("\n")
    );
}

#[test]
fn binding_files_have_no_circle() {
    let files = sources(&root().join("python/src"));
    assert!(files.len() > 5);
    if let Some(c) = file_circle(&files) {
        panic!("python/src imports in a circle: {}", c.join(" -> "));
    }
}

/// A file that keeps growing is a folder waiting to be named: no Rust file
/// of the crate or the binding over 800 lines, and the Python package's
/// `__init__.py` (re-exports and `__all__`) under 300.
#[test]
fn no_file_outgrows_its_subject() {
    let mut long = Vec::new();
    for dir in ["src", "python/src"] {
        for (rel, text) in sources(&root().join(dir)) {
            let n = text.lines().count();
            if n > 800 {
                long.push(format!("{dir}/{rel}: {n} lines"));
            }
        }
    }
    let init = std::fs::read_to_string(root().join("python/tiresweep/__init__.py")).unwrap();
    let n = init.lines().count();
    if n >= 300 {
        long.push(format!("python/tiresweep/__init__.py: {n} lines"));
    }
    assert!(long.is_empty(), "split these by subject: {long:?}");
}
