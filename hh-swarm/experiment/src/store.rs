//! A folder of per-run JSON files, and the atomic write every file of an experiment goes
//! through.
//!
//! A file is written to a temporary file beside it — hidden, named after the target plus a
//! random part unique to this writer (`tempfile`), ending in [`TEMP_SUFFIX`] — synced, and
//! persisted over the target by a rename on the same file system: a reader sees the old file or
//! the whole new one, never a part. A failed write removes its temporary file; only a killed
//! process leaves one behind. Such leftovers are ignored — never read as runs and never swept:
//! another process writing into the same folder (a shard of the same batch) may own them.

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use serde::Serialize;
use serde::de::DeserializeOwned;
use tempfile::NamedTempFile;

use crate::ExperimentError;

/// How the name of a temporary file ends (before any extension an encoder needs).
pub const TEMP_SUFFIX: &str = ".tmp";

/// A new, empty temporary file beside `path`: `.<name>.<random>.tmp<extension>`, so an encoder
/// that picks its format by extension (`extension` = ".png") still finds it. `path`'s folder is
/// created if need be.
pub fn temp_beside(path: &Path, extension: &str) -> io::Result<NamedTempFile> {
    let dir = match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    };
    fs::create_dir_all(dir)?;
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    let prefix = format!(".{name}.");
    let suffix = format!("{TEMP_SUFFIX}{extension}");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(&suffix);
    // The mode `File::create` uses (before the umask), not tempfile's owner-only default:
    // results are meant to be shared.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(fs::Permissions::from_mode(0o666));
    }
    builder.tempfile_in(dir)
}

/// Writes `bytes` to `path` atomically (see the module docs), creating `path`'s folder.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut temp = temp_beside(path, "")?;
    temp.write_all(bytes)?;
    temp.as_file().sync_all()?;
    temp.persist(path).map(drop).map_err(|e| e.error)
}

/// A folder of per-run JSON files, addressed by keys such as `flat/roulette/007`
/// (`<dir>/flat/roulette/007.json`).
#[derive(Clone, Debug)]
pub struct RunStore {
    dir: PathBuf,
}

/// What the store holds for a key.
#[derive(Clone, Debug, PartialEq)]
pub enum Stored<T> {
    /// No file.
    Missing,
    /// A file that does not parse as a `T` (another build's format, or edited by hand).
    Unreadable,
    Found(T),
}

impl RunStore {
    /// Opens (creating) `dir`.
    pub fn open(dir: impl Into<PathBuf>) -> Result<Self, ExperimentError> {
        let dir = dir.into();
        fs::create_dir_all(&dir).map_err(ExperimentError::io(&dir))?;
        Ok(Self { dir })
    }

    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The file of run `key`.
    pub fn path(&self, key: &str) -> PathBuf {
        self.dir.join(format!("{key}.json"))
    }

    /// What the store holds for `key`.
    pub fn load<T: DeserializeOwned>(&self, key: &str) -> Stored<T> {
        match fs::read_to_string(self.path(key)) {
            Err(e) if e.kind() == io::ErrorKind::NotFound => Stored::Missing,
            Err(_) => Stored::Unreadable,
            Ok(text) => serde_json::from_str(&text).map_or(Stored::Unreadable, Stored::Found),
        }
    }

    /// Stores the result of `key` atomically, as pretty JSON.
    pub fn save<T: Serialize>(&self, key: &str, value: &T) -> Result<(), ExperimentError> {
        crate::report::write_json(&self.path(key), value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stored_runs_come_back_and_a_killed_writers_temp_file_is_left_alone() {
        let dir = tempfile::tempdir().unwrap();
        let store = RunStore::open(dir.path()).unwrap();
        store.save("flat/roulette/001", &vec![1.5, 2.5]).unwrap();
        assert_eq!(
            store.load::<Vec<f64>>("flat/roulette/001"),
            Stored::Found(vec![1.5, 2.5])
        );
        assert_eq!(store.load::<Vec<f64>>("flat/roulette/002"), Stored::Missing);
        // What a writer killed mid-write leaves: its temporary file, never the run's file.
        let leftover = dir.path().join("flat/roulette/.002.json.a1b2c3.tmp");
        fs::write(&leftover, "{ half").unwrap();
        let store = RunStore::open(dir.path()).unwrap();
        assert_eq!(store.load::<Vec<f64>>("flat/roulette/002"), Stored::Missing);
        assert!(
            leftover.exists(),
            "another writer's temp file is not touched"
        );
        fs::write(store.path("flat/roulette/003"), "{ not a run").unwrap();
        assert_eq!(
            store.load::<Vec<f64>>("flat/roulette/003"),
            Stored::Unreadable
        );
    }

    #[test]
    fn an_atomic_write_leaves_only_the_file_and_replaces_it_whole() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("sub/report.md");
        write_atomic(&path, b"first").unwrap();
        write_atomic(&path, b"second").unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "second");
        let names: Vec<_> = fs::read_dir(dir.path().join("sub"))
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["report.md"]);
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = fs::metadata(&path).unwrap().permissions().mode();
            assert_ne!(mode & 0o044, 0, "readable beyond its owner: {mode:o}");
        }
    }

    #[test]
    fn a_failed_write_leaves_nothing_behind() {
        let dir = tempfile::tempdir().unwrap();
        // The target is a folder: the rename fails, and the temporary file goes with it.
        let target = dir.path().join("taken");
        fs::create_dir(&target).unwrap();
        fs::write(target.join("inside"), "x").unwrap();
        assert!(write_atomic(&target, b"text").is_err());
        let names: Vec<_> = fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["taken"]);
    }
}
