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
//! The scanner never fails: on malformed text it records what it could. Its memory is bounded:
//! the values form a tree of small fixed-size nodes (paths are rebuilt on demand, field names
//! are stored once), tokens are produced one at a time, and at most
//! [`MAX_LOCATED_VALUES`] values are recorded (later ones are parsed but not located).

use std::collections::HashMap;

use super::error::Location;
use super::limits::MAX_LOCATED_VALUES;

/// How many top-level field names (and scalar values) are kept for kind detection and the
/// schema check; a real file has about twenty.
pub const MAX_TOP_FIELDS: usize = 256;

/// "No node" in the tree links.
const NONE: u32 = u32::MAX;

/// A position stored compactly (saturating at `u32::MAX`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct Pos {
    line: u32,
    col: u32,
}

impl Pos {
    fn from(l: Location) -> Self {
        let c = |x: usize| u32::try_from(x).unwrap_or(u32::MAX);
        Self { line: c(l.line), col: c(l.col) }
    }

    fn location(self) -> Location {
        Location { line: self.line as usize, col: self.col as usize }
    }
}

/// How a node hangs from its parent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Key {
    /// The top-level value.
    Root,
    /// A struct field: `.name` (name id).
    Field(u32),
    /// A list or tuple item: `[i]`.
    Index(u32),
    /// A map entry: `[key]` (key id).
    Entry(u32),
    /// A one-element wrapper whose contents were moved up to its parent.
    Detached,
}

/// One recorded value: its place in the tree and its span (from the field name, or from the
/// value when it has no name, to the end of the value).
#[derive(Debug, Clone, Copy)]
struct Node {
    parent: u32,
    first_child: u32,
    next_sibling: u32,
    key: Key,
    start: Pos,
    end: Pos,
}

/// Field-path ↔ position map of one RON text.
#[derive(Debug, Clone, Default)]
pub struct FieldMap {
    nodes: Vec<Node>,
    names: Vec<String>,
    name_ids: HashMap<String, u32>,
    /// Text and position of the first [`MAX_TOP_FIELDS`] top-level scalar fields.
    top_scalars: Vec<(String, String, Location)>,
    /// Whether values past [`MAX_LOCATED_VALUES`] were left unrecorded.
    pub truncated: bool,
    /// The top-level struct name, if written (`Mission(` …).
    pub struct_name: Option<String>,
    /// Top-level field names, in file order (the first [`MAX_TOP_FIELDS`]).
    pub top_fields: Vec<String>,
}

/// One step of a field path.
#[derive(Debug, PartialEq)]
enum Segment<'a> {
    Field(&'a str),
    Index(u32),
    MapKey(&'a str),
}

/// Splits `stages[1].engines[0].isp_vac_s` into its steps.
fn segments(path: &str) -> Vec<Segment<'_>> {
    let mut out = Vec::new();
    let mut rest = path;
    while !rest.is_empty() {
        if let Some(r) = rest.strip_prefix('[') {
            let close = r.find(']').unwrap_or(r.len());
            let inner = &r[..close];
            out.push(match inner.parse::<u32>() {
                Ok(i) => Segment::Index(i),
                Err(_) => Segment::MapKey(inner),
            });
            rest = r.get(close + 1..).unwrap_or("");
        } else {
            let r = rest.strip_prefix('.').unwrap_or(rest);
            let end = r.find(['.', '[']).unwrap_or(r.len());
            if end > 0 {
                out.push(Segment::Field(&r[..end]));
            }
            rest = &r[end..];
        }
    }
    out
}

impl FieldMap {
    /// Scans `text`.
    pub fn scan(text: &str) -> Self {
        let mut p = Parser::new(text);
        // A top-level struct name: `Mission(`.
        if let (Some(Tok::Ident(name)), Some(Tok::Open('('))) =
            (p.peek_tok(0).copied(), p.peek_tok(1).copied())
        {
            p.map.struct_name = Some(p.text(name).to_string());
        }
        p.value(None, Key::Root, None, 0);
        p.map
    }

