//! A field locator for RON text: maps every field path (`stages[1].engines[0].isp_vac_s`) to
//! its line and column, and a parser position back to the innermost field path.
//!
//! `ron` reports a position for syntax and type errors but no field path, and cannot report a
//! position for values rejected later by validation. This module scans the same text with a
//! small tolerant tokenizer (strings, raw strings, characters, nested block comments and line
//! comments are skipped correctly) and records the span of every value under the path the
//! configuration layer uses in its messages:
//!
//! - struct fields append `.name` (`initial_state: OnPad(vertical_rise_s: 5.0)` gives
//!   `initial_state.vertical_rise_s`: enum variant names are not part of the path);
//! - list and multi-element tuple items append `[i]`;
//! - a one-element parenthesised body (`Some(x)`, `G0(4.0)`) keeps the path of its parent.
//!
//! The scanner never fails: on malformed text it records what it could.

use super::error::Location;

/// One recorded value: its field path and its span (from the field name, or from the value when
/// it has no name, to the end of the value).
#[derive(Debug, Clone)]
struct Entry {
    path: String,
    start: Location,
    end: Location,
    /// The text of a scalar value (number, string, bare identifier).
    scalar: Option<String>,
}

/// Field-path ↔ position map of one RON text.
#[derive(Debug, Clone, Default)]
pub struct FieldMap {
    entries: Vec<Entry>,
    /// The top-level struct name, if written (`Mission(` …).
    pub struct_name: Option<String>,
    /// Top-level field names, in file order.
    pub top_fields: Vec<String>,
}

impl FieldMap {
    /// Scans `text`.
    pub fn scan(text: &str) -> Self {
        let tokens = tokenize(text);
        let mut p = Parser { tokens: &tokens, pos: 0, map: FieldMap::default() };
        // A top-level struct name: `Mission(`.
        if let (Some(Tok::Ident(name)), Some(Tok::Open('('))) =
            (p.peek_tok(0).cloned(), p.peek_tok(1).cloned())
        {
            p.map.struct_name = Some(name);
        }
        p.value(String::new(), 0);
        p.map
    }

    /// Position of the value at `path`, if that path occurs in the text.
    pub fn location_of(&self, path: &str) -> Option<Location> {
        self.entries.iter().find(|e| e.path == path).map(|e| e.start)
    }

    /// Position of `path`, or of its nearest written ancestor (`a.b[2].c` → `a.b[2]` → `a.b` → `a`).
    pub fn location_or_parent(&self, path: &str) -> Option<Location> {
        let mut p = path;
        loop {
            if let Some(l) = self.location_of(p) {
                return Some(l);
            }
            let cut = p.rfind(['.', '['])?;
            p = &p[..cut];
        }
    }

    /// The innermost field path whose span contains `at` (empty string at the top level).
    pub fn path_at(&self, at: Location) -> String {
        self.entries
            .iter()
            .filter(|e| e.start <= at && at <= e.end && !e.path.is_empty())
            .max_by_key(|e| (e.path.len(), std::cmp::Reverse(e.start)))
            .map(|e| e.path.clone())
            .unwrap_or_default()
    }

