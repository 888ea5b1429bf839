//! The scene as one tree over all its files: the first of the reader's two passes.
//!
//! A Mitsuba scene may span several files: `<include filename=".."/>` splices the children of
//! another file's `<scene>` (or that file's single object) in its place, `<path value=".."/>`
//! adds a folder to those file names are searched in, `<default>` and the command line's
//! `-D name=value` give the `$name` parameters substituted into attributes, and `<alias>` gives
//! an object a second id. This pass resolves all of that, as Mitsuba's parser does, into one
//! owned tree of elements that remember the file and byte they came from; the plugin readers
//! then walk the tree without knowing about files.
//!
//! It also enforces the format's limits ([`MAX_FILE_BYTES`], [`MAX_NESTING`],
//! [`MAX_ELEMENTS`], [`MAX_INCLUDE_DEPTH`]) so that no input, however large or deep, exhausts
//! the stack or the memory: each is refused with the file, line and limit.

use crate::io::scene::SceneError;
use crate::io::scene::suggest::did_you_mean;
use roxmltree::Node as XmlNode;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;

/// The element names of Mitsuba's scene format that are objects (plugins).
pub(super) const OBJECT_TAGS: &[&str] = &[
    "scene",
    "bsdf",
    "emitter",
    "shape",
    "sensor",
    "film",
    "sampler",
    "rfilter",
    "integrator",
    "texture",
    "medium",
    "phase",
    "volume",
];

/// Largest XML file, in bytes (every Mitsuba scene we know is under a megabyte: the meshes
/// and textures it names are separate files).
pub const MAX_FILE_BYTES: u64 = 64 << 20;

/// Deepest element nesting, counted from the root `<scene>` through includes (Mitsuba's own
/// scenes nest at most seven deep: scene, shape, bsdf, bsdf, texture, transform, rotate).
pub const MAX_NESTING: usize = 64;

/// Most elements in a scene, all its files together.
pub const MAX_ELEMENTS: usize = 1_000_000;

/// Deepest chain of `<include>`s (a file that includes a file that includes ...).
pub const MAX_INCLUDE_DEPTH: usize = 15;

/// Most nodes (elements, text, comments) roxmltree may build for one file: it bounds the
/// parser's memory before [`MAX_ELEMENTS`] is counted.
const MAX_XML_NODES: u32 = 4 * MAX_ELEMENTS as u32;

/// A problem found while reading, before its offset is turned into a line and column.
#[derive(Debug)]
pub(super) struct Problem {
    /// The file, an index into [`Doc::files`].
    pub file: u32,
    /// Byte offset in the file.
    pub offset: usize,
    /// XML path of the element (`scene/shape[2]/bsdf/float[@name='int_ior']`).
    pub field: String,
    /// What is wrong.
    pub message: String,
}

/// The result of reading part of the scene.
pub(super) type Read<T> = Result<T, Problem>;

/// Where a value came from: the file, the element path and the byte it starts at.
#[derive(Clone, Debug)]
pub(super) struct Loc {
    pub file: u32,
    pub offset: usize,
    pub field: String,
}

impl Loc {
    /// A problem at this place.
    pub fn problem(&self, message: impl Into<String>) -> Problem {
        Problem {
            file: self.file,
            offset: self.offset,
            field: self.field.clone(),
            message: message.into(),
        }
    }
}

/// One attribute of an element, after `$name` substitution.
#[derive(Debug)]
pub(super) struct Attr {
    pub name: String,
    /// The value with parameters substituted.
    pub value: String,
    /// Offset of the attribute's name.
    pub name_at: usize,
    /// Offset of the first character of the value (after the quote).
    pub value_at: usize,
    /// The value as written, when substitution changed it.
    pub written: Option<String>,
}

impl Attr {
    /// `"value"`, followed by what it was substituted from, for messages.
    pub fn shown(&self) -> String {
        match &self.written {
            Some(w) => format!("{:?} (from {w:?})", self.value),
            None => format!("{:?}", self.value),
        }
    }
}

