//! Byte offsets → `file:line:col`, so every diagnostic can point into the scenario file, and
//! the `Reporter` that collects a file's diagnostics.

use crate::raw::Name;
use std::fmt;

/// A position in a source file, 1-based like compilers print them.
#[derive(Clone, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub struct Location {
    pub file: String,
    pub line: usize,
    pub column: usize,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // The file name is user text too.
        write!(
            f,
            "{}:{}:{}",
            obtea_logic::echo(&self.file),
            self.line,
            self.column
        )
    }
}

/// The text of one source file with its line starts, for offset → location.
#[derive(Clone, Debug)]
pub struct SourceFile {
    pub name: String,
    text: String,
    line_starts: Vec<usize>,
    /// Every multi-byte character: its byte offset and the extra bytes (beyond one per
    /// character) of it and all before it, so a column is found without rescanning its line
    /// (a 30 000-pattern array on one line made every location cost the line's length).
    wide_chars: Vec<(usize, usize)>,
}

impl SourceFile {
    pub fn new(name: impl Into<String>, text: impl Into<String>) -> Self {
        let text = text.into();
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        let mut extra = 0;
        let wide_chars = text
            .char_indices()
            .filter(|(_, c)| c.len_utf8() > 1)
            .map(|(i, c)| {
                extra += c.len_utf8() - 1;
                (i, extra)
            })
            .collect();
        SourceFile {
            name: name.into(),
            text,
            line_starts,
            wide_chars,
        }
    }

    /// Extra bytes of the multi-byte characters that start before `offset`.
    fn extra_bytes_before(&self, offset: usize) -> usize {
        match self.wide_chars.partition_point(|&(i, _)| i < offset) {
            0 => 0,
            k => self.wide_chars[k - 1].1,
        }
    }

    pub fn text(&self) -> &str {
        &self.text
    }

    /// Location of a byte offset; offsets past the end clamp to the end.
    pub fn location(&self, offset: usize) -> Location {
        let offset = offset.min(self.text.len());
        let line = self.line_starts.partition_point(|&s| s <= offset) - 1;
        let start = self.line_starts[line];
        // Columns count characters, not bytes, so non-ASCII text points at the right place.
        // An offset inside a character points at that character.
        let mut at = offset;
        while !self.text.is_char_boundary(at) {
            at -= 1;
        }
        let extra = self.extra_bytes_before(at) - self.extra_bytes_before(start);
        let column = at - start - extra + 1;
        Location {
            file: self.name.clone(),
            line: line + 1,
            column,
        }
    }
}

/// A problem found in a scenario, with where it is.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Diagnostic {
    pub location: Location,
    pub message: String,
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.location, self.message)
    }
}

/// Collects the diagnostics of one source file.
pub(crate) struct Reporter<'a> {
    pub file: &'a SourceFile,
    pub diags: Vec<Diagnostic>,
}

impl Reporter<'_> {
    /// Records a problem. Messages quote names from the file, so they are echoed safely
    /// (control characters escaped, length capped).
    pub(crate) fn error(&mut self, offset: usize, message: impl Into<String>) {
        let message = message.into();
        self.diags.push(Diagnostic {
            location: self.file.location(offset),
            message: obtea_logic::excerpt(&message, 1, 2 * obtea_logic::MAX_ECHO_CHARS).text,
        });
    }

    /// Byte offset of `inner` bytes into the string value `s`: exact when the TOML string has no
    /// escapes (the common case), else the start of the string.
    pub(crate) fn inner_offset(&self, s: &Name, inner: usize) -> usize {
        let span = s.span();
        let raw = &self.file.text()[span.clone()];
        let quoted = raw.len() == s.get_ref().len() + 2;
        if quoted {
            span.start + 1 + inner
        } else {
            span.start
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_map_to_lines_and_columns() {
        let src = SourceFile::new("f.toml", "ab\ncdé\nx");
        assert_eq!(src.location(0).to_string(), "f.toml:1:1");
        assert_eq!(src.location(3).to_string(), "f.toml:2:1");
        assert_eq!(src.location(7).to_string(), "f.toml:2:4"); // after the two-byte é
        assert_eq!(src.location(999).to_string(), "f.toml:3:2");
    }

    #[test]
    fn columns_count_characters_on_a_long_mixed_line() {
        let line = "é😀a".repeat(1000);
        let src = SourceFile::new("f.toml", format!("x\n{line}"));
        // 1 000 repeats of 3 characters (7 bytes) after the first line's 2 bytes.
        assert_eq!(src.location(2 + 7 * 1000).to_string(), "f.toml:2:3001");
        assert_eq!(src.location(2 + 7 * 500 + 2).to_string(), "f.toml:2:1502");
        // Inside the 4-byte emoji: no underflow, a column on its character.
        assert_eq!(src.location(2 + 3).column, 2);
    }
}
