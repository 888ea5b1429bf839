//! The element layer of the Mitsuba reader: one element of the scene tree ([`El`]), and the
//! properties (`<float name=".."/>`, `<rgb>`, `<transform>`, nested objects and `<ref>`s) of
//! one object element ([`Props`]).
//!
//! Every problem carries the file and byte offset it is about, so that it can be reported at a
//! line and column: an element's `<`, an attribute's name, or the first character of an
//! attribute's value.

use super::document::OBJECT_TAGS;
pub(super) use super::document::{Attr, Loc, Problem, Read};
use super::document::{Doc, Node, NodeId};
use super::transform::{look_at, matrix_from_rows};
use crate::color::Rgb;
use crate::geometry::{Frame, Vec3};
use crate::io::scene::suggest::did_you_mean;
pub(super) use crate::plugin::quoted;
use crate::spectrum::{Spectrum, SpectrumUse};
use glam::Affine3A;
use std::cell::{Cell, RefCell};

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

impl Doc {
    /// The root element.
    pub fn root_el(&self) -> El<'_> {
        El {
            doc: self,
            id: self.root,
        }
    }

    /// The element with `id="name"` (or the alias `name`), if any.
    pub fn by_id(&self, name: &str) -> Option<El<'_>> {
        let id = *self.ids.get(name)?;
        Some(El { doc: self, id })
    }

    /// All ids, sorted, for messages.
    fn id_names(&self) -> Vec<&str> {
        let mut names: Vec<&str> = self.ids.keys().map(String::as_str).collect();
        names.sort_unstable();
        names
    }
}

/// An element of the scene tree.
#[derive(Clone, Copy)]
pub(super) struct El<'a> {
    pub doc: &'a Doc,
    id: NodeId,
}

