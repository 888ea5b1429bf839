//! The docs name only what exists: every repository path and relative link in `README.md`,
//! `BENCHMARKS.md` and `docs/*.md` is a file or folder of the repository, and every flag of a
//! `caustic` command line shown in them is one the command accepts. The README stays a front
//! page (at most 150 lines) and opens with its two set-up commands.

use caustic::plugin::{Format, Formats};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn documents() -> Vec<PathBuf> {
    let mut docs = vec![root().join("README.md"), root().join("BENCHMARKS.md")];
    let mut more: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    more.sort();
    docs.extend(more);
    docs
}

/// The top folders whose paths a doc may name in backticks.
const TOP: [&str; 10] = [
    "src/",
    "tests/",
    "docs/",
    "scenes/",
    "bench/",
    "benches/",
    "deploy/",
    "examples/",
    "python/",
    "fuzz/",
];

/// The repository paths a text names in backticks: `src/...` and the like, cut at the first
/// character that cannot be part of a path (a `:line`, a `#anchor`, a space). Patterns
/// (`{a,b}`, `*`, `NAME`, `…`) are not paths and are skipped.
fn backticked_paths(text: &str) -> Vec<String> {
    let mut paths = Vec::new();
    for (i, span) in text.split('`').enumerate() {
        if i % 2 == 0 {
            continue;
        }
        for word in span.split_whitespace() {
            let word = word.trim_matches(|c: char| "()[],;\"'".contains(c));
            if !TOP.iter().any(|t| word.starts_with(t)) {
                continue;
            }
            let path: String = word
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || "/._-".contains(*c))
                .collect();
            let rest = &word[path.len()..];
            if rest.starts_with(['{', '*', '<']) || path.contains("NAME") || path.contains("...") {
                continue;
            }
            paths.push(path.trim_end_matches('.').to_string());
        }
    }
    paths
}

/// The targets of the text's relative markdown links, `](target)`, without their anchors.
fn links(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(at) = rest.find("](") {
        rest = &rest[at + 2..];
        let Some(end) = rest.find(')') else { break };
        let target = &rest[..end];
        if !target.contains("://") && !target.starts_with('#') && !target.starts_with("mailto:") {
            out.push(target.split('#').next().unwrap().to_string());
        }
        rest = &rest[end..];
    }
    out
}

#[test]
fn every_path_and_link_in_the_docs_exists() {
    let mut missing = Vec::new();
    for doc in documents() {
        let text = std::fs::read_to_string(&doc).unwrap();
        let name = doc.strip_prefix(root()).unwrap().display().to_string();
        for path in backticked_paths(&text) {
            if !root().join(&path).exists() {
                missing.push(format!("{name}: `{path}`"));
            }
        }
        let dir = doc.parent().unwrap();
        for target in links(&text) {
            if !target.is_empty() && !dir.join(&target).exists() {
                missing.push(format!("{name}: link ({target})"));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "named but missing:\n{}",
        missing.join("\n")
    );
}

/// Every long flag `caustic SUBCOMMAND --help` lists.
fn known_flags() -> BTreeSet<String> {
    let mut flags = BTreeSet::new();
    for sub in ["render", "merge", "scenes", "bench", "compare"] {
        let out = Command::new(env!("CARGO_BIN_EXE_caustic"))
            .args([sub, "--help"])
            .output()
            .unwrap();
        assert!(out.status.success());
        flags.extend(long_flags(&String::from_utf8_lossy(&out.stdout)));
    }
    flags
}

fn long_flags(text: &str) -> Vec<String> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    for (i, _) in text.match_indices("--") {
        if i > 0 && !b" [(`".contains(&bytes[i - 1]) {
            continue;
        }
        let flag: String = text[i + 2..]
            .chars()
            .take_while(|c| c.is_ascii_lowercase() || *c == '-')
            .collect();
        if flag.len() > 1 {
            out.push(flag);
        }
    }
    out
}

/// The flags of the `caustic ...` command lines a text shows: lines (of code blocks or code
/// spans) that start with `caustic ` or `cargo run --release -- `.
fn command_line_flags(text: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for line in text.lines() {
        for (i, piece) in line.split('`').enumerate() {
            let inline = i % 2 == 1;
            let piece = piece.trim().trim_start_matches("$ ");
            let command = if let Some(rest) = piece.strip_prefix("cargo run --release -- ") {
                rest
            } else if let Some(rest) = piece.strip_prefix("caustic ") {
                rest
            } else {
                continue;
            };
            if !inline && line.trim() != piece && !line.trim().starts_with("caustic") {
                continue;
            }
            for flag in long_flags(&format!(" {command}")) {
                out.push((flag, piece.to_string()));
            }
        }
    }
    out
}

#[test]
fn every_flag_the_docs_show_exists() {
    let known = known_flags();
    let mut unknown = Vec::new();
    for doc in documents() {
        let text = std::fs::read_to_string(&doc).unwrap();
        let name = doc.strip_prefix(root()).unwrap().display().to_string();
        for (flag, line) in command_line_flags(&text) {
            if !known.contains(&flag) && flag != "help" && flag != "version" {
                unknown.push(format!("{name}: --{flag} in `{line}`"));
            }
        }
    }
    assert!(
        unknown.is_empty(),
        "flags caustic does not have:\n{}",
        unknown.join("\n")
    );
}

#[test]
fn the_checks_catch_what_is_missing() {
    assert_eq!(
        backticked_paths("see `src/no_such_file.rs:12` and `src/shape/{a,b}.rs`"),
        vec!["src/no_such_file.rs"]
    );
    assert_eq!(
        links("[a](docs/x.md#y) [b](https://e.org) [c](#z)"),
        vec!["docs/x.md"]
    );
    let flags = command_line_flags("```\ncaustic render a.toml --no-such-flag 3\n```");
    assert_eq!(flags[0].0, "no-such-flag");
    assert!(!known_flags().contains("no-such-flag"));
    assert!(known_flags().contains("until"));
}

#[test]
fn the_readme_is_a_front_page() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    assert!(readme.lines().count() <= 150, "README.md is over 150 lines");
    let blocks: Vec<&str> = readme.split("```").collect();
    let first = blocks[1].trim();
    assert_eq!(
        first.lines().collect::<Vec<_>>(),
        [
            "cargo run --release -- render scenes/seed-spheres.toml -o seed-spheres.png",
            "cargo test --release"
        ]
    );
    assert!(Path::new(&root().join("scenes/seed-spheres.toml")).exists());
}

