//! The layout's rules, checked on the source: no module cycles, and the
//! planning library free of terminal and command-line crates.
//!
//! A module depends on another when its code (not its comments, not its
//! `#[cfg(test)]` part) names it: `crate::other`, `super::other` or a
//! `use` of either. Cycles are looked for at two levels: between the
//! top-level modules of a crate (its layers: `model`, `scenario`, `rules`,
//! ...) and between the sibling files of each folder (the rooms of a layer;
//! a folder's `mod.rs`, which declares them, is left out).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A module path (`["search", "plain"]`) and the code of its file.
struct Module {
    path: Vec<String>,
    code: String,
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The code of a file without comments, string contents and its
/// `#[cfg(test)]` items (which come last in every file of this project).
fn code_of(text: &str) -> String {
    let text = match text.find("#[cfg(test)]") {
        Some(i) => &text[..i],
        None => text,
    };
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        let line = match line.find("//") {
            Some(i) => &line[..i],
            None => line,
        };
        // Drop string literals: their text is not code.
        let mut in_str = false;
        let mut prev = ' ';
        for c in line.chars() {
            if c == '"' && prev != '\\' {
                in_str = !in_str;
            } else if !in_str {
                out.push(c);
            }
            prev = c;
        }
        out.push('\n');
    }
    out
}

/// Every `.rs` file under `src`, as a module.
fn modules(src: &Path) -> Vec<Module> {
    fn walk(dir: &Path, src: &Path, out: &mut Vec<Module>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, src, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let rel = p.strip_prefix(src).unwrap();
                let mut path: Vec<String> = rel
                    .iter()
                    .map(|s| s.to_string_lossy().trim_end_matches(".rs").to_string())
                    .collect();
                if path
                    .last()
                    .is_some_and(|l| l == "mod" || l == "lib" || l == "main")
                {
                    path.pop();
                }
                let text = std::fs::read_to_string(&p).unwrap();
                out.push(Module {
                    path,
                    code: code_of(&text),
                });
            }
        }
    }
    let mut out = Vec::new();
    walk(src, src, &mut out);
    out
}

/// The module paths a module's code names: `crate::a::b` gives `[a, b]`,
/// `super::x` in `[p, q]` gives `[p, x]`, and `use crate::{a, b::c}` gives
/// both.
fn references(m: &Module) -> Vec<Vec<String>> {
    let mut refs = Vec::new();
    let words = |s: &str| -> Vec<String> {
        s.split("::")
            .map(|w| {
                w.trim()
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect::<String>()
            })
            .take_while(|w| !w.is_empty())
            .collect()
    };
    for (prefix, base) in [
        ("crate::", Vec::new()),
        // `super` of a file's module is its parent; of a `mod.rs`, the
        // folder's parent too (the file is the folder's module).
        ("super::", m.path[..m.path.len().saturating_sub(1)].to_vec()),
    ] {
        let mut rest = m.code.as_str();
        while let Some(i) = rest.find(prefix) {
            let before = rest[..i].chars().last();
            rest = &rest[i + prefix.len()..];
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
                continue;
            }
            if let Some(group) = rest.strip_prefix('{') {
                let end = group.find('}').unwrap_or(group.len());
                for item in group[..end].split(',') {
                    let mut p = base.clone();
                    p.extend(words(item));
                    refs.push(p);
                }
            } else {
                let mut p = base.clone();
                p.extend(words(rest));
                refs.push(p);
            }
        }
    }
    refs
}

/// The edges between the units that `unit_of` maps module paths to (None:
/// not a unit at this level), without self-loops.
fn graph(
    mods: &[Module],
    unit_of: impl Fn(&[String]) -> Option<String>,
) -> BTreeMap<String, BTreeSet<String>> {
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for m in mods {
        let Some(from) = unit_of(&m.path) else {
            continue;
        };
        g.entry(from.clone()).or_default();
        for r in references(m) {
            if let Some(to) = unit_of(&r)
                && to != from
            {
                g.entry(from.clone()).or_default().insert(to);
            }
        }
    }
    g
}