/// Index of an element in [`Doc`].
pub(super) type NodeId = u32;

/// One element of the scene tree.
#[derive(Debug)]
pub(super) struct Node {
    pub tag: String,
    pub attrs: Vec<Attr>,
    pub children: Vec<NodeId>,
    /// The file it is written in.
    pub file: u32,
    /// Offset of its `<`.
    pub at: usize,
    /// Its XML path within its file.
    pub path: String,
    /// Text inside it other than white space: its offset and the text, an error for the
    /// readers to report where the element is read (Mitsuba gives values in attributes).
    pub text: Option<(usize, String)>,
}

/// One file of the scene.
#[derive(Debug)]
pub(super) struct Source {
    pub path: PathBuf,
    pub text: Rc<str>,
    /// The folders file names written in this file are searched in, first to last: its
    /// `<path>`s (the latest first), its own folder, then those of the file that included it.
    pub search: Vec<PathBuf>,
    /// Where it was included: the file and the offset of the `<include>`.
    pub included_at: Option<(u32, usize)>,
    /// A file of Mitsuba 0.x (`version` below 2.0.0): its parameter names are camelCase,
    /// read as Mitsuba 3's parser upgrades them (see [`legacy_version`]).
    pub legacy: bool,
}

/// The scene tree over all its files, with the ids of its objects.
#[derive(Debug)]
pub(super) struct Doc {
    pub files: Vec<Source>,
    pub nodes: Vec<Node>,
    /// Each id (and alias) with its element.
    pub ids: HashMap<String, NodeId>,
    /// The root `<scene>`.
    pub root: NodeId,
    /// `-D` parameters the scene never used, for a warning.
    pub unused_defines: Vec<String>,
    /// The plugin type each element of a Mitsuba 0.x file was written with, where the upgrade
    /// (`legacy`) gave it another (`ldrfilm` read as `hdrfilm`), for messages.
    pub legacy_types: HashMap<NodeId, String>,
}

impl Doc {
    /// Builds the tree of the scene file `path` whose contents are `text`, with the command
    /// line's `defines` (which override the file's `<default>`s).
    pub fn load(
        path: &Path,
        text: String,
        defines: &[(String, String)],
    ) -> Result<Doc, SceneError> {
        let mut builder = Builder {
            files: Vec::new(),
            nodes: Vec::new(),
            ids: HashMap::new(),
            params: defines
                .iter()
                .map(|(name, value)| Param {
                    name: name.clone(),
                    value: value.clone(),
                    from_command_line: true,
                    used: false,
                })
                .collect(),
            stack: Vec::new(),
        };
        let folder = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let result = builder.file(path.to_path_buf(), text, vec![folder], None, 0);
        let Builder {
            files,
            nodes,
            ids,
            params,
            ..
        } = builder;
        let mut doc = Doc {
            files,
            nodes,
            ids,
            root: 0,
            unused_defines: params
                .iter()
                .filter(|p| p.from_command_line && !p.used)
                .map(|p| p.name.clone())
                .collect(),
            legacy_types: HashMap::new(),
        };
        match result {
            Ok(Some(Spliced::Object(root))) => {
                doc.root = root;
                Ok(doc)
            }
            Ok(_) => unreachable!("the main file's root is kept whole"),
            Err(p) => Err(doc.error(p)),
        }
    }

    /// The located error of a problem, naming the file it is in and, for an included file,
    /// where it was included.
    pub fn error(&self, p: Problem) -> SceneError {
        let source = &self.files[p.file as usize];
        let mut message = p.message;
        let mut at = source.included_at;
        while let Some((file, offset)) = at {
            let including = &self.files[file as usize];
            let (line, column) = crate::io::scene::line_column(&including.text, offset);
            message.push_str(&format!(
                " (in the file included at {}:{line}:{column})",
                including.path.display()
            ));
            at = including.included_at;
        }
        SceneError::at_offset(&source.path, &source.text, p.offset, p.field, message)
    }