    /// The text of a top-level scalar field (e.g. `schema`), with its position.
    pub fn top_scalar(&self, name: &str) -> Option<(String, Location)> {
        self.entries
            .iter()
            .find(|e| e.path == name)
            .and_then(|e| e.scalar.clone().map(|s| (s, e.start)))
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Ident(String),
    /// Any other scalar: number, string, char.
    Scalar(String),
    Open(char),
    Close(char),
    Comma,
    Colon,
}

type Spanned = (Tok, Location, Location);

fn tokenize(text: &str) -> Vec<Spanned> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    let mut line = 1;
    let mut col = 1;
    // Advance one character, tracking line and column.
    let step = |i: &mut usize, line: &mut usize, col: &mut usize| {
        if chars.get(*i) == Some(&'\n') {
            *line += 1;
            *col = 1;
        } else {
            *col += 1;
        }
        *i += 1;
    };
    while i < chars.len() {
        let c = chars[i];
        let start = Location { line, col };
        if c.is_whitespace() {
            step(&mut i, &mut line, &mut col);
        } else if c == '/' && chars.get(i + 1) == Some(&'/') {
            while i < chars.len() && chars[i] != '\n' {
                step(&mut i, &mut line, &mut col);
            }
        } else if c == '/' && chars.get(i + 1) == Some(&'*') {
            let mut depth = 0usize;
            while i < chars.len() {
                if chars[i] == '/' && chars.get(i + 1) == Some(&'*') {
                    depth += 1;
                    step(&mut i, &mut line, &mut col);
                } else if chars[i] == '*' && chars.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    step(&mut i, &mut line, &mut col);
                    if depth == 0 {
                        step(&mut i, &mut line, &mut col);
                        break;
                    }
                }
                step(&mut i, &mut line, &mut col);
            }
        } else if c == '"' || c == '\'' {
            let quote = c;
            let mut s = String::new();
            step(&mut i, &mut line, &mut col);
            while i < chars.len() && chars[i] != quote {
                if chars[i] == '\\' {
                    step(&mut i, &mut line, &mut col);
                }
                if let Some(&ch) = chars.get(i) {
                    s.push(ch);
                }
                step(&mut i, &mut line, &mut col);
            }
            step(&mut i, &mut line, &mut col);
            out.push((Tok::Scalar(s), start, Location { line, col }));
        } else if c == 'r' && matches!(chars.get(i + 1), Some('#') | Some('"')) {
            // Raw string r#"..."#.
            step(&mut i, &mut line, &mut col);
            let mut hashes = 0;
            while chars.get(i) == Some(&'#') {
                hashes += 1;
                step(&mut i, &mut line, &mut col);
            }
            step(&mut i, &mut line, &mut col); // opening quote
            let mut s = String::new();
            while i < chars.len() {
                if chars[i] == '"' && (1..=hashes).all(|k| chars.get(i + k) == Some(&'#')) {
                    for _ in 0..=hashes {
                        step(&mut i, &mut line, &mut col);
                    }
                    break;
                }
                s.push(chars[i]);
                step(&mut i, &mut line, &mut col);
            }
            out.push((Tok::Scalar(s), start, Location { line, col }));
        } else if matches!(c, '(' | '[' | '{') {
            step(&mut i, &mut line, &mut col);
            out.push((Tok::Open(c), start, start));
        } else if matches!(c, ')' | ']' | '}') {
            step(&mut i, &mut line, &mut col);
            out.push((Tok::Close(c), start, start));
        } else if c == ',' {
            step(&mut i, &mut line, &mut col);
            out.push((Tok::Comma, start, start));
        } else if c == ':' {
            step(&mut i, &mut line, &mut col);
            out.push((Tok::Colon, start, start));
        } else if c.is_alphabetic() || c == '_' {
            let mut s = String::new();
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                s.push(chars[i]);
                step(&mut i, &mut line, &mut col);
            }
            let end = Location { line, col: col - 1 };
            out.push((Tok::Ident(s), start, end));
        } else {
            // Numbers and anything else up to a delimiter.
            let mut s = String::new();
            while i < chars.len()
                && !chars[i].is_whitespace()
                && !matches!(chars[i], '(' | ')' | '[' | ']' | '{' | '}' | ',' | ':' | '/')
            {
                s.push(chars[i]);
                step(&mut i, &mut line, &mut col);
            }
            if s.is_empty() {
                step(&mut i, &mut line, &mut col);
                continue;
            }
            let end = Location { line, col: col - 1 };
            out.push((Tok::Scalar(s), start, end));
        }
    }
    out
}

struct Parser<'a> {
    tokens: &'a [Spanned],
    pos: usize,
    map: FieldMap,
}

/// Deepest nesting the locator follows (deeper text is skipped, not an error).
const MAX_DEPTH: usize = 64;

