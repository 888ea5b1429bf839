//! The walk over a pbrt file's directives: the graphics state they change, the transforms,
//! `Include`/`Import`, attribute blocks and object instancing; the directives that make
//! things hand their parameters to the files that make them (`camera.rs`, `materials.rs`,
//! `textures.rs`, `shapes.rs`, `lights.rs`).

use super::params::{Params, is_number};
use super::sources::{MAX_INCLUDE_DEPTH, Source};
use super::state::{Reader, Saved};
use super::tokens::{Kind, Token, site, tokenize};
use super::transform::look_at;
use crate::io::scene::suggest::did_you_mean;
use crate::plugin::{Problem, Read, Site};
use crate::scene::Scene;
use glam::{Mat4, Vec3 as V3, Vec4};
use std::sync::Arc;

/// Every directive pbrt-v4 has, for "did you mean".
const DIRECTIVES: &[&str] = &[
    "Accelerator",
    "ActiveTransform",
    "AreaLightSource",
    "Attribute",
    "AttributeBegin",
    "AttributeEnd",
    "Camera",
    "ColorSpace",
    "ConcatTransform",
    "CoordinateSystem",
    "CoordSysTransform",
    "Film",
    "Identity",
    "Import",
    "Include",
    "Integrator",
    "LightSource",
    "LookAt",
    "MakeNamedMaterial",
    "MakeNamedMedium",
    "Material",
    "MediumInterface",
    "NamedMaterial",
    "ObjectBegin",
    "ObjectEnd",
    "ObjectInstance",
    "Option",
    "PixelFilter",
    "ReverseOrientation",
    "Rotate",
    "Sampler",
    "Scale",
    "Shape",
    "Texture",
    "Transform",
    "TransformBegin",
    "TransformEnd",
    "TransformTimes",
    "Translate",
    "WorldBegin",
    "WorldEnd",
];

impl Reader {
    /// Reads the whole scene.
    pub fn run(&mut self) -> Read<Scene> {
        self.file(0, 0)?;
        let end = site(0, self.sources.files[0].text.len(), "-");
        if let Some(open) = self.stack.last() {
            return Err(open.site.problem(format!(
                "this {} has no end: the file ends inside it",
                open.opened_by
            )));
        }
        if let Some((name, _, at)) = &self.building {
            return Err(at.problem(format!(
                "ObjectBegin \"{name}\" has no ObjectEnd: the file ends inside it"
            )));
        }
        if !self.world {
            return Err(end.problem(
                "the scene has no WorldBegin: a pbrt scene describes its camera, then \
                 WorldBegin, then the world",
            ));
        }
        self.finish_scene(&end)
    }

    /// Reads the directives of file `file`, `depth` includes deep.
    fn file(&mut self, file: u32, depth: usize) -> Read<()> {
        let tokens = tokenize(&self.sources.files[file as usize].text)
            .map_err(|e| site(file, e.offset, "-").problem(e.message))?;
        let mut pos = 0;
        while pos < tokens.len() {
            let t = &tokens[pos];
            let name = match &t.kind {
                Kind::Word(w) if !is_number(w) => w.clone(),
                Kind::Word(w) => {
                    return Err(site(file, t.offset, "-").problem(format!(
                        "a number `{w}` where a directive was expected (too many values for \
                         the directive before it?)"
                    )));
                }
                Kind::Str(s) => {
                    return Err(site(file, t.offset, "-")
                        .problem(format!("a string \"{s}\" where a directive was expected")));
                }
                Kind::Open | Kind::Close => {
                    return Err(site(file, t.offset, "-")
                        .problem("a bracket where a directive was expected"));
                }
            };
            let at = site(file, t.offset, name.clone());
            pos += 1;
            self.directive(&name, &at, &tokens, &mut pos, file, depth)?;
        }
        Ok(())
    }