    /// `line L, column C` of `offset` in `file`, naming the file when it is not `from`'s.
    pub fn place(&self, file: u32, offset: usize, from: u32) -> String {
        place(&self.files, file, offset, from)
    }

    /// Mitsuba's file resolver: `name` as written in `file` (absolute, or relative to one of
    /// the file's search folders: its `<path>`s, latest first, then its own folder, then those
    /// of the files that included it); the first candidate that exists, or an error listing
    /// where it was looked for. Every file a scene names (meshes, included files, textures)
    /// is found through this.
    pub fn resolve(&self, name: &str, file: u32) -> Result<PathBuf, String> {
        resolve(name, &self.files[file as usize].search)
    }
}

/// [`Doc::resolve`] over a list of search folders.
fn resolve(name: &str, search: &[PathBuf]) -> Result<PathBuf, String> {
    if name.is_empty() {
        return Err("the file name is empty".to_string());
    }
    let path = Path::new(name);
    if path.is_absolute() {
        return if path.exists() {
            Ok(path.to_path_buf())
        } else {
            Err(format!("{name}: no such file"))
        };
    }
    let candidates: Vec<PathBuf> = search.iter().map(|d| d.join(path)).collect();
    if let Some(found) = candidates.iter().find(|c| c.exists()) {
        return Ok(found.clone());
    }
    let tried: Vec<String> = candidates.iter().map(|c| c.display().to_string()).collect();
    Err(format!(
        "{name}: no such file (looked for {})",
        tried.join(", ")
    ))
}

/// A `$name` parameter: from `-D name=value` or a `<default>`.
struct Param {
    name: String,
    value: String,
    from_command_line: bool,
    used: bool,
}

/// What a file contributes where it is included.
enum Spliced {
    /// The children of its `<scene>`.
    Children(Vec<NodeId>),
    /// Its single root object.
    Object(NodeId),
}

/// State of the first pass.
struct Builder {
    files: Vec<Source>,
    nodes: Vec<Node>,
    ids: HashMap<String, NodeId>,
    params: Vec<Param>,
    /// The files being read, outermost first (to catch includes that loop).
    stack: Vec<PathBuf>,
}

/// The byte offset of 1-based `row` and character column `col` of `text`.
fn offset_of(text: &str, row: usize, col: usize) -> usize {
    let mut line_start = 0;
    for _ in 1..row {
        match text[line_start..].find('\n') {
            Some(nl) => line_start += nl + 1,
            None => return text.len(),
        }
    }
    let line = &text[line_start..];
    line.char_indices()
        .nth(col.saturating_sub(1))
        .map_or(text.len(), |(i, _)| line_start + i)
}

impl Builder {
    /// Reads one file whose contents are `text` into the tree, nested `depth` elements deep;
    /// `inherited` are the search folders of the file that includes it (for the main file,
    /// its own folder). `None` for an included scene with no children.
    fn file(
        &mut self,
        path: PathBuf,
        text: String,
        search: Vec<PathBuf>,
        included_at: Option<(u32, usize)>,
        depth: usize,
    ) -> Read<Option<Spliced>> {
        let file = self.files.len() as u32;
        // The file's own folder goes first (for an included file, before the includer's).
        let mut search = search;
        if included_at.is_some() {
            let folder = path.parent().map(Path::to_path_buf).unwrap_or_default();
            search.insert(0, folder);
        }
        let text: Rc<str> = text.into();
        self.files.push(Source {
            path: path.clone(),
            text: Rc::clone(&text),
            search,
            included_at,
            legacy: false,
        });
        self.stack
            .push(std::fs::canonicalize(&path).unwrap_or(path));
        let result = self.parse(file, &text, depth);
        self.stack.pop();
        result
    }