/// The names in backquotes of a Markdown table cell (`` `a`, `b` ``) that are bare
/// identifiers: parameter names, not values such as `"nearest"` or `<float>`.
fn names_in(cell: &str) -> BTreeSet<String> {
    cell.split('`')
        .skip(1)
        .step_by(2)
        .filter(|n| !n.is_empty() && n.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'))
        .map(str::to_string)
        .collect()
}

/// The parameters of a plugin table ([`caustic::plugin::parameters`]) that `format` reads.
fn read_in(table: &'static str, format: Format) -> BTreeSet<String> {
    caustic::plugin::parameters(table)
        .filter(|p| p.formats == Formats::Both || p.formats == Formats::Only(format))
        .map(|p| p.name.to_string())
        .collect()
}

/// `docs/scene-format.md`, read once for the tests that check its chapters.
static SCENE_FORMAT: std::sync::LazyLock<String> = std::sync::LazyLock::new(|| {
    std::fs::read_to_string(root().join("docs/scene-format.md")).unwrap()
});

/// The `### ` sections of `doc` under its `## {chapter}` heading, each with its heading.
fn sections<'d>(doc: &'d str, chapter: &str) -> Vec<&'d str> {
    let start = doc
        .find(&format!("\n## {chapter}"))
        .unwrap_or_else(|| panic!("docs/scene-format.md has no chapter {chapter}"));
    let rest = &doc[start + 1..];
    let end = rest[3..].find("\n## ").map_or(rest.len(), |e| e + 3);
    rest[..end].split("\n### ").skip(1).collect()
}

/// The section of `sections` headed `` `type = "kind"` `` (a `what`: texture, light...).
fn type_section<'d>(sections: &[&'d str], kind: &str, what: &str) -> &'d str {
    sections
        .iter()
        .find(|s| s.lines().next().unwrap() == format!("`type = \"{kind}\"`"))
        .unwrap_or_else(|| panic!("docs/scene-format.md has no {what} section {kind}"))
}

/// The first-column names of the field rows (`| `name` | ...`) of a section.
fn field_names(section: &str) -> BTreeSet<String> {
    section
        .lines()
        .filter(|l| l.starts_with("| `"))
        .flat_map(|l| names_in(l.split('|').nth(1).unwrap()))
        .collect()
}