    /// One directive, whose name `name` is at `at`; its arguments follow at `tokens[*pos]`.
    fn directive(
        &mut self,
        name: &str,
        at: &Site,
        tokens: &[Token],
        pos: &mut usize,
        file: u32,
        depth: usize,
    ) -> Read<()> {
        let args = Args {
            tokens,
            file,
            at: at.clone(),
        };
        match name {
            "Identity" => self.set(Mat4::IDENTITY, Mat4::IDENTITY),
            "Translate" => {
                let v = args.numbers(pos, 3)?;
                let d = V3::new(v[0], v[1], v[2]);
                self.concat(Mat4::from_translation(d), Mat4::from_translation(-d));
            }
            "Scale" => {
                let v = args.numbers(pos, 3)?;
                let s = V3::new(v[0], v[1], v[2]);
                self.concat(Mat4::from_scale(s), Mat4::from_scale(s.recip()));
            }
            "Rotate" => {
                let v = args.numbers(pos, 4)?;
                let axis = V3::new(v[1], v[2], v[3]);
                let axis = axis
                    .try_normalize()
                    .ok_or_else(|| at.problem("the rotation axis must not be the zero vector"))?;
                let r = Mat4::from_axis_angle(axis, v[0].to_radians());
                self.concat(r, r.transpose());
            }
            "LookAt" => {
                let v = args.numbers(pos, 9)?;
                let (m, inverse) = look_at(
                    V3::new(v[0], v[1], v[2]),
                    V3::new(v[3], v[4], v[5]),
                    V3::new(v[6], v[7], v[8]),
                )
                .ok_or_else(|| {
                    at.problem(
                        "LookAt's eye and target coincide, or its up vector is parallel to the \
                         view direction",
                    )
                })?;
                self.concat(m, inverse);
            }
            "Transform" | "ConcatTransform" => {
                let v = args.numbers(pos, 16)?;
                let m = Mat4::from_cols_slice(&v);
                if name == "Transform" {
                    self.set(m, m.inverse());
                } else {
                    self.concat(m, m.inverse());
                }
            }
            "CoordinateSystem" => {
                let n = args.string(pos, "a name")?;
                self.named_cs
                    .insert(n, (self.state.ctm, self.state.inverse));
            }
            "CoordSysTransform" => {
                let n = args.string(pos, "a name")?;
                match self.named_cs.get(&n) {
                    Some(&(m, inverse)) => self.set(m, inverse),
                    None => {
                        let known: Vec<&str> = self.named_cs.keys().map(String::as_str).collect();
                        return Err(at.problem(format!(
                            "no coordinate system \"{n}\"{} has been named (CoordinateSystem \
                             names one; \"camera\" is the camera's after Camera)",
                            did_you_mean(&n, known.iter().copied(), "\"")
                        )));
                    }
                }
            }
            "ReverseOrientation" => self.state.reverse = !self.state.reverse,
            "TransformTimes" => {
                // Shutter times only matter with animated transforms, which are refused.
                args.numbers(pos, 2)?;
            }
            "ActiveTransform" => {
                let which = args.word(pos)?;
                if which != "All" {
                    return Err(at.problem(format!(
                        "ActiveTransform {which}: caustic has no motion blur, so transforms \
                         apply at all times (only `ActiveTransform All` is read)"
                    )));
                }
            }
            "AttributeBegin" | "TransformBegin" => {
                if name == "TransformBegin" {
                    self.warn(
                        at,
                        "TransformBegin is deprecated in pbrt-v4; read as AttributeBegin, which \
                         also saves the material and area light",
                    );
                }
                self.stack.push(Saved {
                    state: self.state.clone(),
                    site: at.clone(),
                    opened_by: if name == "TransformBegin" {
                        "TransformBegin"
                    } else {
                        "AttributeBegin"
                    },
                });
            }
            "AttributeEnd" | "TransformEnd" => {
                let expected = if name == "TransformEnd" {
                    "TransformBegin"
                } else {
                    "AttributeBegin"
                };
                match self.stack.last() {
                    Some(s) if s.opened_by == expected => {
                        let s = self.stack.pop().expect("checked");
                        self.state = s.state;
                    }
                    Some(s) => {
                        return Err(at.problem(format!(
                            "{name} closes the {} at byte {}: blocks must nest",
                            s.opened_by, s.site.offset
                        )));
                    }
                    None => {
                        return Err(at.problem(format!("{name} without a matching {expected}")));
                    }
                }
            }
            "Include" | "Import" => {
                let n = args.string(pos, "a file name")?;
                self.include(&n, at, depth, name == "Import")?;
            }
            "WorldBegin" => {
                if self.world {
                    return Err(at.problem("a second WorldBegin"));
                }
                if let Some(s) = self.stack.last() {
                    return Err(s
                        .site
                        .problem(format!("this {} is still open at WorldBegin", s.opened_by)));
                }
                self.world = true;
                self.set(Mat4::IDENTITY, Mat4::IDENTITY);
                self.named_cs
                    .insert("world".into(), (Mat4::IDENTITY, Mat4::IDENTITY));
            }
            "WorldEnd" => {
                // pbrt-v3's end of the world; pbrt-v4 ends it at the end of the file.
                self.world_only(at, name)?;
            }
            "Camera" | "Film" | "Sampler" | "PixelFilter" | "Integrator" | "Accelerator"
            | "ColorSpace" | "Option" => {
                if self.world && name != "ColorSpace" && name != "Option" {
                    return Err(at.problem(format!(
                        "{name} belongs before WorldBegin, with the other rendering options"
                    )));
                }
                let ty = args.string(pos, "a type")?;
                let owner = format!("{name} \"{ty}\"");
                let params = Params::parse(tokens, pos, file, owner, at.clone())?;
                if name == "Camera" {
                    let (ctm, inverse) = (self.state.ctm, self.state.inverse);
                    self.camera(&ty, at, &params, inverse)?;
                    // pbrt names the camera's space.
                    self.named_cs.insert("camera".into(), (inverse, ctm));
                } else {
                    self.option(name, &ty, at, &params)?;
                }
            }
            "MakeNamedMedium" | "MediumInterface" => {
                let mut names = vec![args.string(pos, "a name")?];
                if name == "MediumInterface" {
                    if let Some(Token {
                        kind: Kind::Str(s), ..
                    }) = tokens.get(*pos)
                    {
                        names.push(s.clone());
                        *pos += 1;
                    }
                    if names.iter().all(String::is_empty) {
                        // No medium on either side: what caustic renders.
                        return Ok(());
                    }
                }
                return Err(at.problem(format!(
                    "{name} is not read yet: caustic's pbrt reader has no participating media \
                     (the shapes and lights would render as in vacuum)"
                )));
            }
            "Attribute" => {
                return Err(at.problem(
                    "Attribute (default parameters for later shapes, lights, materials, \
                     textures) is not read: give each parameter on its directive",
                ));
            }
            "Material" | "MakeNamedMaterial" | "NamedMaterial" | "Texture" | "Shape"
            | "LightSource" | "AreaLightSource" | "ObjectBegin" | "ObjectEnd"
            | "ObjectInstance" => {
                self.world_only(at, name)?;
                self.world_directive(name, &args, pos)?;
            }
            other => {
                return Err(at.problem(format!(
                    "unknown directive `{other}`{}",
                    did_you_mean(other, DIRECTIVES.iter().copied(), "`")
                )));
            }
        }
        Ok(())
    }