impl Parser<'_> {
    fn peek_tok(&self, k: usize) -> Option<&Tok> {
        self.tokens.get(self.pos + k).map(|t| &t.0)
    }

    fn last_end(&self) -> Location {
        self.pos
            .checked_sub(1)
            .and_then(|p| self.tokens.get(p))
            .map(|t| t.2)
            .unwrap_or(Location { line: 1, col: 1 })
    }

    /// Parses one value at `path`, records it, returns its scalar text if it is a scalar.
    fn value(&mut self, path: String, depth: usize) -> Option<String> {
        let (tok, start, end) = self.tokens.get(self.pos).cloned()?;
        let mut scalar = None;
        match tok {
            Tok::Ident(name) => {
                self.pos += 1;
                if self.peek_tok(0) == Some(&Tok::Open('(')) {
                    self.pos += 1;
                    self.body(&path, ')', depth);
                } else {
                    scalar = Some(name);
                }
            }
            Tok::Scalar(s) => {
                self.pos += 1;
                scalar = Some(s);
            }
            Tok::Open(c) => {
                self.pos += 1;
                let close = match c {
                    '(' => ')',
                    '[' => ']',
                    _ => '}',
                };
                self.body(&path, close, depth);
            }
            Tok::Close(_) | Tok::Comma | Tok::Colon => {
                // Malformed: let the caller skip it.
                return None;
            }
        }
        let stop = if scalar.is_some() { end } else { self.last_end() };
        self.map.entries.push(Entry { path, start, end: stop, scalar: scalar.clone() });
        scalar
    }

    /// Parses the items of a `(`…`)`, `[`…`]` or `{`…`}` body whose opener was consumed.
    fn body(&mut self, path: &str, close: char, depth: usize) {
        if depth > MAX_DEPTH {
            self.skip_to(close);
            return;
        }
        // First pass over the items to know whether a positional body has one element.
        let mut items: Vec<(Option<(String, Location)>, usize)> = Vec::new();
        let mut index = 0;
        loop {
            match self.peek_tok(0) {
                None => return,
                Some(Tok::Close(_)) => {
                    self.pos += 1;
                    break;
                }
                Some(Tok::Comma) => {
                    self.pos += 1;
                    continue;
                }
                _ => {}
            }
            let key = match (self.peek_tok(0).cloned(), self.peek_tok(1)) {
                (Some(Tok::Ident(k)), Some(Tok::Colon)) if close != ']' => {
                    let loc = self.tokens[self.pos].1;
                    self.pos += 2;
                    Some((k, loc))
                }
                (Some(Tok::Scalar(k)), Some(Tok::Colon)) if close == '}' => {
                    let loc = self.tokens[self.pos].1;
                    self.pos += 2;
                    Some((k, loc))
                }
                _ => None,
            };
            let child = match &key {
                Some((k, _)) if close == '}' => format!("{path}[{k}]"),
                Some((k, _)) => {
                    if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    }
                }
                None => format!("{path}[{index}]"),
            };
            let before = self.pos;
            let n_before = self.map.entries.len();
            self.value(child, depth + 1);
            if self.pos == before {
                // Could not parse a value here: skip one token to make progress.
                self.pos += 1;
            }
            if depth == 0
                && close == ')'
                && let Some((k, _)) = &key
            {
                self.map.top_fields.push(k.clone());
            }
            // A named field's span starts at its name.
            if let Some((_, loc)) = &key
                && let Some(e) = self.map.entries.get_mut(n_before..).and_then(|s| s.last_mut())
            {
                e.start = *loc;
            }
            items.push((key, n_before));
            index += 1;
        }
        // A parenthesised positional body with exactly one element (`Some(x)`, `G0(4.0)`) takes
        // the parent path; one-element lists keep their `[0]`.
        if close == ')' && items.len() == 1 && items[0].0.is_none() {
            let from = items[0].1;
            let old = format!("{path}[0]");
            for e in &mut self.map.entries[from..] {
                if let Some(rest) = e.path.strip_prefix(&old) {
                    e.path = format!("{path}{rest}");
                }
            }
        }
    }

    fn skip_to(&mut self, close: char) {
        let mut depth = 0usize;
        while let Some(t) = self.peek_tok(0).cloned() {
            self.pos += 1;
            match t {
                Tok::Open(_) => depth += 1,
                Tok::Close(c) if depth == 0 && c == close => return,
                Tok::Close(_) => depth = depth.saturating_sub(1),
                _ => {}
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = r#"Vehicle( // a comment with ( and "
    schema: 1,
    name: "a (b) \" c",
    stages: [
        (
            dry_mass_kg: 10.0,
            engines: [(isp_vac_s: 300.0), (isp_vac_s: -3.0)],
        ),
    ],
    /* nested /* block */ comment */
    init: OnPad(vertical_rise_s: 5.0),
    r_eci_m: (1.0, 2.0, 3.0),
    limit: Some(G0(4.0)),
)"#;

    #[test]
    fn paths_and_positions() {
        let m = FieldMap::scan(TEXT);
        assert_eq!(m.struct_name.as_deref(), Some("Vehicle"));
        assert_eq!(m.top_scalar("schema").map(|s| s.0), Some("1".to_string()));
        let loc = m.location_of("stages[0].engines[1].isp_vac_s").expect("found");
        assert_eq!(loc, Location { line: 7, col: 44 });
        assert!(m.location_of("init.vertical_rise_s").is_some());
        assert!(m.location_of("r_eci_m[2]").is_some());
        assert!(m.location_of("limit").is_some());
        assert_eq!(m.top_fields, ["schema", "name", "stages", "init", "r_eci_m", "limit"]);
        assert_eq!(m.path_at(Location { line: 6, col: 28 }), "stages[0].dry_mass_kg");
        assert_eq!(m.location_or_parent("stages[0].missing").map(|l| l.line), Some(5));
    }

    #[test]
    fn malformed_text_does_not_panic() {
        for t in ["(", ")", "(a: [1, (b: ", "r#\"x", "/* x", "'", "(a: b: c,,,)", "]]]"] {
            let _ = FieldMap::scan(t);
        }
    }
}
