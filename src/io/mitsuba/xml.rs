//! The XML layer of the Mitsuba reader: the parsed document with `$name` substituted into its
//! attributes, a readable path for every element, and the properties (`<float name=".."/>`,
//! `<rgb>`, `<transform>`, nested objects and `<ref>`s) of one object element.
//!
//! Every problem carries the byte offset it is about, so that it can be reported at a line and
//! column: an element's `<`, an attribute's name, or the first character of an attribute's
//! value.

use super::transform::read_transform;
use crate::color::Rgb;
use crate::geometry::Vec3;
use glam::Affine3A;
use roxmltree::{Document, Node, NodeId};
use std::cell::{Cell, RefCell};
use std::collections::HashMap;

/// A problem found while reading, before its offset is turned into a line and column.
#[derive(Debug)]
pub(super) struct Problem {
    /// Byte offset in the file.
    pub offset: usize,
    /// XML path of the element (`scene/shape[2]/bsdf/float[@name='int_ior']`).
    pub field: String,
    /// What is wrong.
    pub message: String,
}

/// The result of reading part of the document.
pub(super) type Read<T> = Result<T, Problem>;

/// Where a value came from: the element path and the byte it starts at.
#[derive(Clone, Debug)]
pub(super) struct Loc {
    pub offset: usize,
    pub field: String,
}

