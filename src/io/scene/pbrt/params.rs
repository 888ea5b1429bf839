//! pbrt's parameter lists: `"float radius" [ 2 ]`, `"rgb L" [ 4 4 4 ]`, `"string filename"
//! "a.ply"`, each a declaration (`"type name"`) and its values, bracketed or not.
//!
//! A directive's handler reads its parameters by name and type; each read marks one as used,
//! and [`Params::finish`] refuses any left unread, so that no parameter a scene gives is
//! silently ignored. Unknown names are refused up front with the nearest known one.

use super::tokens::{Kind, Token, site};
use crate::geometry::{Vec2, Vec3};
use crate::io::scene::suggest::did_you_mean;
use crate::plugin::taken::{self, Taken};
use crate::plugin::{Problem, Read, Site};
use std::cell::Cell;

/// pbrt-v4's parameter types, by their canonical names.
pub const TYPES: &[&str] = &[
    "integer",
    "float",
    "point2",
    "vector2",
    "point3",
    "vector3",
    "normal",
    "rgb",
    "spectrum",
    "blackbody",
    "bool",
    "string",
    "texture",
];

/// The other spellings pbrt accepts, and the type each means.
const ALIASES: &[(&str, &str)] = &[
    ("point", "point3"),
    ("vector", "vector3"),
    ("normal3", "normal"),
    ("color", "rgb"),
];

/// A parameter's values: pbrt's values are numbers, strings or booleans, never mixed.
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    /// Numbers (`float`, `integer`, points, vectors, normals, `rgb`, `blackbody`, and a
    /// `spectrum` given as wavelength–value pairs).
    Numbers(Vec<f64>),
    /// Strings (`string`, `texture`, and a `spectrum` named or read from a file).
    Strings(Vec<String>),
    /// Booleans.
    Bools(Vec<bool>),
}

/// One parameter as written.
#[derive(Debug)]
pub struct Param {
    /// Its type, canonical ([`TYPES`]).
    pub ty: &'static str,
    /// Its name.
    pub name: String,
    /// Its values.
    pub values: Values,
    /// Where its declaration (`"type name"`) is.
    pub decl: Site,
    /// Where its (first) value is.
    pub at: Site,
    used: Cell<bool>,
}

/// The parameter list of one directive.
#[derive(Debug)]
pub struct Params {
    /// How messages name the directive (`Shape "sphere"`).
    pub owner: String,
    /// Where the directive is.
    pub site: Site,
    list: Vec<Param>,
}

/// A colour-like parameter as given, before it is turned into RGB for its use.
#[derive(Clone, Debug, PartialEq)]
pub enum ColorParam {
    /// `rgb`.
    Rgb([f32; 3]),
    /// `spectrum` as wavelength–value pairs.
    Pairs(Vec<(f64, f64)>),
    /// `spectrum` by name (`"metal-Cu-eta"`, `"glass-BK7"`) or file.
    Named(String),
    /// `blackbody` temperature in kelvin.
    Blackbody(f32),
    /// `float`: a grey value.
    Grey(f32),
    /// `texture`: a named texture.
    Texture(String),
}

