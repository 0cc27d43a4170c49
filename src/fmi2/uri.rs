//! The resource location an importer passes to `fmi2Instantiate`: a `file:` URI, as fmpy sends
//! it (`file:///home/a%20b/resources`, percent-encoded, no trailing slash) or as other
//! importers do (`file:/home/a b/resources`, `file://localhost/…`).

use std::ffi::OsString;
use std::os::unix::ffi::OsStringExt;
use std::path::PathBuf;

/// The local folder a `file:` URI names, or why it names none.
pub fn resource_dir(uri: &str) -> Result<PathBuf, String> {
    let rest = uri
        .strip_prefix("file:")
        .or_else(|| uri.strip_prefix("FILE:"))
        .ok_or_else(|| format!("`{uri}` is not a file: URI"))?;
    // file:///p and file://localhost/p have an authority; file:/p has none.
    let path = match rest.strip_prefix("//") {
        Some(after) => {
            let slash = after.find('/').unwrap_or(after.len());
            let host = &after[..slash];
            if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
                return Err(format!("`{uri}` names another host ({host})"));
            }
            &after[slash..]
        }
        None => rest,
    };
    if !path.starts_with('/') {
        return Err(format!("`{uri}` has no absolute path"));
    }
    let bytes = percent_decode(path).ok_or_else(|| format!("`{uri}` has a bad % escape"))?;
    Ok(PathBuf::from(OsString::from_vec(bytes)))
}

/// Decodes `%XX` escapes to bytes (UTF-8 file names stay as their bytes).
fn percent_decode(text: &str) -> Option<Vec<u8>> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut k = 0;
    while k < bytes.len() {
        if bytes[k] == b'%' {
            let hex = std::str::from_utf8(bytes.get(k + 1..k + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            k += 3;
        } else {
            out.push(bytes[k]);
            k += 1;
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_forms_importers_send_are_understood() {
        let want = PathBuf::from("/tmp/a b/Grünstein/resources");
        for uri in [
            "file:///tmp/a%20b/Gr%C3%BCnstein/resources",
            "file:/tmp/a%20b/Gr%C3%BCnstein/resources",
            "file://localhost/tmp/a%20b/Gr%C3%BCnstein/resources",
            "file:/tmp/a b/Grünstein/resources",
            "file:///tmp/a%20b/Gr%c3%bcnstein/resources",
        ] {
            assert_eq!(resource_dir(uri).unwrap(), want, "{uri}");
        }
        assert_eq!(
            resource_dir("file:///tmp/res/").unwrap(),
            PathBuf::from("/tmp/res/")
        );
    }

    #[test]
    fn other_uris_are_refused_with_a_reason() {
        for uri in [
            "http://example.com/r",
            "file://server/share/r",
            "file:relative/r",
            "file:///tmp/%zz",
            "file:///tmp/%4",
            "",
        ] {
            assert!(resource_dir(uri).is_err(), "{uri}");
        }
    }
}
