//! The XML reading the standards' files share (modelDescription.xml, and SSP's .ssd,
//! .ssv and .ssm): elements one by one with the line each starts on, and their
//! attributes read by the XML Schema's rules, so every error names the line.

use crate::{Error, Result};
use quick_xml::events::{BytesStart, Event};
use std::collections::HashMap;

/// An error at a line of the file being read (the caller prefixes the file's name).
pub fn at(line: usize, message: impl std::fmt::Display) -> Error {
    Error::new(format!(":{line}: {message}"))
}

/// What the reader meets next.
pub enum Node {
    /// An element opens (`empty`: it also closes, `<a/>`).
    Open { attributes: Attributes, empty: bool },
    /// The innermost open element closes.
    Close,
}

/// Elements in document order, each with its line; text, comments and processing
/// instructions are skipped.
pub struct Reader<'a> {
    text: &'a str,
    reader: quick_xml::Reader<&'a [u8]>,
    line: usize,
    counted: usize,
    /// Names by their local part (`ssd:System` is `System`), for namespaced formats.
    local_names: bool,
}

impl<'a> Reader<'a> {
    pub fn new(text: &'a str) -> Reader<'a> {
        let mut reader = quick_xml::Reader::from_reader(text.as_bytes());
        reader.config_mut().trim_text(true);
        Reader { text, reader, line: 1, counted: 0, local_names: false }
    }

    /// The line the reader is at.
    pub fn line(&self) -> usize {
        self.line
    }

    pub fn next_node(&mut self) -> Result<Option<Node>> {
        loop {
            let event_start = self.position();
            self.line += self.newlines(self.counted, event_start);
            self.counted = event_start;
            let event = self.reader.read_event().map_err(|e| at(self.line, format!("malformed XML: {e}")))?;
            // The line of the element's '<' (past this event's leading whitespace).
            let here = self.line
                + self.text.as_bytes()[self.counted..self.position()]
                    .iter()
                    .take_while(|b| b.is_ascii_whitespace())
                    .filter(|&&b| b == b'\n')
                    .count();
            return Ok(Some(match &event {
                Event::Start(e) => {
                    Node::Open { attributes: Attributes::read(e, here, self.local_names)?, empty: false }
                }
                Event::Empty(e) => Node::Open { attributes: Attributes::read(e, here, self.local_names)?, empty: true },
                Event::End(_) => Node::Close,
                Event::Eof => return Ok(None),
                _ => continue,
            }));
        }
    }

    fn position(&self) -> usize {
        (self.reader.buffer_position() as usize).min(self.text.len())
    }

    fn newlines(&self, from: usize, to: usize) -> usize {
        self.text.as_bytes()[from..to].iter().filter(|&&b| b == b'\n').count()
    }
}

/// An element with its children, for formats read as a whole (SSP's files are small).
pub struct Element {
    pub attributes: Attributes,
    pub children: Vec<Element>,
}

impl Element {
    pub fn name(&self) -> &str {
        &self.attributes.element
    }

    pub fn line(&self) -> usize {
        self.attributes.line
    }

    /// The children named `name`.
    pub fn all<'e>(&'e self, name: &'e str) -> impl Iterator<Item = &'e Element> + 'e {
        self.children.iter().filter(move |c| c.name() == name)
    }

    /// The only child named `name`, if any; a second one is an error.
    pub fn one<'e>(&'e self, name: &'e str) -> Result<Option<&'e Element>> {
        let mut found = self.all(name);
        let first = found.next();
        if let Some(second) = found.next() {
            return Err(at(second.line(), format!("a second <{name}> in <{}>", self.name())));
        }
        Ok(first)
    }
}

