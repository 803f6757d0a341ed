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

/// The paths in a `use` group's text (`a::{b, c::{d, e}}, f`), each as
/// its segments; a glob (`*`) ends a path.
fn group_paths(text: &str) -> Vec<Vec<String>> {
    // Split at the commas of this level.
    let mut items = Vec::new();
    let (mut depth, mut start) = (0, 0);
    for (i, c) in text.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                items.push(&text[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    items.push(&text[start..]);
    let mut out = Vec::new();
    for item in items {
        let item = item.trim();
        if item.is_empty() {
            continue;
        }
        let mut head = Vec::new();
        let mut rest = item;
        loop {
            if let Some(inner) = rest.strip_prefix('{') {
                let inner = inner.strip_suffix('}').unwrap_or(inner);
                for p in group_paths(inner) {
                    let mut q = head.clone();
                    q.extend(p);
                    out.push(q);
                }
                break;
            }
            let word: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == '*')
                .collect();
            if word.is_empty() {
                out.push(head);
                break;
            }
            head.push(word.clone());
            rest = rest[word.len()..].trim_start();
            match rest.strip_prefix("::") {
                Some(r) => rest = r.trim_start(),
                None => {
                    out.push(head);
                    break;
                }
            }
        }
    }
    out
}

/// The end of the `use` group or path that starts `text`: its closing
/// brace, or the first character that cannot be in a path.
fn path_text(text: &str) -> &str {
    let mut depth = 0;
    for (i, c) in text.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => return &text[..i],
            '}' => {
                depth -= 1;
                if depth == 0 {
                    return &text[..=i];
                }
            }
            c if depth == 0 && !(c.is_alphanumeric() || c == '_' || c == ':' || c == '*') => {
                return &text[..i];
            }
            _ => {}
        }
    }
    text
}

/// The module paths a module's code names: `crate::a::b` gives `[a, b]`,
/// `super::x` in `[p, q]` gives `[p, x]`, and `use crate::{a, b::{c, d}}`
/// gives each.
fn references(m: &Module) -> Vec<Vec<String>> {
    let mut refs = Vec::new();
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
            for p in group_paths(path_text(rest)) {
                let mut q = base.clone();
                q.extend(p);
                refs.push(q);
            }
        }
    }
    refs
}

/// What the `pub use` lines of each folder's `mod.rs` (and of `lib.rs`)
/// re-export: `(folder, name)` to the module path that defines the name,
/// and, for a glob, `(folder, "*")` to every module the folder re-exports
/// from.
fn re_exports(mods: &[Module]) -> BTreeMap<(Vec<String>, String), Vec<Vec<String>>> {
    let mut map: BTreeMap<(Vec<String>, String), Vec<Vec<String>>> = BTreeMap::new();
    for m in mods {
        let mut rest = m.code.as_str();
        while let Some(i) = rest.find("pub use ") {
            rest = &rest[i + "pub use ".len()..];
            let (base, text) = if let Some(r) = rest.strip_prefix("crate::") {
                (Vec::new(), r)
            } else if let Some(r) = rest.strip_prefix("super::") {
                (m.path[..m.path.len().saturating_sub(1)].to_vec(), r)
            } else {
                (m.path.clone(), rest)
            };
            for p in group_paths(path_text(text)) {
                let Some(name) = p.last().cloned() else {
                    continue;
                };
                let mut from = base.clone();
                from.extend(p[..p.len() - 1].iter().cloned());
                map.entry((m.path.clone(), name))
                    .or_default()
                    .push(from.clone());
                map.entry((m.path.clone(), "*".into()))
                    .or_default()
                    .push(from);
            }
        }
    }
    map
}

/// A referenced path with its re-exports followed: `super::Name`, where the
/// folder's `mod.rs` re-exports `Name` from a file, names that file.
fn resolved(
    path: Vec<String>,
    known: &BTreeSet<Vec<String>>,
    exports: &BTreeMap<(Vec<String>, String), Vec<Vec<String>>>,
) -> Vec<Vec<String>> {
    // The longest known module that the path starts with, and the name
    // after it.
    let mut k = path.len();
    while k > 0 && !known.contains(&path[..k]) {
        k -= 1;
    }
    let (module, name) = (path[..k].to_vec(), path.get(k).cloned());
    match name.and_then(|n| exports.get(&(module.clone(), n))) {
        Some(from) => from
            .iter()
            .filter(|f| **f != module)
            .flat_map(|f| resolved(f.clone(), known, exports))
            .chain(std::iter::once(module.clone()))
            .collect(),
        None => vec![module],
    }
}

/// The edges between the units that `unit_of` maps module paths to (None:
/// not a unit at this level), without self-loops; references are followed
/// through re-exports to the modules that define what they name.
fn graph(
    mods: &[Module],
    unit_of: impl Fn(&[String]) -> Option<String>,
) -> BTreeMap<String, BTreeSet<String>> {
    let known: BTreeSet<Vec<String>> = mods.iter().map(|m| m.path.clone()).collect();
    let exports = re_exports(mods);
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for m in mods {
        let Some(from) = unit_of(&m.path) else {
            continue;
        };
        g.entry(from.clone()).or_default();
        for r in references(m) {
            for target in resolved(r, &known, &exports) {
                if let Some(to) = unit_of(&target)
                    && to != from
                {
                    g.entry(from.clone()).or_default().insert(to);
                }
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

/// The cycles that [`cycles_in`] finds in a crate of these files, written
/// to a folder of their own.
fn cycles_of_files(files: &[(&str, &str)]) -> Vec<String> {
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("skyroute-layout-{}-{n}", std::process::id()));
    for (name, text) in files {
        let p = dir.join(name);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    }
    let found = cycles_in(&dir);
    std::fs::remove_dir_all(&dir).unwrap();
    found
}

#[test]
fn the_cycle_check_finds_a_cycle() {
    // Two layers that name each other, and two rooms of one layer.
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
    let found = cycles_of_files(&files);
    assert_eq!(found.len(), 2, "{found:?}");
    assert!(found[0].contains("layers a -> b -> a"), "{found:?}");
    assert!(found[1].contains("files x -> y -> x"), "{found:?}");
}

#[test]
fn the_cycle_check_follows_re_exports_and_nested_groups() {
    // `y` names `X` through the folder's re-export, and `b` names `a` in a
    // nested group: both cycles must be found.
    let files = [
        ("lib.rs", "pub mod a;\npub mod b;\n"),
        ("a/mod.rs", "mod x;\nmod y;\npub use x::X;\npub use y::Y;\n"),
        ("a/x.rs", "use super::Y;\npub struct X;\n"),
        ("a/y.rs", "use super::X;\npub struct Y;\nuse crate::b::B;\n"),
        ("b.rs", "use crate::{c::D, a::{X, Y}};\npub struct B;\n"),
        ("c.rs", "pub struct D;\n"),
    ];
    let found = cycles_of_files(&files);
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