    fn children(&self, node: u32) -> impl Iterator<Item = u32> + '_ {
        let first = self.nodes.get(node as usize).map_or(NONE, |n| n.first_child);
        std::iter::successors((first != NONE).then_some(first), |&c| {
            let next = self.nodes[c as usize].next_sibling;
            (next != NONE).then_some(next)
        })
    }

    fn name(&self, id: u32) -> &str {
        self.names.get(id as usize).map_or("", String::as_str)
    }

    /// The deepest node along `path` and whether the whole path was found.
    fn walk(&self, path: &str) -> (Option<u32>, bool) {
        if self.nodes.is_empty() {
            return (None, false);
        }
        let mut at: Option<u32> = None;
        let mut current = 0_u32;
        for seg in segments(path) {
            let found =
                self.children(current).find(|&c| match (self.nodes[c as usize].key, &seg) {
                    (Key::Field(id), Segment::Field(f)) => self.name(id) == *f,
                    (Key::Index(i), Segment::Index(j)) => i == *j,
                    (Key::Entry(id), Segment::MapKey(k)) => self.name(id) == *k,
                    _ => false,
                });
            match found {
                Some(c) => {
                    current = c;
                    at = Some(c);
                }
                None => return (at, false),
            }
        }
        (at, true)
    }

    /// Position of the value at `path`, if that path occurs in the text.
    pub fn location_of(&self, path: &str) -> Option<Location> {
        match self.walk(path) {
            (Some(n), true) => Some(self.nodes[n as usize].start.location()),
            _ => None,
        }
    }

    /// Position of `path`, or of its nearest written ancestor (`a.b[2].c` → `a.b[2]` → `a.b` → `a`).
    pub fn location_or_parent(&self, path: &str) -> Option<Location> {
        self.walk(path).0.map(|n| self.nodes[n as usize].start.location())
    }

    /// The field path of a node.
    fn path_of(&self, node: u32) -> String {
        let mut steps = Vec::new();
        let mut n = node;
        while n != NONE {
            let Some(nd) = self.nodes.get(n as usize) else { break };
            steps.push(nd.key);
            n = nd.parent;
        }
        let mut out = String::new();
        for key in steps.iter().rev() {
            match *key {
                Key::Field(id) => {
                    if !out.is_empty() {
                        out.push('.');
                    }
                    out.push_str(self.name(id));
                }
                Key::Index(i) => out.push_str(&format!("[{i}]")),
                Key::Entry(id) => out.push_str(&format!("[{}]", self.name(id))),
                Key::Root | Key::Detached => {}
            }
        }
        out
    }

    fn depth_of(&self, node: u32) -> usize {
        let mut d = 0;
        let mut n = node;
        while let Some(nd) = self.nodes.get(n as usize) {
            d += 1;
            n = nd.parent;
        }
        d
    }

    /// The innermost field path whose span contains `at` (empty string at the top level).
    pub fn path_at(&self, at: Location) -> String {
        let at = Pos::from(at);
        self.nodes
            .iter()
            .enumerate()
            .filter(|(_, n)| {
                !matches!(n.key, Key::Root | Key::Detached) && n.start <= at && at <= n.end
            })
            .map(|(i, n)| (i as u32, n.start))
            .max_by_key(|&(i, start)| (self.depth_of(i), std::cmp::Reverse(start)))
            .map(|(i, _)| self.path_of(i))
            .unwrap_or_default()
    }

    /// The text of a top-level scalar field (e.g. `schema`), with its position.
    pub fn top_scalar(&self, name: &str) -> Option<(String, Location)> {
        self.top_scalars.iter().find(|(n, _, _)| n == name).map(|(_, t, l)| (t.clone(), *l))
    }

    /// Number of values recorded (at most [`MAX_LOCATED_VALUES`] + 1 with the top level).
    pub fn n_located(&self) -> usize {
        self.nodes.len()
    }

    fn intern(&mut self, name: &str) -> u32 {
        if let Some(&id) = self.name_ids.get(name) {
            return id;
        }
        let id = u32::try_from(self.names.len()).unwrap_or(u32::MAX);
        self.names.push(name.to_string());
        self.name_ids.insert(name.to_string(), id);
        id
    }
}

/// A byte range of the scanned text (tokens do not copy their text).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Span(usize, usize);