    fn parse(&mut self, file: u32, text: &str, depth: usize) -> Read<Option<Spliced>> {
        if text.len() as u64 > MAX_FILE_BYTES {
            return Err(Problem {
                file,
                offset: 0,
                field: "-".to_string(),
                message: format!(
                    "the file has {} bytes, more than the limit of {MAX_FILE_BYTES} for a scene file",
                    text.len()
                ),
            });
        }
        let options = roxmltree::ParsingOptions {
            allow_dtd: true,
            nodes_limit: MAX_XML_NODES,
            ..Default::default()
        };
        let xml = roxmltree::Document::parse_with_options(text, options).map_err(|e| {
            let pos = e.pos();
            let message = match e {
                roxmltree::Error::NodesLimitReached => format!(
                    "the file has more than {MAX_XML_NODES} XML nodes, the limit for a scene file"
                ),
                _ => format!(
                    "not well-formed XML: {}",
                    e.to_string().replace(&format!(" at {pos}"), "")
                ),
            };
            Problem {
                file,
                offset: offset_of(text, pos.row as usize, pos.col as usize),
                field: "-".to_string(),
                message,
            }
        })?;
        let root = xml.root_element();
        let tag = root.tag_name().name().to_string();
        self.files[file as usize].legacy = root.attribute("version").is_some_and(legacy_version);
        let included = self.files[file as usize].included_at.is_some();
        if included && tag == "scene" {
            // An included scene: its children take the place of the <include>.
            check_version(file, root, &tag)?;
            let mut children = Vec::new();
            self.children(file, root, &tag, depth, true, &mut children)?;
            return Ok(Some(Spliced::Children(children)));
        }
        if included && !OBJECT_TAGS.contains(&tag.as_str()) {
            return Err(Problem {
                file,
                offset: root.range().start,
                field: tag.clone(),
                message: format!(
                    "an included file's root must be a <scene> or one object (such as a <bsdf> \
                     or a <shape>), found <{tag}>"
                ),
            });
        }
        if included {
            check_version(file, root, &tag)?;
        }
        let depth = if included { depth + 1 } else { depth };
        let id = self
            .element(file, root, tag, depth, true)?
            .expect("an object element is kept");
        // Its `version` belongs to the file, not to the object.
        self.nodes[id as usize]
            .attrs
            .retain(|a| a.name != "version" || !included);
        Ok(Some(Spliced::Object(id)))
    }

    /// Reads the element `node` at `path`, `depth` deep, and its descendants; `None` for the
    /// elements this pass consumes (`<default>`, `<alias>`, `<path>`) or an `<include>`,
    /// whose nodes are added to the parent by [`Builder::children`].
    fn element(
        &mut self,
        file: u32,
        node: XmlNode,
        path: String,
        depth: usize,
        is_root: bool,
    ) -> Read<Option<NodeId>> {
        let at = node.range().start;
        if depth >= MAX_NESTING {
            return Err(Problem {
                file,
                offset: at,
                field: path,
                message: format!(
                    "elements are nested more than {MAX_NESTING} deep, the limit for a scene"
                ),
            });
        }
        if self.nodes.len() >= MAX_ELEMENTS {
            return Err(Problem {
                file,
                offset: at,
                field: path,
                message: format!(
                    "the scene has more than {MAX_ELEMENTS} elements, the limit for a scene"
                ),
            });
        }
        let mut attrs = self.attributes(file, node, &path)?;
        let tag = node.tag_name().name().to_string();
        if self.files[file as usize].legacy {
            upgrade_legacy(&tag, &mut attrs);
        }
        let id = self.nodes.len() as NodeId;
        // The ids: objects may be named by `<ref>` before or after their definition.
        if !matches!(
            tag.as_str(),
            "ref" | "alias" | "default" | "include" | "path"
        ) {
            if let Some(a) = attrs.iter().find(|a| a.name == "id") {
                if let Some(&first) = self.ids.get(&a.value) {
                    let other = &self.nodes[first as usize];
                    let place = self.place(other.file, other.at, file);
                    return Err(Problem {
                        file,
                        offset: a.value_at,
                        field: path,
                        message: format!(
                            "duplicate id {:?}: it is already the id of the element at {place}",
                            a.value
                        ),
                    });
                }
                self.ids.insert(a.value.clone(), id);
            }
        }
        let text = node
            .children()
            .find(|c| c.is_text() && !c.text().unwrap_or("").trim().is_empty())
            .map(|c| {
                let t = c.text().unwrap_or("");
                let lead = t.len() - t.trim_start().len();
                (c.range().start + lead, t.trim().to_string())
            });
        self.nodes.push(Node {
            tag: tag.clone(),
            attrs,
            children: Vec::new(),
            file,
            at,
            path: path.clone(),
            text,
        });
        let mut children = Vec::new();
        self.children(file, node, &path, depth, is_root, &mut children)?;
        self.nodes[id as usize].children = children;
        Ok(Some(id))
    }

