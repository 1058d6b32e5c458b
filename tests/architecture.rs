//! The shape of the code, checked: the core depends on no IO crate, no source file
//! outside the tests is over 700 lines, and there is no import loop between files (a
//! file that uses another, directly or through a chain, is never used back), which also
//! rules out a module's files importing from their parent module file.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

const ROOTS: &[&str] = &["src", "crates/whereto-core/src"];

fn rust_files(root: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(root) else {
        return;
    };
    let mut entries: Vec<_> = entries.flatten().map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// The module path of a file under its crate root (`scene/mod.rs` → `scene`).
fn module_of(root: &Path, file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(root).expect("under the root");
    let mut parts: Vec<String> = rel
        .with_extension("")
        .iter()
        .map(|s| s.to_string_lossy().into_owned())
        .collect();
    if matches!(
        parts.last().map(String::as_str),
        Some("mod" | "lib" | "main")
    ) {
        parts.pop();
    }
    parts
}

/// The source without comments, strings and `#[cfg(test)]` modules.
fn code(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '/' if chars.peek() == Some(&'/') => {
                for c in chars.by_ref() {
                    if c == '\n' {
                        out.push('\n');
                        break;
                    }
                }
            }
            '/' if chars.peek() == Some(&'*') => {
                let mut prev = ' ';
                for c in chars.by_ref() {
                    if prev == '*' && c == '/' {
                        break;
                    }
                    prev = c;
                }
            }
            '"' => {
                let mut escaped = false;
                for c in chars.by_ref() {
                    if escaped {
                        escaped = false;
                    } else if c == '\\' {
                        escaped = true;
                    } else if c == '"' {
                        break;
                    }
                }
                out.push_str("\"\"");
            }
            c => out.push(c),
        }
    }
    match out.find("#[cfg(test)]\nmod tests") {
        Some(k) => out[..k].to_string(),
        None => out,
    }
}

/// Paths named in a `use` tree: `a::{b, c::{d}}` → [a, b], [a, c, d].
fn use_paths(tree: &str, prefix: &[String], out: &mut Vec<Vec<String>>) {
    let tree = tree.trim();
    if let Some(inner) = tree.strip_prefix('{').and_then(|t| t.strip_suffix('}')) {
        let mut depth = 0;
        let mut cur = String::new();
        for c in inner.chars() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                _ => {}
            }
            if c == ',' && depth == 0 {
                use_paths(&cur, prefix, out);
                cur.clear();
            } else {
                cur.push(c);
            }
        }
        use_paths(&cur, prefix, out);
        return;
    }
    let head: String = tree
        .chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect();
    if head.is_empty() {
        return;
    }
    let rest = tree[head.len()..].trim_start();
    let mut p = prefix.to_vec();
    p.push(head);
    match rest.strip_prefix("::") {
        Some(r) => use_paths(r, &p, out),
        None => out.push(p),
    }
}

/// Paths like `crate::a::b`, `super::x` and `child::y` used in expressions and types.
fn inline_paths(code: &str, children: &BTreeSet<String>) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let bytes: Vec<char> = code.chars().collect();
    let mut k = 0;
    while k < bytes.len() {
        let boundary = k == 0 || !(bytes[k - 1].is_alphanumeric() || bytes[k - 1] == '_');
        if boundary && (bytes[k].is_alphabetic() || bytes[k] == '_') {
            let start = k;
            let mut parts = Vec::new();
            let mut word = String::new();
            while k < bytes.len() {
                let c = bytes[k];
                if c.is_alphanumeric() || c == '_' {
                    word.push(c);
                    k += 1;
                } else if c == ':' && bytes.get(k + 1) == Some(&':') {
                    parts.push(std::mem::take(&mut word));
                    k += 2;
                } else {
                    break;
                }
            }
            if !word.is_empty() {
                parts.push(word);
            }
            let first = parts.first().map(String::as_str).unwrap_or("");
            if parts.len() > 1
                && (matches!(first, "crate" | "super" | "self") || children.contains(first))
            {
                out.push(parts);
            }
            if k == start {
                k += 1;
            }
        } else {
            k += 1;
        }
    }
    out
}

struct Crate {
    root: PathBuf,
    files: BTreeMap<Vec<String>, PathBuf>,
}

impl Crate {
    /// The file a module path (or an item inside it) lives in: the longest prefix.
    fn file_of(&self, path: &[String]) -> Option<&PathBuf> {
        (1..=path.len())
            .rev()
            .find_map(|n| self.files.get(&path[..n]))
    }
}

