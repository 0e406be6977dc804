//! A small HTML parser for the tests (the report is machine-written: tags, attributes in double
//! quotes, escaped text): a tree of elements with attributes and text, void elements closed,
//! `<style>`/`<title>` content kept as raw text.
#![allow(dead_code)]

#[derive(Debug, Clone)]
pub enum Node {
    Element(Element),
    Text(String),
}

#[derive(Debug, Clone)]
pub struct Element {
    pub name: String,
    pub attrs: Vec<(String, String)>,
    pub children: Vec<Node>,
}

const VOID: [&str; 8] = ["meta", "br", "hr", "img", "input", "link", "col", "wbr"];

pub fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&#39;", "'")
        .replace("&amp;", "&")
}

fn parse_attrs(s: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut rest = s.trim();
    while !rest.is_empty() {
        let end = rest
            .find(|c: char| c == '=' || c.is_whitespace())
            .unwrap_or(rest.len());
        let name = rest[..end].to_string();
        rest = rest[end..].trim_start();
        if let Some(r) = rest.strip_prefix("=\"") {
            let q = r.find('"').expect("closing quote");
            out.push((name, unescape(&r[..q])));
            rest = r[q + 1..].trim_start();
        } else {
            out.push((name, String::new()));
        }
    }
    out
}

/// Parses a document; panics on a malformed one (mismatched closing tags).
pub fn parse(html: &str) -> Element {
    let mut stack = vec![Element {
        name: "#document".into(),
        attrs: Vec::new(),
        children: Vec::new(),
    }];
    let mut i = 0;
    let b = html.as_bytes();
    while i < b.len() {
        if b[i] == b'<' {
            let end = i + html[i..].find('>').expect("tag end");
            let tag = &html[i + 1..end];
            i = end + 1;
            if tag.starts_with('!') {
                continue;
            }
            if let Some(name) = tag.strip_prefix('/') {
                let e = stack.pop().expect("open element");
                assert_eq!(e.name, name.trim(), "mismatched closing tag");
                stack
                    .last_mut()
                    .expect("parent")
                    .children
                    .push(Node::Element(e));
                continue;
            }
            let (name, attrs) = match tag.find(char::is_whitespace) {
                Some(k) => (&tag[..k], parse_attrs(tag[k..].trim_end_matches('/'))),
                None => (tag.trim_end_matches('/'), Vec::new()),
            };
            let e = Element {
                name: name.to_string(),
                attrs,
                children: Vec::new(),
            };
            if VOID.contains(&name) {
                stack
                    .last_mut()
                    .expect("parent")
                    .children
                    .push(Node::Element(e));
            } else if name == "style" || name == "title" {
                let close = format!("</{name}>");
                let k = i + html[i..].find(&close).expect("raw text end");
                let mut e = e;
                e.children.push(Node::Text(unescape(&html[i..k])));
                i = k + close.len();
                stack
                    .last_mut()
                    .expect("parent")
                    .children
                    .push(Node::Element(e));
            } else {
                stack.push(e);
            }
        } else {
            let end = html[i..].find('<').map_or(b.len(), |k| i + k);
            stack
                .last_mut()
                .expect("parent")
                .children
                .push(Node::Text(unescape(&html[i..end])));
            i = end;
        }
    }
    assert_eq!(
        stack.len(),
        1,
        "unclosed elements: {:?}",
        stack.iter().map(|e| &e.name).collect::<Vec<_>>()
    );
    stack.pop().expect("document")
}

impl Element {
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    pub fn has_class(&self, class: &str) -> bool {
        self.attr("class")
            .is_some_and(|c| c.split_whitespace().any(|x| x == class))
    }

    /// Every descendant element (depth first, document order) matching `pred`.
    pub fn find_all<'a>(&'a self, pred: &dyn Fn(&Element) -> bool, out: &mut Vec<&'a Element>) {
        for c in &self.children {
            if let Node::Element(e) = c {
                if pred(e) {
                    out.push(e);
                }
                e.find_all(pred, out);
            }
        }
    }

    pub fn all(&self, pred: &dyn Fn(&Element) -> bool) -> Vec<&Element> {
        let mut v = Vec::new();
        self.find_all(pred, &mut v);
        v
    }

    /// The text content.
    pub fn text(&self) -> String {
        let mut s = String::new();
        for c in &self.children {
            match c {
                Node::Text(t) => s.push_str(t),
                Node::Element(e) => s.push_str(&e.text()),
            }
        }
        s
    }

    /// Every text node outside `<style>`, with its element's name.
    pub fn texts<'a>(&'a self, out: &mut Vec<&'a str>) {
        if self.name == "style" {
            return;
        }
        for c in &self.children {
            match c {
                Node::Text(t) => out.push(t),
                Node::Element(e) => e.texts(out),
            }
        }
    }
}
