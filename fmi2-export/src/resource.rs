//! `fmuResourceLocation` URIs to paths.
//!
//! Masters pass the resources folder in several spellings of a file URI (RFC 8089):
//! `file:///path`, `file:/path`, `file://localhost/path`, with or without a trailing slash, with
//! percent-encoding. Hand-written (≈30 lines) because the `url` crate pulls in the whole ICU
//! stack through `idna`, which would dominate the FMUs' build time.

use std::path::PathBuf;

fn percent_decode(s: &str) -> Result<Vec<u8>, String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = b.get(i + 1..i + 3).ok_or_else(|| format!("truncated percent-escape in '{}'", s))?;
            let hex = std::str::from_utf8(hex).map_err(|_| format!("bad percent-escape in '{}'", s))?;
            let v = u8::from_str_radix(hex, 16).map_err(|_| format!("bad percent-escape '%{}' in '{}'", hex, s))?;
            out.push(v);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    Ok(out)
}

/// The local directory named by a file URI.
pub fn uri_to_path(uri: &str) -> Result<PathBuf, String> {
    let rest = uri.strip_prefix("file:").or_else(|| uri.strip_prefix("FILE:")).ok_or_else(|| format!("'{}' is not a file: URI", uri))?;
    let path = if let Some(auth_and_path) = rest.strip_prefix("//") {
        // file://host/path: only an empty host or localhost is this machine.
        let slash = auth_and_path.find('/').unwrap_or(auth_and_path.len());
        let host = &auth_and_path[..slash];
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return Err(format!("'{}' names the remote host '{}'", uri, host));
        }
        &auth_and_path[slash..]
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err(format!("'{}' has no absolute path", uri));
    }
    let bytes = percent_decode(path)?;
    use std::os::unix::ffi::OsStringExt;
    let mut p = PathBuf::from(std::ffi::OsString::from_vec(bytes));
    // A trailing slash names the same directory.
    if p.as_os_str().len() > 1 && p.to_string_lossy().ends_with('/') {
        p = PathBuf::from(p.to_string_lossy().trim_end_matches('/'));
    }
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spellings_of_the_same_directory() {
        let want = PathBuf::from("/tmp/my fmu/resources");
        for u in [
            "file:///tmp/my%20fmu/resources",
            "file:/tmp/my%20fmu/resources",
            "file://localhost/tmp/my%20fmu/resources",
            "file:///tmp/my%20fmu/resources/",
            "file:/tmp/my%20fmu/resources/",
            "file:///tmp/my fmu/resources",
        ] {
            assert_eq!(uri_to_path(u).unwrap(), want, "{}", u);
        }
        assert_eq!(uri_to_path("file:///tmp/%C3%A9t%C3%A9").unwrap(), PathBuf::from("/tmp/été"));
    }

    #[test]
    fn refused() {
        for u in ["http://x/y", "file://otherhost/x", "file:relative/x", "file:///x%2", "file:///x%zz", "/tmp/x"] {
            assert!(uri_to_path(u).is_err(), "{}", u);
        }
    }
}