    /// The directives of the world block.
    fn world_directive(&mut self, name: &str, args: &Args, pos: &mut usize) -> Read<()> {
        let at = &args.at;
        match name {
            "Material" => {
                let (ty, params) = self.named_params(args, pos, "Material", "a material type")?;
                let m = self.material(&ty, &params, at)?;
                self.state.material = Some(m);
            }
            "MakeNamedMaterial" => {
                let (n, params) = self.named_params(args, pos, "MakeNamedMaterial", "a name")?;
                self.named_material(&n, &params, at)?;
            }
            "NamedMaterial" => {
                let n = args.string(pos, "a name")?;
                let m = self.materials.named(&n, at)?;
                self.state.material = Some(m);
            }
            "Texture" => {
                let n = args.string(pos, "a name")?;
                let ty = args.string(pos, "\"float\" or \"spectrum\"")?;
                let class = args.string(pos, "a texture class")?;
                let params =
                    self.params(args, pos, format!("Texture \"{n}\" \"{ty}\" \"{class}\""))?;
                self.texture(&n, &ty, &class, &params, at)?;
            }
            "Shape" => {
                let (ty, params) = self.named_params(args, pos, "Shape", "a shape type")?;
                self.shape(&ty, &params, at)?;
            }
            "LightSource" => {
                let (ty, params) = self.named_params(args, pos, "LightSource", "a light type")?;
                if self.building.is_some() {
                    return Err(
                        at.problem("a light inside ObjectBegin: pbrt-v4 does not instance lights")
                    );
                }
                let light = self.light(&ty, &params, at)?;
                self.lights.push(light);
            }
            "AreaLightSource" => {
                let (ty, params) =
                    self.named_params(args, pos, "AreaLightSource", "an area light type")?;
                self.state.area = Some(self.area_light(&ty, &params, at)?);
            }
            "ObjectBegin" => {
                let n = args.string(pos, "a name")?;
                if let Some((open, _, first)) = &self.building {
                    return Err(at.problem(format!(
                        "ObjectBegin inside ObjectBegin \"{open}\" (at byte {}): object \
                         definitions do not nest",
                        first.offset
                    )));
                }
                if let Some((_, first)) = self.instances.get(&n) {
                    return Err(at.problem(format!(
                        "the object \"{n}\" is defined twice (first at byte {})",
                        first.offset
                    )));
                }
                // ObjectBegin begins an attribute block too.
                self.stack.push(Saved {
                    state: self.state.clone(),
                    site: at.clone(),
                    opened_by: "ObjectBegin",
                });
                self.building = Some((n, Vec::new(), at.clone()));
            }
            "ObjectEnd" => {
                let Some((n, shapes, first)) = self.building.take() else {
                    return Err(at.problem("ObjectEnd without ObjectBegin"));
                };
                match self.stack.pop() {
                    Some(s) if s.opened_by == "ObjectBegin" => self.state = s.state,
                    Some(s) => {
                        return Err(s.site.problem(format!(
                            "this {} is still open at ObjectEnd: blocks must nest",
                            s.opened_by
                        )));
                    }
                    None => unreachable!("ObjectBegin pushed a block"),
                }
                self.instances.insert(n, (Arc::new(shapes), first));
            }
            "ObjectInstance" => {
                let n = args.string(pos, "a name")?;
                if self.building.is_some() {
                    return Err(at.problem(
                        "ObjectInstance inside ObjectBegin: pbrt-v4 does not nest instances",
                    ));
                }
                let Some((definition, _)) = self.instances.get(&n) else {
                    let known: Vec<&str> = self.instances.keys().map(String::as_str).collect();
                    return Err(at.problem(format!(
                        "no object \"{n}\"{} has been defined (ObjectBegin \"{n}\" ... ObjectEnd \
                         defines one, before it is instanced)",
                        did_you_mean(&n, known.iter().copied(), "\"")
                    )));
                };
                let definition = Arc::clone(definition);
                let ctm = self.affine(at)?;
                self.instance(&definition, ctm, at)?;
            }
            _ => unreachable!("only world directives are passed"),
        }
        Ok(())
    }

