//! Batches of seeded runs, after mahf's experiments: runs go in parallel on a local rayon pool,
//! each one's result is written to its own file as soon as it finishes (atomically: a temp file
//! renamed into place), and a batch started again on the same folder skips the runs already
//! there — so a killed batch resumes with nothing lost or duplicated. Results never depend on
//! the thread count: each run is a pure function of its own key and seed.

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::Serialize;
use serde::de::DeserializeOwned;

/// The suffix of files still being written; a batch that starts removes any left over.
const TEMP_SUFFIX: &str = ".partial";

/// Writes `bytes` to `path` atomically: readers see the old file or the whole new one, never a
/// part. The temp file sits beside the target, so the rename stays on one file system.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    if let Some(parent) = path.parent() {
        fs::create_dir_all(parent)?;
    }
    let mut temp = path.as_os_str().to_owned();
    temp.push(TEMP_SUFFIX);
    let temp = PathBuf::from(temp);
    {
        let mut file = fs::File::create(&temp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
    }
    fs::rename(&temp, path)
}

/// A folder of per-run JSON files, addressed by keys such as `flat/roulette/007`.
#[derive(Clone, Debug)]
pub struct RunStore {
    dir: PathBuf,
}

impl RunStore {
    /// Opens (creating) `dir` and removes files a killed batch left half-written.
    pub fn open(dir: impl Into<PathBuf>) -> io::Result<Self> {
        let dir = dir.into();
        fs::create_dir_all(&dir)?;
        remove_partials(&dir)?;
        Ok(Self { dir })
    }

    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The file of run `key`.
    pub fn path(&self, key: &str) -> PathBuf {
        self.dir.join(format!("{key}.json"))
    }

    /// The stored result of `key`, if there is a readable one.
    pub fn load<T: DeserializeOwned>(&self, key: &str) -> Option<T> {
        let text = fs::read_to_string(self.path(key)).ok()?;
        serde_json::from_str(&text).ok()
    }

    /// Stores the result of `key` atomically.
    pub fn save<T: Serialize>(&self, key: &str, value: &T) -> io::Result<()> {
        let text = serde_json::to_string_pretty(value).map_err(io::Error::other)?;
        write_atomic(&self.path(key), text.as_bytes())
    }
}

fn remove_partials(dir: &Path) -> io::Result<()> {
    for entry in fs::read_dir(dir)? {
        let path = entry?.path();
        if path.is_dir() {
            remove_partials(&path)?;
        } else if path.to_string_lossy().ends_with(TEMP_SUFFIX) {
            fs::remove_file(&path)?;
        }
    }
    Ok(())
}

/// The most worker threads a batch may ask for (each is a real thread).
pub const MAX_THREADS: usize = 256;

/// Runs `work` on every job on a pool of `threads` threads (0: one per core) and returns the
/// results in job order. `on_done(index, &result)` is called as each finishes (from the worker
/// thread), for a progress bar or to store the result at once.
pub fn run_parallel<J, R, F, D>(
    jobs: &[J],
    threads: usize,
    work: F,
    on_done: D,
) -> Result<Vec<R>, rayon::ThreadPoolBuildError>
where
    J: Sync,
    R: Send,
    F: Fn(&J) -> R + Sync,
    D: Fn(usize, &R) + Sync,
{
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    Ok(pool.install(|| {
        jobs.par_iter()
            .enumerate()
            .map(|(i, job)| {
                let result = work(job);
                on_done(i, &result);
                result
            })
            .collect()
    }))
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::{AtomicUsize, Ordering};

    use super::*;

    fn temp_dir(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("hh-swarm-batch-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        dir
    }

    #[test]
    fn stored_runs_come_back_and_partial_files_are_swept_away() {
        let dir = temp_dir("store");
        let store = RunStore::open(&dir).unwrap();
        store.save("flat/roulette/001", &vec![1.5, 2.5]).unwrap();
        assert_eq!(
            store.load::<Vec<f64>>("flat/roulette/001"),
            Some(vec![1.5, 2.5])
        );
        assert_eq!(store.load::<Vec<f64>>("flat/roulette/002"), None);
        let partial = dir.join("flat/roulette/002.json.partial");
        fs::write(&partial, "{ half").unwrap();
        RunStore::open(&dir).unwrap();
        assert!(!partial.exists());
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn results_are_in_job_order_whatever_the_thread_count() {
        let jobs: Vec<u64> = (0..50).collect();
        let done = AtomicUsize::new(0);
        let one = run_parallel(
            &jobs,
            1,
            |j| j * j,
            |_, _| {
                done.fetch_add(1, Ordering::Relaxed);
            },
        )
        .unwrap();
        let two = run_parallel(&jobs, 2, |j| j * j, |_, _| {}).unwrap();
        assert_eq!(one, two);
        assert_eq!(one[7], 49);
        assert_eq!(done.load(Ordering::Relaxed), 50);
    }
}
