//! Atomic file writes: every output file is written to a temporary sibling in the same
//! folder, then renamed over the target, so a reader never sees a half file and a failure
//! leaves the previous file (or none) in place.

use std::path::{Path, PathBuf};

use crate::error::OutputError;

pub(crate) fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// A temporary sibling of `path`: same folder, hidden, unique to this process and call,
/// keeping the extension (image encoders choose the format by it).
pub(crate) fn temp_sibling(path: &Path) -> PathBuf {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let k = COUNTER.fetch_add(1, Ordering::Relaxed);
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("out");
    let ext = path.extension().and_then(|s| s.to_str()).unwrap_or("tmp");
    let name = format!(".{stem}.tmp-{}-{k}.{ext}", std::process::id());
    let tmp = path.with_file_name(name);
    crate::signals::track(&tmp);
    tmp
}

/// Removes a temporary that will not be committed.
pub(crate) fn discard(tmp: &Path) {
    if tmp.is_dir() {
        let _ = std::fs::remove_dir_all(tmp);
    } else {
        let _ = std::fs::remove_file(tmp);
    }
    crate::signals::untrack(tmp);
}

/// The process id in the name of a temporary sibling of `path` (as made by
/// [`temp_sibling`]), or `None` when `name` is not one.
fn sibling_pid(path: &Path, name: &str) -> Option<u32> {
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("out");
    let ext = path.extension().and_then(|s| s.to_str()).unwrap_or("tmp");
    let rest = name
        .strip_prefix(&format!(".{stem}.tmp-"))?
        .strip_suffix(&format!(".{ext}"))?;
    let (pid, k) = rest.split_once('-')?;
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    (digits(pid) && digits(k)).then(|| pid.parse().ok())?
}

/// Removes the temporary siblings of `path` left by processes that have ended (a run
/// killed by SIGKILL cannot clean up after itself). Siblings of a live process, or all of
/// them where liveness cannot be told (no `/proc`), are kept. Returns how many were removed.
pub fn remove_stale_siblings(path: &Path) -> usize {
    let proc = Path::new("/proc");
    if !proc.join("self").exists() {
        return 0;
    }
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let Ok(entries) = std::fs::read_dir(parent) else {
        return 0;
    };
    let mut removed = 0;
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name.to_str().and_then(|n| sibling_pid(path, n)) else {
            continue;
        };
        if pid == std::process::id() || proc.join(pid.to_string()).exists() {
            continue;
        }
        let p = entry.path();
        let gone = if p.is_dir() {
            std::fs::remove_dir_all(&p)
        } else {
            std::fs::remove_file(&p)
        };
        removed += usize::from(gone.is_ok());
    }
    removed
}

/// Moves a finished temporary file over `path` (removing the temporary on failure).
pub(crate) fn commit(tmp: &Path, path: &Path) -> Result<(), OutputError> {
    let moved = std::fs::rename(tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(tmp);
        io_err(path)(e)
    });
    crate::signals::untrack(tmp);
    moved
}

/// Writes `bytes` to `path` atomically (temporary file in the same folder, fsync, rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    use std::io::Write;
    let tmp = temp_sibling(path);
    let result = (|| {
        let mut file = std::fs::File::create(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()
    })();
    if let Err(e) = result {
        discard(&tmp);
        return Err(io_err(path)(e));
    }
    commit(&tmp, path)
}

/// Writes a whole folder atomically: `fill` writes into a temporary sibling of `dir`,
/// which is then renamed into place. An existing `dir` is replaced only after the new
/// one is complete (renamed aside, the new one renamed in, the old one removed), and only
/// when it is empty or a run folder (holds `marker`): any other folder is refused, so a
/// mistaken `--out` never deletes unrelated files. On failure the temporary is removed
/// and `dir` is left as it was. Temporary siblings of `dir` left by ended processes (a
/// run killed by SIGKILL) are removed first ([`remove_stale_siblings`]); on SIGINT or
/// SIGTERM the temporaries are removed by [`crate::signals`]. Returns `fill`'s result with paths under `dir`.
pub fn replace_dir_atomic<F>(dir: &Path, marker: &str, fill: F) -> Result<Vec<PathBuf>, OutputError>
where
    F: FnOnce(&Path) -> Result<Vec<PathBuf>, OutputError>,
{
    let refuse = |why: &str| OutputError::Io {
        path: dir.display().to_string(),
        source: std::io::Error::other(why.to_string()),
    };
    if dir.file_name().is_none() {
        return Err(refuse(
            "the output folder needs a name of its own (not `.`, `..` or `/`)",
        ));
    }
    if dir.exists() {
        let empty = std::fs::read_dir(dir)
            .map_err(io_err(dir))?
            .next()
            .is_none();
        if !empty && !dir.join(marker).is_file() {
            return Err(refuse(&format!(
                "exists and is not a run folder (no {marker}): refusing to replace it"
            )));
        }
    }
    if let Some(parent) = dir.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(io_err(parent))?;
    }
    remove_stale_siblings(dir);
    let tmp = temp_sibling(dir);
    if let Err(e) = std::fs::create_dir(&tmp) {
        crate::signals::untrack(&tmp);
        return Err(io_err(&tmp)(e));
    }
    let files = match fill(&tmp) {
        Ok(files) => files,
        Err(e) => {
            discard(&tmp);
            return Err(e);
        }
    };
    // The renames happen together: a signal waits for them (see `crate::signals`).
    let _commit = crate::signals::commit_guard();
    let old = dir.exists().then(|| temp_sibling(dir));
    if let Some(old) = &old
        && let Err(e) = std::fs::rename(dir, old)
    {
        crate::signals::untrack(old);
        discard(&tmp);
        return Err(io_err(dir)(e));
    }
    if let Err(e) = std::fs::rename(&tmp, dir) {
        // Put the old run back.
        if let Some(old) = &old {
            let _ = std::fs::rename(old, dir);
            crate::signals::untrack(old);
        }
        discard(&tmp);
        return Err(io_err(dir)(e));
    }
    crate::signals::untrack(&tmp);
    if let Some(old) = &old {
        discard(old);
    }
    Ok(files
        .into_iter()
        .map(|f| f.strip_prefix(&tmp).map_or(f.clone(), |rel| dir.join(rel)))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fresh_dir(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("vtol-atomic-{}-{tag}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .map(|rd| {
                rd.filter_map(|e| e.ok())
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .collect()
            })
            .unwrap_or_default();
        v.sort();
        v
    }

    #[test]
    fn atomic_write_replaces_whole_and_cleans_up() {
        let dir = fresh_dir("atomic");
        std::fs::create_dir_all(&dir).unwrap_or_default();
        let path = dir.join("file.txt");
        write_atomic(&path, b"old contents").unwrap_or_else(|e| panic!("{e}"));
        write_atomic(&path, b"new").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(std::fs::read(&path).unwrap_or_default(), b"new");
        assert_eq!(names(&dir), ["file.txt"]);
        // A target that cannot be replaced (a non-empty folder) fails, leaves it intact and
        // removes the temporary file.
        let blocked = dir.join("blocked");
        std::fs::create_dir_all(blocked.join("inner")).unwrap_or_default();
        assert!(write_atomic(&blocked, b"data").is_err());
        assert!(blocked.join("inner").is_dir());
        assert_eq!(names(&dir), ["blocked", "file.txt"]);
        // A folder that does not exist: error, nothing created.
        assert!(write_atomic(&dir.join("missing").join("f.txt"), b"x").is_err());
        assert!(!dir.join("missing").exists());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