impl<'a> El<'a> {
    fn node(&self) -> &'a Node {
        &self.doc.nodes[self.id as usize]
    }

    /// The element's name (`shape`).
    pub fn tag(&self) -> &'a str {
        &self.node().tag
    }

    /// Its XML path within its file.
    pub fn path(&self) -> &'a str {
        &self.node().path
    }

    /// The file it is written in.
    pub fn file(&self) -> u32 {
        self.node().file
    }

    /// Offset of its `<`.
    pub fn at(&self) -> usize {
        self.node().at
    }

    /// Where it is, for problems about the element as a whole.
    pub fn loc(&self) -> Loc {
        Loc {
            file: self.file(),
            offset: self.at(),
            field: self.path().to_string(),
        }
    }

    /// The identity of the element, to memoise what was read from it.
    pub fn id(&self) -> NodeId {
        self.id
    }

    /// A problem about the element as a whole, at its `<`.
    pub fn problem(&self, message: impl Into<String>) -> Problem {
        self.loc().problem(message)
    }

    /// Where `other` is, as seen from this element's file: `line L, column C`, with the
    /// file's name when it is another file.
    pub fn place_of(&self, other: &El) -> String {
        self.doc.place(other.file(), other.at(), self.file())
    }

    /// The attribute `name`, substituted.
    pub fn attr(&self, name: &str) -> Option<&'a Attr> {
        self.node().attrs.iter().find(|a| a.name == name)
    }

    /// A problem about the value of `attr`, at its first character.
    pub fn attr_problem(&self, attr: &Attr, message: impl Into<String>) -> Problem {
        Problem {
            file: self.file(),
            offset: attr.value_at,
            field: self.path().to_string(),
            message: message.into(),
        }
    }

    /// A problem about the name of `attr`.
    pub fn attr_name_problem(&self, attr: &Attr, message: impl Into<String>) -> Problem {
        Problem {
            file: self.file(),
            offset: attr.name_at,
            field: self.path().to_string(),
            message: message.into(),
        }
    }

    /// `<shape type="sphere">`, for messages.
    pub fn describe(&self) -> String {
        match (self.attr("type"), self.written_type()) {
            (Some(t), Some(w)) => {
                format!("<{} type=\"{w}\"> (read as \"{}\")", self.tag(), t.value)
            }
            (Some(t), None) => format!("<{} type=\"{}\">", self.tag(), t.value),
            (None, _) => format!("<{}>", self.tag()),
        }
    }

    /// The plugin type a Mitsuba 0.x file wrote, where its upgrade gave the element another.
    pub fn written_type(&self) -> Option<&'a str> {
        self.doc.legacy_types.get(&self.id).map(String::as_str)
    }

    /// Whether the element was written in a Mitsuba 0.x file (read as Mitsuba 0.6 meant it).
    pub fn is_legacy(&self) -> bool {
        self.doc.files[self.file() as usize].legacy
    }

    /// Mitsuba's file resolver applied to `name` as written in this element's file.
    pub fn resolve(&self, name: &str) -> Result<std::path::PathBuf, String> {
        self.doc.resolve(name, self.file())
    }

    /// Checks that the element has no attribute outside `allowed` and every one in `required`.
    pub fn check_attrs(&self, allowed: &[&str], required: &[&str]) -> Read<()> {
        for a in &self.node().attrs {
            if !allowed.contains(&a.name.as_str()) {
                let takes = if allowed.is_empty() {
                    "takes no attributes".to_string()
                } else {
                    format!("takes {}", quoted(allowed.iter().copied()))
                };
                return Err(self.attr_name_problem(
                    a,
                    format!(
                        "unexpected attribute `{}` on <{}>{}; <{}> {takes}",
                        a.name,
                        self.tag(),
                        did_you_mean(&a.name, allowed.iter().copied(), "`"),
                        self.tag()
                    ),
                ));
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

    /// The element children, in order; text other than white space is an error.
    pub fn children(&self) -> Read<Vec<El<'a>>> {
        if let Some((offset, text)) = &self.node().text {
            return Err(Problem {
                file: self.file(),
                offset: *offset,
                field: self.path().to_string(),
                message: format!(
                    "unexpected text {:?} inside <{}>: Mitsuba scenes give values in attributes",
                    shorten(text),
                    self.tag()
                ),
            });
        }
        Ok(self
            .node()
            .children
            .iter()
            .map(|&id| El { doc: self.doc, id })
            .collect())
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

/// The numbers of a list attribute (`"1, 2, 3"` or `"1 2 3"`).
pub(super) fn numbers(el: &El, attr: &Attr) -> Read<Vec<f32>> {
    crate::numbers::list_items(&attr.value)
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
    /// A spectrum: one number or wavelength:value pairs (turned into RGB where the property is
    /// used, since how depends on what it describes: [`crate::spectrum::SpectrumUse`]).
    Spectrum(Spectrum),
    Transform(Affine3A),
    /// A `<texture>` (nested with a `name`, or a named `<ref>` to one): the element is the
    /// property's [`Prop::texture`], read by whoever asks for it.
    Texture,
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
            Val::Texture => "<texture>",
        }
    }
}

/// One named property of an object.
pub(super) struct Prop<'a> {
    pub name: &'a str,
    pub val: Val,
    /// The element that gives it.
    pub el: El<'a>,
    /// Offset of its value (the `value` attribute, or the element).
    pub value_at: usize,
    /// For a texture, the `<texture>` element (the target of a `<ref>`).
    pub texture: Option<El<'a>>,
    used: Cell<bool>,
}

impl Prop<'_> {
    /// Where its value is.
    pub fn loc(&self) -> Loc {
        Loc {
            file: self.el.file(),
            offset: self.value_at,
            field: self.el.path().to_string(),
        }
    }
}

/// An object nested in another: the object element itself, or the one a `<ref>` names.
#[derive(Clone, Copy)]
pub(super) struct Nested<'a> {
    /// The object element (the target of a reference).
    pub obj: El<'a>,
    /// Where it appears: the element itself or the `<ref>`.
    pub site: El<'a>,
}

/// The properties and nested objects of one object element.
pub(super) struct Props<'a> {
    pub owner: El<'a>,
    props: Vec<Prop<'a>>,
    pub nested: Vec<Nested<'a>>,
    /// The names the reader asked for, to list in messages about unknown ones.
    asked: RefCell<Vec<&'static str>>,
}

