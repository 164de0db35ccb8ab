//! What the XML writer ([`crate::xml`]) and the HTML page ([`crate::html`]) both write their text with.

use std::borrow::Cow;

/// `s` with the five XML entities escaped; borrowed when there is none (most names and descriptions: the
/// GUID's hash writes the whole document in every fmi2Instantiate that has no GUID ahead of time).
pub fn esc(s: &str) -> Cow<'_, str> {
    if !s.contains(['&', '<', '>', '"', '\'']) {
        return Cow::Borrowed(s);
    }
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            _ => o.push(c),
        }
    }
    Cow::Owned(o)
}

/// Shortest representation that reads back to the same f64 (valid xs:double).
pub fn num(x: f64) -> String {
    format!("{:?}", x)
}
