//! The crate's import direction (issue 10, STYLE.md "Shape"): reads every `crate::…` path in
//! `src/` and fails on an import of a module above the importer in the pipeline, and on an
//! import circle between top-level modules.
//!
//! The layers, lowest first (a module may use its own layer and the ones below it; within a
//! layer the modules must not form a circle):

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The pipeline, ground floor first: tables and shared types → design → vehicle/gears →
/// rating/clutch → simulation → life → pipeline → sweep → reports → main.
const LAYERS: &[&[&str]] = &[
    &["alloc", "units", "error", "check", "quiet", "standards", "finite", "format", "ids"],
    &["design"],
    &["vehicle", "gears"],
    &["rating", "clutch"],
    &["simulate"],
    &["duty"],
    // The crate root (`lib.rs`: analyse, analyse_pair, Analysis) and the planetary-stage design.
    &["lib", "planetary_stage"],
    &["whatif"],
    &["report"],
    &["main", "cli"],
];

fn layer_of(module: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&module))
}

/// The top-level module of a source file: `gears/stage.rs` → `gears`, `lib.rs` → `lib`.
fn module_of(rel: &str) -> String {
    rel.split('/').next().unwrap_or("").trim_end_matches(".rs").to_string()
}

/// The code of a file without comments, string and char literals and its `#[cfg(test)]` items
/// (a test module may sit anywhere in a file, with real code after it).
fn code(text: &str) -> String {
    strip_test_items(&strip_comments_and_literals(text))
}

/// `text` without `//` and `/* */` comments, string literals (plain and raw) and char literals,
/// so that neither a path named in a message nor a brace in a literal counts.
fn strip_comments_and_literals(text: &str) -> String {
    let c: Vec<char> = text.chars().collect();
    let ident = |k: usize| k > 0 && (c[k - 1].is_alphanumeric() || c[k - 1] == '_');
    let mut out = String::new();
    let mut i = 0;
    while i < c.len() {
        let next = c.get(i + 1).copied();
        match c[i] {
            '/' if next == Some('/') => {
                while i < c.len() && c[i] != '\n' {
                    i += 1;
                }
            }
            '/' if next == Some('*') => {
                i += 2;
                while i < c.len() && !(c[i] == '*' && c.get(i + 1) == Some(&'/')) {
                    i += 1;
                }
                i += 2;
            }
            // r"…", r#"…"#: ends at the quote followed by as many hashes.
            'r' if !ident(i) && matches!(next, Some('"') | Some('#')) => {
                let mut j = i + 1;
                while c.get(j) == Some(&'#') {
                    j += 1;
                }
                if c.get(j) != Some(&'"') {
                    out.push(c[i]);
                    i += 1;
                    continue;
                }
                let hashes = j - i - 1;
                j += 1;
                while j < c.len() && !(c[j] == '"' && (1..=hashes).all(|h| c.get(j + h) == Some(&'#'))) {
                    j += 1;
                }
                i = j + 1 + hashes;
            }
            '"' => {
                i += 1;
                while i < c.len() && c[i] != '"' {
                    if c[i] == '\\' {
                        i += 1;
                    }
                    i += 1;
                }
                i += 1;
            }
            // 'x' and '\n', '\u{7b}' (a lifetime `'a` has no closing quote after one char).
            '\'' if next == Some('\\') => {
                i += 2;
                while i < c.len() && c[i] != '\'' {
                    i += 1;
                }
                i += 1;
            }
            '\'' if c.get(i + 2) == Some(&'\'') => i += 3,
            ch => {
                out.push(ch);
                i += 1;
            }
        }
    }
    out
}