impl<'a> Props<'a> {
    /// Reads the children of `owner`: properties, and nested objects of the kinds in `nested`
    /// (by element name). Anything else is an error at that child.
    pub fn read(owner: El<'a>, nested: &[&str]) -> Read<Self> {
        let mut props: Vec<Prop<'a>> = Vec::new();
        let mut objects = Vec::new();
        for c in owner.children()? {
            let tag = c.tag();
            if PROPERTY_TAGS.contains(&tag) {
                let prop = read_property(c)?;
                add_once(&mut props, prop, &owner)?;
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
                            did_you_mean(&id.value, names.iter().copied(), "`")
                        ),
                    )
                })?;
                if target.tag() == "texture" && c.attr("name").is_some() {
                    let prop = texture_property(c, target)?;
                    add_once(&mut props, prop, &owner)?;
                    continue;
                }
                if !nested.contains(&target.tag()) {
                    return Err(c.attr_problem(
                        id,
                        format!(
                            "the id {:?} names a <{}> (at {}), which cannot be used inside {}{}",
                            id.value,
                            target.tag(),
                            c.place_of(&target),
                            owner.describe(),
                            expected_objects(nested)
                        ),
                    ));
                }
                objects.push(Nested {
                    obj: target,
                    site: c,
                });
            } else if tag == "texture" && c.attr("name").is_some() {
                let prop = texture_property(c, c)?;
                add_once(&mut props, prop, &owner)?;
            } else if OBJECT_TAGS.contains(&tag) {
                if !nested.contains(&tag) {
                    let why = match tag {
                        "texture" => {
                            " (a <texture> gives a parameter: it needs a `name`)".to_string()
                        }
                        "medium" => {
                            " (a <medium> fills a <shape>'s interior or exterior, or surrounds the <sensor>)".to_string()
                        }
                        "phase" | "volume" => " (it belongs in a <medium>)".to_string(),
                        _ => expected_objects(nested),
                    };
                    return Err(c.problem(format!(
                        "a <{tag}> cannot appear inside {}{why}",
                        owner.describe()
                    )));
                }
                objects.push(Nested { obj: c, site: c });
            } else {
                let known = PROPERTY_TAGS
                    .iter()
                    .chain(OBJECT_TAGS)
                    .chain(["ref"].iter())
                    .copied();
                return Err(c.problem(format!(
                    "unknown element <{tag}>{} inside {}",
                    did_you_mean(tag, known, "`"),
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
    fn get(&self, name: &'static str) -> Option<&Prop<'a>> {
        self.asked.borrow_mut().push(name);
        let p = self.props.iter().find(|p| p.name == name)?;
        p.used.set(true);
        Some(p)
    }

    /// Where a property that was left out would be: at the owner, named as its element would be.
    pub fn missing(&self, tag: &str, name: &str) -> Loc {
        Loc {
            file: self.owner.file(),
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

    /// The property `name` as `read` takes its value, with where its value is; if `read`
    /// takes no value of its type, an error saying it must be `expected`.
    fn typed<'s, T>(
        &'s self,
        name: &'static str,
        expected: &str,
        read: impl FnOnce(&'s Val) -> Option<T>,
    ) -> Read<Option<(T, Loc)>> {
        let Some(p) = self.get(name) else {
            return Ok(None);
        };
        match read(&p.val) {
            Some(v) => Ok(Some((v, p.loc()))),
            None => Err(self.wrong(p, expected)),
        }
    }

    /// A number (`<float>`, or an `<integer>`, which Mitsuba converts).
    pub fn float(&self, name: &'static str) -> Read<Option<(f32, Loc)>> {
        self.typed(name, "a <float>", |v| match *v {
            Val::Float(v) => Some(v),
            Val::Integer(i) => Some(i as f32),
            _ => None,
        })
    }

    /// An `<integer>`.
    pub fn integer(&self, name: &'static str) -> Read<Option<(i64, Loc)>> {
        self.typed(name, "an <integer>", |v| match *v {
            Val::Integer(i) => Some(i),
            _ => None,
        })
    }

    /// A `<boolean>`.
    pub fn boolean(&self, name: &'static str) -> Read<Option<(bool, Loc)>> {
        self.typed(name, "a <boolean>", |v| match *v {
            Val::Boolean(b) => Some(b),
            _ => None,
        })
    }

    /// A `<string>`.
    pub fn string(&self, name: &'static str) -> Read<Option<(&str, Loc)>> {
        self.typed(name, "a <string>", |v| match v {
            Val::Str(s) => Some(s.as_str()),
            _ => None,
        })
    }

    /// A colour: `<rgb>`, `<float>` (grey) or a `<spectrum>`, converted as Mitsuba's RGB
    /// variants convert a spectrum describing `usage`.
    pub fn color_as(&self, name: &'static str, usage: SpectrumUse) -> Read<Option<(Rgb, Loc)>> {
        self.typed(name, "an <rgb>, a <float> or a <spectrum>", |v| match v {
            Val::Rgb(c) => Some(*c),
            Val::Float(v) => Some(Rgb::splat(*v)),
            Val::Spectrum(s) => Some(s.to_rgb(usage)),
            _ => None,
        })
    }

    /// Every `<texture>` given as a named property, whatever its name (Mitsuba's `bumpmap`
    /// takes its height field by kind, not by name), each marked used.
    pub fn textures_of_any_name(&self) -> Vec<(El<'a>, Loc)> {
        self.props
            .iter()
            .filter_map(|p| {
                let texture = p.texture?;
                p.used.set(true);
                Some((texture, p.loc()))
            })
            .collect()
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

    /// Every property, in document order, each marked used: for a reader that checks them
    /// itself (a plugin description's constructor, [`crate::plugin`]).
    pub fn all(&self) -> &[Prop<'a>] {
        for p in &self.props {
            p.used.set(true);
        }
        &self.props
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
                did_you_mean(p.name, names.iter().copied(), "`"),
                self.owner.describe()
            )));
        }
        Ok(())
    }
}

/// Adds `prop` to the properties of `owner`, where no property of its name is yet: a name
/// given twice is an error at the second.
fn add_once<'a>(props: &mut Vec<Prop<'a>>, prop: Prop<'a>, owner: &El) -> Read<()> {
    if let Some(first) = props.iter().find(|p| p.name == prop.name) {
        return Err(prop.el.problem(format!(
            "`{}` is given twice in {} (first at {})",
            prop.name,
            owner.describe(),
            prop.el.place_of(&first.el)
        )));
    }
    props.push(prop);
    Ok(())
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
fn read_property<'a>(el: El<'a>) -> Read<Prop<'a>> {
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
            match (el.attr("value"), el.attr("filename")) {
                (Some(value), None) => {
                    let spectrum = Spectrum::parse(&value.value).map_err(|m| {
                        el.attr_problem(value, format!("{m}, in {}", value.shown()))
                    })?;
                    (Val::Spectrum(spectrum), value.value_at)
                }
                (None, Some(file)) => {
                    let path = el
                        .resolve(&file.value)
                        .map_err(|m| el.attr_problem(file, format!("cannot find the file: {m}")))?;
                    let text = std::fs::read_to_string(&path).map_err(|e| {
                        el.attr_problem(file, format!("cannot read {}: {e}", path.display()))
                    })?;
                    let spectrum = Spectrum::parse_spd(&text)
                        .map_err(|m| el.attr_problem(file, format!("{}: {m}", path.display())))?;
                    (Val::Spectrum(spectrum), file.value_at)
                }
                _ => {
                    return Err(el.problem(
                        "a <spectrum> takes either `value` (a number or wavelength:value pairs) \
                         or `filename` (an .spd file), not both or neither",
                    ));
                }
            }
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
        texture: None,
        used: Cell::new(false),
    })
}

