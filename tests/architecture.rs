//! The library's module graph has no circle: a file that imports another never ends up, by a
//! chain of imports, imported by it.
//!
//! Circles are how a layout decays: two modules that import each other are one module in two
//! files, and neither can be read, tested or moved alone. The check is at file granularity: a
//! module is a file (`src/a/b.rs`), a folder's `mod.rs` is the folder's module (`src/a/mod.rs`
//! is `a`), and a file depends on the module a path in it names — `use crate::a::b::C`,
//! `super::x`, `self::y`, a child module by its bare name, a `use`d module by its alias,
//! wherever the path appears (a `use`, an expression, a type, a macro). Comments and string
//! literals are skipped, so intra-doc links are not dependencies, and so are `#[cfg(test)]`
//! modules (tests may reach anywhere). Declaring a child (`mod b;`) and re-exporting from it
//! (`pub use b::C;`, when the file's own code does not name `C` again) are not dependencies:
//! they make the folder's face, and a child may use what its folder's `mod.rs` defines. Any
//! other use of a child by its parent is, so a `mod.rs` whose own code uses a child must not
//! be imported by it.
//!
//! Each circle found is listed with the line of every import on it, e.g.
//! `src/a.rs:3 → src/b.rs:7 → src/a.rs`.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A token of Rust source as far as paths are concerned: identifiers, `::`, the punctuation of
/// `use` trees, and anything else as one opaque token. Each carries its 1-based line.
#[derive(Clone, Debug, PartialEq)]
enum Token {
    Ident(String),
    PathSep,
    Open,
    Close,
    Comma,
    Semi,
    Star,
    Other(char),
}

