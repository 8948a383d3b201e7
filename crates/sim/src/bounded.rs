//! Reading files with a size bound: a file larger than the bound (or an endless one, such
//! as `/dev/zero`) is refused after reading at most the bound, never read whole.

use std::io::Read;
use std::path::Path;

pub use crate::scenario::check::MAX_SCENARIO_BYTES;

/// Reads `path` as UTF-8 text of at most `limit` bytes.
///
/// # Errors
/// The file's read error, or [`std::io::ErrorKind::InvalidData`] when it holds more than
/// `limit` bytes (the message names the limit) or is not UTF-8.
pub fn read_to_string_at_most(path: &Path, limit: u64) -> std::io::Result<String> {
    let file = std::fs::File::open(path)?;
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("holds more than {limit} bytes, the most read"),
        ));
    }
    String::from_utf8(bytes)
        .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_over_the_limit_is_refused_and_one_at_it_is_read() {
        let dir = std::env::temp_dir().join(format!("vtol-bounded-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap_or_default();
        let path = dir.join("f.txt");
        std::fs::write(&path, "abcdef").unwrap_or_default();
        assert_eq!(
            read_to_string_at_most(&path, 6).ok().as_deref(),
            Some("abcdef")
        );
        let e = read_to_string_at_most(&path, 5).expect_err("over the limit");
        assert!(e.to_string().contains("more than 5 bytes"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[cfg(unix)]
    #[test]
    fn an_endless_file_is_refused_not_read_for_ever() {
        let e = read_to_string_at_most(Path::new("/dev/zero"), 1 << 10).expect_err("endless");
        assert!(e.to_string().contains("more than 1024 bytes"), "{e}");
    }
}