impl Params {
    /// Reads the parameter list that starts at `tokens[*pos]`, up to the next directive (a bare
    /// word) or the end; `file` numbers the file in sites, `owner` and `site` name the directive.
    pub fn parse(
        tokens: &[Token],
        pos: &mut usize,
        file: u32,
        owner: String,
        directive: Site,
    ) -> Read<Self> {
        let mut list: Vec<Param> = Vec::new();
        while let Some(t) = tokens.get(*pos) {
            let decl = match &t.kind {
                Kind::Str(s) => s.clone(),
                Kind::Word(w) if is_number(w) || w == "true" || w == "false" => {
                    return Err(site(file, t.offset, owner.clone()).problem(format!(
                        "a value `{w}` without a parameter: a parameter is declared as \
                         \"type name\" before its values"
                    )));
                }
                Kind::Word(_) => break,
                Kind::Open | Kind::Close => {
                    return Err(site(file, t.offset, owner.clone()).problem(
                        "a bracketed list without a parameter: a parameter is declared as \
                         \"type name\" before its values",
                    ));
                }
            };
            let decl_site = site(file, t.offset, owner.clone());
            let mut words = decl.split_whitespace();
            let (Some(ty), Some(name), None) = (words.next(), words.next(), words.next()) else {
                return Err(decl_site.problem(format!(
                    "\"{decl}\" is not a parameter declaration: pbrt writes one as \
                     \"type name\" (\"float radius\")"
                )));
            };
            let ty = canonical_type(ty).ok_or_else(|| {
                let names = TYPES.iter().copied().chain(ALIASES.iter().map(|a| a.0));
                decl_site.problem(format!(
                    "unknown parameter type `{ty}`{} in \"{decl}\"; pbrt's types are {}",
                    did_you_mean(ty, names, "`"),
                    TYPES.join(", ")
                ))
            })?;
            let field = format!("{owner} \"{name}\"");
            let decl_site = Site {
                field: field.clone(),
                ..decl_site
            };
            if let Some(first) = list.iter().find(|p| p.name == name) {
                return Err(decl_site.problem(format!(
                    "`{name}` is given twice (first at byte {}): give each parameter once",
                    first.decl.offset
                )));
            }
            *pos += 1;
            let (raw, value_offset) = values(tokens, pos, file, &decl_site)?;
            let at = site(file, value_offset, field);
            let values = typed(ty, raw, &at)?;
            list.push(Param {
                ty,
                name: name.to_string(),
                values,
                decl: decl_site,
                at,
                used: Cell::new(false),
            });
        }
        Ok(Self {
            owner,
            site: directive,
            list,
        })
    }

