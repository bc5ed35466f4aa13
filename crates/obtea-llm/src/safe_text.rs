//! Text made safe to show: secrets redacted (API key, URL passwords, secret-looking query
//! values), control characters escaped and echoed excerpts capped. Every message, error and
//! transcript of this crate that carries the server's URL or anything the server or the model
//! wrote goes through these functions.

use reqwest::Url;

/// What replaces a secret.
pub const REDACTED: &str = "[redacted]";

/// Longest excerpt of server or model text quoted in an error or a feedback message, in
/// characters (after escaping).
pub const MAX_EXCERPT_CHARS: usize = 300;

/// Query parameter names whose values are treated as secrets: a name matches when, lower-cased,
/// it contains one of [`SECRET_NAME_PARTS`] or equals one of [`SECRET_NAMES`].
const SECRET_NAME_PARTS: &[&str] = &[
    "key",
    "token",
    "secret",
    "pass",
    "auth",
    "credential",
    "signature",
    "session",
];
const SECRET_NAMES: &[&str] = &["sig", "pwd", "code", "jwt"];

/// True for a query parameter name that looks like it carries a credential.
pub fn is_secret_name(name: &str) -> bool {
    let l = name.to_ascii_lowercase();
    SECRET_NAMES.contains(&l.as_str()) || SECRET_NAME_PARTS.iter().any(|p| l.contains(p))
}

/// The secrets of one configuration, in every spelling they may be echoed in (as written in
/// the URL, percent-decoded, and the base64 `user:password` of the basic-auth header a server
/// may echo), longest first so that no secret is left half-replaced.
#[derive(Clone, Default)]
pub(crate) struct Secrets {
    values: Vec<String>,
}

impl Secrets {
    /// The API key, plus the password and secret-looking query values of `url` (parsed when
    /// possible, else read textually so that even an invalid URL is not echoed with its secrets).
    pub(crate) fn new(api_key: Option<&str>, url: &str) -> Secrets {
        let mut values: Vec<String> = Vec::new();
        let mut add = |s: &str| {
            if !s.is_empty() && s != REDACTED && !values.iter().any(|v| v == s) {
                values.push(s.to_string());
            }
        };
        if let Some(k) = api_key {
            add(k);
        }
        let parts = UrlParts::split(url);
        if let Some(pw) = parts.password {
            add(pw);
            add(&percent_decode(pw));
            let user = parts.user();
            add(&basic_auth_token(
                &percent_decode(user),
                &percent_decode(pw),
            ));
        }
        for (name, value) in parts.query_pairs() {
            if is_secret_name(&percent_decode(name)) {
                add(value);
                add(&percent_decode(value));
                add(&percent_decode(&value.replace('+', " ")));
            }
        }
        if let Ok(u) = Url::parse(url) {
            if let Some(pw) = u.password() {
                add(pw);
            }
            for (name, value) in u.query_pairs() {
                if is_secret_name(&name) {
                    add(&value);
                }
            }
        }
        values.sort_by_key(|v| std::cmp::Reverse(v.len()));
        Secrets { values }
    }

    /// `text` with every secret replaced by [`REDACTED`].
    pub(crate) fn redact(&self, text: &str) -> String {
        let mut out = text.to_string();
        for v in &self.values {
            if out.contains(v.as_str()) {
                out = out.replace(v.as_str(), REDACTED);
            }
        }
        out
    }
}

/// `url` as it may be shown: the userinfo password and secret-looking query values replaced by
/// [`REDACTED`] (structurally, so that short secrets do not blank unrelated text).
pub fn display_url(url: &str) -> String {
    let p = UrlParts::split(url);
    let mut out = String::with_capacity(url.len());
    out.push_str(p.scheme_and_user);
    if p.password.is_some() {
        out.push(':');
        out.push_str(REDACTED);
    }
    out.push_str(p.host_and_path);
    if let Some(q) = p.query {
        out.push('?');
        let pairs: Vec<String> = q
            .split('&')
            .map(|pair| match pair.split_once('=') {
                Some((k, _)) if is_secret_name(&percent_decode(k)) => format!("{k}={REDACTED}"),
                _ => pair.to_string(),
            })
            .collect();
        out.push_str(&pairs.join("&"));
    }
    out.push_str(p.fragment);
    escape_control(&out)
}

/// A URL cut into the parts that matter for redaction, textually (works on invalid URLs too).
struct UrlParts<'a> {
    /// `scheme://user` (or the whole authority prefix when there is no password).
    scheme_and_user: &'a str,
    password: Option<&'a str>,
    /// `@host:port/path` (or `host:port/path`).
    host_and_path: &'a str,
    query: Option<&'a str>,
    /// `#…` or empty.
    fragment: &'a str,
}

