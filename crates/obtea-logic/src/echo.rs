//! Echoing user text in messages safely: control characters (ESC, BEL, CR, …) become visible
//! escapes such as `\u{1b}` so a goal, file name or model answer cannot drive the terminal, and
//! long text is cut to a window around the point of interest, with `…` where it was cut.
//! Every crate that quotes user input in an error uses [`excerpt`] (or [`echo`], its short form).

/// Most characters of user text an error message quotes (before escaping).
pub const MAX_ECHO_CHARS: usize = 200;

/// A quoted piece of user text, ready to print.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Excerpt {
    /// The window of text, control characters escaped, `…` at each end that was cut.
    pub text: String,
    /// 1-based character column in `text` of the focus column given to [`excerpt`], for
    /// drawing a caret under it.
    pub caret: usize,
}

/// At most `max_chars` characters of `text` around the 1-based character `column`, with control
/// characters escaped (`\u{1b}`, `\t`, `\n`, …) and `…` marking a cut. Never panics: a column
/// past the end points just after the last character.
pub fn excerpt(text: &str, column: usize, max_chars: usize) -> Excerpt {
    let chars: Vec<char> = text.chars().collect();
    let focus = column.saturating_sub(1).min(chars.len());
    let max_chars = max_chars.max(1);
    let (start, end) = if chars.len() <= max_chars {
        (0, chars.len())
    } else {
        // Keep a quarter of the window before the focus, the rest after it.
        let before = max_chars / 4;
        let start = focus.saturating_sub(before).min(chars.len() - max_chars);
        (start, start + max_chars)
    };
    let mut out = String::new();
    let mut caret = 1;
    if start > 0 {
        out.push('…');
    }
    for (i, &c) in chars[start..end].iter().enumerate() {
        if start + i == focus {
            caret = out.chars().count() + 1;
        }
        push_visible(&mut out, c);
    }
    if focus >= end {
        caret = out.chars().count() + 1;
    }
    if end < chars.len() {
        out.push('…');
    }
    Excerpt { text: out, caret }
}

/// `text` as it may appear in a message: [`excerpt`] from its start, [`MAX_ECHO_CHARS`] long.
pub fn echo(text: &str) -> String {
    excerpt(text, 1, MAX_ECHO_CHARS).text
}

/// All of `text` with control, line-separator and bidi-override characters escaped as
/// [`excerpt`] does, never cut: for text that must stay whole (a name in an exported file's
/// comment) yet may not carry a raw control character.
pub fn visible(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        push_visible(&mut out, c);
    }
    out
}

/// `text` with every unsafe character ([`is_unsafe_char`]) but `\n` and `\t` written as a
/// four-digit `\uXXXX` escape: the last filter before a program's output leaves it, for text,
/// XML and JSON alike (such characters occur in JSON output only inside strings, where
/// `\uXXXX` is the same string, so a document stays valid and equal). Borrowed when nothing
/// needs escaping, which is the usual case.
pub fn terminal_safe(text: &str) -> std::borrow::Cow<'_, str> {
    let unsafe_here = |c: char| is_unsafe_char(c) && c != '\n' && c != '\t';
    if !text.chars().any(unsafe_here) {
        return std::borrow::Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 16);
    for c in text.chars() {
        if unsafe_here(c) {
            // Every unsafe character is in the Basic Multilingual Plane: four digits suffice.
            out.push_str(&format!("\\u{:04x}", c as u32));
        } else {
            out.push(c);
        }
    }
    std::borrow::Cow::Owned(out)
}

/// `text` with unsafe characters escaped as [`visible`] does, except line breaks and tabs, which
/// a multi-line message (a caret under a quoted goal) keeps.
pub fn visible_lines(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if c == '\n' || c == '\t' {
            out.push(c);
        } else {
            push_visible(&mut out, c);
        }
    }
    out
}

/// Whether `c` is printed as an escape: C0/C1 controls and DEL, the line and paragraph
/// separators, and the bidi embedding, override, isolate and mark characters (which reorder
/// what a terminal shows).
pub fn is_unsafe_char(c: char) -> bool {
    c.is_control()
        || matches!(
            c,
            '\u{2028}' | '\u{2029}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}'
                | '\u{200e}' | '\u{200f}' | '\u{061c}' | '\u{feff}'
        )
}

fn push_visible(out: &mut String, c: char) {
    if is_unsafe_char(c) {
        // `escape_debug` gives `\t`, `\n`, `\r`, `\0` or `\u{…}` for these.
        out.extend(c.escape_debug());
    } else {
        out.push(c);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_characters_are_escaped() {
        assert_eq!(echo("a\u{1b}[31mb\u{7}"), "a\\u{1b}[31mb\\u{7}");
        assert_eq!(echo("x\ty\r\n"), "x\\ty\\r\\n");
        assert_eq!(echo("Café 🦀"), "Café 🦀");
        assert_eq!(echo("\u{202e}evil"), "\\u{202e}evil");
        assert_eq!(
            echo("a\u{7f}b\u{9b}c\u{2067}d"),
            "a\\u{7f}b\\u{9b}c\\u{2067}d"
        );
        assert_eq!(
            terminal_safe("a\u{1b}[2J\n\tb\u{9b}"),
            "a\\u001b[2J\n\tb\\u009b"
        );
        let doc = serde_json::json!({"name": "x\u{7f}\u{202e}y"}).to_string();
        let back: serde_json::Value = serde_json::from_str(&terminal_safe(&doc)).unwrap();
        assert_eq!(back["name"], "x\u{7f}\u{202e}y");
        assert_eq!(visible(&"\u{1b}".repeat(300)).len(), 300 * 6);
    }

    #[test]
    fn long_text_is_cut_around_the_column() {
        let long = "x".repeat(1000) + "HERE" + &"y".repeat(1000);
        let e = excerpt(&long, 1001, 40);
        assert!(
            e.text.starts_with('…') && e.text.ends_with('…'),
            "{}",
            e.text
        );
        assert_eq!(e.text.chars().count(), 42);
        let at: String = e.text.chars().skip(e.caret - 1).take(4).collect();
        assert_eq!(at, "HERE");
        let short = excerpt("a & b", 3, 40);
        assert_eq!((short.text.as_str(), short.caret), ("a & b", 3));
        // The caret counts escapes as what they print.
        let esc = excerpt("\u{1b}x", 2, 40);
        assert_eq!(esc.caret, 7);
        assert_eq!(excerpt("ab", 99, 40).caret, 3);
        assert_eq!(echo(&"z".repeat(5000)).chars().count(), MAX_ECHO_CHARS + 1);
        assert_eq!(excerpt("", 1, 0).text, "");
    }
}