    /// Refuses the first parameter whose name is not in `known`, with the nearest known name.
    pub fn check_known(&self, known: &[&str]) -> Read<()> {
        let Some(p) = self.list.iter().find(|p| !known.contains(&p.name.as_str())) else {
            return Ok(());
        };
        let takes = if known.is_empty() {
            "takes no parameters".to_string()
        } else {
            format!(
                "takes {}",
                known
                    .iter()
                    .map(|k| format!("`{k}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        };
        Err(p.decl.problem(format!(
            "unknown parameter `{}`{} of {}; caustic's reading of it {takes}",
            p.name,
            did_you_mean(&p.name, known.iter().copied(), "`"),
            self.owner
        )))
    }

    /// Refuses the first parameter no reader used.
    pub fn finish(&self) -> Read<()> {
        taken::refuse_untaken(&self.list, &self.owner)
    }

    /// The parameter `name`, marked as used.
    pub fn get(&self, name: &str) -> Option<&Param> {
        taken::take(&self.list, name)
    }

    /// Whether `name` is given (without using it).
    pub fn has(&self, name: &str) -> bool {
        self.list.iter().any(|p| p.name == name)
    }

    /// Where a parameter left out would be: at the directive.
    pub fn missing(&self, name: &str) -> Site {
        Site {
            field: format!("{} \"{name}\"", self.owner),
            ..self.site.clone()
        }
    }

    /// The numbers of `name`, which must be of one of the types `types`.
    pub fn numbers(&self, name: &str, types: &[&str]) -> Read<Option<(&[f64], &Param)>> {
        let Some(p) = self.get(name) else {
            return Ok(None);
        };
        if !types.contains(&p.ty) {
            return Err(self.wrong_type(p, types));
        }
        match &p.values {
            Values::Numbers(v) => Ok(Some((v.as_slice(), p))),
            _ => Err(self.wrong_type(p, types)),
        }
    }

    fn wrong_type(&self, p: &Param, types: &[&str]) -> Problem {
        let list = types
            .iter()
            .map(|t| format!("\"{t} {}\"", p.name))
            .collect::<Vec<_>>()
            .join(" or ");
        p.decl.problem(format!(
            "`{}` of {} is declared \"{} {}\"; it takes {list}",
            p.name, self.owner, p.ty, p.name
        ))
    }

    /// Exactly `n` numbers of `name` of type `types`.
    fn exactly(&self, name: &str, types: &[&str], n: usize) -> Read<Option<(&[f64], Site)>> {
        let Some((v, p)) = self.numbers(name, types)? else {
            return Ok(None);
        };
        if v.len() != n {
            return Err(p.at.problem(format!(
                "`{name}` takes {n} number{}, found {}",
                if n == 1 { "" } else { "s" },
                v.len()
            )));
        }
        Ok(Some((v, p.at.clone())))
    }

    /// A `float` (an `integer` is read as one too).
    pub fn float(&self, name: &str) -> Read<Option<(f32, Site)>> {
        Ok(self
            .exactly(name, &["float", "integer"], 1)?
            .map(|(v, at)| (v[0] as f32, at)))
    }

    /// The angle `name` in degrees (`default` if absent), strictly between 0 and 180: a
    /// field of view, a cone's opening.
    pub fn angle(&self, name: &str, default: f32) -> Read<f32> {
        self.float_in(
            name,
            default,
            |a| a > 0.0 && a < 180.0,
            "strictly between 0 and 180 degrees",
        )
    }

    /// A `float`, `default` if left out, which must be `rule` (`ok`).
    pub fn float_in(
        &self,
        name: &str,
        default: f32,
        ok: impl FnOnce(f32) -> bool,
        rule: &str,
    ) -> Read<f32> {
        match self.float(name)? {
            None => Ok(default),
            Some((v, at)) if ok(v) => {
                let _ = at;
                Ok(v)
            }
            Some((v, at)) => Err(at.problem(format!("`{name}` must be {rule}, found {v}"))),
        }
    }

    /// An `integer`.
    pub fn integer(&self, name: &str) -> Read<Option<(i64, Site)>> {
        Ok(self
            .exactly(name, &["integer"], 1)?
            .map(|(v, at)| (v[0] as i64, at)))
    }

    /// A `bool`.
    pub fn boolean(&self, name: &str) -> Read<Option<(bool, Site)>> {
        let Some(p) = self.get(name) else {
            return Ok(None);
        };
        match (&p.values, p.ty) {
            (Values::Bools(b), "bool") if b.len() == 1 => Ok(Some((b[0], p.at.clone()))),
            (Values::Bools(b), "bool") => Err(p
                .at
                .problem(format!("`{name}` takes one value, found {}", b.len()))),
            _ => Err(self.wrong_type(p, &["bool"])),
        }
    }

    /// A `string` (or, with `ty`, a `texture` name).
    fn one_string(&self, name: &str, ty: &'static str) -> Read<Option<(&str, Site)>> {
        let Some(p) = self.get(name) else {
            return Ok(None);
        };
        match &p.values {
            Values::Strings(s) if p.ty == ty && s.len() == 1 => Ok(Some((&s[0], p.at.clone()))),
            Values::Strings(s) if p.ty == ty => Err(p
                .at
                .problem(format!("`{name}` takes one string, found {}", s.len()))),
            _ => Err(self.wrong_type(p, &[ty])),
        }
    }

    /// A `string`.
    pub fn string(&self, name: &str) -> Read<Option<(&str, Site)>> {
        self.one_string(name, "string")
    }

    /// The strings of `name` (a `string` parameter of any length).
    pub fn strings(&self, name: &str) -> Read<Option<(Vec<String>, Site)>> {
        let Some(p) = self.get(name) else {
            return Ok(None);
        };
        match &p.values {
            Values::Strings(s) if p.ty == "string" => Ok(Some((s.clone(), p.at.clone()))),
            _ => Err(self.wrong_type(p, &["string"])),
        }
    }

    /// A `point3`.
    pub fn point3(&self, name: &str) -> Read<Option<(Vec3, Site)>> {
        Ok(self
            .exactly(name, &["point3"], 3)?
            .map(|(v, at)| (vec3(v), at)))
    }

    /// The `point3` list `name`, three numbers a point.
    pub fn points(&self, name: &str, ty: &'static str) -> Read<Option<(Vec<Vec3>, Site)>> {
        let Some((v, p)) = self.numbers(name, &[ty])? else {
            return Ok(None);
        };
        if v.len() % 3 != 0 {
            return Err(p.at.problem(format!(
                "`{name}` takes three numbers a {ty}, found {}",
                v.len()
            )));
        }
        Ok(Some((v.chunks(3).map(vec3).collect(), p.at.clone())))
    }

    /// The `point2` list `name` (a `float` list is read as one too, as pbrt does for `uv`).
    pub fn points2(&self, name: &str) -> Read<Option<(Vec<Vec2>, Site)>> {
        let Some((v, p)) = self.numbers(name, &["point2", "float"])? else {
            return Ok(None);
        };
        if v.len() % 2 != 0 {
            return Err(p.at.problem(format!(
                "`{name}` takes two numbers a point, found {}",
                v.len()
            )));
        }
        Ok(Some((
            v.chunks(2)
                .map(|c| Vec2::new(c[0] as f32, c[1] as f32))
                .collect(),
            p.at.clone(),
        )))
    }

    /// The `integer` list `name`, each at least 0.
    pub fn indices(&self, name: &str) -> Read<Option<(Vec<u32>, Site)>> {
        let Some((v, p)) = self.numbers(name, &["integer"])? else {
            return Ok(None);
        };
        let mut out = Vec::with_capacity(v.len());
        for &i in v {
            if !(0.0..=u32::MAX as f64).contains(&i) {
                return Err(p
                    .at
                    .problem(format!("`{name}` holds {i}: an index is at least 0")));
            }
            out.push(i as u32);
        }
        Ok(Some((out, p.at.clone())))
    }

    /// A colour-like parameter (`rgb`, `spectrum`, `blackbody`, `float`, `texture`) as given.
    pub fn color(&self, name: &str) -> Read<Option<(ColorParam, Site)>> {
        let Some(p) = self.get(name) else {
            return Ok(None);
        };
        let value = match (p.ty, &p.values) {
            ("rgb", Values::Numbers(v)) if v.len() == 3 => {
                ColorParam::Rgb([v[0] as f32, v[1] as f32, v[2] as f32])
            }
            ("rgb", Values::Numbers(v)) => {
                return Err(p.at.problem(format!(
                    "`{name}` takes three numbers (r g b), found {}",
                    v.len()
                )));
            }
            ("float", Values::Numbers(v)) if v.len() == 1 => ColorParam::Grey(v[0] as f32),
            ("blackbody", Values::Numbers(v)) if v.len() == 1 => {
                if v[0] <= 0.0 {
                    return Err(p.at.problem(format!(
                        "a blackbody's temperature is greater than 0 K, found {}",
                        v[0]
                    )));
                }
                ColorParam::Blackbody(v[0] as f32)
            }
            ("spectrum", Values::Numbers(v)) => {
                if v.len() < 4 || v.len() % 2 != 0 {
                    return Err(p.at.problem(format!(
                        "a spectrum is wavelength–value pairs, at least two, found {} numbers",
                        v.len()
                    )));
                }
                let pairs: Vec<(f64, f64)> = v.chunks(2).map(|c| (c[0], c[1])).collect();
                if let Some(w) = pairs.windows(2).find(|w| w[1].0 <= w[0].0) {
                    return Err(p.at.problem(format!(
                        "a spectrum's wavelengths must increase ({} nm, then {} nm)",
                        w[0].0, w[1].0
                    )));
                }
                ColorParam::Pairs(pairs)
            }
            ("spectrum", Values::Strings(s)) if s.len() == 1 => ColorParam::Named(s[0].clone()),
            ("texture", Values::Strings(s)) if s.len() == 1 => ColorParam::Texture(s[0].clone()),
            ("float" | "blackbody" | "texture", values)
            | ("spectrum", values @ Values::Strings(_)) => {
                return Err(p
                    .at
                    .problem(format!("`{name}` takes one value, found {}", count(values))));
            }
            _ => {
                return Err(
                    self.wrong_type(p, &["rgb", "spectrum", "blackbody", "float", "texture"])
                );
            }
        };
        Ok(Some((value, p.at.clone())))
    }
}

/// How many values there are.
/// The error for a `what` of type `ty` that is none of `known`: the nearest name ("did you
/// mean"), then the list, after `whose` ("pbrt-v4's are" where caustic reads them all, "caustic
/// reads" where it reads only these).
pub fn unknown_type(what: &str, ty: &str, known: &[&str], whose: &str, at: &Site) -> Problem {
    at.problem(format!(
        "unknown {what} \"{ty}\"{}; {whose} {}",
        did_you_mean(ty, known.iter().copied(), "\""),
        known.join(", ")
    ))
}

fn count(v: &Values) -> usize {
    match v {
        Values::Numbers(n) => n.len(),
        Values::Strings(s) => s.len(),
        Values::Bools(b) => b.len(),
    }
}

fn vec3(v: &[f64]) -> Vec3 {
    Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32)
}

/// A type name in canonical form, if pbrt has it.
fn canonical_type(ty: &str) -> Option<&'static str> {
    TYPES
        .iter()
        .copied()
        .find(|t| *t == ty)
        .or_else(|| ALIASES.iter().find(|a| a.0 == ty).map(|a| a.1))
}

/// Whether a bare word is a number.
pub fn is_number(w: &str) -> bool {
    w.parse::<f64>().is_ok()
}

/// A raw value token.
enum Raw {
    Number(f64),
    Str(String),
    Bool(bool),
}

/// The values after a declaration: a bracketed list or one value; with where they start.
fn values(
    tokens: &[Token],
    pos: &mut usize,
    file: u32,
    decl: &Site,
) -> Read<(Vec<(Raw, usize)>, usize)> {
    let Some(t) = tokens.get(*pos) else {
        return Err(decl.problem("the parameter has no value: the file ends after it"));
    };
    let start = t.offset;
    let mut out = Vec::new();
    match &t.kind {
        Kind::Open => {
            *pos += 1;
            loop {
                let Some(t) = tokens.get(*pos) else {
                    return Err(site(file, start, decl.field.clone())
                        .problem("this `[` is not closed: the file ends before its `]`"));
                };
                *pos += 1;
                match &t.kind {
                    Kind::Close => break,
                    Kind::Open => {
                        return Err(site(file, t.offset, decl.field.clone())
                            .problem("a `[` inside a list: pbrt's lists are flat"));
                    }
                    _ => out.push((raw(t, file, &decl.field)?, t.offset)),
                }
            }
        }
        Kind::Close => {
            return Err(site(file, t.offset, decl.field.clone()).problem("a `]` without its `["));
        }
        _ => {
            *pos += 1;
            out.push((raw(t, file, &decl.field)?, t.offset));
        }
    }
    Ok((out, start))
}

/// One value token.
fn raw(t: &Token, file: u32, field: &str) -> Read<Raw> {
    match &t.kind {
        Kind::Str(s) => Ok(Raw::Str(s.clone())),
        Kind::Word(w) if w == "true" => Ok(Raw::Bool(true)),
        Kind::Word(w) if w == "false" => Ok(Raw::Bool(false)),
        Kind::Word(w) => match w.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(Raw::Number(v)),
            Ok(_) => {
                Err(site(file, t.offset, field).problem(format!("`{w}` is not a finite number")))
            }
            Err(_) => Err(site(file, t.offset, field).problem(format!(
                "`{w}` is not a value: a value is a number, a quoted string, true or false \
                 (a directive cannot stand inside a parameter's values)"
            ))),
        },
        Kind::Open | Kind::Close => unreachable!("brackets are handled by the caller"),
    }
}

/// The raw values as the type `ty` takes them.
fn typed(ty: &'static str, raw: Vec<(Raw, usize)>, at: &Site) -> Read<Values> {
    let what = |r: &Raw| match r {
        Raw::Number(_) => "a number",
        Raw::Str(_) => "a string",
        Raw::Bool(_) => "a boolean",
    };
    let problem = |r: &Raw, offset: usize, expected: &str| {
        Site {
            offset,
            ..at.clone()
        }
        .problem(format!(
            "a \"{ty}\" parameter takes {expected}, found {}",
            what(r)
        ))
    };
    // Every value a string, else the first that is not, said to take `expected`.
    let strings = |raw: Vec<(Raw, usize)>, expected: &str| {
        let mut v = Vec::new();
        for (r, o) in raw {
            match r {
                Raw::Str(s) => v.push(s),
                r => return Err(problem(&r, o, expected)),
            }
        }
        Ok(Values::Strings(v))
    };
    match ty {
        "string" | "texture" => strings(raw, "strings"),
        "bool" => {
            let mut v = Vec::new();
            for (r, o) in raw {
                match r {
                    Raw::Bool(b) => v.push(b),
                    Raw::Str(s) if s == "true" => v.push(true),
                    Raw::Str(s) if s == "false" => v.push(false),
                    r => return Err(problem(&r, o, "true or false")),
                }
            }
            Ok(Values::Bools(v))
        }
        "spectrum" if matches!(raw.first(), Some((Raw::Str(_), _))) => {
            strings(raw, "a name, a file or numbers")
        }
        _ => {
            let mut v = Vec::new();
            for (r, o) in raw {
                match r {
                    Raw::Number(x) => {
                        if ty == "integer" && x.fract() != 0.0 {
                            return Err(Site {
                                offset: o,
                                ..at.clone()
                            }
                            .problem(format!(
                                "an \"integer\" parameter holds {x}, not a whole number"
                            )));
                        }
                        v.push(x)
                    }
                    r => return Err(problem(&r, o, "numbers")),
                }
            }
            Ok(Values::Numbers(v))
        }
    }
}

impl Taken for Param {
    fn entry(&self) -> (&str, &Site, &Cell<bool>) {
        (&self.name, &self.decl, &self.used)
    }
}

#[cfg(test)]
mod tests {
    use super::super::tokens::tokenize;
    use super::*;