impl Loc {
    /// A problem at this place.
    pub fn problem(&self, message: impl Into<String>) -> Problem {
        Problem {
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

/// What the first pass learned about one element.
struct Info {
    path: String,
    attrs: Vec<Attr>,
}

/// The parsed document, its substituted attributes, element paths and `id`s.
pub(super) struct Doc<'i> {
    xml: Document<'i>,
    info: HashMap<NodeId, Info>,
    ids: HashMap<String, NodeId>,
}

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

/// The element names that give a property a value.
const PROPERTY_TAGS: &[&str] = &[
    "float",
    "integer",
    "boolean",
    "string",
    "point",
    "vector",
    "rgb",
    "spectrum",
    "transform",
];

/// Mitsuba's other elements, which this reader does not support.
const UNSUPPORTED_TAGS: &[&str] = &["include", "alias", "path", "default", "ref"];

impl<'i> Doc<'i> {
    /// Parses `text` and runs the first pass: substitutes the `<default>` parameters into the
    /// attributes of every element that follows them, names each element by its path, and
    /// indexes the `id`s.
    pub fn parse(text: &'i str) -> Read<Self> {
        let options = roxmltree::ParsingOptions {
            allow_dtd: true,
            ..Default::default()
        };
        let xml = Document::parse_with_options(text, options).map_err(|e| {
            let pos = e.pos();
            let message = e.to_string().replace(&format!(" at {pos}"), "");
            Problem {
                offset: offset_of(text, pos.row as usize, pos.col as usize),
                field: "-".to_string(),
                message: format!("not well-formed XML: {message}"),
            }
        })?;
        let mut doc = Self {
            xml,
            info: HashMap::new(),
            ids: HashMap::new(),
        };
        let root = doc.xml.root_element();
        let mut first = FirstPass {
            params: Vec::new(),
            info: HashMap::new(),
            ids: HashMap::new(),
            xml: &doc.xml,
        };
        first.visit(root, root.tag_name().name().to_string())?;
        doc.info = first.info;
        doc.ids = first.ids.into_iter().map(|(k, (id, _))| (k, id)).collect();
        Ok(doc)
    }

    /// The root element.
    pub fn root(&self) -> El<'_, 'i> {
        El {
            doc: self,
            node: self.xml.root_element(),
        }
    }

    /// The element with `id="name"`, if any.
    pub fn by_id(&self, name: &str) -> Option<El<'_, 'i>> {
        let id = *self.ids.get(name)?;
        Some(El {
            doc: self,
            node: self.xml.get_node(id)?,
        })
    }

    /// All ids, sorted, for messages.
    fn id_names(&self) -> Vec<&str> {
        let mut names: Vec<&str> = self.ids.keys().map(String::as_str).collect();
        names.sort_unstable();
        names
    }

    /// `line L, column C` of byte `offset`, for messages that point at a second place.
    pub fn line_col(&self, offset: usize) -> String {
        let pos = self.xml.text_pos_at(offset);
        format!("line {}, column {}", pos.row, pos.col)
    }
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

/// State of the first pass over the document.
struct FirstPass<'a, 'i> {
    /// `<default>` parameters seen so far, in order.
    params: Vec<(String, String)>,
    info: HashMap<NodeId, Info>,
    /// Each id, its element, and the offset of its value (for "already used" messages).
    ids: HashMap<String, (NodeId, usize)>,
    xml: &'a Document<'i>,
}

impl<'i> FirstPass<'_, 'i> {
    /// Substitutes, names and indexes `node` and then, in document order, its descendants
    /// (Mitsuba substitutes an element's attributes when it reaches it, so a parameter applies
    /// only after its `<default>`).
    fn visit(&mut self, node: Node<'_, 'i>, path: String) -> Read<()> {
        let mut attrs = Vec::new();
        for a in node.attributes() {
            let raw = a.value();
            let value_at = a.range_value().start;
            let (value, written) = if raw.contains('$') {
                let value = self.substitute(raw, value_at, &path)?;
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
        let tag = node.tag_name().name();
        let is_top = node.parent_element() == Some(self.xml.root_element());
        if tag == "default" && is_top {
            let get = |n: &str| attrs.iter().find(|a| a.name == n);
            if let (Some(name), Some(value)) = (get("name"), get("value")) {
                if name.value.is_empty() {
                    return Err(Problem {
                        offset: name.value_at,
                        field: path,
                        message: "a <default> needs a non-empty name".to_string(),
                    });
                }
                // As in Mitsuba, the first definition of a parameter wins.
                if !self.params.iter().any(|(n, _)| *n == name.value) {
                    self.params.push((name.value.clone(), value.value.clone()));
                }
            }
        }
        if tag != "ref" && tag != "default" {
            if let Some(id) = attrs.iter().find(|a| a.name == "id") {
                if let Some(&(_, first)) = self.ids.get(&id.value) {
                    let pos = self.xml.text_pos_at(first);
                    return Err(Problem {
                        offset: id.value_at,
                        field: path,
                        message: format!(
                            "duplicate id {:?}: it is already the id of the element at line {}, column {}",
                            id.value, pos.row, pos.col
                        ),
                    });
                }
                self.ids
                    .insert(id.value.clone(), (node.id(), node.range().start));
            }
        }
        // Children are named by tag, then by their `name` or `id`, else by their 1-based index
        // among siblings of the same tag when there are several.
        let children: Vec<Node> = node.children().filter(|c| c.is_element()).collect();
        let mut counts: HashMap<&str, usize> = HashMap::new();
        for c in &children {
            *counts.entry(c.tag_name().name()).or_default() += 1;
        }
        let mut seen: HashMap<&str, usize> = HashMap::new();
        self.info.insert(
            node.id(),
            Info {
                path: path.clone(),
                attrs,
            },
        );
        for c in children {
            let ctag = c.tag_name().name();
            let index = seen.entry(ctag).or_default();
            *index += 1;
            // The child's own name and id, substituted as the parent's were.
            let name = c.attribute("name").filter(|v| !v.contains('$'));
            let id = c.attribute("id").filter(|v| !v.contains('$'));
            let segment = if let Some(name) = name {
                format!("{ctag}[@name='{name}']")
            } else if let (Some(id), false) = (id, ctag == "ref") {
                format!("{ctag}[@id='{id}']")
            } else if counts[ctag] > 1 {
                format!("{ctag}[{index}]")
            } else {
                ctag.to_string()
            };
            self.visit(c, format!("{path}/{segment}"))?;
        }
        Ok(())
    }

    /// `raw` with every `$name` replaced by its parameter, longest names first (as Mitsuba
    /// does); an error at the first `$` left over.
    fn substitute(&self, raw: &str, value_at: usize, path: &str) -> Read<String> {
        let mut params: Vec<&(String, String)> = self.params.iter().collect();
        params.sort_by_key(|p| std::cmp::Reverse(p.0.len()));
        // Find the first `$` that no parameter name follows, in the text as written.
        let mut i = 0;
        while let Some(d) = raw[i..].find('$') {
            let at = i + d;
            let rest = &raw[at + 1..];
            match params.iter().find(|(n, _)| rest.starts_with(n.as_str())) {
                Some((n, _)) => i = at + 1 + n.len(),
                None => {
                    let name: String = rest
                        .chars()
                        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                        .collect();
                    let known = if self.params.is_empty() {
                        "no <default> precedes it".to_string()
                    } else {
                        let names: Vec<String> =
                            self.params.iter().map(|(n, _)| format!("${n}")).collect();
                        format!("the parameters defined before it are {}", names.join(", "))
                    };
                    return Err(Problem {
                        offset: value_at + at,
                        field: path.to_string(),
                        message: format!(
                            "undefined parameter `${name}`: declare it with <default name=\"{name}\" value=\"...\"/> \
                             before its first use ({known}; command-line -D parameters are not supported)"
                        ),
                    });
                }
            }
        }
        let mut value = raw.to_string();
        for (name, v) in params {
            value = value.replace(&format!("${name}"), v);
        }
        Ok(value)
    }
}

/// An element of the document, with what the first pass learned about it.
#[derive(Clone, Copy)]
pub(super) struct El<'a, 'i> {
    pub doc: &'a Doc<'i>,
    pub node: Node<'a, 'i>,
}

impl<'a, 'i> El<'a, 'i> {
    fn info(&self) -> &'a Info {
        &self.doc.info[&self.node.id()]
    }

    /// The element's name (`shape`).
    pub fn tag(&self) -> &'a str {
        self.node.tag_name().name()
    }

    /// Its XML path.
    pub fn path(&self) -> &'a str {
        &self.info().path
    }

    /// Offset of its `<`.
    pub fn at(&self) -> usize {
        self.node.range().start
    }

    /// Where it is, for problems about the element as a whole.
    pub fn loc(&self) -> Loc {
        Loc {
            offset: self.at(),
            field: self.path().to_string(),
        }
    }

    /// The identity of the element, to memoise what was read from it.
    pub fn id(&self) -> NodeId {
        self.node.id()
    }

    /// A problem about the element as a whole, at its `<`.
    pub fn problem(&self, message: impl Into<String>) -> Problem {
        self.loc().problem(message)
    }

    /// The attribute `name`, substituted.
    pub fn attr(&self, name: &str) -> Option<&'a Attr> {
        self.info().attrs.iter().find(|a| a.name == name)
    }