/// `code` without its `#[cfg(test)]` items: each runs from the attribute to its first `;` outside
/// brackets (`mod tests;`, a `use`) or to the brace matching its first `{` (a module, a function),
/// counted on code already stripped of comments and literals.
fn strip_test_items(code: &str) -> String {
    const ATTR: &str = "#[cfg(test)]";
    let mut out = String::new();
    let mut rest = code;
    while let Some(i) = rest.find(ATTR) {
        out.push_str(&rest[..i]);
        let after = &rest[i + ATTR.len()..];
        let (mut braces, mut brackets) = (0i32, 0i32);
        let mut end = after.len();
        for (j, ch) in after.char_indices() {
            match ch {
                '(' | '[' => brackets += 1,
                ')' | ']' => brackets -= 1,
                ';' if braces == 0 && brackets == 0 => {
                    end = j + 1;
                    break;
                }
                '{' => braces += 1,
                '}' => {
                    braces -= 1;
                    if braces == 0 {
                        end = j + 1;
                        break;
                    }
                }
                _ => {}
            }
        }
        rest = &after[end..];
    }
    out.push_str(rest);
    out
}

/// Every top-level name a file reaches through `crate::`: `crate::gears::stage` gives `gears`,
/// `use crate::{a, b::c}` gives `a` and `b`; a root item (`crate::analyse`, `crate::Check`)
/// gives `lib`, and the `detail!` macro the `quiet` module that defines it.
fn imports(code: &str, modules: &BTreeSet<String>) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let mut rest = code;
    while let Some(i) = rest.find("crate::") {
        let after = &rest[i + "crate::".len()..];
        let preceded_by_ident = rest[..i].chars().last().is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '$');
        if !preceded_by_ident {
            if let Some(group) = after.strip_prefix('{') {
                // `use crate::{a, b::c, d::{e, f}}`: the leading name of each item at depth 0.
                let mut depth = 0;
                let mut items = vec![String::new()];
                for ch in group.chars() {
                    match ch {
                        '{' => depth += 1,
                        '}' if depth == 0 => break,
                        '}' => depth -= 1,
                        ',' if depth == 0 => items.push(String::new()),
                        c => items.last_mut().unwrap().push(c),
                    }
                }
                for item in items {
                    let name: String = item.trim().chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                    if !name.is_empty() {
                        out.insert(resolve(&name, modules));
                    }
                }
            } else {
                let name: String = after.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                let is_macro = after[name.len()..].starts_with('!');
                if is_macro && name == "detail" {
                    out.insert("quiet".to_string());
                } else if !name.is_empty() {
                    out.insert(resolve(&name, modules));
                }
            }
        }
        rest = after;
    }
    out
}

fn resolve(name: &str, modules: &BTreeSet<String>) -> String {
    if modules.contains(name) { name.to_string() } else { "lib".to_string() }
}

fn sources(dir: &Path, root: &Path, out: &mut Vec<(String, String)>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            sources(&p, root, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            let rel = p.strip_prefix(root).unwrap().to_string_lossy().replace('\\', "/");
            out.push((rel, std::fs::read_to_string(&p).unwrap()));
        }
    }
}

/// (importer, imported) → the files that import it.
fn graph() -> BTreeMap<(String, String), BTreeSet<String>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&root, &root, &mut files);
    let modules: BTreeSet<String> =
        files.iter().map(|(rel, _)| module_of(rel)).filter(|m| m != "lib" && m != "main").collect();
    let mut edges: BTreeMap<(String, String), BTreeSet<String>> = BTreeMap::new();
    for (rel, text) in &files {
        let from = module_of(rel);
        // main.rs is the binary: it reaches the library as `coupler_design::`, never `crate::`.
        for to in imports(&code(text), &modules) {
            if to != from {
                edges.entry((from.clone(), to)).or_default().insert(rel.clone());
            }
        }
    }
    edges
}

#[test]
fn every_module_has_a_layer() {
    for ((from, to), files) in graph() {
        assert!(layer_of(&from).is_some(), "{from} (in {files:?}) is in no layer of LAYERS: add it");
        assert!(layer_of(&to).is_some(), "{to} (used by {files:?}) is in no layer of LAYERS: add it");
    }
}