    fn params(text: &str) -> Read<Params> {
        let tokens = tokenize(text).unwrap();
        let mut pos = 0;
        Params::parse(
            &tokens,
            &mut pos,
            0,
            "Shape \"x\"".into(),
            site(0, 0, "Shape"),
        )
    }

    #[test]
    fn values_are_typed_and_bracketed_or_not() {
        let p = params(
            "\"float radius\" 2 \"point3 P\" [0 0 0 1 0 0 0 1 0] \"bool on\" true \
             \"string name\" [\"a\"] \"rgb L\" [1 2 3] \"spectrum eta\" \"glass-BK7\" \
             \"integer indices\" [0 1 2] \"color Kd\" [.5 .5 .5]",
        )
        .unwrap();
        assert_eq!(p.float("radius").unwrap().unwrap().0, 2.0);
        assert_eq!(p.points("P", "point3").unwrap().unwrap().0.len(), 3);
        assert!(p.boolean("on").unwrap().unwrap().0);
        assert_eq!(p.string("name").unwrap().unwrap().0, "a");
        assert_eq!(
            p.color("L").unwrap().unwrap().0,
            ColorParam::Rgb([1.0, 2.0, 3.0])
        );
        assert_eq!(
            p.color("eta").unwrap().unwrap().0,
            ColorParam::Named("glass-BK7".into())
        );
        assert_eq!(p.indices("indices").unwrap().unwrap().0, vec![0, 1, 2]);
        // `color` is pbrt's old spelling of `rgb`.
        assert!(matches!(
            p.color("Kd").unwrap().unwrap().0,
            ColorParam::Rgb(_)
        ));
        p.finish().unwrap();
    }

