//! Checks of a LandXML document before and after parsing: the element nesting depth (the XML
//! parser recurses per level), and that every number of the selected alignment and its profile
//! parses (formats.md 1.1 "Design axis": a bad number is an error at its line, even where it is
//! redundant).

use super::landxml::{is_inf, name, Ctx};
use super::DesignAxisError;
use roxmltree::Node;

/// Deepest element nesting accepted.
pub const MAX_DEPTH: usize = 256;

/// Byte offset of the first start tag nested deeper than `limit`, by a linear scan of the
/// markup (comments, CDATA, processing instructions and declarations skipped; quotes inside
/// tags respected). Exact for well-formed XML; for malformed XML the parser reports the error.
pub(super) fn too_deep(text: &str, limit: usize) -> Option<usize> {
    let b = text.as_bytes();
    let find = |from: usize, pat: &[u8]| {
        b[from.min(b.len())..]
            .windows(pat.len())
            .position(|w| w == pat)
            .map(|k| from + k + pat.len())
    };
    let (mut i, mut depth) = (0usize, 0usize);
    while i < b.len() {
        if b[i] != b'<' {
            i += 1;
            continue;
        }
        let at = i;
        match b.get(i + 1) {
            Some(b'/') => {
                depth = depth.saturating_sub(1);
                i = find(i, b">")?;
            }
            Some(b'?') => i = find(i, b"?>")?,
            Some(b'!') if b[i..].starts_with(b"<!--") => i = find(i + 4, b"-->")?,
            Some(b'!') if b[i..].starts_with(b"<![CDATA[") => i = find(i, b"]]>")?,
            Some(b'!') => i = find(i, b">")?,
            _ => {
                // A start tag: to its '>' outside quotes.
                let mut q = 0u8;
                let mut j = i + 1;
                while j < b.len() {
                    match b[j] {
                        c @ (b'"' | b'\'') if q == 0 => q = c,
                        c if c == q => q = 0,
                        b'>' if q == 0 => break,
                        _ => {}
                    }
                    j += 1;
                }
                if j >= b.len() {
                    return None;
                }
                if b[j - 1] != b'/' {
                    depth += 1;
                    if depth > limit {
                        return Some(at);
                    }
                }
                i = j + 1;
            }
        }
    }
    None
}

/// Attributes that hold numbers (lengths, stations, radii, angles) wherever they appear.
const NUMERIC_ATTRS: [&str; 23] = [
    "length",
    "dir",
    "staEnd",
    "staStart",
    "radius",
    "radiusStart",
    "radiusEnd",
    "staAhead",
    "staBack",
    "staInternal",
    "chord",
    "delta",
    "tangent",
    "midOrd",
    "external",
    "constant",
    "dirStart",
    "dirEnd",
    "theta",
    "totalX",
    "totalY",
    "tanLong",
    "tanShort",
];

/// Elements whose text is a list of numbers.
const NUMERIC_TEXT: [&str; 7] = [
    "Start",
    "End",
    "Center",
    "PI",
    "PVI",
    "ParaCurve",
    "CircCurve",
];

/// Every number of the alignment `al` and its profile `pa` must parse: the first bad one (in
/// document order) is an error at its line. `Feature` blocks and the other children of
/// `Profile` (ground surfaces, other profiles) are not ours to check. Iterative (an explicit
/// stack): any nesting depth costs no call stack.
pub(super) fn check_numbers(cx: &Ctx, al: Node, pa: Option<Node>) -> Result<(), DesignAxisError> {
    let mut stack = vec![al];
    while let Some(n) = stack.pop() {
        for a in n.attributes() {
            let an = a.name();
            let inf_ok = an.starts_with("radius") || an == "constant";
            if NUMERIC_ATTRS.contains(&an) && !(inf_ok && is_inf(a.value())) {
                cx.number(n, an, a.value())?;
            }
        }
        if NUMERIC_TEXT.contains(&name(n)) {
            let text = n.text().unwrap_or("");
            let names: &[&str] = if matches!(name(n), "PVI" | "ParaCurve" | "CircCurve") {
                &["station", "elevation"]
            } else {
                &["northing", "easting", "elevation"]
            };
            for (k, t) in text.split_whitespace().enumerate() {
                cx.number(n, names.get(k).copied().unwrap_or("coordinate"), t)?;
            }
        }
        let in_profile = name(n) == "Profile" && n.parent() == Some(al);
        // Children pushed in reverse: popped in document order.
        let kids: Vec<Node> = n
            .children()
            .filter(|c| c.is_element() && name(*c) != "Feature")
            .filter(|c| !in_profile || Some(*c) == pa)
            .collect();
        stack.extend(kids.into_iter().rev());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nesting_depth_scan() {
        let ok = "<?xml version=\"1.0\"?><!-- <a><a> --><a x=\"&gt;/\" y='<'><b/><![CDATA[<c><c>]]><c></c></a>";
        assert_eq!(too_deep(ok, 2), None);
        assert_eq!(too_deep(ok, 1), Some(ok.rfind("<c>").unwrap()));
        let deep = format!("<r>\n{}{}</r>", "<a>".repeat(300), "</a>".repeat(300));
        assert_eq!(too_deep(&deep, MAX_DEPTH), Some(4 + 3 * 255));
        let e = crate::design_axis::parse_landxml(&deep, "d.xml", None).unwrap_err();
        assert_eq!(
            e.to_string(),
            "d.xml:2: elements nested deeper than 256 levels"
        );
    }
}
