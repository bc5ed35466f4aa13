//! Reading an input file with a size cap, refusing anything that is not a regular file
//! (`/dev/zero`, a FIFO, a directory) before reading it, and never blocking on one: the
//! metadata is checked first, the file is opened non-blocking on unix, and the opened handle is
//! checked again (a file swapped for a FIFO in between is refused too).

use obtea_logic::echo;
use std::io::Read;
use std::path::Path;

/// Default size cap for scenario files: 64 MiB (the largest bundled scenario is ~100 KiB).
pub const DEFAULT_MAX_FILE_BYTES: u64 = 64 << 20;

/// Why an input file could not be read. Paths are echoed safely in messages.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    #[error("cannot read {}: {source}", echo(path))]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("cannot read {}: it is {kind}, not a regular file", echo(path))]
    NotRegularFile { path: String, kind: &'static str },
    #[error(
        "cannot read {}: it has {size} bytes, more than the limit of {max} bytes",
        echo(path)
    )]
    TooLarge { path: String, size: u64, max: u64 },
    #[error(
        "cannot read {}: not UTF-8 text (invalid byte at offset {offset})",
        echo(path)
    )]
    NotUtf8 { path: String, offset: usize },
}

impl ReadError {
    /// The path as given.
    pub fn path(&self) -> &str {
        match self {
            ReadError::Io { path, .. }
            | ReadError::NotRegularFile { path, .. }
            | ReadError::TooLarge { path, .. }
            | ReadError::NotUtf8 { path, .. } => path,
        }
    }

    /// The file is over the size cap: a limit (exit 5 in the CLI), not a defect of the input.
    pub fn is_limit(&self) -> bool {
        matches!(self, ReadError::TooLarge { .. })
    }
}

fn kind_of(t: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() {
        "a directory"
    } else {
        "not a regular file"
    }
}

/// The text of the regular file at `path`, if it has at most `max_bytes` bytes of UTF-8.
pub fn read_file_capped(path: impl AsRef<Path>, max_bytes: u64) -> Result<String, ReadError> {
    let path = path.as_ref();
    let name = || path.display().to_string();
    let io = |source| ReadError::Io {
        path: name(),
        source,
    };
    let check = |meta: &std::fs::Metadata| {
        if !meta.is_file() {
            return Err(ReadError::NotRegularFile {
                path: name(),
                kind: kind_of(meta.file_type()),
            });
        }
        if meta.len() > max_bytes {
            return Err(ReadError::TooLarge {
                path: name(),
                size: meta.len(),
                max: max_bytes,
            });
        }
        Ok(())
    };
    check(&std::fs::metadata(path).map_err(io)?)?;
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    let file = options.open(path).map_err(io)?;
    check(&file.metadata().map_err(io)?)?;
    let mut bytes = Vec::new();
    // One byte more than the cap tells a file that grew since `metadata` from one that fits.
    file.take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > max_bytes {
        return Err(ReadError::TooLarge {
            path: name(),
            size: bytes.len() as u64,
            max: max_bytes,
        });
    }
    String::from_utf8(bytes).map_err(|e| ReadError::NotUtf8 {
        path: name(),
        offset: e.utf8_error().valid_up_to(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("obtea-read-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join(name)
    }

    #[test]
    fn regular_files_within_the_cap_are_read() {
        let p = temp("ok.txt");
        std::fs::write(&p, "héllo").unwrap();
        assert_eq!(read_file_capped(&p, 6).unwrap(), "héllo");
        let e = read_file_capped(&p, 5).unwrap_err();
        assert!(
            matches!(
                e,
                ReadError::TooLarge {
                    size: 6,
                    max: 5,
                    ..
                }
            ),
            "{e}"
        );
        std::fs::write(&p, b"ab\xffcd").unwrap();
        let e = read_file_capped(&p, 100).unwrap_err();
        assert!(matches!(e, ReadError::NotUtf8 { offset: 2, .. }), "{e}");
        let e = read_file_capped(temp("missing.txt"), 100).unwrap_err();
        assert!(matches!(e, ReadError::Io { .. }), "{e}");
    }

    #[cfg(unix)]
    #[test]
    fn devices_directories_and_fifos_are_refused_without_reading() {
        let e = read_file_capped("/dev/zero", 1 << 30).unwrap_err();
        assert!(
            matches!(
                e,
                ReadError::NotRegularFile {
                    kind: "a character device",
                    ..
                }
            ),
            "{e}"
        );
        let e = read_file_capped(std::env::temp_dir(), 100).unwrap_err();
        assert!(matches!(
            e,
            ReadError::NotRegularFile {
                kind: "a directory",
                ..
            }
        ));
        // A FIFO with no writer: opening it for reading would block forever.
        let fifo = temp("fifo");
        let _ = std::fs::remove_file(&fifo);
        let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
        // SAFETY: `c` is a valid NUL-terminated path.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        let e = read_file_capped(&fifo, 100).unwrap_err();
        assert!(
            matches!(e, ReadError::NotRegularFile { kind: "a FIFO", .. }),
            "{e}"
        );
        assert!(e.to_string().contains("not a regular file"));
    }

    #[test]
    fn paths_are_echoed_safely() {
        let e = read_file_capped("no\u{1b}[2Jsuch", 10).unwrap_err();
        assert!(e.to_string().contains("no\\u{1b}[2Jsuch"), "{e}");
        assert_eq!(e.path(), "no\u{1b}[2Jsuch");
    }
}