    /// Reads the children of `node` (at `path`, `depth` deep) into `out`, in order: their
    /// names, substitutions and ids, with includes spliced and the pass's own elements
    /// consumed.
    fn children(
        &mut self,
        file: u32,
        node: XmlNode,
        path: &str,
        depth: usize,
        is_root: bool,
        out: &mut Vec<NodeId>,
    ) -> Read<()> {
        // Children are named by tag, then by their `name` or `id`, else by their 1-based index
        // among siblings of the same tag when there are several.
        let elements: Vec<XmlNode> = node.children().filter(|c| c.is_element()).collect();
        let mut counts: HashMap<&str, usize> = HashMap::new();
        for c in &elements {
            *counts.entry(c.tag_name().name()).or_default() += 1;
        }
        let mut seen: HashMap<&str, usize> = HashMap::new();
        for c in elements {
            let ctag = c.tag_name().name();
            let index = seen.entry(ctag).or_default();
            *index += 1;
            let name = c.attribute("name").filter(|v| !v.contains('$'));
            let id = c.attribute("id").filter(|v| !v.contains('$'));
            let segment = if let Some(name) = name {
                format!("{ctag}[@name='{name}']")
            } else if let (Some(id), false) = (id, ctag == "ref" || ctag == "alias") {
                format!("{ctag}[@id='{id}']")
            } else if counts[ctag] > 1 {
                format!("{ctag}[{index}]")
            } else {
                ctag.to_string()
            };
            let cpath = format!("{path}/{segment}");
            match ctag {
                "default" => self.default(file, c, &cpath, is_root)?,
                "alias" => self.alias(file, c, &cpath)?,
                "path" => self.search_path(file, c, &cpath, is_root)?,
                "include" => match self.include(file, c, &cpath, depth)? {
                    Some(Spliced::Children(ids)) => out.extend(ids),
                    Some(Spliced::Object(id)) => out.push(id),
                    None => {}
                },
                _ => {
                    if let Some(id) = self.element(file, c, cpath, depth + 1, false)? {
                        out.push(id);
                    }
                }
            }
        }
        Ok(())
    }

    /// The substituted attributes of `node`.
    fn attributes(&mut self, file: u32, node: XmlNode, path: &str) -> Read<Vec<Attr>> {
        let mut attrs = Vec::new();
        for a in node.attributes() {
            let raw = a.value();
            let value_at = a.range_value().start;
            let (value, written) = if raw.contains('$') {
                let value = self.substitute(raw, file, value_at, path)?;
                (value, Some(raw.to_string()))
            } else {
                (raw.to_string(), None)
            };
            attrs.push(Attr {
                name: a.name().to_string(),
                value,
                name_at: a.range().start,
                value_at,
                written,
            });
        }
        Ok(attrs)
    }

