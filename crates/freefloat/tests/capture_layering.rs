//! The modules of `capture/` import each other without a cycle (issue 10, "Clean layering"): a
//! stage file never reaches back to the pipeline that runs it. Reads the crate's own sources.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// `capture/` module names a source file refers to (`super::x`, `crate::capture::x`, and
/// `stages::x` for the stage files).
fn references(text: &str, in_stages: bool) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let ident = |s: &str| -> String {
        s.chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect()
    };
    for (prefix, stages_rel) in [("crate::capture::", false), ("super::", in_stages)] {
        let mut rest = text;
        while let Some(i) = rest.find(prefix) {
            rest = &rest[i + prefix.len()..];
            let first = ident(rest);
            if first.is_empty() || first == "super" {
                continue;
            }
            let name = if stages_rel {
                format!("stages::{first}")
            } else if first == "stages" {
                let after = &rest[first.len()..];
                match after.strip_prefix("::") {
                    Some(r) if !ident(r).is_empty() => format!("stages::{}", ident(r)),
                    _ => continue,
                }
            } else {
                first
            };
            out.insert(name);
        }
    }
    out
}

fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/capture");
    let mut g = BTreeMap::new();
    for (dir, in_stages) in [(root.clone(), false), (root.join("stages"), true)] {
        for entry in std::fs::read_dir(&dir).expect("capture sources") {
            let path = entry.expect("entry").path();
            let Some(stem) = path.file_stem().and_then(|s| s.to_str()) else {
                continue;
            };
            if path.extension().and_then(|e| e.to_str()) != Some("rs") || stem == "mod" {
                continue;
            }
            let text = std::fs::read_to_string(&path).expect("source");
            // Unit tests may use anything of their module.
            let text = text.split("#[cfg(test)]").next().unwrap_or("");
            let name = if in_stages {
                format!("stages::{stem}")
            } else {
                stem.to_string()
            };
            let mut refs = references(text, in_stages);
            refs.remove(&name);
            g.insert(name, refs);
        }
    }
    g
}

/// A cycle through `node`, if any (depth-first search).
fn cycle(
    g: &BTreeMap<String, BTreeSet<String>>,
    node: &str,
    stack: &mut Vec<String>,
    done: &mut BTreeSet<String>,
) -> Option<Vec<String>> {
    if let Some(i) = stack.iter().position(|n| n == node) {
        let mut c = stack[i..].to_vec();
        c.push(node.to_string());
        return Some(c);
    }
    if done.contains(node) {
        return None;
    }
    stack.push(node.to_string());
    for next in g.get(node).into_iter().flatten() {
        if g.contains_key(next) {
            if let Some(c) = cycle(g, next, stack, done) {
                return Some(c);
            }
        }
    }
    stack.pop();
    done.insert(node.to_string());
    None
}

#[test]
fn capture_modules_import_each_other_without_a_cycle() {
    let g = graph();
    assert!(g.contains_key("plan") && g.contains_key("stages::tree_growth"), "{g:?}");
    let mut done = BTreeSet::new();
    for node in g.keys() {
        if let Some(c) = cycle(&g, node, &mut Vec::new(), &mut done) {
            panic!("import cycle in capture/: {}", c.join(" -> "));
        }
    }
}

#[test]
fn the_stage_files_do_not_import_the_pipeline() {
    let g = graph();
    for (name, refs) in &g {
        if name.starts_with("stages::") {
            for up in ["plan", "attempt", "view"] {
                assert!(!refs.contains(up), "{name} imports {up}");
            }
        }
    }
}

#[test]
fn the_reference_finder_sees_a_cycle() {
    // The test's own parser: a known cycle must be found, a chain must not.
    let mut g = BTreeMap::new();
    g.insert("a".to_string(), references("use super::b::X;", false));
    g.insert("b".to_string(), references("crate::capture::stages::c::f()", false));
    g.insert("stages::c".to_string(), references("use super::d; use crate::capture::a;", true));
    g.insert("stages::d".to_string(), BTreeSet::new());
    let c = cycle(&g, "a", &mut Vec::new(), &mut BTreeSet::new()).expect("a cycle");
    assert_eq!(c, ["a", "b", "stages::c", "a"]);
    g.get_mut("stages::c").map(|r| r.remove("a"));
    assert!(cycle(&g, "a", &mut Vec::new(), &mut BTreeSet::new()).is_none());
}
