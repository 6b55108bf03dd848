//! Reading BSDF files: the XML document (through roxmltree) and the few
//! ways Radiance's loader looks into it (`ezxml_child`, `ezxml_txt`, the
//! numbers of `ScatteringData`). Errors carry the file's line.

use roxmltree::{Document, Node};

/// A problem in a BSDF file: its line (1 for the document as a whole)
/// and what is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct XmlError {
    pub line: u32,
    pub message: String,
}

impl XmlError {
    pub fn at(doc: &Document, node: Node, message: impl Into<String>) -> XmlError {
        XmlError { line: line_of(doc, node), message: message.into() }
    }
    pub fn whole(message: impl Into<String>) -> XmlError {
        XmlError { line: 1, message: message.into() }
    }
}

/// Parse the text of a BSDF file. DTDs are allowed (WINDOW writes none, but
/// they are legal XML), entity expansion is roxmltree's (bounded).
pub fn parse(text: &str) -> Result<Document<'_>, XmlError> {
    let opts = roxmltree::ParsingOptions { allow_dtd: true, ..Default::default() };
    Document::parse_with_options(text, opts).map_err(|e| XmlError { line: e.pos().row, message: format!("not well-formed XML: {e}") })
}

/// The line a node starts on.
pub fn line_of(doc: &Document, node: Node) -> u32 {
    doc.text_pos_at(node.range().start).row
}

/// The first child element named `name` (namespaces are not looked at, as
/// ezxml does not).
pub fn child<'a, 'i>(node: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    node.children().find(|c| c.is_element() && c.tag_name().name() == name)
}

/// All child elements named `name`, in order.
pub fn children<'a, 'i>(node: Node<'a, 'i>, name: &'a str) -> impl Iterator<Item = Node<'a, 'i>> + 'a {
    node.children().filter(move |c| c.is_element() && c.tag_name().name() == name)
}

/// The character data directly inside an element, without surrounding
/// white space ("" for none).
pub fn text(node: Node) -> String {
    let mut s = String::new();
    for c in node.children() {
        if c.is_text()
            && let Some(t) = c.text()
        {
            s.push_str(t);
        }
    }
    s.trim().to_string()
}

/// The text of a child element, "" when absent.
pub fn child_text(node: Node, name: &str) -> String {
    child(node, name).map(text).unwrap_or_default()
}

/// Skip one decimal number at the start of `s` (after white space), as
/// Radiance's `fskip`: a sign, digits with at most one point, then an
/// optional exponent. None when there is no number there.
fn skip_number(s: &[u8]) -> Option<usize> {
    let mut i = 0;
    while i < s.len() && s[i].is_ascii_whitespace() {
        i += 1;
    }
    if i < s.len() && (s[i] == b'-' || s[i] == b'+') {
        i += 1;
    }
    let start = i;
    let mut digits = 0;
    while i < s.len() && s[i].is_ascii_digit() {
        i += 1;
        digits += 1;
    }
    if i < s.len() && s[i] == b'.' {
        i += 1;
        while i < s.len() && s[i].is_ascii_digit() {
            i += 1;
            digits += 1;
        }
    }
    if digits == 0 || i == start {
        return None;
    }
    if i < s.len() && (s[i] == b'e' || s[i] == b'E') {
        i += 1;
        if i < s.len() && (s[i] == b'-' || s[i] == b'+') {
            i += 1;
        }
        let e0 = i;
        while i < s.len() && s[i].is_ascii_digit() {
            i += 1;
        }
        if i == e0 {
            return None;
        }
    }
    Some(i)
}

/// The first `n` numbers of a `ScatteringData` text (separated by white
/// space and optional commas); None when there are fewer.
pub fn numbers(text: &str, n: usize) -> Option<Vec<f64>> {
    numbers_with_length(text, n).map(|(v, _)| v)
}

/// The first `n` numbers of a text and how many bytes they took (with
/// their separators); None when there are fewer.
pub fn numbers_with_length(text: &str, n: usize) -> Option<(Vec<f64>, usize)> {
    let s = text.as_bytes();
    let mut out = Vec::with_capacity(n);
    let mut at = 0;
    while out.len() < n {
        let end = at + skip_number(&s[at..])?;
        out.push(text[at..end].trim_start().parse().ok()?);
        at = end;
        while at < s.len() && s[at].is_ascii_whitespace() {
            at += 1;
        }
        if at < s.len() && s[at] == b',' {
            at += 1;
        }
    }
    Some((out, at))
}

/// C's `atof` on a whole text: the leading number, 0 when none.
pub fn atof(text: &str) -> f64 {
    let s = text.trim_start();
    match skip_number(s.as_bytes()) {
        Some(end) => s[..end].trim_start_matches('+').parse().unwrap_or(0.0),
        None => 0.0,
    }
}

/// C's `atoi` on a whole text: the leading integer, 0 when none.
pub fn atoi(text: &str) -> i64 {
    let s = text.trim_start();
    let b = s.as_bytes();
    let mut end = usize::from(!b.is_empty() && (b[0] == b'-' || b[0] == b'+'));
    while end < b.len() && b[end].is_ascii_digit() {
        end += 1;
    }
    s[..end].trim_start_matches('+').parse().unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_take_commas_and_exponents() {
        assert_eq!(numbers(" 1, 2.5e-1\n-3 ,.5 ", 4), Some(vec![1.0, 0.25, -3.0, 0.5]));
        assert_eq!(numbers("1 2", 3), None);
        assert_eq!(numbers("1 x", 2), None);
        assert_eq!(numbers("1e", 1), None);
    }

    #[test]
    fn atof_and_atoi_read_leading_numbers() {
        assert_eq!(atof(" 12.5deg"), 12.5);
        assert_eq!(atof("x"), 0.0);
        assert_eq!(atoi(" 8 "), 8);
        assert_eq!(atoi("+3"), 3);
        assert_eq!(atoi(""), 0);
    }

    #[test]
    fn children_and_text_ignore_namespaces() {
        let d = parse("<a xmlns='http://x'><b> hi </b><b>2</b><c/></a>").unwrap();
        let a = d.root_element();
        assert_eq!(child_text(a, "b"), "hi");
        assert_eq!(children(a, "b").count(), 2);
        assert_eq!(child_text(a, "c"), "");
        assert_eq!(child_text(a, "d"), "");
    }

    #[test]
    fn malformed_xml_names_its_line() {
        let e = parse("<a>\n<b>\n</a>").unwrap_err();
        assert!(e.line >= 2, "{e:?}");
    }
}