    /// `raw` with every `$name` replaced by its parameter, longest names first (as Mitsuba
    /// does); `\$` stands for a `$` itself. An error at the first `$` left over.
    fn substitute(&mut self, raw: &str, file: u32, value_at: usize, path: &str) -> Read<String> {
        let mut order: Vec<usize> = (0..self.params.len()).collect();
        order.sort_by_key(|&i| std::cmp::Reverse(self.params[i].name.len()));
        let mut value = String::with_capacity(raw.len());
        let mut i = 0;
        while i < raw.len() {
            let rest = &raw[i..];
            if rest.starts_with("\\$") {
                value.push('$');
                i += 2;
                continue;
            }
            if let Some(after) = rest.strip_prefix('$') {
                if let Some(&p) = order
                    .iter()
                    .find(|&&p| after.starts_with(self.params[p].name.as_str()))
                {
                    let param = &mut self.params[p];
                    param.used = true;
                    value.push_str(&param.value);
                    i += 1 + param.name.len();
                    continue;
                }
                let name: String = after
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                let known: Vec<String> =
                    self.params.iter().map(|p| format!("${}", p.name)).collect();
                let known = if known.is_empty() {
                    "no parameter is defined before it".to_string()
                } else {
                    format!("the parameters defined before it are {}", known.join(", "))
                };
                return Err(Problem {
                    file,
                    offset: value_at + i,
                    field: path.to_string(),
                    message: format!(
                        "undefined parameter `${name}`: give it on the command line with \
                         `-D {name}=...` or declare it with <default name=\"{name}\" \
                         value=\"...\"/> before its first use ({known})"
                    ),
                });
            }
            let c = rest.chars().next().expect("not at the end");
            value.push(c);
            i += c.len_utf8();
        }
        Ok(value)
    }

    /// `<default name=".." value=".."/>`: a parameter, unless the command line or an earlier
    /// `<default>` already gave it (the first definition wins, as in Mitsuba).
    fn default(&mut self, file: u32, node: XmlNode, path: &str, is_top: bool) -> Read<()> {
        let attrs = self.attributes(file, node, path)?;
        let problem = |offset: usize, message: String| Problem {
            file,
            offset,
            field: path.to_string(),
            message,
        };
        let at = node.range().start;
        if !is_top {
            return Err(problem(
                at,
                "a <default> must be a child of <scene>".to_string(),
            ));
        }
        only_attributes(file, node, path, &attrs, &["name", "value"])?;
        let get = |n: &str| attrs.iter().find(|a| a.name == n);
        let (Some(name), Some(value)) = (get("name"), get("value")) else {
            let missing = if get("name").is_none() {
                "name"
            } else {
                "value"
            };
            return Err(problem(
                at,
                format!("<default> is missing its `{missing}` attribute"),
            ));
        };
        if name.value.is_empty() {
            return Err(problem(
                name.value_at,
                "a <default> needs a non-empty name".to_string(),
            ));
        }
        if let Some(c) = node.children().find(|c| c.is_element()) {
            return Err(problem(
                c.range().start,
                "<default> cannot contain elements".to_string(),
            ));
        }
        if !self.params.iter().any(|p| p.name == name.value) {
            self.params.push(Param {
                name: name.value.clone(),
                value: value.value.clone(),
                from_command_line: false,
                used: false,
            });
        }
        Ok(())
    }

    /// `<alias id="a" as="b"/>`: `b` names the object already named `a`.
    fn alias(&mut self, file: u32, node: XmlNode, path: &str) -> Read<()> {
        let attrs = self.attributes(file, node, path)?;
        only_attributes(file, node, path, &attrs, &["id", "as"])?;
        let get = |n: &str| attrs.iter().find(|a| a.name == n);
        let problem = |offset: usize, message: String| Problem {
            file,
            offset,
            field: path.to_string(),
            message,
        };
        let (Some(from), Some(to)) = (get("id"), get("as")) else {
            let missing = if get("id").is_none() { "id" } else { "as" };
            return Err(problem(
                node.range().start,
                format!("<alias> is missing its `{missing}` attribute"),
            ));
        };
        let Some(&target) = self.ids.get(&from.value) else {
            let names: Vec<&str> = self.ids.keys().map(String::as_str).collect();
            return Err(problem(
                from.value_at,
                format!(
                    "<alias> names the id {:?}, which no object defined before it has{}",
                    from.value,
                    did_you_mean(&from.value, names, "`")
                ),
            ));
        };
        if let Some(&other) = self.ids.get(&to.value) {
            let n = &self.nodes[other as usize];
            let place = self.place(n.file, n.at, file);
            return Err(problem(
                to.value_at,
                format!(
                    "the alias {:?} is already the id of the element at {place}",
                    to.value
                ),
            ));
        }
        self.ids.insert(to.value.clone(), target);
        Ok(())
    }