    #[test]
    fn mistakes_are_refused_where_they_are() {
        let e = params("\"flaot radius\" 1").unwrap_err();
        assert!(e.message.contains("did you mean `float`"), "{}", e.message);
        let e = params("\"float radius\" 1 \"float radius\" 2").unwrap_err();
        assert!(e.message.contains("twice"), "{}", e.message);
        let e = params("\"integer n\" 1.5").unwrap_err();
        assert!(e.message.contains("whole number"), "{}", e.message);
        let e = params("\"float r\" [1 2").unwrap_err();
        assert!(e.message.contains("not closed"), "{}", e.message);
        let e = params("\"float r\" \"x\"").unwrap_err();
        assert!(e.message.contains("takes numbers"), "{}", e.message);
        let e = params("\"float\" 1").unwrap_err();
        assert!(e.message.contains("type name"), "{}", e.message);
        let p = params("\"float radius\" 1 \"float radus\" 2").unwrap();
        let e = p.check_known(&["radius"]).unwrap_err();
        assert!(e.message.contains("did you mean `radius`"), "{}", e.message);
        let p = params("\"float radius\" 1").unwrap();
        assert!(p.finish().is_err(), "an unread parameter is refused");
        let p = params("\"string radius\" \"1\"").unwrap();
        assert!(p.float("radius").is_err());
    }
}