fn edges() -> BTreeMap<PathBuf, BTreeSet<PathBuf>> {
    let mut graph: BTreeMap<PathBuf, BTreeSet<PathBuf>> = BTreeMap::new();
    for root in ROOTS {
        let root = PathBuf::from(root);
        let mut files = Vec::new();
        rust_files(&root, &mut files);
        files.retain(|f| !f.ends_with("tests.rs"));
        let krate = Crate {
            files: files
                .iter()
                .map(|f| (module_of(&root, f), f.clone()))
                .collect(),
            root: root.clone(),
        };
        for file in &files {
            let here = module_of(&krate.root, file);
            let text = std::fs::read_to_string(file).expect("readable source");
            let code = code(&text);
            let children: BTreeSet<String> = code
                .lines()
                .filter_map(|l| {
                    let l = l.trim();
                    let l = l.strip_prefix("pub ").unwrap_or(l);
                    let l = l
                        .strip_prefix("pub(crate) ")
                        .or_else(|| l.strip_prefix("pub(super) "))
                        .unwrap_or(l);
                    l.strip_prefix("mod ")
                        .and_then(|r| r.strip_suffix(';'))
                        .map(str::to_string)
                })
                .collect();
            let mut paths = Vec::new();
            let mut rest = code.as_str();
            while let Some(k) = rest.find("use ") {
                let before = rest[..k].chars().last();
                let after = &rest[k + 4..];
                rest = after;
                if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                    continue;
                }
                if let Some(end) = after.find(';') {
                    use_paths(&after[..end], &[], &mut paths);
                }
            }
            paths.extend(inline_paths(&code, &children));
            for p in paths {
                let absolute: Option<Vec<String>> = match p[0].as_str() {
                    "crate" => Some(p[1..].to_vec()),
                    "self" => Some(here.iter().cloned().chain(p[1..].iter().cloned()).collect()),
                    "super" => {
                        let mut base = here.clone();
                        let mut k = 0;
                        while k < p.len() && p[k] == "super" {
                            base.pop();
                            k += 1;
                        }
                        Some(base.into_iter().chain(p[k..].iter().cloned()).collect())
                    }
                    c if children.contains(c) => {
                        Some(here.iter().cloned().chain(p.iter().cloned()).collect())
                    }
                    _ => None,
                };
                if let Some(target) = absolute.as_deref().and_then(|a| krate.file_of(a))
                    && target != file
                {
                    graph
                        .entry(file.clone())
                        .or_default()
                        .insert(target.clone());
                }
            }
            graph.entry(file.clone()).or_default();
        }
    }
    graph
}

/// Strongly connected components with more than one file (Tarjan).
fn cycles(graph: &BTreeMap<PathBuf, BTreeSet<PathBuf>>) -> Vec<Vec<PathBuf>> {
    struct T<'a> {
        g: &'a BTreeMap<PathBuf, BTreeSet<PathBuf>>,
        index: BTreeMap<&'a PathBuf, usize>,
        low: BTreeMap<&'a PathBuf, usize>,
        stack: Vec<&'a PathBuf>,
        on: BTreeSet<&'a PathBuf>,
        next: usize,
        out: Vec<Vec<PathBuf>>,
    }
    fn visit<'a>(t: &mut T<'a>, v: &'a PathBuf) {
        t.index.insert(v, t.next);
        t.low.insert(v, t.next);
        t.next += 1;
        t.stack.push(v);
        t.on.insert(v);
        if let Some(ws) = t.g.get(v) {
            for w in ws {
                if !t.index.contains_key(w) {
                    visit(t, w);
                    let lw = t.low[w];
                    let lv = t.low[v];
                    t.low.insert(v, lv.min(lw));
                } else if t.on.contains(w) {
                    let iw = t.index[w];
                    let lv = t.low[v];
                    t.low.insert(v, lv.min(iw));
                }
            }
        }
        if t.low[v] == t.index[v] {
            let mut comp = Vec::new();
            while let Some(w) = t.stack.pop() {
                t.on.remove(w);
                comp.push(w.clone());
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                comp.sort();
                t.out.push(comp);
            }
        }
    }
    let mut t = T {
        g: graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on: BTreeSet::new(),
        next: 0,
        out: Vec::new(),
    };
    for v in graph.keys() {
        if !t.index.contains_key(v) {
            visit(&mut t, v);
        }
    }
    t.out
}

#[test]
fn no_import_loops_between_files() {
    let graph = edges();
    let found = cycles(&graph);
    let shown: Vec<String> = found
        .iter()
        .map(|comp| {
            let edges: Vec<String> = comp
                .iter()
                .flat_map(|a| {
                    graph[a]
                        .iter()
                        .filter(|b| comp.contains(b))
                        .map(move |b| format!("    {} -> {}", a.display(), b.display()))
                })
                .collect();
            edges.join("\n")
        })
        .collect();
    assert!(
        found.is_empty(),
        "{} import loops:\n{}",
        found.len(),
        shown.join("\n\n")
    );
}

#[test]
fn no_source_file_is_over_700_lines() {
    let mut files = Vec::new();
    for root in ROOTS {
        rust_files(Path::new(root), &mut files);
    }
    let long: Vec<String> = files
        .iter()
        .filter(|f| !f.ends_with("tests.rs"))
        .filter_map(|f| {
            let n = std::fs::read_to_string(f).ok()?.lines().count();
            (n > 700).then(|| format!("{} ({n} lines)", f.display()))
        })
        .collect();
    assert!(long.is_empty(), "split these along their seams: {long:?}");
}

#[test]
fn the_core_depends_on_no_io_crate() {
    let manifest = std::fs::read_to_string("crates/whereto-core/Cargo.toml").expect("manifest");
    let deps = manifest
        .split("[dependencies]")
        .nth(1)
        .expect("a dependencies table");
    let deps = deps.split("\n[").next().unwrap_or(deps);
    for io in [
        "reqwest",
        "tokio",
        "rusqlite",
        "ratatui",
        "crossterm",
        "clap",
        "hyper",
        "dirs",
        "tracing",
    ] {
        assert!(
            !deps
                .lines()
                .any(|l| l.trim_start().starts_with(&format!("{io} "))
                    || l.trim_start().starts_with(&format!("{io}."))),
            "whereto-core depends on {io}"
        );
    }
    // And reads no files: no std::fs or std::net in the core's code.
    let mut files = Vec::new();
    rust_files(Path::new("crates/whereto-core/src"), &mut files);
    for f in files {
        let text = std::fs::read_to_string(&f).expect("readable");
        let code = code(&text);
        for banned in ["std::fs", "std::net", "std::process", "File::open"] {
            assert!(
                !code.contains(banned),
                "{} uses {banned}: the core does no IO",
                f.display()
            );
        }
    }
}