    /// `<path value=".."/>`: a folder file names are searched in, ahead of the others.
    fn search_path(&mut self, file: u32, node: XmlNode, path: &str, is_top: bool) -> Read<()> {
        let attrs = self.attributes(file, node, path)?;
        only_attributes(file, node, path, &attrs, &["value"])?;
        let problem = |offset: usize, message: String| Problem {
            file,
            offset,
            field: path.to_string(),
            message,
        };
        if !is_top {
            return Err(problem(
                node.range().start,
                "a <path> must be a child of the file's root <scene>".to_string(),
            ));
        }
        let Some(value) = attrs.iter().find(|a| a.name == "value") else {
            return Err(problem(
                node.range().start,
                "<path> is missing its `value` attribute".to_string(),
            ));
        };
        let search = &self.files[file as usize].search;
        let folder = resolve(&value.value, search)
            .ok()
            .filter(|p| p.is_dir())
            .ok_or_else(|| {
                problem(
                    value.value_at,
                    format!(
                        "the search path {} is not a folder (relative paths start at the scene \
                         file's folder)",
                        value.shown()
                    ),
                )
            })?;
        self.files[file as usize].search.insert(0, folder);
        Ok(())
    }

    /// `<include filename=".."/>`: the other file's tree, to be spliced in place.
    fn include(
        &mut self,
        file: u32,
        node: XmlNode,
        path: &str,
        depth: usize,
    ) -> Read<Option<Spliced>> {
        let attrs = self.attributes(file, node, path)?;
        only_attributes(file, node, path, &attrs, &["filename", "name"])?;
        let at = node.range().start;
        let problem = |offset: usize, message: String| Problem {
            file,
            offset,
            field: path.to_string(),
            message,
        };
        let Some(name) = attrs.iter().find(|a| a.name == "filename") else {
            return Err(problem(
                at,
                "<include> is missing its `filename` attribute".to_string(),
            ));
        };
        if self.stack.len() > MAX_INCLUDE_DEPTH {
            return Err(problem(
                at,
                format!(
                    "<include>s are nested more than {MAX_INCLUDE_DEPTH} deep, the limit for a scene"
                ),
            ));
        }
        let found = self
            .resolve_from(file, &name.value)
            .map_err(|m| problem(name.value_at, format!("cannot include the file: {m}")))?;
        let canonical = std::fs::canonicalize(&found).unwrap_or_else(|_| found.clone());
        if let Some(k) = self.stack.iter().position(|p| *p == canonical) {
            let chain: Vec<String> = self.stack[k..]
                .iter()
                .chain(std::iter::once(&canonical))
                .map(|p| {
                    p.file_name()
                        .map_or_else(|| p.display().to_string(), |n| n.to_string_lossy().into())
                })
                .collect();
            return Err(problem(
                name.value_at,
                format!("the file includes itself ({})", chain.join(" → ")),
            ));
        }
        let text = read_text(&found).map_err(|m| problem(name.value_at, m))?;
        let search = self.files[file as usize].search.clone();
        self.file(found, text, search, Some((file, at)), depth)
    }

    fn resolve_from(&self, file: u32, name: &str) -> Result<PathBuf, String> {
        resolve(name, &self.files[file as usize].search)
    }

    fn place(&self, file: u32, offset: usize, from: u32) -> String {
        place(&self.files, file, offset, from)
    }
}

