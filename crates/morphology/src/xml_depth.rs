//! How deep the elements of XML text nest, found in one pass without recursion.
//!
//! The XML parsers inside `urdf-rs` recurse once per nesting level, so a deeply nested file
//! overflows the stack and aborts the process before any error can be returned; the URDF reader
//! asks this scanner first. It only counts: start tags (`<name ...>`) open a level, end tags
//! (`</name>`) close one, empty-element tags (`<name .../>`) do neither; comments, CDATA sections,
//! processing instructions and declarations (`<!DOCTYPE ...>`) are skipped so that a `<` or `>`
//! inside them is not taken for a tag; tags are read both with and without their quoted values
//! honoured (see `first_too_deep`). Well-formedness is left to the parser.
//! Syntax of tags: XML 1.0, section 3.1, <https://www.w3.org/TR/xml/#sec-starttags>.

/// The 1-based line of the first start tag that nests deeper than `max`, if any does, read both
/// with quoted attribute values honoured and with tags ending at their first `>`: a parser's
/// reading of a malformed value is one of the two, so neither a quote it ignores nor one it
/// honours can hide levels from the scan.
pub(crate) fn first_too_deep(text: &str, max: usize) -> Option<usize> {
    match (scan(text, max, true), scan(text, max, false)) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    }
}

fn scan(text: &str, max: usize, quotes: bool) -> Option<usize> {
    let bytes = text.as_bytes();
    let mut depth = 0usize;
    let mut i = 0;
    while let Some(offset) = bytes[i..].iter().position(|&b| b == b'<') {
        let at = i + offset;
        let rest = &text[at..];
        i = if rest.starts_with("<!--") {
            past(text, at + 4, "-->")
        } else if rest.starts_with("<![CDATA[") {
            past(text, at + 9, "]]>")
        } else if rest.starts_with("<?") {
            past(text, at + 2, "?>")
        } else if rest.starts_with("<!") {
            past_declaration(bytes, at + 2)
        } else if rest.starts_with("</") {
            depth = depth.saturating_sub(1);
            past_tag(bytes, at + 2, quotes).0
        } else {
            let (end, empty) = past_tag(bytes, at + 1, quotes);
            if !empty {
                depth += 1;
                if depth > max {
                    return Some(line_of(bytes, at));
                }
            }
            end
        };
    }
    None
}

/// The index just past the first `end` at or after `from` (the end of the text if none).
fn past(text: &str, from: usize, end: &str) -> usize {
    text.get(from..)
        .and_then(|rest| rest.find(end))
        .map_or(text.len(), |k| from + k + end.len())
}

/// The index just past the `>` closing a tag whose name starts at `from`, and whether the tag is
/// an empty-element tag (`/>`). With `quotes`, quoted attribute values may hold `>` and `/`;
/// without, the tag ends at its first `>`.
fn past_tag(bytes: &[u8], from: usize, quotes: bool) -> (usize, bool) {
    let mut quote: Option<u8> = None;
    let mut last = 0u8;
    for (k, &b) in bytes.iter().enumerate().skip(from) {
        match quote {
            Some(q) if b == q => quote = None,
            Some(_) => {}
            None => match b {
                b'"' | b'\'' if quotes => quote = Some(b),
                b'>' => return (k + 1, last == b'/'),
                b if b.is_ascii_whitespace() => {}
                b => last = b,
            },
        }
    }
    // Unterminated: the parser reports it; it opens nothing here.
    (bytes.len(), true)
}

/// The index just past the `>` closing a declaration such as `<!DOCTYPE robot [ ... ]>`, whose
/// internal subset in brackets and quoted literals may hold `>`.
fn past_declaration(bytes: &[u8], from: usize) -> usize {
    let mut quote: Option<u8> = None;
    let mut brackets = 0usize;
    for (k, &b) in bytes.iter().enumerate().skip(from) {
        match quote {
            Some(q) if b == q => quote = None,
            Some(_) => {}
            None => match b {
                b'"' | b'\'' => quote = Some(b),
                b'[' => brackets += 1,
                b']' => brackets = brackets.saturating_sub(1),
                b'>' if brackets == 0 => return k + 1,
                _ => {}
            },
        }
    }
    bytes.len()
}

fn line_of(bytes: &[u8], at: usize) -> usize {
    1 + bytes[..at].iter().filter(|&&b| b == b'\n').count()
}

#[cfg(test)]
mod tests {
    use super::first_too_deep;

    fn depth_ok(text: &str, max: usize) -> bool {
        first_too_deep(text, max).is_none()
    }

    #[test]
    fn nesting_is_counted_by_start_and_end_tags() {
        let text = "<a><b><c></c></b></a>";
        assert!(depth_ok(text, 3));
        assert!(!depth_ok(text, 2));
    }

    #[test]
    fn empty_element_tags_open_no_level() {
        let text = "<a><b/><b x=\"1\" /><b/></a>";
        assert!(depth_ok(text, 1));
    }

    #[test]
    fn siblings_do_not_add_up() {
        let text = "<a>".to_string() + &"<b></b>".repeat(1000) + "</a>";
        assert!(depth_ok(&text, 2));
    }

    #[test]
    fn tags_inside_comments_cdata_and_instructions_are_not_counted() {
        let text = concat!(
            "<?xml version=\"1.0\"?><!DOCTYPE r [ <!ENTITY e \"<x>\"> ]>",
            "<a><!-- <b><b><b> --><![CDATA[<b><b>]]><?pi <b><b> ?>",
            "<c v=\"<b>\" w='/>'></c></a>"
        );
        assert!(depth_ok(text, 2));
        // `<c ...>` opens level 2.
        assert!(!depth_ok(text, 1));
        // A `<` inside a quoted value counts: a value the parser reads differently cannot hide
        // levels from the scan.
        let quoted = format!("<a v=\"{}\"></a>", "<b>".repeat(5));
        assert!(!depth_ok(&quoted, 3));
    }

    #[test]
    fn the_line_of_the_first_too_deep_tag_is_reported() {
        let text = "<a>\n<b>\n<c>\n</c></b></a>";
        assert_eq!(first_too_deep(text, 2), Some(3));
    }

    #[test]
    fn unterminated_constructs_end_the_scan_without_panicking() {
        for text in [
            "<a",
            "<!--",
            "<![CDATA[",
            "<?",
            "<!DOCTYPE [",
            "<a x=\"",
            "<",
            "</",
        ] {
            assert!(depth_ok(text, 0), "{text}");
        }
    }
}
