//! Where a value sits in a JSON text: the path of the innermost value at a byte offset
//! (to name the field of a parse error) and the line and column of a path (to place an
//! error found after parsing). A small scanner of its own; it stops quietly at the first
//! syntax error, since the parser reports those.

use std::fmt;

/// One step of a path: an object key or an array index.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Step {
    Key(String),
    Index(usize),
}

/// A path into a JSON document, written `cases[0].scene.furnace_sphere.albedo`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct JsonPath(pub Vec<Step>);

impl JsonPath {
    pub fn root() -> Self {
        Self::default()
    }
    pub fn key(&self, key: &str) -> Self {
        let mut p = self.clone();
        p.0.push(Step::Key(key.to_owned()));
        p
    }
    pub fn index(&self, i: usize) -> Self {
        let mut p = self.clone();
        p.0.push(Step::Index(i));
        p
    }
}

impl fmt::Display for JsonPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return write!(f, "(top level)");
        }
        for (i, s) in self.0.iter().enumerate() {
            match s {
                Step::Key(k) if i == 0 => write!(f, "{k}")?,
                Step::Key(k) => write!(f, ".{k}")?,
                Step::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

/// A value's span: from its key (or its first byte) to one past its last byte.
#[derive(Clone, Debug)]
struct Span {
    path: JsonPath,
    start: usize,
    end: usize,
}

/// The spans of every value of a JSON text.
#[derive(Debug)]
pub struct Locator<'a> {
    text: &'a str,
    spans: Vec<Span>,
}

impl<'a> Locator<'a> {
    pub fn new(text: &'a str) -> Self {
        let mut s = Scanner {
            bytes: text.as_bytes(),
            pos: 0,
            spans: Vec::new(),
        };
        s.skip_ws();
        let _ = s.value(JsonPath::root(), None);
        Self {
            text,
            spans: s.spans,
        }
    }

    /// The innermost value (or key) whose span holds `offset`.
    pub fn path_at(&self, offset: usize) -> Option<JsonPath> {
        self.spans
            .iter()
            .filter(|s| s.start <= offset && offset <= s.end)
            .max_by_key(|s| (s.path.0.len(), s.start))
            .map(|s| s.path.clone())
    }

    /// The 1-based line and column where `path` starts (at its key, if it has one).
    pub fn line_of(&self, path: &JsonPath) -> Option<(usize, usize)> {
        let span = self.spans.iter().find(|s| &s.path == path)?;
        Some(self.line_col(span.start))
    }

    /// The longest prefix of `path` present in the text, with its line and column.
    pub fn nearest(&self, path: &JsonPath) -> (usize, usize) {
        let mut p = path.clone();
        loop {
            if let Some(lc) = self.line_of(&p) {
                return lc;
            }
            if p.0.pop().is_none() {
                return (1, 1);
            }
        }
    }

    /// Byte offset of a 1-based line and column as `serde_json` reports them.
    pub fn offset(&self, line: usize, column: usize) -> usize {
        let start: usize = self
            .text
            .split_inclusive('\n')
            .take(line.saturating_sub(1))
            .map(str::len)
            .sum();
        (start + column.saturating_sub(1)).min(self.text.len())
    }

    fn line_col(&self, offset: usize) -> (usize, usize) {
        let before = &self.text.as_bytes()[..offset.min(self.text.len())];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let col = before.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
        (line, col)
    }
}

struct Scanner<'b> {
    bytes: &'b [u8],
    pos: usize,
    spans: Vec<Span>,
}

type Scan = Result<(), ()>;

impl Scanner<'_> {
    fn peek(&self) -> Option<u8> {
        self.bytes.get(self.pos).copied()
    }
    fn skip_ws(&mut self) {
        while matches!(self.peek(), Some(b' ' | b'\t' | b'\n' | b'\r')) {
            self.pos += 1;
        }
    }
    fn expect(&mut self, b: u8) -> Scan {
        self.skip_ws();
        if self.peek() == Some(b) {
            self.pos += 1;
            Ok(())
        } else {
            Err(())
        }
    }

    /// A value at `path`; `key_start` is where its key began.
    fn value(&mut self, path: JsonPath, key_start: Option<usize>) -> Scan {
        self.skip_ws();
        let start = key_start.unwrap_or(self.pos);
        let index = self.spans.len();
        self.spans.push(Span {
            path: path.clone(),
            start,
            end: self.bytes.len(),
        });
        match self.peek().ok_or(())? {
            b'{' => self.object(&path)?,
            b'[' => self.array(&path)?,
            b'"' => {
                self.string()?;
            }
            _ => {
                while matches!(self.peek(), Some(c) if !matches!(c, b',' | b'}' | b']' | b' ' | b'\n' | b'\r' | b'\t'))
                {
                    self.pos += 1;
                }
            }
        }
        self.spans[index].end = self.pos;
        Ok(())
    }

    fn object(&mut self, path: &JsonPath) -> Scan {
        self.pos += 1;
        self.skip_ws();
        if self.peek() == Some(b'}') {
            self.pos += 1;
            return Ok(());
        }
        loop {
            self.skip_ws();
            let key_start = self.pos;
            let key = self.string()?;
            self.expect(b':')?;
            self.value(path.key(&key), Some(key_start))?;
            self.skip_ws();
            match self.peek() {
                Some(b',') => self.pos += 1,
                Some(b'}') => {
                    self.pos += 1;
                    return Ok(());
                }
                _ => return Err(()),
            }
        }
    }

    fn array(&mut self, path: &JsonPath) -> Scan {
        self.pos += 1;
        self.skip_ws();
        if self.peek() == Some(b']') {
            self.pos += 1;
            return Ok(());
        }
        for i in 0.. {
            self.value(path.index(i), None)?;
            self.skip_ws();
            match self.peek() {
                Some(b',') => self.pos += 1,
                Some(b']') => {
                    self.pos += 1;
                    return Ok(());
                }
                _ => return Err(()),
            }
        }
        Ok(())
    }

    /// A string (escapes kept raw except `\"` and `\\`, enough for keys).
    fn string(&mut self) -> Result<String, ()> {
        if self.peek() != Some(b'"') {
            return Err(());
        }
        self.pos += 1;
        let mut out = Vec::new();
        loop {
            match self.peek().ok_or(())? {
                b'"' => {
                    self.pos += 1;
                    return String::from_utf8(out).map_err(|_| ());
                }
                b'\\' => {
                    let next = *self.bytes.get(self.pos + 1).ok_or(())?;
                    out.push(next);
                    self.pos += 2;
                }
                c => {
                    out.push(c);
                    self.pos += 1;
                }
            }
        }
    }
}

