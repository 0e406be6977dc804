//! SIGINT and SIGTERM (formats.md 1.1 "Safe outputs"): the run's temporary files are removed and
//! the process exits with 130 or 143. A thread of `signal-hook` waits for the signals; the files
//! are listed in a registry that [`crate::cli_outputs`] keeps under a lock, so the handler never
//! runs in the middle of a creation or of the final renames; a signal after the renames (the run
//! has succeeded) is ignored, so the status stays 0 and matches the complete files.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, MutexGuard};

static REGISTRY: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
/// Set (under the registry's lock) once the outputs were renamed into place: the run has
/// succeeded, so a signal that arrives later changes nothing and the exit status stays 0.
static COMMITTED: AtomicBool = AtomicBool::new(false);

/// The registry of temporary files, locked.
pub struct Registry(MutexGuard<'static, Vec<PathBuf>>);

impl Registry {
    pub fn register(&mut self, path: &Path) {
        self.0.push(path.to_path_buf());
    }

    pub fn forget(&mut self, path: &Path) {
        self.0.retain(|p| p != path);
    }

    /// The targets are in place (called with the lock held, after the renames).
    pub fn committed(&mut self) {
        COMMITTED.store(true, Ordering::SeqCst);
    }
}

/// Locks the registry (a poisoned lock is still usable: it only holds paths).
pub fn lock() -> Registry {
    Registry(REGISTRY.lock().unwrap_or_else(|e| e.into_inner()))
}

/// Starts the signal thread. Without it (e.g. the handler could not be installed) the run
/// still works; an interrupted run would then leave its temporary files.
pub fn install() {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) else {
        return;
    };
    let _ = std::thread::Builder::new()
        .name("signals".into())
        .spawn(move || {
            if let Some(sig) = signals.forever().next() {
                let reg = lock();
                if COMMITTED.load(Ordering::SeqCst) {
                    // the run has succeeded and its files are whole: let it end with 0
                    return;
                }
                for p in reg.0.iter() {
                    let _ = std::fs::remove_file(p);
                }
                std::process::exit(128 + sig);
            }
        });
}
