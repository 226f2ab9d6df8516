//! Reading input files: from the file system, or from files held in memory under a path.
//!
//! Every loader of glint (maps, meshes, glTF files with their buffers and images, scene
//! files) reads through [`read`], so a front end without a file system (the web page,
//! crates/glint-web) hands its dropped files to [`provide`] and then loads them by path as
//! the CLI does: a .gltf finds its .bin and textures beside it, relative URIs included.
//! Provided files shadow the file system; paths are compared as given (no normalisation
//! beyond `Path`'s component comparison).

use std::collections::HashMap;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};

/// The files held in memory, by path.
fn provided() -> &'static Mutex<HashMap<PathBuf, Arc<[u8]>>> {
    static FILES: OnceLock<Mutex<HashMap<PathBuf, Arc<[u8]>>>> = OnceLock::new();
    FILES.get_or_init(|| Mutex::new(HashMap::new()))
}

fn lock() -> std::sync::MutexGuard<'static, HashMap<PathBuf, Arc<[u8]>>> {
    provided().lock().unwrap_or_else(|p| p.into_inner())
}

/// Holds `bytes` in memory as the file at `path` (replacing one provided before), for
/// every later [`read`] of that path.
pub fn provide(path: impl Into<PathBuf>, bytes: impl Into<Arc<[u8]>>) {
    lock().insert(path.into(), bytes.into());
}

/// Forgets every file held in memory under `folder` (the folder itself included).
pub fn forget_under(folder: &Path) {
    lock().retain(|p, _| !p.starts_with(folder));
}

/// The bytes of the file at `path`: the provided one, else the file system's.
pub fn read(path: &Path) -> io::Result<Vec<u8>> {
    if let Some(b) = lock().get(path) {
        return Ok(b.to_vec());
    }
    std::fs::read(path)
}

/// The file at `path` as UTF-8 text ([`read`]).
pub fn read_to_string(path: &Path) -> io::Result<String> {
    String::from_utf8(read(path)?).map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e))
}

/// Whether `path` is a provided file or a file of the file system.
pub fn is_file(path: &Path) -> bool {
    lock().contains_key(path) || path.is_file()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn provided_files_shadow_the_file_system_and_are_forgotten() {
        let dir = tempfile::tempdir().unwrap();
        let on_disk = dir.path().join("a.txt");
        std::fs::write(&on_disk, b"disk").unwrap();
        assert_eq!(read(&on_disk).unwrap(), b"disk");
        provide(on_disk.clone(), b"memory".to_vec());
        let only_provided = dir.path().join("sub/b.bin");
        provide(only_provided.clone(), vec![1u8, 2, 3]);
        assert_eq!(read(&on_disk).unwrap(), b"memory");
        assert_eq!(read(&only_provided).unwrap(), [1, 2, 3]);
        assert!(is_file(&only_provided));
        forget_under(dir.path());
        assert_eq!(read_to_string(&on_disk).unwrap(), "disk");
        assert!(!is_file(&only_provided));
        assert_eq!(
            read(&only_provided).unwrap_err().kind(),
            io::ErrorKind::NotFound
        );
    }
}
