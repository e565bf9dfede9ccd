//! The limits on URDF text, checked before the URDF parser sees it.
//!
//! urdf-rs builds a DOM (RustyXML) and deserialises it (serde-xml-rs), both recursively: a
//! file nested tens of thousands of elements deep overflows the stack (a segfault of the
//! Python interpreter, an abort of the CLI). So the text is first scanned by quick-xml's
//! streaming reader (already a dependency of urdf-rs: no new crate, and a pull parser keeps
//! no stack of its own), counting the depth of open elements, and refused past
//! [`MAX_DEPTH`]. A URDF needs 5 levels (`robot`/`link`/`visual`/`geometry`/`box`); 64
//! leaves room for any extension element. The size is bounded by [`MAX_BYTES`] (the largest
//! real robot descriptions are a few hundred kB: meshes live in their own files).

use quick_xml::Reader;
use quick_xml::events::Event;

/// The deepest element nesting accepted (the root `<robot>` is depth 1).
pub const MAX_DEPTH: usize = 64;

/// The largest URDF text accepted, bytes (4 MiB).
pub const MAX_BYTES: usize = 4 << 20;

/// Checks `text` against [`MAX_BYTES`] and [`MAX_DEPTH`] in one pass of bounded memory; the
/// error says which limit, and where (line of the element that goes too deep).
pub(crate) fn check_limits(text: &str) -> Result<(), String> {
    if text.len() > MAX_BYTES {
        return Err(format!(
            "the URDF text is {} bytes, more than the limit of {MAX_BYTES} bytes ({} MiB)",
            text.len(),
            MAX_BYTES >> 20
        ));
    }
    let mut reader = Reader::from_str(text);
    let mut depth = 0_usize;
    loop {
        match reader.read_event() {
            Ok(Event::Start(_)) => {
                depth += 1;
                if depth > MAX_DEPTH {
                    let at = usize::try_from(reader.buffer_position()).unwrap_or(text.len());
                    return Err(format!(
                        "elements nested more than {MAX_DEPTH} deep (line {})",
                        line_of(text, at)
                    ));
                }
            }
            Ok(Event::End(_)) => depth = depth.saturating_sub(1),
            Ok(Event::Eof) => return Ok(()),
            Ok(_) => {}
            Err(e) => {
                let at = usize::try_from(reader.error_position()).unwrap_or(text.len());
                return Err(format!("malformed XML at line {}: {e}", line_of(text, at)));
            }
        }
    }
}

/// The 1-based line of byte `offset` of `text`.
fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())]
        .iter()
        .filter(|b| **b == b'\n')
        .count()
        + 1
}
