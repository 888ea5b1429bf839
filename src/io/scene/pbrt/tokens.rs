//! pbrt's lexical layer: a file's text cut into tokens, each with the byte it starts at.
//!
//! pbrt-v4's scene format has four kinds of token (its `Tokenizer`): a quoted string (with
//! the escapes `\n`, `\t`, `\\`, `\"` and the others of C), a bracket `[` or `]`, and a bare
//! word — a directive name, a number or `true`/`false`. `#` starts a comment to the end of the
//! line. Everything else is white space.

use crate::plugin::Site;

/// The kind of a token.
#[derive(Clone, Debug, PartialEq)]
pub enum Kind {
    /// A quoted string, its escapes resolved.
    Str(String),
    /// `[`.
    Open,
    /// `]`.
    Close,
    /// A bare word: a directive, a number, `true` or `false`.
    Word(String),
}

/// A token and where it starts.
#[derive(Clone, Debug, PartialEq)]
pub struct Token {
    /// What it is.
    pub kind: Kind,
    /// Byte offset of its first character in the file.
    pub offset: usize,
}

/// A token that cannot be read, and where.
#[derive(Clone, Debug, PartialEq)]
pub struct LexError {
    /// Byte offset of the problem.
    pub offset: usize,
    /// What is wrong.
    pub message: String,
}

/// Every token of `text`, in order; the first malformed one (an unterminated string, an
/// unknown escape) is an error at its place.
pub fn tokenize(text: &str) -> Result<Vec<Token>, LexError> {
    let bytes = text.as_bytes();
    let mut tokens = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        match c {
            b' ' | b'\t' | b'\n' | b'\r' | b'\x0c' | b'\x0b' => i += 1,
            b'#' => {
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
            }
            b'[' => {
                tokens.push(Token {
                    kind: Kind::Open,
                    offset: i,
                });
                i += 1;
            }
            b']' => {
                tokens.push(Token {
                    kind: Kind::Close,
                    offset: i,
                });
                i += 1;
            }
            b'"' => {
                let (s, end) = string(text, i)?;
                tokens.push(Token {
                    kind: Kind::Str(s),
                    offset: i,
                });
                i = end;
            }
            _ => {
                let start = i;
                while i < bytes.len()
                    && !matches!(
                        bytes[i],
                        b' ' | b'\t'
                            | b'\n'
                            | b'\r'
                            | b'\x0c'
                            | b'\x0b'
                            | b'"'
                            | b'['
                            | b']'
                            | b'#'
                    )
                {
                    i += 1;
                }
                tokens.push(Token {
                    kind: Kind::Word(text[start..i].to_string()),
                    offset: start,
                });
            }
        }
    }
    Ok(tokens)
}

/// The quoted string starting at byte `start` (a `"`), and the byte after its closing quote.
fn string(text: &str, start: usize) -> Result<(String, usize), LexError> {
    let mut out = String::new();
    let mut chars = text[start + 1..].char_indices();
    while let Some((k, c)) = chars.next() {
        let at = start + 1 + k;
        match c {
            '"' => return Ok((out, at + 1)),
            '\n' => {
                return Err(LexError {
                    offset: start,
                    message: "this string runs to the end of the line: close it with `\"`".into(),
                });
            }
            '\\' => {
                let Some((_, e)) = chars.next() else {
                    break;
                };
                out.push(match e {
                    'b' => '\u{8}',
                    'f' => '\u{c}',
                    'n' => '\n',
                    'r' => '\r',
                    't' => '\t',
                    '\\' => '\\',
                    '\'' => '\'',
                    '"' => '"',
                    other => {
                        return Err(LexError {
                            offset: at,
                            message: format!(
                                "unknown escape `\\{other}` in a string (pbrt knows \\b \\f \\n \
                                 \\r \\t \\\\ \\' \\\")"
                            ),
                        });
                    }
                });
            }
            c => out.push(c),
        }
    }
    Err(LexError {
        offset: start,
        message: "this string is not closed: it runs to the end of the file".into(),
    })
}

/// A token's place in file `file`, named `field` in messages.
pub fn site(file: u32, offset: usize, field: impl Into<String>) -> Site {
    Site {
        file,
        offset,
        field: field.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> Vec<Kind> {
        tokenize(text)
            .unwrap()
            .into_iter()
            .map(|t| t.kind)
            .collect()
    }

    #[test]
    fn words_strings_brackets_and_comments() {
        assert_eq!(
            kinds("Shape \"sphere\" # a comment [ \"ignored\"\n \"float radius\" [2.5]"),
            vec![
                Kind::Word("Shape".into()),
                Kind::Str("sphere".into()),
                Kind::Str("float radius".into()),
                Kind::Open,
                Kind::Word("2.5".into()),
                Kind::Close,
            ]
        );
        // Brackets and quotes end a word without white space.
        assert_eq!(
            kinds("[1 2]\"a\"x"),
            vec![
                Kind::Open,
                Kind::Word("1".into()),
                Kind::Word("2".into()),
                Kind::Close,
                Kind::Str("a".into()),
                Kind::Word("x".into()),
            ]
        );
    }

    #[test]
    fn offsets_are_where_each_token_starts() {
        let t = tokenize("  Scale\n\"x\" ]").unwrap();
        assert_eq!(
            t.iter().map(|t| t.offset).collect::<Vec<_>>(),
            vec![2, 8, 12]
        );
    }

    #[test]
    fn escapes_resolve_and_bad_strings_are_located() {
        assert_eq!(kinds(r#""a\"b\\c\n""#), vec![Kind::Str("a\"b\\c\n".into())]);
        let e = tokenize("Shape \"sph").unwrap_err();
        assert_eq!(e.offset, 6);
        assert!(e.message.contains("not closed"), "{}", e.message);
        let e = tokenize("\"ab\ncd\"").unwrap_err();
        assert_eq!(e.offset, 0);
        let e = tokenize(r#"  "a\qb""#).unwrap_err();
        assert_eq!(e.offset, 4);
        assert!(e.message.contains("\\q"), "{}", e.message);
        // A backslash at the very end is an unterminated string, not a panic.
        assert!(tokenize("\"\\").is_err());
    }
}