    /// A problem about the value of `attr`, at its first character.
    pub fn attr_problem(&self, attr: &Attr, message: impl Into<String>) -> Problem {
        Problem {
            offset: attr.value_at,
            field: self.path().to_string(),
            message: message.into(),
        }
    }

    /// `<shape type="sphere">`, for messages.
    pub fn describe(&self) -> String {
        match self.attr("type") {
            Some(t) => format!("<{} type=\"{}\">", self.tag(), t.value),
            None => format!("<{}>", self.tag()),
        }
    }

    /// Checks that the element has no attribute outside `allowed` and every one in `required`.
    pub fn check_attrs(&self, allowed: &[&str], required: &[&str]) -> Read<()> {
        for a in &self.info().attrs {
            if !allowed.contains(&a.name.as_str()) {
                let takes = if allowed.is_empty() {
                    "takes no attributes".to_string()
                } else {
                    format!("takes {}", quoted(allowed.iter().copied()))
                };
                return Err(Problem {
                    offset: a.name_at,
                    field: self.path().to_string(),
                    message: format!(
                        "unexpected attribute `{}` on <{}>{}; <{}> {takes}",
                        a.name,
                        self.tag(),
                        did_you_mean(&a.name, allowed.iter().copied()),
                        self.tag()
                    ),
                });
            }
        }
        for r in required {
            if self.attr(r).is_none() {
                return Err(
                    self.problem(format!("<{}> is missing its `{r}` attribute", self.tag()))
                );
            }
        }
        Ok(())
    }