/// [`Doc::place`] over the files read so far.
fn place(files: &[Source], file: u32, offset: usize, from: u32) -> String {
    let source = &files[file as usize];
    let (line, column) = crate::io::scene::line_column(&source.text, offset);
    if file == from {
        format!("line {line}, column {column}")
    } else {
        format!("{}:{line}:{column}", source.path.display())
    }
}

/// A text file of at most [`MAX_FILE_BYTES`], or why it cannot be read.
pub(super) fn read_text(path: &Path) -> Result<String, String> {
    let size = std::fs::metadata(path)
        .map_err(|e| format!("{}: {e}", path.display()))?
        .len();
    if size > MAX_FILE_BYTES {
        return Err(format!(
            "{}: the file has {size} bytes, more than the limit of {MAX_FILE_BYTES} for a scene file",
            path.display()
        ));
    }
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    String::from_utf8(bytes).map_err(|e| {
        format!(
            "{}: not a text file: byte {} is not valid UTF-8",
            path.display(),
            e.utf8_error().valid_up_to()
        )
    })
}

/// Fails at the first attribute of `node` outside `allowed`.
fn only_attributes(
    file: u32,
    node: XmlNode,
    path: &str,
    attrs: &[Attr],
    allowed: &[&str],
) -> Read<()> {
    if let Some(a) = attrs.iter().find(|a| !allowed.contains(&a.name.as_str())) {
        let tag = node.tag_name().name();
        return Err(Problem {
            file,
            offset: a.name_at,
            field: path.to_string(),
            message: format!(
                "unexpected attribute `{}` on <{tag}>{}; <{tag}> takes {}",
                a.name,
                did_you_mean(&a.name, allowed.iter().copied(), "`"),
                crate::plugin::quoted(allowed.iter().copied())
            ),
        });
    }
    Ok(())
}

/// Whether `version` (three numbers) is a Mitsuba 0.x file's, below 2.0.0: Mitsuba 3 still
/// reads those, upgrading their names (Mitsuba 3's own documentation has such scenes).
pub(super) fn legacy_version(version: &str) -> bool {
    let parts: Vec<Option<u32>> = version.split('.').map(|p| p.trim().parse().ok()).collect();
    matches!(parts.as_slice(), [Some(major), Some(_), Some(_)] if *major < 2)
}

/// What Mitsuba 3's parser does to an element of a file older than 2.0.0 before reading it:
/// every `name` (except a `<default>`'s, which names a parameter) from camelCase to
/// snake_case (`maxDepth` → `max_depth`, `intIOR` → `int_ior`). Element names stay (Mitsuba
/// 3.9 refuses a 0.x `<lookAt>`, and so does caustic).
fn upgrade_legacy(tag: &str, attrs: &mut [Attr]) {
    if tag == "default" {
        return;
    }
    for a in attrs.iter_mut().filter(|a| a.name == "name") {
        a.value = snake_case(&a.value);
    }
}

/// `camelCase` → `camel_case`: an underscore before each capital that follows a lower-case
/// letter or a digit, and everything in lower case (a run of capitals, `IOR`, stays one word).
pub(super) fn snake_case(name: &str) -> String {
    let mut out = String::with_capacity(name.len() + 4);
    let mut previous: Option<char> = None;
    for c in name.chars() {
        if c.is_ascii_uppercase()
            && previous.is_some_and(|p| p.is_ascii_lowercase() || p.is_ascii_digit())
        {
            out.push('_');
        }
        out.push(c.to_ascii_lowercase());
        previous = Some(c);
    }
    out
}

/// An included file's root needs a `version`, as Mitsuba requires of every file.
fn check_version(file: u32, root: XmlNode, tag: &str) -> Read<()> {
    if root.attribute("version").is_none() {
        return Err(Problem {
            file,
            offset: root.range().start,
            field: tag.to_string(),
            message: format!(
                "the root <{tag}> of an included file needs a `version` attribute, such as \
                 version=\"3.0.0\""
            ),
        });
    }
    Ok(())
}
