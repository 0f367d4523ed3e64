//! The FMU's `resources` folder from the `fmuResourceLocation` of `fmi2Instantiate` (FMI 2.0
//! section 2.1.5: "a URI according to the IETF RFC3986 syntax to indicate the location to
//! the resources directory of the unzipped FMU"), for models that read files shipped there.
//!
//! Only `file:` URIs name a folder this library can read: `file:///abs/path`,
//! `file://localhost/abs/path` and `file:/abs/path` (the short form some importers write),
//! with `%XX` escapes decoded (RFC 3986 section 2.1). On Windows a drive letter follows the
//! slash (`file:///C:/fmu/resources`). Anything else (another scheme, an escape that is not
//! two hex digits, a path that is not UTF-8 after decoding) is not a folder: the caller logs
//! why and goes on without one, so only a model that needs a relative file refuses later.

use std::path::PathBuf;

/// The folder a `file:` URI names, or why it names none.
pub fn folder_of_uri(uri: &str) -> Result<PathBuf, String> {
    let rest = strip_prefix_ignore_case(uri, "file:")
        .ok_or_else(|| format!("{uri:?} is not a file: URI"))?;
    let path = if let Some(after) = rest.strip_prefix("//") {
        let (host, path) = after.split_at(after.find('/').unwrap_or(after.len()));
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return Err(format!("{uri:?} names the host {host:?}, not this machine"));
        }
        path
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err(format!("{uri:?} holds no absolute path"));
    }
    let decoded = percent_decode(path).ok_or_else(|| {
        format!("{uri:?} has a %-escape that is not two hex digits or decodes to non-UTF-8")
    })?;
    Ok(PathBuf::from(platform_path(&decoded)))
}

fn strip_prefix_ignore_case<'a>(text: &'a str, prefix: &str) -> Option<&'a str> {
    let head = text.get(..prefix.len())?;
    head.eq_ignore_ascii_case(prefix)
        .then(|| &text[prefix.len()..])
}

/// `%XX` escapes replaced by their bytes; `None` for a bad escape or non-UTF-8 bytes.
fn percent_decode(text: &str) -> Option<String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = text.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// `/C:/dir` is `C:/dir` on Windows; elsewhere the path stands.
fn platform_path(path: &str) -> &str {
    let b = path.as_bytes();
    if cfg!(windows) && b.len() >= 3 && b[0] == b'/' && b[1].is_ascii_alphabetic() && b[2] == b':' {
        &path[1..]
    } else {
        path
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uris_name_their_folder() {
        for uri in [
            "file:///tmp/fmu/resources",
            "file://localhost/tmp/fmu/resources",
            "FILE:/tmp/fmu/resources",
        ] {
            assert_eq!(
                folder_of_uri(uri),
                Ok(PathBuf::from("/tmp/fmu/resources")),
                "{uri}"
            );
        }
        assert_eq!(
            folder_of_uri("file:///tmp/my%20fmu/r%C3%A9sources/"),
            Ok(PathBuf::from("/tmp/my fmu/résources/"))
        );
    }

    #[test]
    fn anything_else_names_no_folder() {
        for (uri, why) in [
            ("http://example.org/resources", "not a file: URI"),
            ("/tmp/resources", "not a file: URI"),
            ("file://server/share", "host"),
            ("file:relative/dir", "no absolute path"),
            ("file:///tmp/bad%2", "%-escape"),
            ("file:///tmp/bad%zz", "%-escape"),
            ("file:///tmp/%ff", "%-escape"),
        ] {
            let err = folder_of_uri(uri).unwrap_err();
            assert!(err.contains(why), "{uri}: {err}");
        }
    }
}
