//! The TOML reader's field helpers: where a value is ([`At`], a dotted field path and its
//! bytes), a table read against the fields it may have ([`Table`], [`Schema`]), and the typed
//! reads of its fields (numbers, vectors, strings, choices, the `type` of a table), each
//! failing with a [`Problem`] that names the field. The reader of the scene (`toml.rs`) and
//! those of its `[materials]` and `[media]` all read with them, so they sit below all three.

use crate::color::Rgb;
use crate::geometry::Vec3;
use crate::io::grouped;
use crate::io::scene::suggest::did_you_mean;
use std::fmt::Display;
use std::ops::{Range, RangeInclusive};
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// Byte range of a key or value in the file.
pub(super) type Span = Range<usize>;

/// A value of the parsed tree, with its span.
pub(super) type Value<'i> = Spanned<DeValue<'i>>;

/// A problem found while reading the tree, before its span is turned into a line and column.
#[derive(Debug)]
pub(super) struct Problem {
    pub(super) span: Span,
    pub(super) field: String,
    pub(super) message: String,
}

/// The result of reading part of the tree.
pub(super) type Read<T> = Result<T, Problem>;

/// Where a value is: its dotted field path and the bytes it came from. For a field that was
/// left out (and took its default) the bytes are those of the table it is missing from.
#[derive(Clone, Debug)]
pub(super) struct At {
    pub(super) field: String,
    pub(super) span: Span,
}

impl At {
    pub(super) fn problem(&self, message: impl Into<String>) -> Problem {
        Problem {
            span: self.span.clone(),
            field: self.field.clone(),
            message: message.into(),
        }
    }
}

/// The dotted path of field `name` of the table at `parent` (`""` for the top level). Names
/// that are not bare TOML keys are quoted, as they would be in the file.
pub(super) fn child(parent: &str, name: &str) -> String {
    let bare = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    let name = if bare {
        name.to_string()
    } else {
        format!("{name:?}")
    };
    if parent.is_empty() {
        name
    } else {
        format!("{parent}.{name}")
    }
}

/// The path of element `index` (0-based) of the array at `parent`.
pub(super) fn element(parent: &str, index: usize) -> String {
    format!("{parent}[{index}]")
}

/// A kind of table: how messages name it and which fields it may have.
pub(super) struct Schema {
    pub(super) name: &'static str,
    pub(super) fields: &'static [&'static str],
}

/// How a value reads in a message: its type, and its text when short.
pub(super) fn describe(value: &DeValue) -> String {
    match value {
        DeValue::String(s) => format!("the string {s:?}"),
        DeValue::Integer(i) => format!("the integer {i}"),
        DeValue::Float(f) => format!("the float {f}"),
        DeValue::Boolean(b) => format!("the boolean {b}"),
        DeValue::Datetime(d) => format!("the date-time {d}"),
        DeValue::Array(a) => match a.len() {
            1 => "an array of 1 element".to_string(),
            n => format!("an array of {n} elements"),
        },
        DeValue::Table(_) => "a table".to_string(),
    }
}