impl<'a> UrlParts<'a> {
    fn split(url: &'a str) -> UrlParts<'a> {
        let (before_frag, fragment) = match url.find('#') {
            Some(i) => (&url[..i], &url[i..]),
            None => (url, ""),
        };
        let (before_query, query) = match before_frag.split_once('?') {
            Some((b, q)) => (b, Some(q)),
            None => (before_frag, None),
        };
        let auth_start = before_query.find("://").map_or(0, |i| i + 3);
        let auth_end = before_query[auth_start..]
            .find('/')
            .map_or(before_query.len(), |i| auth_start + i);
        let authority = &before_query[auth_start..auth_end];
        let (scheme_and_user, password, host_and_path) = match authority.rfind('@') {
            Some(at) => {
                let userinfo = &authority[..at];
                match userinfo.find(':') {
                    Some(colon) => (
                        &before_query[..auth_start + colon],
                        Some(&userinfo[colon + 1..]),
                        &before_query[auth_start + at..],
                    ),
                    None => (
                        &before_query[..auth_start + at],
                        None,
                        &before_query[auth_start + at..],
                    ),
                }
            }
            None => (
                &before_query[..auth_start],
                None,
                &before_query[auth_start..],
            ),
        };
        UrlParts {
            scheme_and_user,
            password,
            host_and_path,
            query,
            fragment,
        }
    }

    /// The user name as written (empty when there is none).
    fn user(&self) -> &'a str {
        let s = self.scheme_and_user;
        match s.find("://") {
            Some(i) => &s[i + 3..],
            None => s,
        }
    }

    /// Raw `name`, `value` pairs of the query (value empty when there is no `=`).
    fn query_pairs(&self) -> impl Iterator<Item = (&'a str, &'a str)> {
        self.query
            .into_iter()
            .flat_map(|q| q.split('&'))
            .map(|pair| pair.split_once('=').unwrap_or((pair, "")))
    }
}

/// The base64 credentials of an HTTP basic `Authorization` header.
fn basic_auth_token(user: &str, password: &str) -> String {
    use base64::Engine;
    base64::engine::general_purpose::STANDARD.encode(format!("{user}:{password}"))
}

fn percent_decode(s: &str) -> String {
    percent_encoding::percent_decode_str(s)
        .decode_utf8_lossy()
        .into_owned()
}

/// True for characters that must not reach a terminal raw: C0/C1 controls (ESC, BEL, CR, …),
/// DEL, and the Unicode bidirectional overrides that reorder what a reader sees.
fn needs_escape(c: char) -> bool {
    c.is_control() || matches!(c, '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}')
}

/// `s` with control characters written as Rust escapes (`\u{1b}`, `\n`, …); everything else,
/// including non-ASCII text, is kept.
pub fn escape_control(s: &str) -> String {
    if !s.chars().any(needs_escape) {
        return s.to_string();
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        if needs_escape(c) {
            out.extend(c.escape_debug());
        } else {
            out.push(c);
        }
    }
    out
}

/// `s` trimmed, control characters escaped, and cut to at most `max_chars` characters of
/// output (an ellipsis marks the cut). For quoting untrusted text in messages.
pub fn excerpt(s: &str, max_chars: usize) -> String {
    let mut out = String::new();
    let mut n = 0;
    for c in s.trim().chars() {
        let piece: String = if needs_escape(c) {
            c.escape_debug().collect()
        } else {
            c.to_string()
        };
        let len = piece.chars().count();
        if n + len > max_chars {
            out.push('…');
            return out;
        }
        out.push_str(&piece);
        n += len;
    }
    out
}

/// The longest prefix of `s` of at most `max_bytes` bytes that ends on a character boundary.
pub(crate) fn prefix_within(s: &str, max_bytes: usize) -> &str {
    if s.len() <= max_bytes {
        return s;
    }
    let mut end = max_bytes;
    while !s.is_char_boundary(end) {
        end -= 1;
    }
    &s[..end]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn urls_are_shown_without_passwords_or_query_secrets() {
        assert_eq!(
            display_url("http://user:PW@127.0.0.1:8/v1?api_key=K1&x=1&Access_Token=T#f"),
            "http://user:[redacted]@127.0.0.1:8/v1?api_key=[redacted]&x=1&Access_Token=[redacted]#f"
        );
        assert_eq!(
            display_url("http://127.0.0.1:8/v1"),
            "http://127.0.0.1:8/v1"
        );
        assert_eq!(display_url("http://u@h/v1"), "http://u@h/v1");
        // Not a valid URL: still nothing secret shown, and no control characters.
        assert_eq!(
            display_url("u:pw@h:99999/v1?token=abc\u{1b}&q=\u{7}"),
            "u:[redacted]@h:99999/v1?token=[redacted]&q=\\u{7}"
        );
    }

    #[test]
    fn secrets_are_redacted_in_every_spelling() {
        let s = Secrets::new(
            Some("sk-1"),
            "http://me:p%40ss@h/v1?key=a%2Bb&model=m&auth=c+d",
        );
        let text = "sk-1 p%40ss p@ss a%2Bb a+b c+d c d model=m bWU6cEBzcw==";
        assert_eq!(
            s.redact(text),
            "[redacted] [redacted] [redacted] [redacted] [redacted] [redacted] [redacted] model=m \
             [redacted]"
        );
    }

    #[test]
    fn control_characters_are_escaped_and_excerpts_capped() {
        assert_eq!(escape_control("a\u{1b}[31mb\u{7}"), "a\\u{1b}[31mb\\u{7}");
        assert_eq!(escape_control("é\u{202e}"), "é\\u{202e}");
        assert_eq!(excerpt("  abcdef  ", 4), "abcd…");
        assert_eq!(excerpt("ab\n", 10), "ab");
        assert_eq!(excerpt("a\u{1b}b", 3), "a…");
        assert_eq!(prefix_within("aé", 2), "a");
    }
}