/// The parameters column of `docs/mitsuba.md`'s row whose element cell is `element`
/// (`` `<bsdf>` ``, `` `<emitter>` in a `<shape>` ``) and whose types name `kind` (a row may
/// list several types).
fn mitsuba_row(doc: &str, element: &str, kind: &str) -> String {
    doc.lines()
        .find(|l| {
            let cells: Vec<&str> = l.split('|').collect();
            cells.len() > 3 && cells[1].trim() == element && names_in(cells[2]).contains(kind)
        })
        .unwrap_or_else(|| panic!("docs/mitsuba.md has no row {element} of type \"{kind}\""))
        .split('|')
        .nth(3)
        .unwrap()
        .to_string()
}

/// Every parameter a plugin's table has for Mitsuba is named in its row of `docs/mitsuba.md`
/// (the rows are prose: they name values too, so the check is one way).
fn check_mitsuba_rows<'k>(element: &str, types: impl IntoIterator<Item = (&'k str, &'static str)>) {
    let doc = std::fs::read_to_string(root().join("docs/mitsuba.md")).unwrap();
    for (kind, table) in types {
        let named = names_in(&mitsuba_row(&doc, element, kind));
        for p in read_in(table, Format::Mitsuba) {
            assert!(
                named.contains(&p),
                "docs/mitsuba.md does not name `{p}` of {element} type \"{kind}\""
            );
        }
    }
}

#[test]
fn the_docs_list_every_texture_parameter() {
    use caustic::plugin::texture::{TYPES, parameters, types};
    let sections = sections(&SCENE_FORMAT, "Textures");
    for kind in types(Format::Toml) {
        let section = type_section(&sections, kind, "texture");
        assert_eq!(
            field_names(section),
            read_in(parameters(kind).unwrap(), Format::Toml),
            "docs/scene-format.md, texture {kind}"
        );
    }
    check_mitsuba_rows("`<texture>`", TYPES.iter().map(|&(n, t, _)| (n, t)));
}

#[test]
fn the_docs_list_every_medium_parameter() {
    use caustic::plugin::medium::{PHASE_TYPES, TYPES};
    let sections = sections(&SCENE_FORMAT, "`[media.NAME]`");
    let fields = sections
        .iter()
        .find(|s| s.starts_with("A medium's fields"))
        .expect("docs/scene-format.md has the table of a medium's fields");
    let mut read: BTreeSet<String> = TYPES
        .iter()
        .flat_map(|&(_, t)| read_in(t, Format::Toml))
        .collect();
    read.insert("type".to_string());
    assert_eq!(field_names(fields), read, "docs/scene-format.md, [media]");
    check_mitsuba_rows("`<medium>`", TYPES.iter().copied());
    check_mitsuba_rows("`<phase>`", PHASE_TYPES.iter().copied());
}

#[test]
fn the_docs_list_every_light_parameter() {
    use caustic::plugin::light::{TYPES, parameters};
    let sections = sections(&SCENE_FORMAT, "`[[lights]]`");
    for &(kind, _, _) in TYPES {
        let section = type_section(&sections, kind, "light");
        let mut read = read_in(parameters(kind).unwrap(), Format::Toml);
        read.insert("type".to_string());
        assert_eq!(
            field_names(section),
            read,
            "docs/scene-format.md, light {kind}"
        );
    }
    check_mitsuba_rows("`<emitter>`", TYPES.iter().map(|&(n, t, _)| (n, t)));
}

#[test]
fn the_docs_list_every_shape_parameter() {
    use caustic::plugin::shape::{TYPES, parameters, types};
    let sections = sections(&SCENE_FORMAT, "`[[shapes]]`");
    // What a shape's entry gives its object, not its shape: read by the TOML reader itself.
    let of_object = ["material", "emission", "interior", "exterior"];
    for kind in types(Format::Toml) {
        let section = type_section(&sections, kind, "shape");
        let mut named = field_names(section);
        assert!(named.remove("material"), "{kind}: `material` is not listed");
        named.retain(|n| !of_object.contains(&n.as_str()));
        assert_eq!(
            named,
            read_in(parameters(kind).unwrap(), Format::Toml),
            "docs/scene-format.md, shape {kind}"
        );
    }
    let mitsuba = TYPES
        .iter()
        .filter(|&&(_, _, f)| f != Formats::Only(Format::Toml))
        .map(|&(n, t, _)| (n, t));
    check_mitsuba_rows("`<shape>`", mitsuba);
}

/// The area emitter's table: Mitsuba's `radiance` in its row, TOML's `emission` in every
/// section of a shape that takes it.
#[test]
fn the_docs_list_the_area_emitters_parameters() {
    use caustic::plugin::light::AREA;
    check_mitsuba_rows("`<emitter>` in a `<shape>`", [("area", AREA)]);
    assert_eq!(
        read_in(AREA, Format::Toml),
        BTreeSet::from(["emission".to_string()])
    );
}