/// The byte offset where `text`'s arrays and objects first nest deeper than `max`
/// levels, if they do: a scan of the bytes with no allocation, made before parsing so
/// that neither the parser nor the locator recurses without bound.
pub fn too_deep(text: &str, max: usize) -> Option<usize> {
    let (mut depth, mut in_string, mut escaped) = (0usize, false, false);
    for (i, &b) in text.as_bytes().iter().enumerate() {
        if in_string {
            match b {
                _ if escaped => escaped = false,
                b'\\' => escaped = true,
                b'"' => in_string = false,
                _ => {}
            }
            continue;
        }
        match b {
            b'"' => in_string = true,
            b'[' | b'{' => {
                depth += 1;
                if depth > max {
                    return Some(i);
                }
            }
            b']' | b'}' => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    None
}

/// The byte offset where `text` first holds more than `max` values (counted as the
/// separators and openers outside strings, an upper bound of the values before them), if
/// it does: the locator's memory grows with the values, so they are bounded before it runs.
pub fn too_many_values(text: &str, max: usize) -> Option<usize> {
    let (mut values, mut in_string, mut escaped) = (1usize, false, false);
    for (i, &b) in text.as_bytes().iter().enumerate() {
        if in_string {
            match b {
                _ if escaped => escaped = false,
                b'\\' => escaped = true,
                b'"' => in_string = false,
                _ => {}
            }
            continue;
        }
        match b {
            b'"' => in_string = true,
            b'[' | b'{' | b',' => {
                values += 1;
                if values > max {
                    return Some(i);
                }
            }
            _ => {}
        }
    }
    None
}

/// Reads at most `limit` bytes of UTF-8 text from `path` (a byte order mark is dropped):
/// a larger file, or an endless one such as `/dev/zero`, is refused after `limit + 1`
/// bytes, never read into memory whole.
pub fn read_limited(path: &std::path::Path, limit: u64) -> std::io::Result<String> {
    use std::io::Read;
    let file = std::fs::File::open(path)?;
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("larger than the limit of {}", bytes_text(limit)),
        ));
    }
    let mut text = String::from_utf8(bytes).map_err(|e| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "not UTF-8 text (byte {} is not valid UTF-8)",
                e.utf8_error().valid_up_to()
            ),
        )
    })?;
    if text.starts_with('\u{feff}') {
        text.drain(..'\u{feff}'.len_utf8());
    }
    Ok(text)
}

/// `16 MiB`, `512 KiB` or `100 bytes`.
pub fn bytes_text(n: u64) -> String {
    match n {
        _ if n >= 1 << 20 && n.is_multiple_of(1 << 20) => format!("{} MiB", n >> 20),
        _ if n >= 1 << 10 && n.is_multiple_of(1 << 10) => format!("{} KiB", n >> 10),
        _ => format!("{n} bytes"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str =
        "{\n  \"name\": \"x\",\n  \"cases\": [\n    {\"a\": 1, \"b\": [2, {\"c\": true}]}\n  ]\n}";

    #[test]
    fn paths_and_lines() {
        let l = Locator::new(TEXT);
        let c = JsonPath::root()
            .key("cases")
            .index(0)
            .key("b")
            .index(1)
            .key("c");
        assert_eq!(c.to_string(), "cases[0].b[1].c");
        assert_eq!(l.line_of(&c), Some((4, 24)));
        let off = l.offset(4, 28);
        assert_eq!(l.path_at(off), Some(c));
        assert_eq!(l.line_of(&JsonPath::root().key("name")), Some((2, 3)));
        assert_eq!(l.nearest(&JsonPath::root().key("cases").index(7)), (3, 3));
    }
}