/// A texture property: the `<texture name="..">` itself (`site` = `texture`), or a `<ref
/// name=".." id=".."/>` (`site`) to a `<texture>` (`texture`).
fn texture_property<'a>(site: El<'a>, texture: El<'a>) -> Read<Prop<'a>> {
    let name = site.required("name")?;
    if name.value.is_empty() {
        return Err(site.attr_problem(name, "a property needs a non-empty name"));
    }
    Ok(Prop {
        name: name.value.as_str(),
        val: Val::Texture,
        el: site,
        value_at: site.at(),
        texture: Some(texture),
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
            return Err(el.attr_name_problem(
                a,
                format!(
                    "<{}> takes either `value` or `x`/`y`/`z`, not both",
                    el.tag()
                ),
            ));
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

/// The matrix of a `<transform>` element.
fn read_transform(el: El) -> Read<Affine3A> {
    let mut m = Affine3A::IDENTITY;
    for op in el.children()? {
        let step = match op.tag() {
            "translate" => {
                op.check_attrs(&["x", "y", "z", "value"], &[])?;
                Affine3A::from_translation(xyz(&op, Some(0.0))?.into())
            }
            "scale" => {
                op.check_attrs(&["x", "y", "z", "value"], &[])?;
                Affine3A::from_scale(xyz(&op, Some(1.0))?.into())
            }
            "rotate" => {
                if let Some(a) = op.attr("axis") {
                    return Err(op.attr_name_problem(
                        a,
                        "Mitsuba 3's <rotate> has no `axis` attribute: give the axis as \
                         `x`/`y`/`z` attributes or as `value=\"x, y, z\"`",
                    ));
                }
                op.check_attrs(&["x", "y", "z", "value", "angle"], &["angle"])?;
                let axis = xyz(&op, Some(0.0))?;
                let angle = op.required("angle")?;
                let degrees = parse_f32(&op, angle, &angle.value)?;
                let Some(axis) = axis.try_normalize() else {
                    return Err(op.problem("<rotate> needs a non-zero axis (set `x`, `y` or `z`)"));
                };
                Affine3A::from_axis_angle(axis.into(), degrees.to_radians())
            }
            "matrix" => {
                op.check_attrs(&["value"], &["value"])?;
                let value = op.required("value")?;
                let n = numbers(&op, value)?;
                matrix_from_rows(&n).map_err(|m| op.attr_problem(value, m))?
            }
            "lookat" => {
                op.check_attrs(&["origin", "target", "up"], &["origin", "target"])?;
                let vector = |name: &str| -> Read<Option<Vec3>> {
                    let Some(a) = op.attr(name) else {
                        return Ok(None);
                    };
                    let n = numbers(&op, a)?;
                    match n.as_slice() {
                        [x, y, z] => Ok(Some(Vec3::new(*x, *y, *z))),
                        _ => Err(op.attr_problem(
                            a,
                            format!(
                                "`{name}` must have three numbers, found {} in {}",
                                n.len(),
                                a.shown()
                            ),
                        )),
                    }
                };
                let origin = vector("origin")?.unwrap_or_default();
                let target = vector("target")?.unwrap_or_default();
                let up = vector("up")?;
                let target_attr = op.required("target")?;
                let Some(dir) = (target - origin).try_normalize() else {
                    return Err(op.attr_problem(
                        target_attr,
                        "the lookat `target` must differ from its `origin`",
                    ));
                };
                // Without `up` (or with a zero one) Mitsuba takes any perpendicular direction.
                let up = match up {
                    Some(u) if u != Vec3::ZERO => u,
                    _ => Frame::from_normal(dir).s,
                };
                look_at(origin, dir, up).ok_or_else(|| {
                    op.attr_problem(
                        op.attr("up").unwrap_or(target_attr),
                        "the lookat `up` is parallel to the view direction from `origin` to `target`",
                    )
                })?
            }
            other => {
                return Err(op.problem(format!(
                    "<{other}> cannot appear in a <transform>, which takes <translate>, <rotate>, \
                     <scale>, <matrix> and <lookat>"
                )));
            }
        };
        m = step * m;
    }
    if !m.is_finite() {
        return Err(el.problem("the transform is not finite"));
    }
    Ok(m)
}
