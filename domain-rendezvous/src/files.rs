//! Atomic output: every file is written to a temporary sibling and renamed over its path, so a
//! reader — or a batch interrupted and resumed — never sees half a file.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use serde::Serialize;

use crate::RendezvousError;

/// A fresh hidden temporary path beside `path` (same directory, so the rename stays on one file
/// system), ending like `path` (the PNG encoder picks the format from the extension).
pub(crate) fn temp_path(path: &Path) -> PathBuf {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let name = path
        .file_name()
        .map_or_else(Default::default, |n| n.to_string_lossy());
    path.with_file_name(format!(".tmp-{}-{n}.{name}", std::process::id()))
}

/// Moves `temp` over `path`; on failure removes `temp`.
pub(crate) fn commit(temp: &Path, path: &Path) -> Result<(), RendezvousError> {
    std::fs::rename(temp, path).map_err(|e| {
        let _ = std::fs::remove_file(temp);
        RendezvousError::io(path)(e)
    })
}

/// Writes `bytes` to `path` atomically.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), RendezvousError> {
    let temp = temp_path(path);
    std::fs::write(&temp, bytes).map_err(RendezvousError::io(&temp))?;
    commit(&temp, path)
}

/// Writes `value` as pretty JSON to `path` atomically.
pub(crate) fn write_json(path: &Path, value: &impl Serialize) -> Result<(), RendezvousError> {
    let json = serde_json::to_vec_pretty(value).map_err(|source| RendezvousError::Json {
        path: path.to_owned(),
        source,
    })?;
    write_atomic(path, &json)
}

/// Creates `dir` and its parents.
pub(crate) fn create_dir(dir: &Path) -> Result<(), RendezvousError> {
    std::fs::create_dir_all(dir).map_err(RendezvousError::io(dir))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_atomic_write_leaves_only_the_file() {
        let dir = std::env::temp_dir().join(format!("rdv-files-{}", std::process::id()));
        create_dir(&dir).unwrap();
        let path = dir.join("a.json");
        write_json(&path, &[1, 2, 3]).unwrap();
        write_json(&path, &[4]).unwrap();
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("a.json")]);
        let back: Vec<i32> = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
        assert_eq!(back, vec![4]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