/// The document's root element, read whole (by local names if `local_names`).
pub fn tree(text: &str, local_names: bool) -> Result<Element> {
    let mut reader = Reader::new(text);
    reader.local_names = local_names;
    let mut open: Vec<Element> = Vec::new();
    let mut root = None;
    while let Some(node) = reader.next_node()? {
        let finished = match node {
            Node::Open { attributes, empty } => {
                let e = Element { attributes, children: Vec::new() };
                if !empty {
                    open.push(e);
                    continue;
                }
                e
            }
            Node::Close => open.pop().ok_or_else(|| at(reader.line(), "a closing tag without its opening"))?,
        };
        match open.last_mut() {
            Some(parent) => parent.children.push(finished),
            None if root.is_none() => root = Some(finished),
            None => return Err(at(finished.line(), "a second root element")),
        }
    }
    if let Some(e) = open.last() {
        return Err(at(reader.line(), format!("the document ends inside <{}>", e.name())));
    }
    root.ok_or_else(|| at(1, "no root element"))
}

/// Attributes of one element as owned strings.
pub struct Attributes {
    pub element: String,
    pub line: usize,
    values: HashMap<String, String>,
}

impl Attributes {
    fn read(e: &BytesStart, line: usize, local_name: bool) -> Result<Attributes> {
        let name = if local_name { e.local_name().into_inner() } else { e.name().into_inner() };
        let element = String::from_utf8_lossy(name).into_owned();
        let mut values = HashMap::new();
        for attribute in e.attributes() {
            let attribute = attribute.map_err(|err| at(line, format!("malformed attribute in <{element}>: {err}")))?;
            let key = String::from_utf8_lossy(attribute.key.as_ref()).into_owned();
            let value = attribute
                .unescape_value()
                .map_err(|err| at(line, format!("malformed value of {key} in <{element}>: {err}")))?
                .into_owned();
            if values.insert(key.clone(), value).is_some() {
                return Err(at(line, format!("<{element}> repeats attribute {key}")));
            }
        }
        Ok(Attributes { element, line, values })
    }

    pub fn get(&self, key: &str) -> Option<&str> {
        self.values.get(key).map(String::as_str)
    }

    pub fn required(&self, key: &str) -> Result<&str> {
        self.get(key).ok_or_else(|| at(self.line, format!("<{}> lacks the required attribute {key}", self.element)))
    }

    pub fn number<T: std::str::FromStr>(&self, key: &str) -> Result<Option<T>> {
        self.get(key)
            .map(|v| {
                v.trim().parse::<T>().map_err(|_| {
                    at(
                        self.line,
                        format!(
                            "{key}=\"{v}\" in <{}> is not a valid number (xs syntax, '.' decimal point)",
                            self.element
                        ),
                    )
                })
            })
            .transpose()
    }

    /// An xs:double: digits, sign, point and exponent, or exactly INF, -INF, NaN.
    /// Rust's parser also takes `inf`, `infinity` and `nan` in any case, which
    /// xs:double does not, and reads an overflow such as 1e999 as infinity.
    pub fn real(&self, key: &str) -> Result<Option<f64>> {
        let Some(text) = self.get(key).map(str::trim) else { return Ok(None) };
        let refuse = |why: &str| at(self.line, format!("{key}=\"{text}\" in <{}> {why}", self.element));
        match text {
            "INF" => return Ok(Some(f64::INFINITY)),
            "-INF" => return Ok(Some(f64::NEG_INFINITY)),
            "NaN" => return Ok(Some(f64::NAN)),
            _ => {}
        }
        if !text.chars().all(|c| c.is_ascii_digit() || matches!(c, '+' | '-' | '.' | 'e' | 'E')) {
            return Err(refuse("is not an xs:double (digits, sign, '.', exponent, or INF, -INF, NaN)"));
        }
        let value: f64 = self.number(key)?.expect("present");
        if !value.is_finite() {
            return Err(refuse("overflows a double"));
        }
        Ok(Some(value))
    }

    pub fn boolean(&self, key: &str) -> Result<Option<bool>> {
        match self.get(key) {
            None => Ok(None),
            Some("true") | Some("1") => Ok(Some(true)),
            Some("false") | Some("0") => Ok(Some(false)),
            Some(other) => Err(at(self.line, format!("{key}=\"{other}\" in <{}> is not a boolean", self.element))),
        }
    }

    pub fn flag(&self, key: &str) -> Result<bool> {
        Ok(self.boolean(key)?.unwrap_or(false))
    }
}