#[derive(Debug, Clone, Copy, PartialEq)]
enum Tok {
    Ident(Span),
    /// Any other scalar: number, string or char (the text between the quotes, escapes as
    /// written).
    Scalar(Span),
    Open(char),
    Close(char),
    Comma,
    Colon,
}

type Spanned = (Tok, Location, Location);

/// Produces the tokens of a text one at a time.
struct Lexer<'a> {
    text: &'a str,
    i: usize,
    line: usize,
    col: usize,
}

impl<'a> Lexer<'a> {
    fn new(text: &'a str) -> Self {
        Self { text, i: 0, line: 1, col: 1 }
    }

    fn peek_char(&self, k: usize) -> Option<char> {
        self.text.get(self.i..)?.chars().nth(k)
    }

    /// Advances one character, tracking line and column.
    fn step(&mut self) -> Option<char> {
        let c = self.text.get(self.i..)?.chars().next()?;
        if c == '\n' {
            self.line += 1;
            self.col = 1;
        } else {
            self.col += 1;
        }
        self.i += c.len_utf8();
        Some(c)
    }

    fn here(&self) -> Location {
        Location { line: self.line, col: self.col }
    }

    /// The end position of a token whose last character was just consumed.
    fn last_col(&self) -> Location {
        Location { line: self.line, col: self.col.saturating_sub(1).max(1) }
    }

    fn next_token(&mut self) -> Option<Spanned> {
        loop {
            let c = self.peek_char(0)?;
            let start = self.here();
            if c.is_whitespace() {
                self.step();
            } else if c == '/' && self.peek_char(1) == Some('/') {
                while let Some(ch) = self.peek_char(0) {
                    if ch == '\n' {
                        break;
                    }
                    self.step();
                }
            } else if c == '/' && self.peek_char(1) == Some('*') {
                let mut depth = 0usize;
                while let Some(ch) = self.peek_char(0) {
                    let next = self.peek_char(1);
                    if ch == '/' && next == Some('*') {
                        depth += 1;
                        self.step();
                    } else if ch == '*' && next == Some('/') {
                        depth = depth.saturating_sub(1);
                        self.step();
                        if depth == 0 {
                            self.step();
                            break;
                        }
                    }
                    self.step();
                }
            } else if c == '"' || c == '\'' {
                let quote = c;
                self.step();
                let from = self.i;
                while let Some(ch) = self.peek_char(0) {
                    if ch == quote {
                        break;
                    }
                    if ch == '\\' {
                        self.step();
                    }
                    self.step();
                }
                let to = self.i;
                self.step();
                return Some((Tok::Scalar(Span(from, to)), start, self.here()));
            } else if c == 'r' && matches!(self.peek_char(1), Some('#') | Some('"')) {
                // Raw string r#"..."#.
                self.step();
                let mut hashes = 0;
                while self.peek_char(0) == Some('#') {
                    hashes += 1;
                    self.step();
                }
                self.step(); // opening quote
                let from = self.i;
                let mut to = self.i;
                while let Some(ch) = self.peek_char(0) {
                    if ch == '"' && (1..=hashes).all(|k| self.peek_char(k) == Some('#')) {
                        to = self.i;
                        for _ in 0..=hashes {
                            self.step();
                        }
                        break;
                    }
                    self.step();
                    to = self.i;
                }
                return Some((Tok::Scalar(Span(from, to)), start, self.here()));
            } else if matches!(c, '(' | '[' | '{') {
                self.step();
                return Some((Tok::Open(c), start, start));
            } else if matches!(c, ')' | ']' | '}') {
                self.step();
                return Some((Tok::Close(c), start, start));
            } else if c == ',' {
                self.step();
                return Some((Tok::Comma, start, start));
            } else if c == ':' {
                self.step();
                return Some((Tok::Colon, start, start));
            } else if c.is_alphabetic() || c == '_' {
                let from = self.i;
                while let Some(ch) = self.peek_char(0) {
                    if !(ch.is_alphanumeric() || ch == '_') {
                        break;
                    }
                    self.step();
                }
                return Some((Tok::Ident(Span(from, self.i)), start, self.last_col()));
            } else {
                // Numbers and anything else up to a delimiter.
                let from = self.i;
                while let Some(ch) = self.peek_char(0) {
                    if ch.is_whitespace()
                        || matches!(ch, '(' | ')' | '[' | ']' | '{' | '}' | ',' | ':' | '/')
                    {
                        break;
                    }
                    self.step();
                }
                if self.i == from {
                    self.step();
                    continue;
                }
                return Some((Tok::Scalar(Span(from, self.i)), start, self.last_col()));
            }
        }
    }
}

