//! The resource bounds of the URDF reader, checked on the raw text before
//! the XML parser (which recurses once per nesting level) sees it.

use crate::ModelError;
use std::io::Read;
use std::path::Path;

/// Largest URDF text the reader accepts (bytes): 16 MiB. Published arm
/// descriptions are a few hundred kB at most (meshes live in separate files);
/// the bound keeps `from_urdf_file("/dev/zero")` from reading forever.
pub const MAX_URDF_BYTES: usize = 16 << 20;

/// Deepest element nesting the reader accepts: 64 levels. URDF needs 5
/// (`robot/link/inertial/inertia`, `robot/link/visual/geometry/mesh`); the
/// parser recurses once per level, so a bound keeps a hostile file from
/// overflowing the stack (tested with 15,000 levels, and with 4,000 levels on
/// a 2 MiB thread stack).
pub const MAX_URDF_DEPTH: usize = 64;

/// The text of the file at `path`, reading at most [`MAX_URDF_BYTES`] + 1
/// bytes.
pub(super) fn read_bounded(path: &Path) -> Result<String, ModelError> {
    let unreadable = |e: std::io::Error| ModelError::Urdf {
        why: format!("{}: {e}", path.display()),
    };
    let file = std::fs::File::open(path).map_err(unreadable)?;
    let mut bytes = Vec::new();
    file.take(MAX_URDF_BYTES as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(unreadable)?;
    check_size(bytes.len())?;
    String::from_utf8(bytes).map_err(|e| ModelError::Urdf {
        why: format!("{}: not UTF-8 text ({e})", path.display()),
    })
}

/// [`ModelError::TooLarge`] for a text longer than [`MAX_URDF_BYTES`].
pub(super) fn check_size(bytes: usize) -> Result<(), ModelError> {
    if bytes > MAX_URDF_BYTES {
        return Err(ModelError::TooLarge {
            what: "URDF text (bytes)",
            limit: MAX_URDF_BYTES,
            got: bytes,
        });
    }
    Ok(())
}

/// [`ModelError::TooLarge`] if the elements of `xml` nest deeper than
/// [`MAX_URDF_DEPTH`], by one linear scan that counts start and end tags
/// (skipping comments, processing instructions, declarations, CDATA and
/// quoted attribute values). Malformed text is left for the parser to
/// report; the scan only bounds the depth it will see.
pub(super) fn check_depth(xml: &str) -> Result<(), ModelError> {
    let bytes = xml.as_bytes();
    let mut depth = 0usize;
    let mut at = 0;
    while let Some(offset) = bytes[at..].iter().position(|&b| b == b'<') {
        let start = at + offset;
        let rest = &bytes[start..];
        let skip_to = |end: &[u8]| {
            rest.windows(end.len())
                .position(|w| w == end)
                .map_or(bytes.len(), |k| start + k + end.len())
        };
        at = if rest.starts_with(b"<!--") {
            skip_to(b"-->")
        } else if rest.starts_with(b"<![CDATA[") {
            skip_to(b"]]>")
        } else if rest.starts_with(b"<?") {
            skip_to(b"?>")
        } else if rest.starts_with(b"<!") {
            skip_to(b">")
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            skip_to(b">")
        } else {
            let end = tag_end(bytes, start + 1);
            if end < bytes.len() && bytes[end - 1] != b'/' {
                depth += 1;
                if depth > MAX_URDF_DEPTH {
                    return Err(ModelError::TooLarge {
                        what: "URDF element nesting depth",
                        limit: MAX_URDF_DEPTH,
                        got: depth,
                    });
                }
            }
            (end + 1).min(bytes.len())
        };
    }
    Ok(())
}

/// Index of the `>` that closes the start tag whose name begins at `from`,
/// outside quoted attribute values (`bytes.len()` if there is none).
fn tag_end(bytes: &[u8], from: usize) -> usize {
    let mut quote = None;
    for (k, &b) in bytes[from..].iter().enumerate() {
        match (quote, b) {
            (None, b'"' | b'\'') => quote = Some(b),
            (Some(q), _) if b == q => quote = None,
            (None, b'>') => return from + k,
            _ => {}
        }
    }
    bytes.len()
}