    /// The required attribute `name` (checked by [`El::check_attrs`] first).
    pub fn required(&self, name: &str) -> Read<&'a Attr> {
        self.attr(name).ok_or_else(|| {
            self.problem(format!(
                "<{}> is missing its `{name}` attribute",
                self.tag()
            ))
        })
    }

    /// The element children, in order; text other than white space is an error (comments and
    /// processing instructions are skipped).
    pub fn children(&self) -> Read<Vec<El<'a, 'i>>> {
        let mut out = Vec::new();
        for c in self.node.children() {
            if c.is_element() {
                out.push(El {
                    doc: self.doc,
                    node: c,
                });
            } else if c.is_text() && !c.text().unwrap_or("").trim().is_empty() {
                let text = c.text().unwrap_or("");
                let lead = text.len() - text.trim_start().len();
                return Err(Problem {
                    offset: c.range().start + lead,
                    field: self.path().to_string(),
                    message: format!(
                        "unexpected text {:?} inside <{}>: Mitsuba scenes give values in attributes",
                        shorten(text.trim()),
                        self.tag()
                    ),
                });
            }
        }
        Ok(out)
    }
}

/// At most 40 characters of `s`, for messages.
fn shorten(s: &str) -> String {
    if s.chars().count() <= 40 {
        s.to_string()
    } else {
        format!("{}…", s.chars().take(40).collect::<String>())
    }
}

/// `a`, `b`, `c` in backquotes, joined by commas.
pub(super) fn quoted<'k>(items: impl IntoIterator<Item = &'k str>) -> String {
    items
        .into_iter()
        .map(|i| format!("`{i}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// ` (did you mean `x`?)` when `word` is close to one of `candidates`, else nothing.
pub(super) fn did_you_mean<'k>(
    word: &str,
    candidates: impl IntoIterator<Item = &'k str>,
) -> String {
    let lower = word.to_ascii_lowercase();
    candidates
        .into_iter()
        .map(|c| (edit_distance(&lower, &c.to_ascii_lowercase()), c))
        .filter(|&(d, c)| d <= (c.chars().count() / 3).max(1))
        .min_by_key(|&(d, _)| d)
        .map_or(String::new(), |(_, c)| format!(" (did you mean `{c}`?)"))
}

/// Edit distance in characters, counting a swap of two neighbours as one edit (`bdsf` is one
/// edit from `bsdf`).
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut best = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = best;
        }
    }
    d[a.len()][b.len()]
}

/// The numbers of a list attribute (`"1, 2, 3"` or `"1 2 3"`).
pub(super) fn numbers(el: &El, attr: &Attr) -> Read<Vec<f32>> {
    attr.value
        .split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
        .map(|t| parse_f32(el, attr, t))
        .collect()
}

/// One finite number, `token` of `attr`.
pub(super) fn parse_f32(el: &El, attr: &Attr, token: &str) -> Read<f32> {
    match token.trim().parse::<f32>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(el.attr_problem(
            attr,
            format!(
                "`{}` must be a finite number, found {}",
                attr.name,
                if token.trim() == attr.value.trim() {
                    attr.shown()
                } else {
                    format!("{:?} in {}", token.trim(), attr.shown())
                }
            ),
        )),
    }
}

/// The value of a property.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Val {
    Float(f32),
    Integer(i64),
    Boolean(bool),
    Str(String),
    Point(Vec3),
    Vector(Vec3),
    Rgb(Rgb),
    /// A constant spectrum, read as grey.
    Spectrum(f32),
    Transform(Affine3A),
}