#[test]
fn no_module_imports_one_above_it() {
    let mut upward = Vec::new();
    for ((from, to), files) in graph() {
        let (Some(lf), Some(lt)) = (layer_of(&from), layer_of(&to)) else { continue };
        if lt > lf {
            for f in files {
                upward.push(format!("{f}: {from} (layer {lf}) imports {to} (layer {lt})"));
            }
        }
    }
    assert!(upward.is_empty(), "imports against the pipeline:\n{}", upward.join("\n"));
}

#[test]
fn no_import_circles_between_modules() {
    // Depth-first search for a cycle in the module graph (within a layer too).
    let edges = graph();
    let mut next: BTreeMap<&str, Vec<&str>> = BTreeMap::new();
    for (from, to) in edges.keys() {
        next.entry(from.as_str()).or_default().push(to.as_str());
    }
    fn visit<'a>(
        n: &'a str,
        next: &BTreeMap<&'a str, Vec<&'a str>>,
        path: &mut Vec<&'a str>,
        done: &mut BTreeSet<&'a str>,
    ) -> Option<Vec<&'a str>> {
        if let Some(i) = path.iter().position(|p| *p == n) {
            let mut cycle = path[i..].to_vec();
            cycle.push(n);
            return Some(cycle);
        }
        if done.contains(n) {
            return None;
        }
        path.push(n);
        for m in next.get(n).into_iter().flatten() {
            if let Some(c) = visit(m, next, path, done) {
                return Some(c);
            }
        }
        path.pop();
        done.insert(n);
        None
    }
    let mut done = BTreeSet::new();
    for n in next.keys() {
        if let Some(c) = visit(n, &next, &mut Vec::new(), &mut done) {
            let why: Vec<String> = c
                .windows(2)
                .map(|w| format!("{} -> {} ({:?})", w[0], w[1], edges[&(w[0].to_string(), w[1].to_string())]))
                .collect();
            panic!("import circle: {}", why.join(", "));
        }
    }
}

#[test]
fn the_reader_finds_what_it_should() {
    // The parser itself, on hand-written code: a plain path, a group, a root item, the macro,
    // a path in a comment and one in a string (neither counts).
    let modules: BTreeSet<String> = ["gears", "design", "quiet", "check"].iter().map(|s| s.to_string()).collect();
    let text = "use crate::gears::stage;\nuse crate::{design::Design, check};\nlet x = crate::analyse(d);\nlet s = crate::detail!(\"x\");\n// crate::nothing\nlet m = \"crate::nope\";\n";
    let got = imports(&code(text), &modules);
    let want: BTreeSet<String> = ["gears", "design", "check", "lib", "quiet"].iter().map(|s| s.to_string()).collect();
    assert_eq!(got, want);
}

#[test]
fn test_items_are_dropped_and_the_code_after_them_kept() {
    // A test module in the middle of a file (src/duty/mod.rs has real code after its own), a
    // brace in a string and in a char literal inside it, a one-line test import, a raw string
    // and a block comment naming paths: only the real code's imports count.
    let modules: BTreeSet<String> =
        ["gears", "report", "whatif", "design", "rating"].iter().map(|s| s.to_string()).collect();
    let text = "use crate::gears::x;\n\
                #[cfg(test)]\nmod tests {\n    use crate::whatif::y;\n    fn f() { let s = \"}}\"; let c = '}'; let d: [u8; 2] = [0; 2]; }\n}\n\
                #[cfg(test)]\nuse crate::design::z;\n\
                /* crate::design::w */ const R: &str = r#\"crate::rating\"#;\n\
                fn later<'a>(v: &'a str) -> &'a str { crate::report::render(v) }\n";
    let got = imports(&code(text), &modules);
    let want: BTreeSet<String> = ["gears", "report"].iter().map(|s| s.to_string()).collect();
    assert_eq!(got, want);
    // The old rule (everything after the first test module dropped) missed `report`.
    let old = &text[..text.find("#[cfg(test)]\nmod tests").unwrap()];
    assert!(!imports(&code(old), &modules).contains("report"));
}
