//! The scene text as a spanned TOML document, to turn a field path such as
//! `cloth[0].pin[1].vertices` into a line and column and back.

use crate::error::Location;
use std::ops::Range;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// One step of a field path.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Segment<'p> {
    Key(&'p str),
    Index(usize),
}

/// Splits `cloth[0].pin[1].vertices` into keys and indices. Text that is not
/// a well-formed path ends the walk early (the caller falls back to the
/// deepest part that resolved).
fn segments(path: &str) -> Vec<Segment<'_>> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (key, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if !key.is_empty() {
            out.push(Segment::Key(key));
        }
        while let Some(close) = rest.find(']') {
            match rest[1..close].parse() {
                Ok(i) => out.push(Segment::Index(i)),
                Err(_) => return out,
            }
            rest = &rest[close + 1..];
        }
    }
    out
}

/// A parsed scene text with the spans of its keys and values.
pub(crate) struct Document<'a> {
    pub file: &'a str,
    pub text: &'a str,
    pub root: Spanned<DeTable<'a>>,
}

impl<'a> Document<'a> {
    /// Parses the text; a syntax error is returned with its span.
    pub fn parse(file: &'a str, text: &'a str) -> Result<Document<'a>, toml::de::Error> {
        Ok(Document { file, text, root: DeTable::parse(text)? })
    }

    /// Line and column of a byte offset.
    pub fn location(&self, offset: usize) -> Location {
        location(self.file, self.text, offset)
    }

    /// Where `path` is written: the value of its last key when the whole path
    /// exists, else the deepest part of it that does (a section header, a key),
    /// else the start of the file.
    pub fn span_of(&self, path: &str) -> Range<usize> {
        let mut best = 0..0;
        let mut table = Some(self.root.get_ref());
        let mut value: Option<&Spanned<DeValue<'a>>> = None;
        for seg in segments(path) {
            let next = match (seg, table, value) {
                (Segment::Key(k), Some(t), _) => t.get_key_value(k).map(|(key, v)| {
                    best = key.span();
                    v
                }),
                (Segment::Index(i), _, Some(v)) => match v.get_ref() {
                    DeValue::Array(a) => a.get(i),
                    _ => None,
                },
                _ => None,
            };
            let Some(v) = next else { return best };
            best = v.span();
            value = Some(v);
            table = match v.get_ref() {
                DeValue::Table(t) => Some(t),
                _ => None,
            };
        }
        best
    }

    /// The field path of the smallest key or value whose span contains `span`
    /// (empty if none does).
    pub fn path_at(&self, span: &Range<usize>) -> String {
        let mut best: Option<(usize, String)> = None;
        walk(self.root.get_ref(), String::new(), &mut |path, s, _| {
            if s.start <= span.start && span.end <= s.end {
                let len = s.end - s.start;
                if best.as_ref().is_none_or(|(l, _)| len < *l) {
                    best = Some((len, path.to_string()));
                }
            }
        });
        best.map(|b| b.1).unwrap_or_default()
    }

    /// The first float that is NaN or infinite: its path, span and text.
    pub fn first_non_finite(&self) -> Option<(String, Range<usize>, String)> {
        let mut found: Option<(String, Range<usize>, String)> = None;
        walk(self.root.get_ref(), String::new(), &mut |path, span, value| {
            if let Some(DeValue::Float(f)) = value {
                let s = f.as_str();
                let bad = s.contains("nan") || s.contains("inf") || s.parse::<f64>().is_ok_and(|x| !x.is_finite());
                if bad && found.as_ref().is_none_or(|(_, r, _)| span.start < r.start) {
                    found = Some((path.to_string(), span, s.to_string()));
                }
            }
        });
        found
    }
}

/// What [`walk`] calls for every key (value `None`) and value: path, span, value.
type Visit<'v, 'a> = dyn FnMut(&str, Range<usize>, Option<&DeValue<'a>>) + 'v;

/// Calls `f(path, span, value)` for every key and value of the tree.
fn walk<'a>(table: &DeTable<'a>, prefix: String, f: &mut Visit<'_, 'a>) {
    for (key, value) in table.iter() {
        let path = if prefix.is_empty() { key.get_ref().to_string() } else { format!("{prefix}.{}", key.get_ref()) };
        f(&path, key.span(), None);
        walk_value(value, path, f);
    }
}

fn walk_value<'a>(value: &Spanned<DeValue<'a>>, path: String, f: &mut Visit<'_, 'a>) {
    f(&path, value.span(), Some(value.get_ref()));
    match value.get_ref() {
        DeValue::Table(t) => walk(t, path, f),
        DeValue::Array(a) => {
            for (i, e) in a.iter().enumerate() {
                walk_value(e, format!("{path}[{i}]"), f);
            }
        }
        _ => {}
    }
}

/// 1-based line and column (in characters) of a byte offset of `text`.
pub(crate) fn location(file: &str, text: &str, offset: usize) -> Location {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    Location { file: file.to_string(), line, column: Some(column) }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "a = nan\n[[cloth]]\nmass = 1\n[[cloth]]\nmass = -1\n[[cloth.pin]]\nvertices = [1, 2]\n";

    #[test]
    fn paths_resolve_to_the_value_they_name() {
        let d = Document::parse("s.toml", TEXT).unwrap();
        let at = |p: &str| {
            let l = d.location(d.span_of(p).start);
            (l.line, l.column.unwrap())
        };
        assert_eq!(at("cloth[1].mass"), (5, 8));
        assert_eq!(at("cloth[1].pin[0].vertices"), (7, 12));
        assert_eq!(at("cloth[1].pin[0].vertices[1]"), (7, 16));
        // A missing key falls back to the deepest part that exists: the section header.
        assert_eq!(at("cloth[0].density"), (2, 1));
        assert_eq!(at("nothing.here"), (1, 1));
    }

    #[test]
    fn spans_map_back_to_paths() {
        let d = Document::parse("s.toml", TEXT).unwrap();
        let span = d.span_of("cloth[1].pin[0].vertices[1]");
        assert_eq!(d.path_at(&span), "cloth[1].pin[0].vertices[1]");
        let span = d.span_of("cloth[1].mass");
        assert_eq!(d.path_at(&span), "cloth[1].mass");
    }

    #[test]
    fn non_finite_floats_are_found_with_their_place() {
        let d = Document::parse("s.toml", TEXT).unwrap();
        let (path, span, text) = d.first_non_finite().unwrap();
        assert_eq!((path.as_str(), text.as_str()), ("a", "nan"));
        assert_eq!(d.location(span.start).column, Some(5));
        let d = Document::parse("s.toml", "[forces]\ngravity = [0, -inf, 0]\n").unwrap();
        assert_eq!(d.first_non_finite().unwrap().0, "forces.gravity[1]");
        let d = Document::parse("s.toml", "x = 1e400\n").unwrap();
        assert_eq!(d.first_non_finite().unwrap().0, "x");
        assert!(Document::parse("s.toml", "x = 1.5\n").unwrap().first_non_finite().is_none());
    }

    #[test]
    fn columns_count_characters_not_bytes() {
        let l = location("f", "é = 1\nab = ü\n", "é = 1\nab = ".len());
        assert_eq!((l.line, l.column), (2, Some(6)));
    }
}