impl Val {
    /// The element that gives a value of this kind, for messages.
    pub fn kind(&self) -> &'static str {
        match self {
            Val::Float(_) => "<float>",
            Val::Integer(_) => "<integer>",
            Val::Boolean(_) => "<boolean>",
            Val::Str(_) => "<string>",
            Val::Point(_) => "<point>",
            Val::Vector(_) => "<vector>",
            Val::Rgb(_) => "<rgb>",
            Val::Spectrum(_) => "<spectrum>",
            Val::Transform(_) => "<transform>",
        }
    }
}

/// One named property of an object.
pub(super) struct Prop<'a, 'i> {
    pub name: &'a str,
    pub val: Val,
    /// The element that gives it.
    pub el: El<'a, 'i>,
    /// Offset of its value (the `value` attribute, or the element).
    pub value_at: usize,
    used: Cell<bool>,
}

impl Prop<'_, '_> {
    /// Where its value is.
    pub fn loc(&self) -> Loc {
        Loc {
            offset: self.value_at,
            field: self.el.path().to_string(),
        }
    }
}

/// An object nested in another: the object element itself, or the one a `<ref>` names.
#[derive(Clone, Copy)]
pub(super) struct Nested<'a, 'i> {
    /// The object element (the target of a reference).
    pub obj: El<'a, 'i>,
    /// Where it appears: the element itself or the `<ref>`.
    pub site: El<'a, 'i>,
}

/// The properties and nested objects of one object element.
pub(super) struct Props<'a, 'i> {
    pub owner: El<'a, 'i>,
    props: Vec<Prop<'a, 'i>>,
    pub nested: Vec<Nested<'a, 'i>>,
    /// The names the reader asked for, to list in messages about unknown ones.
    asked: RefCell<Vec<&'static str>>,
}

impl<'a, 'i> Props<'a, 'i> {
    /// Reads the children of `owner`: properties, and nested objects of the kinds in `nested`
    /// (by element name). Anything else is an error at that child.
    pub fn read(owner: El<'a, 'i>, nested: &[&str]) -> Read<Self> {
        let mut props: Vec<Prop<'a, 'i>> = Vec::new();
        let mut objects = Vec::new();
        for c in owner.children()? {
            let tag = c.tag();
            if PROPERTY_TAGS.contains(&tag) {
                let prop = read_property(c)?;
                if let Some(first) = props.iter().find(|p| p.name == prop.name) {
                    return Err(c.problem(format!(
                        "`{}` is given twice in {} (first at {})",
                        prop.name,
                        owner.describe(),
                        owner.doc.line_col(first.el.at())
                    )));
                }
                props.push(prop);
            } else if tag == "ref" {
                c.check_attrs(&["id", "name"], &["id"])?;
                let id = c.required("id")?;
                let target = owner.doc.by_id(&id.value).ok_or_else(|| {
                    let names = owner.doc.id_names();
                    let defined = if names.is_empty() {
                        "the scene defines no ids".to_string()
                    } else {
                        format!("the scene defines {}", quoted(names.iter().copied()))
                    };
                    c.attr_problem(
                        id,
                        format!(
                            "no object has the id {}{}; {defined}",
                            id.shown(),
                            did_you_mean(&id.value, names.iter().copied())
                        ),
                    )
                })?;
                if !nested.contains(&target.tag()) {
                    return Err(c.attr_problem(
                        id,
                        format!(
                            "the id {:?} names a <{}> (at {}), which cannot be used inside {}{}",
                            id.value,
                            target.tag(),
                            owner.doc.line_col(target.at()),
                            owner.describe(),
                            expected_objects(nested)
                        ),
                    ));
                }
                objects.push(Nested {
                    obj: target,
                    site: c,
                });
            } else if OBJECT_TAGS.contains(&tag) {
                if !nested.contains(&tag) {
                    let why = match tag {
                        "texture" => {
                            " (textures are not supported: give a constant <rgb> or <float>)"
                                .to_string()
                        }
                        "medium" | "phase" | "volume" => {
                            " (participating media are not supported)".to_string()
                        }
                        _ => expected_objects(nested),
                    };
                    return Err(c.problem(format!(
                        "a <{tag}> cannot appear inside {}{why}",
                        owner.describe()
                    )));
                }
                objects.push(Nested { obj: c, site: c });
            } else if UNSUPPORTED_TAGS.contains(&tag) {
                let why = match tag {
                    "default" => "a <default> must be a child of <scene>",
                    "include" => "<include> is not supported: put the scene in one file",
                    "alias" => "<alias> is not supported: use the original id",
                    _ => "<path> is not supported: give file names relative to the scene file",
                };
                return Err(c.problem(why.to_string()));
            } else {
                let known = PROPERTY_TAGS
                    .iter()
                    .chain(OBJECT_TAGS)
                    .chain(["ref"].iter())
                    .copied();
                return Err(c.problem(format!(
                    "unknown element <{tag}>{} inside {}",
                    did_you_mean(tag, known),
                    owner.describe()
                )));
            }
        }
        Ok(Self {
            owner,
            props,
            nested: objects,
            asked: RefCell::new(Vec::new()),
        })
    }

