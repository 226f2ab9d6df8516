//! The temporary files and folders that atomic writes have in flight, so that an
//! interrupted program (Ctrl-C) can remove them before it exits.
//!
//! A write registers its temporary path ([`Temporary::new`]) and renames it into place
//! inside [`Temporary::commit`], which holds the registry's lock: an interrupt handler
//! calling [`remove_all`] either runs before the commit (and removes the temporary; the
//! destination is untouched) or after it (nothing is left to remove), never in between.

use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn pending() -> MutexGuard<'static, Vec<PathBuf>> {
    // A panic while holding the lock leaves the list itself consistent.
    PENDING.lock().unwrap_or_else(|p| p.into_inner())
}

/// A registered temporary path; dropping it unregisters the path (it does not delete it).
#[derive(Debug)]
pub struct Temporary {
    path: PathBuf,
}

impl Temporary {
    /// Registers `path` (a file or a folder about to be created).
    pub fn new(path: &Path) -> Temporary {
        pending().push(path.to_path_buf());
        Temporary {
            path: path.to_path_buf(),
        }
    }

    /// The temporary path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Runs `rename` (what moves the temporary into place) with the registry locked, then
    /// unregisters the path.
    pub fn commit<T>(self, rename: impl FnOnce(&Path) -> T) -> T {
        let mut list = pending();
        let out = rename(&self.path);
        list.retain(|p| p != &self.path);
        drop(list);
        std::mem::forget(self);
        out
    }
}

impl Drop for Temporary {
    fn drop(&mut self) {
        pending().retain(|p| p != &self.path);
    }
}

/// Removes every registered temporary file and folder and returns the registry's lock,
/// which the caller holds until it exits (so that no commit starts afterwards).
pub fn remove_all() -> MutexGuard<'static, Vec<PathBuf>> {
    let mut list = pending();
    for p in list.drain(..) {
        if p.is_dir() {
            let _ = std::fs::remove_dir_all(&p);
        } else {
            let _ = std::fs::remove_file(&p);
        }
    }
    list
}