    /// The parameter list after a directive's positional arguments.
    fn params(&self, args: &Args, pos: &mut usize, owner: String) -> Read<Params> {
        Params::parse(args.tokens, pos, args.file, owner, args.at.clone())
    }

    /// The string that begins the arguments of `directive` (a type or a name, `what` in the
    /// error when it is missing) and the parameters after it, which messages name as
    /// `directive "string"`.
    fn named_params(
        &self,
        args: &Args,
        pos: &mut usize,
        directive: &str,
        what: &str,
    ) -> Read<(String, Params)> {
        let name = args.string(pos, what)?;
        let params = self.params(args, pos, format!("{directive} \"{name}\""))?;
        Ok((name, params))
    }

    /// Refuses a world directive before `WorldBegin`.
    fn world_only(&self, at: &Site, name: &str) -> Read<()> {
        if self.world {
            Ok(())
        } else {
            Err(at.problem(format!(
                "{name} belongs after WorldBegin (before it come the camera and rendering \
                 options)"
            )))
        }
    }

    /// The current transform as an affine map (pbrt allows projective ones, which shapes
    /// cannot take).
    pub fn affine(&self, at: &Site) -> Read<glam::Affine3A> {
        let m = self.state.ctm;
        if m.row(3) != Vec4::new(0.0, 0.0, 0.0, 1.0) || !m.is_finite() {
            return Err(at.problem(
                "the current transform is projective or not finite: a shape or light is placed \
                 by an affine one",
            ));
        }
        Ok(glam::Affine3A::from_mat4(m))
    }

    /// `ctm = ctm · m` (and its inverse `m⁻¹ · ctm⁻¹`), as pbrt's transform directives
    /// compose.
    fn concat(&mut self, m: Mat4, inverse: Mat4) {
        self.state.ctm *= m;
        self.state.inverse = inverse * self.state.inverse;
    }