    /// The property `name`, marked as used.
    fn get(&self, name: &'static str) -> Option<&Prop<'a, 'i>> {
        self.asked.borrow_mut().push(name);
        let p = self.props.iter().find(|p| p.name == name)?;
        p.used.set(true);
        Some(p)
    }

    /// Where a property that was left out would be: at the owner, named as its element would be.
    pub fn missing(&self, tag: &str, name: &str) -> Loc {
        Loc {
            offset: self.owner.at(),
            field: format!("{}/{tag}[@name='{name}']", self.owner.path()),
        }
    }

    /// A problem for a property of the wrong type.
    fn wrong(&self, p: &Prop, expected: &str) -> Problem {
        p.el.problem(format!(
            "`{}` of {} must be {expected}, found {}",
            p.name,
            self.owner.describe(),
            p.val.kind()
        ))
    }

    /// The property `name` as it is, whatever its type (marks it used).
    pub fn value(&self, name: &'static str) -> Option<&Prop<'a, 'i>> {
        self.get(name)
    }

    /// A number (`<float>`, or an `<integer>`, which Mitsuba converts).
    pub fn float(&self, name: &'static str) -> Read<Option<(f32, Loc)>> {
        let Some(p) = self.get(name) else {
            return Ok(None);
        };
        match p.val {
            Val::Float(v) => Ok(Some((v, p.loc()))),
            Val::Integer(i) => Ok(Some((i as f32, p.loc()))),
            _ => Err(self.wrong(p, "a <float>")),
        }
    }

    /// An `<integer>`.
    pub fn integer(&self, name: &'static str) -> Read<Option<(i64, Loc)>> {
        let Some(p) = self.get(name) else {
            return Ok(None);
        };
        match p.val {
            Val::Integer(i) => Ok(Some((i, p.loc()))),
            _ => Err(self.wrong(p, "an <integer>")),
        }
    }

    /// A `<boolean>`.
    pub fn boolean(&self, name: &'static str) -> Read<Option<(bool, Loc)>> {
        let Some(p) = self.get(name) else {
            return Ok(None);
        };
        match p.val {
            Val::Boolean(b) => Ok(Some((b, p.loc()))),
            _ => Err(self.wrong(p, "a <boolean>")),
        }
    }

    /// A `<string>`.
    pub fn string(&self, name: &'static str) -> Read<Option<(&str, Loc)>> {
        let Some(p) = self.get(name) else {
            return Ok(None);
        };
        match &p.val {
            Val::Str(s) => Ok(Some((s.as_str(), p.loc()))),
            _ => Err(self.wrong(p, "a <string>")),
        }
    }