struct Parser<'a> {
    lexer: Lexer<'a>,
    /// Tokens read ahead (at most two).
    ahead: std::collections::VecDeque<Spanned>,
    /// End of the last consumed token.
    last_end: Location,
    /// Tokens consumed so far.
    consumed: usize,
    map: FieldMap,
}

/// Deepest nesting the locator follows (deeper text is skipped, not an error).
const MAX_DEPTH: usize = 64;

impl<'a> Parser<'a> {
    fn new(text: &'a str) -> Self {
        Self {
            lexer: Lexer::new(text),
            ahead: std::collections::VecDeque::new(),
            last_end: Location { line: 1, col: 1 },
            consumed: 0,
            map: FieldMap::default(),
        }
    }

    fn fill(&mut self, k: usize) {
        while self.ahead.len() <= k {
            match self.lexer.next_token() {
                Some(t) => self.ahead.push_back(t),
                None => break,
            }
        }
    }

    fn peek(&mut self, k: usize) -> Option<&Spanned> {
        self.fill(k);
        self.ahead.get(k)
    }

    /// The text of a token.
    fn text(&self, sp: Span) -> &'a str {
        let text: &'a str = self.lexer.text;
        text.get(sp.0..sp.1).unwrap_or("")
    }

    fn peek_tok(&mut self, k: usize) -> Option<&Tok> {
        self.peek(k).map(|t| &t.0)
    }

    fn bump(&mut self) -> Option<Spanned> {
        self.fill(0);
        let t = self.ahead.pop_front()?;
        self.last_end = t.2;
        self.consumed += 1;
        Some(t)
    }

    /// Records a node under `parent` (after `prev`, its previous sibling), unless the
    /// parent is unrecorded or the cap is reached.
    fn record(
        &mut self,
        parent: Option<u32>,
        prev: Option<u32>,
        key: Key,
        start: Location,
    ) -> Option<u32> {
        let root = matches!(key, Key::Root);
        if !root && parent.is_none() {
            return None;
        }
        if self.map.nodes.len() > MAX_LOCATED_VALUES {
            self.map.truncated = true;
            return None;
        }
        let id = u32::try_from(self.map.nodes.len()).ok()?;
        let p = Pos::from(start);
        self.map.nodes.push(Node {
            parent: parent.unwrap_or(NONE),
            first_child: NONE,
            next_sibling: NONE,
            key,
            start: p,
            end: p,
        });
        match (parent, prev) {
            (_, Some(prev)) => self.map.nodes[prev as usize].next_sibling = id,
            (Some(parent), None) => self.map.nodes[parent as usize].first_child = id,
            (None, None) => {}
        }
        Some(id)
    }

    /// Parses one value as a child `key` of `parent` (after sibling `prev`), starting at
    /// `key_at` when it has a name; returns the recorded node, if any, and its scalar text.
    fn value(
        &mut self,
        parent: Option<u32>,
        key: Key,
        prev: Option<u32>,
        depth: usize,
    ) -> (Option<u32>, Option<Span>) {
        self.value_at(parent, key, prev, None, depth)
    }

    fn value_at(
        &mut self,
        parent: Option<u32>,
        key: Key,
        prev: Option<u32>,
        key_at: Option<Location>,
        depth: usize,
    ) -> (Option<u32>, Option<Span>) {
        let Some((tok, start, _)) = self.peek(0).copied() else { return (None, None) };
        if matches!(tok, Tok::Close(_) | Tok::Comma | Tok::Colon) {
            // Malformed: let the caller skip it.
            return (None, None);
        }
        let node = self.record(parent, prev, key, key_at.unwrap_or(start));
        let mut scalar = None;
        match tok {
            Tok::Ident(name) => {
                self.bump();
                if self.peek_tok(0) == Some(&Tok::Open('(')) {
                    self.bump();
                    self.body(node, ')', depth);
                } else {
                    scalar = Some(name);
                }
            }
            Tok::Scalar(s) => {
                self.bump();
                scalar = Some(s);
            }
            Tok::Open(c) => {
                self.bump();
                let close = match c {
                    '(' => ')',
                    '[' => ']',
                    _ => '}',
                };
                self.body(node, close, depth);
            }
            Tok::Close(_) | Tok::Comma | Tok::Colon => {}
        }
        if let Some(n) = node {
            self.map.nodes[n as usize].end = Pos::from(self.last_end);
        }
        (node, scalar)
    }

    /// Parses the items of a `(`…`)`, `[`…`]` or `{`…`}` body whose opener was consumed.
    fn body(&mut self, node: Option<u32>, close: char, depth: usize) {
        if depth > MAX_DEPTH {
            self.skip_to(close);
            return;
        }
        let mut index: u32 = 0;
        let mut prev: Option<u32> = None;
        let mut only_unnamed: Option<u32> = None;
        let mut n_items = 0usize;
        let mut first_named = false;
        loop {
            match self.peek_tok(0) {
                None => break,
                Some(Tok::Close(_)) => {
                    self.bump();
                    break;
                }
                Some(Tok::Comma) => {
                    self.bump();
                    continue;
                }
                _ => {}
            }
            let key = match (self.peek_tok(0).copied(), self.peek_tok(1).copied()) {
                (Some(Tok::Ident(k)), Some(Tok::Colon)) if close != ']' => {
                    let (_, loc, _) =
                        self.bump().unwrap_or((Tok::Comma, self.last_end, self.last_end));
                    self.bump();
                    Some((k, loc))
                }
                (Some(Tok::Scalar(k)), Some(Tok::Colon)) if close == '}' => {
                    let (_, loc, _) =
                        self.bump().unwrap_or((Tok::Comma, self.last_end, self.last_end));
                    self.bump();
                    Some((k, loc))
                }
                _ => None,
            };
            let child_key = match key {
                Some((k, _)) if close == '}' => Key::Entry(self.map.intern(self.text(k))),
                Some((k, _)) => Key::Field(self.map.intern(self.text(k))),
                None => Key::Index(index),
            };
            let before = self.consumed;
            let (child, scalar) =
                self.value_at(node, child_key, prev, key.as_ref().map(|(_, l)| *l), depth + 1);
            if self.consumed == before {
                // Could not parse a value here: skip one token to make progress.
                self.bump();
            }
            if depth == 0
                && close == ')'
                && let Some((k, loc)) = key
                && self.map.top_fields.len() < MAX_TOP_FIELDS
            {
                let name = self.text(k);
                self.map.top_fields.push(name.to_string());
                if let Some(text) = scalar
                    && !self.map.top_scalars.iter().any(|(n, _, _)| n == name)
                {
                    let text = self.text(text).to_string();
                    self.map.top_scalars.push((name.to_string(), text, loc));
                }
            }
            if child.is_some() {
                prev = child;
            }
            if n_items == 0 {
                first_named = key.is_some();
                only_unnamed = child;
            }
            n_items += 1;
            index = index.saturating_add(1);
        }
        // A parenthesised positional body with exactly one element (`Some(x)`, `G0(4.0)`)
        // takes the parent path; one-element lists keep their `[0]`.
        if close == ')'
            && n_items == 1
            && !first_named
            && let (Some(parent), Some(child)) = (node, only_unnamed)
        {
            self.lift(parent, child);
        }
    }

    /// Moves the children of the single item `child` up to `parent` and detaches `child`.
    fn lift(&mut self, parent: u32, child: u32) {
        let grand = self.map.nodes[child as usize].first_child;
        self.map.nodes[parent as usize].first_child = grand;
        let mut g = grand;
        while g != NONE {
            self.map.nodes[g as usize].parent = parent;
            g = self.map.nodes[g as usize].next_sibling;
        }
        let c = &mut self.map.nodes[child as usize];
        c.key = Key::Detached;
        c.first_child = NONE;
        c.parent = NONE;
    }

    fn skip_to(&mut self, close: char) {
        let mut depth = 0usize;
        while let Some((t, _, _)) = self.bump() {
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