/// The tokens of `source`, with comments, string, byte-string, raw-string and character
/// literals, lifetimes and numbers dropped.
fn tokens(source: &str) -> Vec<(Token, usize)> {
    let chars: Vec<char> = source.chars().collect();
    let mut out = Vec::new();
    let mut line = 1;
    let mut i = 0;
    let at = |i: usize| chars.get(i).copied().unwrap_or('\0');
    while i < chars.len() {
        let c = chars[i];
        if c == '\n' {
            line += 1;
            i += 1;
        } else if c.is_whitespace() {
            i += 1;
        } else if c == '/' && at(i + 1) == '/' {
            while i < chars.len() && chars[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && at(i + 1) == '*' {
            let mut depth = 0;
            loop {
                if at(i) == '/' && at(i + 1) == '*' {
                    depth += 1;
                    i += 2;
                } else if at(i) == '*' && at(i + 1) == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else if i >= chars.len() {
                    break;
                } else {
                    line += usize::from(chars[i] == '\n');
                    i += 1;
                }
            }
        } else if c == '"' {
            i += 1;
            while i < chars.len() && chars[i] != '"' {
                line += usize::from(chars[i] == '\n');
                i += if chars[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
        } else if c == '\'' {
            if at(i + 1) == '\\' {
                i += 2;
                while i < chars.len() && chars[i] != '\'' {
                    i += 1;
                }
                i += 1;
            } else if at(i + 2) == '\'' {
                i += 3;
            } else {
                // A lifetime or label: the identifier after it is not a path.
                i += 1;
                while at(i).is_alphanumeric() || at(i) == '_' {
                    i += 1;
                }
            }
        } else if c.is_ascii_digit() {
            while at(i).is_alphanumeric()
                || at(i) == '_'
                || (at(i) == '.' && at(i + 1).is_ascii_digit())
            {
                i += 1;
            }
        } else if c.is_alphabetic() || c == '_' {
            let start = i;
            while at(i).is_alphanumeric() || at(i) == '_' {
                i += 1;
            }
            let word: String = chars[start..i].iter().collect();
            let raw_string = (word == "r" || word == "br") && (at(i) == '#' || at(i) == '"');
            if raw_string && at(i) == '#' && at(i + 1) != '#' && at(i + 1) != '"' {
                // A raw identifier, `r#type`.
                i += 1;
                continue;
            }
            if raw_string {
                let mut hashes = 0;
                while at(i) == '#' {
                    hashes += 1;
                    i += 1;
                }
                i += 1;
                loop {
                    if i >= chars.len() {
                        break;
                    }
                    if chars[i] == '"' && (1..=hashes).all(|k| at(i + k) == '#') {
                        i += 1 + hashes;
                        break;
                    }
                    line += usize::from(chars[i] == '\n');
                    i += 1;
                }
            } else if word == "b" && (at(i) == '"' || at(i) == '\'') {
                // A byte string or byte: the literal is skipped on the next turn.
            } else {
                out.push((Token::Ident(word), line));
            }
        } else {
            let token = match c {
                ':' if at(i + 1) == ':' => {
                    i += 1;
                    Token::PathSep
                }
                '{' => Token::Open,
                '}' => Token::Close,
                ',' => Token::Comma,
                ';' => Token::Semi,
                '*' => Token::Star,
                other => Token::Other(other),
            };
            out.push((token, line));
            i += 1;
        }
    }
    out
}

/// A path as written: its segments, the name it is imported as (for a `use`), its line.
struct Written {
    segments: Vec<String>,
    alias: Option<String>,
    line: usize,
    /// Written in a `pub use` (or `pub(crate) use`): a re-export.
    reexport: bool,
}

/// Every path in `tokens`: the leaves of each `use` tree spelled out in full, and every other
/// run of `a::b::c`.
///
/// Inside an inline module (`mod tests { … }`) `super::` first climbs out of it: such a path
/// is rewritten as if written at the file's level, and one that stays inside the file
/// (`use super::*` in a file's tests) is not a dependency at all. Paths inside a
/// `#[cfg(test)]` module are not counted: tests may reach anywhere, the layering is the
/// library's.
fn written_paths(tokens: &[(Token, usize)]) -> Vec<Written> {
    let mut out: Vec<Written> = Vec::new();
    let mut i = 0;
    // Brace depth, and the depths at which the inline modules around `i` opened.
    let mut braces = 0usize;
    let mut inline: Vec<(usize, bool)> = Vec::new();
    while i < tokens.len() {
        let (token, line) = &tokens[i];
        let after_sep = i > 0 && tokens[i - 1].0 == Token::PathSep;
        let before = out.len();
        match token {
            Token::Ident(word)
                if word == "mod"
                    && matches!(tokens.get(i + 1), Some((Token::Ident(_), _)))
                    && tokens.get(i + 2).map(|t| &t.0) == Some(&Token::Open) =>
            {
                braces += 1;
                inline.push((braces, is_test_only(tokens, i)));
                i += 3;
            }
            Token::Open => {
                braces += 1;
                i += 1;
            }
            Token::Close => {
                if inline.last().map(|m| m.0) == Some(braces) {
                    inline.pop();
                }
                braces = braces.saturating_sub(1);
                i += 1;
            }
            Token::Ident(word) if word == "use" && !after_sep => {
                let public = matches!(&tokens[i.saturating_sub(1)].0, Token::Ident(w) if w == "pub")
                    || tokens[i.saturating_sub(1)].0 == Token::Other(')');
                i = use_tree(tokens, i + 1, &mut Vec::new(), &mut out);
                for written in &mut out[before..] {
                    written.reexport = public;
                }
            }
            Token::Ident(_)
                if !after_sep && tokens.get(i + 1).map(|t| &t.0) == Some(&Token::PathSep) =>
            {
                let mut segments = Vec::new();
                while let Some((Token::Ident(word), _)) = tokens.get(i) {
                    segments.push(word.clone());
                    if tokens.get(i + 1).map(|t| &t.0) != Some(&Token::PathSep) {
                        break;
                    }
                    i += 2;
                }
                out.push(Written {
                    segments,
                    alias: None,
                    line: *line,
                    reexport: false,
                });
                i += 1;
            }
            _ => i += 1,
        }
        if !inline.is_empty() {
            let depth = inline.len();
            let test_only = inline.iter().any(|m| m.1);
            let mut kept = out.split_off(before);
            kept.retain_mut(|w| {
                if test_only {
                    return false;
                }
                let supers = w.segments.iter().take_while(|s| *s == "super").count();
                match w.segments.first().map(String::as_str) {
                    Some("self") => false,
                    Some("super") if supers <= depth => false,
                    Some("super") => {
                        w.segments.drain(..depth);
                        true
                    }
                    _ => true,
                }
            });
            out.extend(kept);
        }
    }
    out
}

/// Whether the `mod` at `tokens[i]` carries `#[cfg(test)]` (before its visibility, if any).
fn is_test_only(tokens: &[(Token, usize)], i: usize) -> bool {
    let mut j = i;
    // Step back over `pub`, `pub(crate)` and the like.
    while j > 0
        && (matches!(&tokens[j - 1].0, Token::Ident(w) if w == "pub" || w == "crate" || w == "super")
            || matches!(tokens[j - 1].0, Token::Other('(') | Token::Other(')')))
    {
        j -= 1;
    }
    let attribute = [
        Token::Other('#'),
        Token::Other('['),
        Token::Ident("cfg".into()),
        Token::Other('('),
        Token::Ident("test".into()),
        Token::Other(')'),
        Token::Other(']'),
    ];
    j >= attribute.len()
        && tokens[j - attribute.len()..j]
            .iter()
            .map(|t| &t.0)
            .eq(attribute.iter())
}

/// Reads the `use` tree starting at `tokens[i]` under the segments `prefix`, pushing its leaves
/// to `out`; returns the index after it (after the `;`, `,` or before the `}` that ends it).
fn use_tree(
    tokens: &[(Token, usize)],
    mut i: usize,
    prefix: &mut Vec<String>,
    out: &mut Vec<Written>,
) -> usize {
    let depth = prefix.len();
    let line = tokens.get(i).map_or(0, |t| t.1);
    loop {
        match tokens.get(i).map(|t| &t.0) {
            Some(Token::Ident(word)) if word == "as" => {
                let alias = match tokens.get(i + 1) {
                    Some((Token::Ident(a), _)) => Some(a.clone()),
                    _ => None,
                };
                out.push(Written {
                    segments: prefix.clone(),
                    alias,
                    line,
                    reexport: false,
                });
                i += 2;
                break;
            }
            Some(Token::Ident(word)) => {
                if word == "self" && depth > 0 && prefix.len() == depth {
                    // `a::{self, ...}` names `a` itself.
                } else {
                    prefix.push(word.clone());
                }
                i += 1;
                if tokens.get(i).map(|t| &t.0) == Some(&Token::PathSep) {
                    i += 1;
                    continue;
                }
                let alias = prefix.last().cloned();
                out.push(Written {
                    segments: prefix.clone(),
                    alias,
                    line,
                    reexport: false,
                });
                break;
            }
            Some(Token::Star) => {
                out.push(Written {
                    segments: prefix.clone(),
                    alias: None,
                    line,
                    reexport: false,
                });
                i += 1;
                break;
            }
            Some(Token::Open) => {
                i += 1;
                while !matches!(tokens.get(i).map(|t| &t.0), Some(Token::Close) | None) {
                    i = use_tree(tokens, i, prefix, out);
                    if tokens.get(i).map(|t| &t.0) == Some(&Token::Comma) {
                        i += 1;
                    }
                }
                i += 1;
                break;
            }
            _ => break,
        }
    }
    prefix.truncate(depth);
    if depth == 0 {
        while !matches!(tokens.get(i).map(|t| &t.0), Some(Token::Semi) | None) {
            i += 1;
        }
        i += 1;
    }
    i
}

/// The modules of the library under `src`: module path (`["io", "scene"]`) → file.
fn modules(src: &Path) -> BTreeMap<Vec<String>, PathBuf> {
    fn walk(dir: &Path, path: &[String], out: &mut BTreeMap<Vec<String>, PathBuf>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        for entry in entries {
            let name = entry.file_stem().unwrap().to_str().unwrap().to_string();
            let mut module = path.to_vec();
            if entry.is_dir() {
                module.push(name);
                walk(&entry, &module, out);
            } else if entry.extension().is_some_and(|e| e == "rs") {
                match name.as_str() {
                    // The binary is a crate of its own; `crate::` in it is not the library.
                    "main" if path.is_empty() => continue,
                    "lib" if path.is_empty() => {}
                    "mod" => {}
                    _ => module.push(name),
                }
                out.insert(module, entry);
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(src, &[], &mut out);
    out
}

/// The module a path written in module `from` names: the deepest module along it, or `None`
/// for a path outside the library (`std::…`, another crate).
fn resolve(
    from: &[String],
    segments: &[String],
    aliases: &BTreeMap<String, Vec<String>>,
    modules: &BTreeMap<Vec<String>, PathBuf>,
) -> Option<Vec<String>> {
    let (mut base, rest) = match segments.first().map(String::as_str) {
        Some("crate") => (Vec::new(), &segments[1..]),
        Some("self") => (from.to_vec(), &segments[1..]),
        Some("super") => {
            let supers = segments.iter().take_while(|s| *s == "super").count();
            let base = from[..from.len().checked_sub(supers)?].to_vec();
            (base, &segments[supers..])
        }
        Some(first) => {
            let mut child = from.to_vec();
            child.push(first.to_string());
            if modules.contains_key(&child) {
                (child, &segments[1..])
            } else if let Some(module) = aliases.get(first) {
                (module.clone(), &segments[1..])
            } else {
                return None;
            }
        }
        None => return None,
    };
    for segment in rest {
        base.push(segment.clone());
        if !modules.contains_key(&base) {
            base.pop();
            break;
        }
    }
    Some(base)
}

/// The names a file's code uses outside its `use` statements and `mod` declarations.
fn names_in_code(tokens: &[(Token, usize)]) -> BTreeSet<&str> {
    let mut names = BTreeSet::new();
    let mut i = 0;
    while i < tokens.len() {
        let after_sep = i > 0 && tokens[i - 1].0 == Token::PathSep;
        match &tokens[i].0 {
            Token::Ident(word) if word == "use" && !after_sep => {
                while !matches!(tokens.get(i).map(|t| &t.0), Some(Token::Semi) | None) {
                    i += 1;
                }
            }
            Token::Ident(word)
                if word == "mod" && tokens.get(i + 2).map(|t| &t.0) == Some(&Token::Semi) =>
            {
                i += 2;
            }
            Token::Ident(word) => {
                names.insert(word.as_str());
            }
            _ => {}
        }
        i += 1;
    }
    names
}

/// Each module's dependencies, with the line of the first path naming each.
fn graph(
    modules: &BTreeMap<Vec<String>, PathBuf>,
) -> BTreeMap<Vec<String>, BTreeMap<Vec<String>, usize>> {
    let mut graph = BTreeMap::new();
    for (module, file) in modules {
        let source = std::fs::read_to_string(file).unwrap();
        let tokens = tokens(&source);
        let paths = written_paths(&tokens);
        // How often each name occurs in the file's code: a re-exported name that occurs again
        // is used by the file itself.
        let occurrences = names_in_code(&tokens);
        let only_reexported = |w: &Written| {
            w.reexport
                && w.alias
                    .as_deref()
                    .or(w.segments.last().map(String::as_str))
                    .is_none_or(|name| !occurrences.contains(name))
        };
        // A `use` of a module makes its last segment (or alias) a name for it in this file.
        let mut aliases = BTreeMap::new();
        for written in &paths {
            if let Some(alias) = &written.alias
                && let Some(target) = resolve(module, &written.segments, &BTreeMap::new(), modules)
                && target.last() == written.segments.last()
                && !target.is_empty()
            {
                aliases.insert(alias.clone(), target);
            }
        }
        let mut edges: BTreeMap<Vec<String>, usize> = BTreeMap::new();
        for written in &paths {
            if let Some(target) = resolve(module, &written.segments, &aliases, modules)
                && &target != module
                && !(only_reexported(written) && target.starts_with(module))
            {
                edges.entry(target).or_insert(written.line);
            }
        }
        graph.insert(module.clone(), edges);
    }
    graph
}

/// The circles of `graph`: one shortest cycle through each strongly connected component of
/// more than one module (Tarjan's algorithm, then a breadth-first search inside each).
fn circles(graph: &BTreeMap<Vec<String>, BTreeMap<Vec<String>, usize>>) -> Vec<Vec<Vec<String>>> {
    struct Tarjan<'a> {
        graph: &'a BTreeMap<Vec<String>, BTreeMap<Vec<String>, usize>>,
        index: BTreeMap<&'a Vec<String>, usize>,
        low: BTreeMap<&'a Vec<String>, usize>,
        stack: Vec<&'a Vec<String>>,
        on_stack: BTreeSet<&'a Vec<String>>,
        components: Vec<BTreeSet<Vec<String>>>,
    }
    impl<'a> Tarjan<'a> {
        fn visit(&mut self, v: &'a Vec<String>) {
            let n = self.index.len();
            self.index.insert(v, n);
            self.low.insert(v, n);
            self.stack.push(v);
            self.on_stack.insert(v);
            for w in self.graph[v].keys() {
                let Some((w, _)) = self.graph.get_key_value(w) else {
                    continue;
                };
                if !self.index.contains_key(w) {
                    self.visit(w);
                    let low = self.low[v].min(self.low[w]);
                    self.low.insert(v, low);
                } else if self.on_stack.contains(w) {
                    let low = self.low[v].min(self.index[w]);
                    self.low.insert(v, low);
                }
            }
            if self.low[v] == self.index[v] {
                let mut component = BTreeSet::new();
                while let Some(w) = self.stack.pop() {
                    self.on_stack.remove(w);
                    component.insert(w.clone());
                    if w == v {
                        break;
                    }
                }
                if component.len() > 1 {
                    self.components.push(component);
                }
            }
        }
    }
    let mut tarjan = Tarjan {
        graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        components: Vec::new(),
    };
    for v in graph.keys() {
        if !tarjan.index.contains_key(v) {
            tarjan.visit(v);
        }
    }
    let mut out = Vec::new();
    for component in &tarjan.components {
        let start = component.iter().next().unwrap();
        // Shortest way from `start` back to itself inside the component.
        let mut previous: BTreeMap<&Vec<String>, &Vec<String>> = BTreeMap::new();
        let mut queue = std::collections::VecDeque::from([start]);
        'search: while let Some(v) = queue.pop_front() {
            for w in graph[v].keys().filter(|w| component.contains(*w)) {
                if w == start {
                    previous.insert(start, v);
                    break 'search;
                }
                if !previous.contains_key(w) {
                    previous.insert(w, v);
                    queue.push_back(w);
                }
            }
        }
        let mut cycle = vec![start.clone()];
        let mut v = previous[start];
        while v != start {
            cycle.push(v.clone());
            v = previous[v];
        }
        cycle.push(start.clone());
        cycle.reverse();
        out.push(cycle);
    }
    out
}

/// The imports still on a circle, each `(from, to, why)`: the test removes them from the graph
/// and requires no other circle, and it fails when one of them is gone (no longer an import
/// or no longer on a circle) so that the list only shrinks. Every one is work left (issue 16).
const KNOWN_CIRCLES: &[(&str, &str, &str)] = &[
    (
        "texture/bitmap.rs",
        "texture/mod.rs",
        "the kinds use the vocabulary `texture/mod.rs` defines beside the `Texture` set that dispatches to them (to break: the vocabulary in a file of its own)",
    ),
    (
        "texture/checkerboard.rs",
        "texture/mod.rs",
        "as texture/bitmap.rs → texture/mod.rs",
    ),
    (
        "io/scene/mitsuba/shape.rs",
        "io/scene/mitsuba/mod.rs",
        "the plugin readers extend the `Reader` of `mitsuba/mod.rs`, which calls them (to break: the reader's state in a file of its own)",
    ),
    (
        "io/scene/mitsuba/texture.rs",
        "io/scene/mitsuba/mod.rs",
        "as io/scene/mitsuba/shape.rs → io/scene/mitsuba/mod.rs",
    ),
    (
        "io/scene/mitsuba/xml.rs",
        "io/scene/mitsuba/document.rs",
        "the element accessors and the document (includes, defaults, references) read each other",
    ),
    (
        "io/scene/toml/materials.rs",
        "io/scene/toml.rs",
        "the materials table reads with the TOML reader's field helpers, and the reader calls it (to break: the helpers in a file of their own)",
    ),
    (
        "io/scene/toml/media.rs",
        "io/scene/toml.rs",
        "the media table reads with the TOML reader's field helpers, and the reader calls it (to break: the helpers in a file of their own, as for the materials)",
    ),
];

#[test]
fn the_library_has_no_import_circle() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let modules = modules(&src);
    let mut graph = graph(&modules);
    let file = |m: &Vec<String>| {
        modules[m]
            .strip_prefix(env!("CARGO_MANIFEST_DIR"))
            .unwrap()
            .display()
            .to_string()
    };
    let module_of = |f: &str| {
        modules
            .iter()
            .find(|(_, path)| path.strip_prefix(&src).is_ok_and(|p| p == Path::new(f)))
            .map(|(m, _)| m.clone())
            .unwrap_or_else(|| panic!("KNOWN_CIRCLES names `{f}`, which is not a file of src/"))
    };
    let mut stale = Vec::new();
    for &(from, to, _) in KNOWN_CIRCLES {
        let (from_m, to_m) = (module_of(from), module_of(to));
        if !graph[&from_m].contains_key(&to_m) || !reaches(&graph, &to_m, &from_m) {
            stale.push(format!("{from} → {to}"));
        }
    }
    assert!(
        stale.is_empty(),
        "known circles that are gone (remove them from KNOWN_CIRCLES): {}",
        stale.join(", ")
    );
    for &(from, to, _) in KNOWN_CIRCLES {
        graph
            .get_mut(&module_of(from))
            .unwrap()
            .remove(&module_of(to));
    }
    let report: Vec<String> = circles(&graph)
        .iter()
        .map(|cycle| {
            let mut text = String::new();
            for pair in cycle.windows(2) {
                text += &format!("{}:{} → ", file(&pair[0]), graph[&pair[0]][&pair[1]]);
            }
            text + &file(cycle.last().unwrap())
        })
        .collect();
    assert!(
        report.is_empty(),
        "{} new import circle(s) among the library's files (file:line of each import):\n{}",
        report.len(),
        report.join("\n")
    );
}

/// Whether `to` is reachable from `from` along the graph's imports.
fn reaches(
    graph: &BTreeMap<Vec<String>, BTreeMap<Vec<String>, usize>>,
    from: &[String],
    to: &[String],
) -> bool {
    let mut seen = BTreeSet::new();
    let mut stack = vec![from.to_vec()];
    while let Some(m) = stack.pop() {
        if m == to {
            return true;
        }
        if seen.insert(m.clone()) {
            stack.extend(graph[&m].keys().cloned());
        }
    }
    false
}

/// The check finds what it is meant to: paths in `use` trees, expressions and aliases, those
/// in an inline module as from its file; not those in comments and strings.
#[test]
fn paths_are_read_from_code_not_from_comments_or_strings() {
    let source = r##"
        use crate::a::{self, b::{C, d as e}, f::*};
        // crate::comment::x
        /* crate::block::y */
        let s = "crate::string::z";
        let r = r#"crate::raw::w"#;
        let c = '"'; let l: &'static str = "";
        super::g::h();
        <T as crate::i::J>::k();
        mod inner { use super::*; use super::super::m::N; fn f() { crate::p::q(); } }
        #[cfg(test)]
        pub(crate) mod tests { use crate::only::in_tests; }
    "##;
    let paths: Vec<String> = written_paths(&tokens(source))
        .iter()
        .map(|w| w.segments.join("::"))
        .collect();
    assert_eq!(
        paths,
        [
            "crate::a",
            "crate::a::b::C",
            "crate::a::b::d",
            "crate::a::b",
            "crate::a::f",
            "super::g::h",
            "crate::i::J",
            "super::m::N",
            "crate::p::q"
        ]
    );
}