    /// A `<point>` or `<vector>` (Mitsuba stores both alike).
    pub fn point(&self, name: &'static str) -> Read<Option<(Vec3, Loc)>> {
        let Some(p) = self.get(name) else {
            return Ok(None);
        };
        match p.val {
            Val::Point(v) | Val::Vector(v) => Ok(Some((v, p.loc()))),
            _ => Err(self.wrong(p, "a <point>")),
        }
    }

    /// A colour: `<rgb>`, `<float>` (grey) or a constant `<spectrum>` (grey).
    pub fn color(&self, name: &'static str) -> Read<Option<(Rgb, Loc)>> {
        let Some(p) = self.get(name) else {
            return Ok(None);
        };
        match p.val {
            Val::Rgb(c) => Ok(Some((c, p.loc()))),
            Val::Float(v) | Val::Spectrum(v) => Ok(Some((Rgb::splat(v), p.loc()))),
            _ => Err(self.wrong(p, "an <rgb>, a <float> or a constant <spectrum>")),
        }
    }

    /// A `<transform>`.
    pub fn transform(&self, name: &'static str) -> Read<Option<(Affine3A, Loc)>> {
        let Some(p) = self.get(name) else {
            return Ok(None);
        };
        match p.val {
            Val::Transform(m) => Ok(Some((m, p.el.loc()))),
            _ => Err(self.wrong(p, "a <transform>")),
        }
    }

    /// Fails at the first property (in document order) the reader did not ask for: a parameter
    /// the plugin does not have, or one outside the supported subset.
    pub fn finish(&self) -> Read<()> {
        if let Some(p) = self.props.iter().find(|p| !p.used.get()) {
            let asked = self.asked.borrow();
            let mut names: Vec<&str> = asked.clone();
            names.sort_unstable();
            names.dedup();
            let takes = if names.is_empty() {
                "takes no parameters".to_string()
            } else {
                format!("takes {}", quoted(names.iter().copied()))
            };
            return Err(p.el.problem(format!(
                "unknown parameter `{}`{} of {}; caustic's subset of it {takes}",
                p.name,
                did_you_mean(p.name, names.iter().copied()),
                self.owner.describe()
            )));
        }
        Ok(())
    }
}

/// `; it may contain <bsdf>, <emitter>` for messages about misplaced objects.
fn expected_objects(nested: &[&str]) -> String {
    if nested.is_empty() {
        "; it contains no objects".to_string()
    } else {
        let list: Vec<String> = nested.iter().map(|t| format!("<{t}>")).collect();
        format!("; it may contain {}", list.join(", "))
    }
}