    /// Sets the current transform and its inverse.
    fn set(&mut self, m: Mat4, inverse: Mat4) {
        self.state.ctm = m;
        self.state.inverse = inverse;
    }

    /// Reads the file an `Include` or `Import` names as if it stood here; an `Import`'s changes
    /// to the graphics state stay inside it (pbrt-v4 imports files whose definitions only are
    /// kept).
    fn include(&mut self, name: &str, at: &Site, depth: usize, import: bool) -> Read<()> {
        if depth + 1 >= MAX_INCLUDE_DEPTH {
            return Err(at.problem(format!(
                "includes nest more than {MAX_INCLUDE_DEPTH} deep: a file that includes itself?"
            )));
        }
        let path = self.sources.resolve(name, at)?;
        let text = self.sources.read_text(&path, at)?;
        self.sources.files.push(Source { path, text });
        let index = (self.sources.files.len() - 1) as u32;
        if import {
            let saved = self.state.clone();
            let open = self.stack.len();
            self.file(index, depth + 1)?;
            if self.stack.len() != open {
                return Err(at.problem("the imported file leaves a block open"));
            }
            self.state = saved;
        } else {
            self.file(index, depth + 1)?;
        }
        Ok(())
    }

    /// The [`Scene`] of everything read.
    fn finish_scene(&mut self, end: &Site) -> Read<Scene> {
        let camera = self.build_camera(end)?;
        let settings = self.settings();
        Ok(Scene {
            camera,
            background: crate::color::Rgb::ZERO,
            lights: std::mem::take(&mut self.lights),
            materials: self.materials.take(),
            objects: std::mem::take(&mut self.objects),
            settings,
            media: Vec::new(),
            camera_medium: None,
            accel: Default::default(),
        })
    }
}

/// Reads a directive's positional arguments.
struct Args<'a> {
    tokens: &'a [Token],
    file: u32,
    /// The directive.
    at: Site,
}

impl Args<'_> {
    /// `message` at the token `at`, or at the directive where there is none (the file ended).
    fn problem_at(&self, at: Option<&Token>, message: String) -> Problem {
        let offset = at.map_or(self.at.offset, |t| t.offset);
        site(self.file, offset, self.at.field.clone()).problem(message)
    }

    /// `n` numbers, bare or in one bracketed list.
    fn numbers(&self, pos: &mut usize, n: usize) -> Read<Vec<f32>> {
        let bracketed = matches!(
            self.tokens.get(*pos),
            Some(Token {
                kind: Kind::Open,
                ..
            })
        );
        if bracketed {
            *pos += 1;
        }
        let mut out = Vec::with_capacity(n);
        while out.len() < n {
            match self.tokens.get(*pos) {
                Some(Token {
                    kind: Kind::Word(w),
                    offset,
                }) if is_number(w) => {
                    let v: f32 = w.parse().expect("is a number");
                    if !v.is_finite() {
                        return Err(site(self.file, *offset, self.at.field.clone())
                            .problem(format!("`{w}` is not a finite number")));
                    }
                    out.push(v);
                    *pos += 1;
                }
                other => {
                    return Err(self.problem_at(
                        other,
                        format!("{} takes {n} numbers, found {}", self.at.field, out.len()),
                    ));
                }
            }
        }
        if bracketed {
            match self.tokens.get(*pos) {
                Some(Token {
                    kind: Kind::Close, ..
                }) => *pos += 1,
                other => {
                    return Err(self.problem_at(
                        other,
                        format!(
                            "{} takes {n} numbers: expected `]` after them",
                            self.at.field
                        ),
                    ));
                }
            }
        }
        Ok(out)
    }

    /// One quoted string (`what` says what it is, for the message).
    fn string(&self, pos: &mut usize, what: &str) -> Read<String> {
        match self.tokens.get(*pos) {
            Some(Token {
                kind: Kind::Str(s), ..
            }) => {
                *pos += 1;
                Ok(s.clone())
            }
            other => Err(self.problem_at(
                other,
                format!("{} takes {what} in quotes here", self.at.field),
            )),
        }
    }

    /// One bare word.
    fn word(&self, pos: &mut usize) -> Read<String> {
        match self.tokens.get(*pos) {
            Some(Token {
                kind: Kind::Word(w),
                ..
            }) => {
                *pos += 1;
                Ok(w.clone())
            }
            other => Err(self.problem_at(other, format!("{} takes a word here", self.at.field))),
        }
    }
}