/// `a`, `b` and `c` quoted with `quote` and joined by commas, for lists in messages.
pub(super) fn list<'k>(items: impl IntoIterator<Item = &'k str>, quote: &str) -> String {
    items
        .into_iter()
        .map(|i| format!("{quote}{i}{quote}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A vector as a message shows it, in TOML's notation.
pub(super) fn show_vector(v: Vec3) -> String {
    format!("[{}, {}, {}]", v.x, v.y, v.z)
}

/// A number read from the file, with where it came from so that checks can point at it.
pub(super) struct Num {
    pub(super) value: f32,
    pub(super) at: At,
}

impl Num {
    /// The value if `ok` holds for it; otherwise a problem saying it must be `rule`.
    pub(super) fn check(self, ok: impl FnOnce(f32) -> bool, rule: &str) -> Read<f32> {
        if ok(self.value) {
            Ok(self.value)
        } else {
            Err(self
                .at
                .problem(format!("must be {rule}, found {}", self.value)))
        }
    }
}

/// A 3-vector read from the file, with where it and each of its components came from.
pub(super) struct Vector {
    pub(super) value: Vec3,
    /// Whether the file gave it (rather than it taking its default).
    pub(super) given: bool,
    pub(super) at: At,
    pub(super) components: [At; 3],
}

impl Vector {
    /// The value if `ok` holds for every component; otherwise a problem at the first component
    /// that fails, saying it must be `rule`.
    pub(super) fn check_each(self, ok: impl Fn(f32) -> bool, rule: &str) -> Read<Vec3> {
        for (value, at) in self.value.to_array().into_iter().zip(&self.components) {
            if !ok(value) {
                return Err(at.problem(format!("must be {rule}, found {value}")));
            }
        }
        Ok(self.value)
    }
}

/// A string read from the file, with where it came from.
pub(super) struct Text<'a> {
    pub(super) value: &'a str,
    pub(super) at: At,
}

/// A table of the file being read against its [`Schema`].
pub(super) struct Table<'a, 'i> {
    pub(super) entries: &'a DeTable<'i>,
    /// Dotted path of the table (`""` for the top level).
    pub(super) path: String,
    /// Where the table starts: its `[header]`, the `{` of an inline table, or the key of a
    /// table made by dotted keys. Fields missing from the table are reported here.
    pub(super) span: Span,
    pub(super) schema: &'static Schema,
}

impl<'a, 'i> Table<'a, 'i> {
    /// `entries` read as a `schema`; fails at the first key (in file order) it does not know.
    pub(super) fn from_entries(
        entries: &'a DeTable<'i>,
        path: String,
        span: Span,
        schema: &'static Schema,
    ) -> Read<Self> {
        let table = Self {
            entries,
            path,
            span,
            schema,
        };
        let unknown = entries
            .iter()
            .map(|(key, _)| key)
            .filter(|key| !schema.fields.contains(&key.get_ref().as_ref()))
            .min_by_key(|key| key.span().start);
        if let Some(key) = unknown {
            let name: &str = key.get_ref();
            let mut message = format!(
                "unknown field `{name}`{}; {} takes {}",
                did_you_mean(name, schema.fields.iter().copied(), "`"),
                schema.name,
                list(schema.fields.iter().copied(), "`"),
            );
            if name == "map_scale" {
                message.push_str(" (`map_scale` sets the texel area of a plane's illumination map, so only planes have it)");
            }
            return Err(Problem {
                span: key.span(),
                field: child(&table.path, name),
                message,
            });
        }
        Ok(table)
    }

    /// `entries` for reading the fields of `schema` it has, leaving the others to be checked
    /// by whoever reads them (a plugin's constructor, against its parameter table).
    pub(super) fn unchecked(
        entries: &'a DeTable<'i>,
        path: String,
        span: Span,
        schema: &'static Schema,
    ) -> Self {
        Self {
            entries,
            path,
            span,
            schema,
        }
    }

    /// `value`, which must be a table, read as a `schema`.
    pub(super) fn new(value: &'a Value<'i>, path: String, schema: &'static Schema) -> Read<Self> {
        match value.get_ref() {
            DeValue::Table(entries) => Self::from_entries(entries, path, value.span(), schema),
            other => Err(Problem {
                span: value.span(),
                field: path,
                message: format!(
                    "expected a table ({}), found {}",
                    schema.name,
                    describe(other)
                ),
            }),
        }
    }

    pub(super) fn get(&self, name: &str) -> Option<&'a Value<'i>> {
        debug_assert!(
            self.schema.fields.contains(&name),
            "`{name}` is read but not in the schema of {}",
            self.schema.name
        );
        self.entries.get(name)
    }

    /// Where field `name` is: its value if given, else this table.
    pub(super) fn at(&self, name: &str) -> At {
        At {
            field: child(&self.path, name),
            span: self.get(name).map_or(self.span.clone(), |v| v.span()),
        }
    }

    /// The problem of field `name` missing; `expected` says what it should be.
    pub(super) fn missing(&self, name: &str, expected: &str) -> Problem {
        self.at(name)
            .problem(format!("missing field `{name}`; expected {expected}"))
    }

    /// Field `name` as a finite number; `default` if it is left out, or an error if there is
    /// no default.
    pub(super) fn number(&self, name: &str, default: Option<f32>) -> Read<Num> {
        let at = self.at(name);
        match (self.get(name), default) {
            (Some(v), _) => Ok(Num {
                value: number(v, &at)?,
                at,
            }),
            (None, Some(value)) => Ok(Num { value, at }),
            (None, None) => Err(self.missing(name, "a number")),
        }
    }

    /// Whether field `name` is given.
    pub(super) fn has(&self, name: &str) -> bool {
        self.get(name).is_some()
    }

    /// Field `name`, if given, as a finite number.
    pub(super) fn optional_number(&self, name: &str) -> Read<Option<Num>> {
        match self.get(name) {
            Some(_) => self.number(name, None).map(Some),
            None => Ok(None),
        }
    }

    /// Field `name` as an `[x, y, z]` of finite numbers; `default` if it is left out, or an
    /// error if there is no default.
    pub(super) fn vector(&self, name: &str, default: Option<[f32; 3]>) -> Read<Vector> {
        let at = self.at(name);
        let Some(value) = self.get(name) else {
            let Some(default) = default else {
                return Err(self.missing(name, "[x, y, z], an array of 3 numbers"));
            };
            return Ok(Vector {
                value: Vec3::from_array(default),
                given: false,
                components: [0, 1, 2].map(|i| At {
                    field: element(&at.field, i),
                    span: at.span.clone(),
                }),
                at,
            });
        };
        let items = match value.get_ref() {
            DeValue::Array(items) if items.len() == 3 => items,
            other => {
                return Err(at.problem(format!(
                    "expected [x, y, z], an array of 3 numbers, found {}",
                    describe(other)
                )));
            }
        };
        let components = [0, 1, 2].map(|i| At {
            field: element(&at.field, i),
            span: items[i].span(),
        });
        let mut xyz = [0.0; 3];
        for ((out, item), item_at) in xyz.iter_mut().zip(items.iter()).zip(&components) {
            *out = number(item, item_at)?;
        }
        Ok(Vector {
            value: Vec3::from_array(xyz),
            given: true,
            at,
            components,
        })
    }

    /// Field `name` as a colour: `[r, g, b]`, each component finite and not negative (colours
    /// above 1 are allowed: they are linear, not display, values).
    pub(super) fn color(&self, name: &str, default: [f32; 3]) -> Read<Rgb> {
        self.vector(name, Some(default))?
            .check_each(|c| c >= 0.0, "at least 0 (colours are not negative)")
    }

    /// Field `name` as a whole number in `range`; `default` if it is left out.
    pub(super) fn integer<T>(&self, name: &str, default: T, range: RangeInclusive<T>) -> Read<T>
    where
        T: Copy + Display + Into<i128> + TryFrom<i128>,
    {
        let Some(value) = self.get(name) else {
            return Ok(default);
        };
        let at = self.at(name);
        let (low, high) = ((*range.start()).into(), (*range.end()).into());
        // TOML integers stop at i64::MAX, so a larger bound is no bound as far as users see.
        let rule = if high >= i128::from(i64::MAX) {
            format!("at least {}", grouped(range.start()))
        } else {
            format!(
                "between {} and {}",
                grouped(range.start()),
                grouped(range.end())
            )
        };
        match value.get_ref() {
            DeValue::Integer(i) => {
                let n = i128::from_str_radix(i.as_str(), i.radix()).ok();
                match n.filter(|n| (low..=high).contains(n)).map(T::try_from) {
                    Some(Ok(n)) => Ok(n),
                    _ => {
                        let found = match n {
                            Some(n) if i.radix() == 10 => grouped(n),
                            _ => i.to_string(),
                        };
                        Err(at.problem(format!("must be {rule}, found {found}")))
                    }
                }
            }
            DeValue::Float(f) => {
                let hint = if f.as_str().parse::<f64>().is_ok_and(|x| x.fract() == 0.0) {
                    " (write it without a decimal point)"
                } else {
                    ""
                };
                Err(at.problem(format!(
                    "expected a whole number {rule}, found the float {f}{hint}"
                )))
            }
            other => Err(at.problem(format!(
                "expected a whole number {rule}, found {}",
                describe(other)
            ))),
        }
    }

    /// Field `name` as a boolean; `default` if it is left out.
    pub(super) fn boolean(&self, name: &str, default: bool) -> Read<bool> {
        match self.get(name) {
            None => Ok(default),
            Some(value) => match value.get_ref() {
                DeValue::Boolean(b) => Ok(*b),
                other => Err(self
                    .at(name)
                    .problem(format!("expected true or false, found {}", describe(other)))),
            },
        }
    }

    /// Field `name`, if given, as a string.
    pub(super) fn text(&self, name: &str) -> Read<Option<Text<'a>>> {
        let Some(value) = self.get(name) else {
            return Ok(None);
        };
        let at = self.at(name);
        match value.get_ref() {
            DeValue::String(s) => Ok(Some(Text { value: s, at })),
            other => Err(at.problem(format!("expected a string, found {}", describe(other)))),
        }
    }

    /// Field `name`, if given, as a `schema` table.
    pub(super) fn table(&self, name: &str, schema: &'static Schema) -> Read<Option<Table<'a, 'i>>> {
        self.get(name)
            .map(|value| Table::new(value, child(&self.path, name), schema))
            .transpose()
    }

    /// Field `name` as an array of tables (`[[name]]` sections), each with its path; empty if
    /// it is left out. More than `max` entries is an error at the first one too many.
    pub(super) fn tables(&self, name: &str, max: usize) -> Read<Vec<(String, &'a Value<'i>)>> {
        let Some(value) = self.get(name) else {
            return Ok(Vec::new());
        };
        let path = child(&self.path, name);
        let DeValue::Array(items) = value.get_ref() else {
            let hint = if value.get_ref().is_table() {
                format!(" (write each entry as [[{name}]], with double brackets)")
            } else {
                String::new()
            };
            return Err(self.at(name).problem(format!(
                "expected an array of tables, found {}{hint}",
                describe(value.get_ref())
            )));
        };
        if let Some(extra) = items.get(max) {
            return Err(Problem {
                span: extra.span(),
                field: element(&path, max),
                message: format!(
                    "more than {} [[{name}]], the most a scene may have (the limit of the format)",
                    grouped(max)
                ),
            });
        }
        Ok(items
            .iter()
            .enumerate()
            .map(|(i, item)| (element(&path, i), item))
            .collect())
    }
}

/// `value` as a finite `f32`. TOML integers are numbers too (`fov = 45`).
pub(super) fn number(value: &Value, at: &At) -> Read<f32> {
    // The text as written, for messages: `nan` and `1e400` are clearer than what they parse to.
    let (x, text) = match value.get_ref() {
        DeValue::Float(f) => (f.as_str().parse::<f64>().ok(), f.to_string()),
        DeValue::Integer(i) => (
            i64::from_str_radix(i.as_str(), i.radix())
                .ok()
                .map(|i| i as f64),
            i.to_string(),
        ),
        other => {
            return Err(at.problem(format!("expected a number, found {}", describe(other))));
        }
    };
    match x {
        Some(x) if !x.is_finite() => {
            Err(at.problem(format!("expected a finite number, found {text}")))
        }
        Some(x) if (x as f32).is_finite() => Ok(x as f32),
        _ => Err(at.problem(format!(
            "{text} is too large; numbers must be within ±{:e}",
            f32::MAX
        ))),
    }
}

/// The kind named by the `type` of the table `value` at `path`, one of `kinds`, with the
/// table's entries; `family` (`shape`, `light`) names them in messages.
pub(super) fn tag<'a, 'i, K: Copy>(
    value: &'a Value<'i>,
    path: &str,
    family: &str,
    kinds: &[(&str, K)],
) -> Read<(K, &'a DeTable<'i>)> {
    let names = || kinds.iter().map(|(name, _)| *name);
    let DeValue::Table(entries) = value.get_ref() else {
        return Err(Problem {
            span: value.span(),
            field: path.to_string(),
            message: format!(
                "expected a table (a {family}), found {}",
                describe(value.get_ref())
            ),
        });
    };
    let Some(tag) = entries.get("type") else {
        return Err(Problem {
            span: value.span(),
            field: child(path, "type"),
            message: format!(
                "missing field `type`; expected the kind of {family}, one of {}",
                list(names(), "\"")
            ),
        });
    };
    let at = At {
        field: child(path, "type"),
        span: tag.span(),
    };
    let DeValue::String(name) = tag.get_ref() else {
        return Err(at.problem(format!(
            "expected a string, one of {}, found {}",
            list(names(), "\""),
            describe(tag.get_ref())
        )));
    };
    kinds
        .iter()
        .find(|(n, _)| n == name)
        .map(|&(_, kind)| (kind, entries))
        .ok_or_else(|| {
            at.problem(format!(
                "unknown {family} type {name:?}{}; expected one of {}",
                did_you_mean(name, names(), "\""),
                list(names(), "\"")
            ))
        })
}

/// Field `name` of `t`, a string naming one of `options` (`what` names them in messages);
/// `default` if it is left out.
pub(super) fn choice<T: Copy>(
    t: &Table,
    name: &str,
    what: &str,
    options: &[(&str, T)],
    default: T,
) -> Read<T> {
    let Some(text) = t.text(name)? else {
        return Ok(default);
    };
    options
        .iter()
        .find(|(option, _)| *option == text.value)
        .map(|&(_, value)| value)
        .ok_or_else(|| {
            let names = options.iter().map(|(option, _)| *option);
            text.at.problem(format!(
                "unknown {what} {:?}{}; expected one of {}",
                text.value,
                did_you_mean(text.value, names.clone(), "\""),
                list(names, "\"")
            ))
        })
}