/// A property element: `<float name="fov" value="45"/>` and its kin.
fn read_property<'a, 'i>(el: El<'a, 'i>) -> Read<Prop<'a, 'i>> {
    let tag = el.tag();
    let (val, value_at) = match tag {
        "transform" => {
            el.check_attrs(&["name"], &["name"])?;
            (Val::Transform(read_transform(el)?), el.at())
        }
        "point" | "vector" => {
            el.check_attrs(&["name", "value", "x", "y", "z"], &["name"])?;
            no_children(&el)?;
            let v = xyz(&el, None)?;
            let at = el
                .attr("value")
                .or(el.attr("x"))
                .map_or(el.at(), |a| a.value_at);
            (
                if tag == "point" {
                    Val::Point(v)
                } else {
                    Val::Vector(v)
                },
                at,
            )
        }
        "spectrum" => {
            el.check_attrs(&["name", "value", "filename"], &["name"])?;
            no_children(&el)?;
            if el.attr("filename").is_some() {
                return Err(el.problem(
                    "a <spectrum> read from a file is not supported: give a constant value or an <rgb>",
                ));
            }
            let value = el.required("value")?;
            let nums = value
                .value
                .split(|c: char| c == ',' || c.is_whitespace())
                .filter(|t| !t.is_empty())
                .collect::<Vec<_>>();
            if nums.len() != 1 || nums[0].contains(':') {
                return Err(el.attr_problem(
                    value,
                    format!(
                        "only a constant <spectrum> (one number, read as grey) is supported, found {}; \
                         give an <rgb> instead of wavelength:value pairs",
                        value.shown()
                    ),
                ));
            }
            (
                Val::Spectrum(parse_f32(&el, value, nums[0])?),
                value.value_at,
            )
        }
        _ => {
            el.check_attrs(&["name", "value"], &["name", "value"])?;
            no_children(&el)?;
            let value = el.required("value")?;
            let v = value.value.trim();
            let val = match tag {
                "float" => Val::Float(parse_f32(&el, value, v)?),
                "integer" => Val::Integer(v.parse::<i64>().map_err(|_| {
                    el.attr_problem(
                        value,
                        format!("`value` must be an integer, found {}", value.shown()),
                    )
                })?),
                "boolean" => match v.to_ascii_lowercase().as_str() {
                    "true" => Val::Boolean(true),
                    "false" => Val::Boolean(false),
                    _ => {
                        return Err(el.attr_problem(
                            value,
                            format!(
                                "`value` must be \"true\" or \"false\", found {}",
                                value.shown()
                            ),
                        ));
                    }
                },
                "string" => Val::Str(value.value.clone()),
                "rgb" => {
                    let n = numbers(&el, value)?;
                    match n.as_slice() {
                        [g] => Val::Rgb(Rgb::splat(*g)),
                        [r, g, b] => Val::Rgb(Rgb::new(*r, *g, *b)),
                        _ => {
                            return Err(el.attr_problem(
                                value,
                                format!(
                                    "an <rgb> takes one or three numbers, found {} in {}",
                                    n.len(),
                                    value.shown()
                                ),
                            ));
                        }
                    }
                }
                _ => unreachable!("property tags are listed in PROPERTY_TAGS"),
            };
            (val, value.value_at)
        }
    };
    let name = el.required("name")?;
    if name.value.is_empty() {
        return Err(el.attr_problem(name, "a property needs a non-empty name"));
    }
    Ok(Prop {
        name: name.value.as_str(),
        val,
        el,
        value_at,
        used: Cell::new(false),
    })
}

/// Fails if `el` has child elements (properties are leaves).
pub(super) fn no_children(el: &El) -> Read<()> {
    if let Some(c) = el.children()?.first() {
        return Err(c.problem(format!(
            "<{}> cannot contain elements (found <{}>)",
            el.tag(),
            c.tag()
        )));
    }
    Ok(())
}

/// The vector of an element that has `x`/`y`/`z` attributes or a `value` of one or three
/// numbers. With `default` the components may be left out (transform operations); without,
/// all three are required (points and vectors), as in Mitsuba.
pub(super) fn xyz(el: &El, default: Option<f32>) -> Read<Vec3> {
    if let Some(value) = el.attr("value") {
        if let Some(a) = ["x", "y", "z"].iter().find_map(|n| el.attr(n)) {
            return Err(Problem {
                offset: a.name_at,
                field: el.path().to_string(),
                message: format!(
                    "<{}> takes either `value` or `x`/`y`/`z`, not both",
                    el.tag()
                ),
            });
        }
        let n = numbers(el, value)?;
        return match n.as_slice() {
            [v] => Ok(Vec3::splat(*v)),
            [x, y, z] => Ok(Vec3::new(*x, *y, *z)),
            _ => Err(el.attr_problem(
                value,
                format!(
                    "`value` must have one or three numbers, found {} in {}",
                    n.len(),
                    value.shown()
                ),
            )),
        };
    }
    let mut v = [0.0f32; 3];
    for (i, n) in ["x", "y", "z"].iter().enumerate() {
        v[i] = match (el.attr(n), default) {
            (Some(a), _) => parse_f32(el, a, &a.value)?,
            (None, Some(d)) => d,
            (None, None) => {
                return Err(el.problem(format!(
                    "<{}> needs `x`, `y` and `z` (or `value=\"x, y, z\"`); `{n}` is missing",
                    el.tag()
                )));
            }
        };
    }
    Ok(Vec3::from_array(v))
}