/// A cycle of the graph, if it has one.
fn cycle(g: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        n: &str,
        g: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(n.to_string(), 1);
        stack.push(n.to_string());
        for m in g.get(n).into_iter().flatten() {
            match state.get(m.as_str()).copied().unwrap_or(0) {
                0 => {
                    if let Some(c) = visit(m, g, state, stack) {
                        return Some(c);
                    }
                }
                1 => {
                    let i = stack.iter().position(|s| s == m).unwrap();
                    let mut c = stack[i..].to_vec();
                    c.push(m.clone());
                    return Some(c);
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(n.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for n in g.keys() {
        if state.get(n.as_str()).copied().unwrap_or(0) == 0
            && let Some(c) = visit(n, g, &mut state, &mut Vec::new())
        {
            return Some(c);
        }
    }
    None
}

/// The cycles of a crate's source, at both levels, as messages.
fn cycles_in(src: &Path) -> Vec<String> {
    let mods = modules(src);
    let known: BTreeSet<Vec<String>> = mods.iter().map(|m| m.path.clone()).collect();
    let mut found = Vec::new();
    let layers = graph(&mods, |p| p.first().cloned());
    if let Some(c) = cycle(&layers) {
        found.push(format!("{}: layers {}", src.display(), c.join(" -> ")));
    }
    // Sibling files of each folder below the crate's root (whose files
    // are the layers).
    let folders: BTreeSet<Vec<String>> = known
        .iter()
        .filter(|p| p.len() > 1)
        .map(|p| p[..p.len() - 1].to_vec())
        .collect();
    for folder in folders {
        let n = folder.len();
        let g = graph(&mods, |p| {
            (p.len() > n && p[..n] == folder[..] && known.contains(&p[..n + 1]))
                .then(|| p[n].clone())
        });
        if let Some(c) = cycle(&g) {
            found.push(format!(
                "{}/{}: files {}",
                src.display(),
                folder.join("/"),
                c.join(" -> ")
            ));
        }
    }
    found
}

#[test]
fn no_module_cycles_in_the_library_or_the_program() {
    let mut found = Vec::new();
    for src in [root().join("core/src"), root().join("src")] {
        found.extend(cycles_in(&src));
    }
    assert!(found.is_empty(), "module cycles:\n{}", found.join("\n"));
}

#[test]
fn the_cycle_check_finds_a_cycle() {
    // Two layers that name each other, and two rooms of one layer.
    let dir = std::env::temp_dir().join(format!("skyroute-layout-{}", std::process::id()));
    let files = [
        ("lib.rs", "pub mod a;\npub mod b;\n"),
        ("a/mod.rs", "mod x;\nmod y;\nuse crate::b::Thing;\n"),
        ("a/x.rs", "use super::y::Y;\npub struct X;\n"),
        ("a/y.rs", "pub struct Y(super::x::X);\n"),
        (
            "b.rs",
            "use crate::{a::X, a};\n// crate::nothing in a comment\n",
        ),
    ];
    for (name, text) in files {
        let p = dir.join(name);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    }
    let found = cycles_in(&dir);
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(found.len(), 2, "{found:?}");
    assert!(found[0].contains("layers a -> b -> a"), "{found:?}");
    assert!(found[1].contains("files x -> y -> x"), "{found:?}");
}

#[test]
fn the_library_depends_on_no_terminal_or_command_line_crate() {
    let manifest = std::fs::read_to_string(root().join("core/Cargo.toml")).unwrap();
    let deps = manifest
        .split("[dependencies]")
        .nth(1)
        .expect("core/Cargo.toml has dependencies");
    let deps = deps.split("\n[").next().unwrap();
    for name in ["clap", "ratatui", "crossterm"] {
        assert!(
            !deps.lines().any(|l| l.trim_start().starts_with(name)),
            "core/Cargo.toml depends on {name}"
        );
    }
}
