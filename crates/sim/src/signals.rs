//! Interrupted cleanly: on SIGINT, SIGTERM or SIGHUP the temporaries of the outputs being
//! written are removed and the process exits with the conventional status 128 + signal
//! (130 for SIGINT, 143 for SIGTERM), so an output folder is left absent, as the complete
//! old run, or as the complete new run — never half written.
//!
//! Every temporary made by `crate::atomic` is tracked here until it is renamed into
//! place or removed. A multi-rename commit (an old run moved aside, the new one moved in,
//! the old one removed) holds `commit_guard`, and the signal handler waits for it, so a
//! signal never lands between two renames. SIGKILL cannot be caught: the temporary
//! siblings it leaves are removed by the next write of the same folder
//! (`atomic::replace_dir_atomic` removes siblings of processes that have ended).

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, MutexGuard};

/// Temporaries not yet renamed into place or removed.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
/// Held across a multi-rename commit; the signal handler takes it before cleaning up.
static COMMIT: Mutex<()> = Mutex::new(());
/// Set when a signal arrived: the handler is cleaning up and will end the process.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

fn lock<T>(m: &'static Mutex<T>) -> MutexGuard<'static, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Tracks a temporary (file or folder) for removal on a signal.
pub(crate) fn track(path: &Path) {
    lock(&PENDING).push(path.to_path_buf());
}

/// Stops tracking a temporary (renamed into place or removed).
pub(crate) fn untrack(path: &Path) {
    let mut pending = lock(&PENDING);
    if let Some(i) = pending.iter().rposition(|p| p == path) {
        pending.swap_remove(i);
    }
}

/// Held while several renames must happen together.
pub(crate) fn commit_guard() -> MutexGuard<'static, ()> {
    lock(&COMMIT)
}

/// Removes every tracked temporary that still exists; returns how many were removed.
pub fn remove_pending() -> usize {
    let mut pending = lock(&PENDING);
    let mut removed = 0;
    for path in pending.drain(..) {
        removed += usize::from(remove_now(&path));
    }
    removed
}

/// Removes a temporary that another thread may still be writing into: a folder is first
/// renamed to a fresh name of the same pattern (so no new file can appear in it), then
/// removed.
fn remove_now(path: &Path) -> bool {
    if !path.is_dir() {
        return std::fs::remove_file(path).is_ok();
    }
    static K: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or(".out.tmp");
    let k = K.fetch_add(1, Ordering::Relaxed);
    let dead = path.with_file_name(format!("{name}-gone{k}"));
    let target = if std::fs::rename(path, &dead).is_ok() {
        dead
    } else {
        path.to_path_buf()
    };
    // A writer racing a removal in place can refill the folder: try a few times.
    (0..10).any(|_| std::fs::remove_dir_all(&target).is_ok() || !target.exists())
}

/// True once a signal arrived (the process is about to exit with 128 + signal).
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// Blocks for good once a signal arrived, so that the handler's exit status (not an error
/// from the outputs it just removed) ends the process; returns at once otherwise. Call it
/// before reporting a result.
pub fn hold_if_interrupted() {
    while interrupted() {
        std::thread::park();
    }
}

/// Installs the handler: on SIGINT, SIGTERM or SIGHUP, wait for a commit in progress,
/// remove the tracked temporaries and exit with status 128 + signal. Call it once, early
/// in `main`; a second call installs a second (harmless) listener.
///
/// # Errors
/// When the signal handlers cannot be registered.
#[cfg(unix)]
pub fn exit_cleanly_on_signals() -> std::io::Result<()> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])?;
    std::thread::Builder::new()
        .name("vtol-signals".into())
        .spawn(move || {
            if let Some(signal) = signals.forever().next() {
                INTERRUPTED.store(true, Ordering::SeqCst);
                let _commit = commit_guard();
                remove_pending();
                std::process::exit(128 + signal);
            }
        })?;
    Ok(())
}

/// Without Unix signals there is nothing to install.
///
/// # Errors
/// Never.
#[cfg(not(unix))]
pub fn exit_cleanly_on_signals() -> std::io::Result<()> {
    Ok(())
}
