//! The one parallel batch runner, after mahf's experiments. A batch is a list of keys; each key
//! names one run, stored under its name in a [`RunStore`]. The runner reads back every run the
//! store already holds (the batch decides whether a stored run is its own), runs the rest in
//! parallel on a local rayon pool, stores each as soon as it finishes, and returns every run in
//! key order. A killed batch started again resumes with nothing lost or duplicated, and results
//! never depend on the thread count: each run is a pure function of its key. A share of a
//! batch ([`Shard`](crate::shard::Shard)) is the same runner over the share's keys.

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::ExperimentError;
use crate::store::{RunStore, Stored};

/// The most worker threads a batch may ask for (each is a real thread).
pub const MAX_THREADS: usize = 256;

/// What a batch runs: its keys' names in the store, what it makes of a stored run, and a run.
pub trait Batch: Sync {
    type Key: Sync;
    /// One run's result, as stored.
    type Run: Serialize + DeserializeOwned + Send;
    type Error: From<ExperimentError> + Send;

    /// The run's name in the store, e.g. `flat/roulette/007`.
    fn name(&self, key: &Self::Key) -> String;

    /// What the store holds for `key`, judged: `Some(run)` to reuse it, `None` to run it (again),
    /// an error when the file belongs to another batch or build.
    fn check(
        &self,
        key: &Self::Key,
        stored: Stored<Self::Run>,
        store: &RunStore,
    ) -> Result<Option<Self::Run>, Self::Error>;

    /// Runs `key`.
    fn run(&self, key: &Self::Key) -> Result<Self::Run, Self::Error>;
}

/// How far a batch is, for a progress bar.
#[derive(Clone, Copy, Debug)]
pub struct Progress<'a, K, R> {
    /// Runs finished, resumed ones included.
    pub done: usize,
    pub total: usize,
    /// Runs read back from the store rather than run.
    pub resumed: usize,
    /// The run that just finished, or `None` for the first report, once the stored runs are
    /// read back.
    pub finished: Option<(&'a K, &'a R)>,
}

/// Every run of a batch, in key order.
#[derive(Clone, Debug, PartialEq)]
pub struct Finished<R> {
    pub runs: Vec<R>,
    /// How many were read back from the store rather than run.
    pub resumed: usize,
}

/// Runs `batch` over `keys` on `jobs` worker threads (0: one per core), resuming from `store`.
/// `on_progress` hears once when the stored runs are read back, then after each run (from the
/// worker threads). The first error in key order stops the batch's report; every run that
/// finished is stored all the same.
pub fn run<B: Batch>(
    batch: &B,
    store: &RunStore,
    keys: &[B::Key],
    jobs: usize,
    on_progress: impl Fn(Progress<'_, B::Key, B::Run>) + Sync,
) -> Result<Finished<B::Run>, B::Error> {
    let stored = keys
        .iter()
        .map(|key| batch.check(key, store.load(&batch.name(key)), store))
        .collect::<Result<Vec<_>, _>>()?;
    let todo: Vec<&B::Key> = keys
        .iter()
        .zip(&stored)
        .filter(|(_, s)| s.is_none())
        .map(|(k, _)| k)
        .collect();
    let resumed = keys.len() - todo.len();
    let done = AtomicUsize::new(resumed);
    let progress = |finished: Option<(&B::Key, &B::Run)>| {
        let done = match finished {
            Some(_) => done.fetch_add(1, Ordering::Relaxed) + 1,
            None => resumed,
        };
        on_progress(Progress {
            done,
            total: keys.len(),
            resumed,
            finished,
        });
    };
    progress(None);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| ExperimentError::ThreadPool {
            jobs,
            message: e.to_string(),
        })?;
    let computed: Vec<Result<B::Run, B::Error>> = pool.install(|| {
        todo.par_iter()
            .map(|&key| {
                let run = batch.run(key)?;
                store.save(&batch.name(key), &run)?;
                progress(Some((key, &run)));
                Ok(run)
            })
            .collect()
    });
    let mut computed = computed.into_iter();
    let runs = stored
        .into_iter()
        .map(|s| match s {
            Some(run) => Ok(run),
            None => computed.next().expect("one result per run to do"),
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Finished { runs, resumed })
}

/// The worker threads a batch of `jobs` gets (0: one per core), for reports.
pub fn threads(jobs: usize) -> usize {
    if jobs == 0 {
        rayon::current_num_threads()
    } else {
        jobs
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Mutex;

    use super::*;

    /// Squares, stored as `n/<key>`; a stored value that is not a square is another batch's.
    struct Squares {
        ran: Mutex<Vec<u64>>,
    }

    impl Batch for Squares {
        type Key = u64;
        type Run = u64;
        type Error = String;

        fn name(&self, key: &u64) -> String {
            format!("n/{key:03}")
        }

        fn check(
            &self,
            key: &u64,
            stored: Stored<u64>,
            store: &RunStore,
        ) -> Result<Option<u64>, String> {
            match stored {
                Stored::Found(v) if v == key * key => Ok(Some(v)),
                Stored::Found(_) => Err(format!("{}", store.path(&self.name(key)).display())),
                Stored::Missing | Stored::Unreadable => Ok(None),
            }
        }

        fn run(&self, key: &u64) -> Result<u64, String> {
            self.ran.lock().unwrap().push(*key);
            Ok(key * key)
        }
    }

    impl From<ExperimentError> for String {
        fn from(e: ExperimentError) -> String {
            e.to_string()
        }
    }

    fn squares() -> Squares {
        Squares {
            ran: Mutex::new(Vec::new()),
        }
    }

    #[test]
    fn results_are_in_key_order_whatever_the_thread_count() {
        let keys: Vec<u64> = (0..50).collect();
        let (one, two) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
        let calls = AtomicUsize::new(0);
        let a = run(
            &squares(),
            &RunStore::open(one.path()).unwrap(),
            &keys,
            1,
            |_| {
                calls.fetch_add(1, Ordering::Relaxed);
            },
        )
        .unwrap();
        let b = run(
            &squares(),
            &RunStore::open(two.path()).unwrap(),
            &keys,
            2,
            |_| {},
        )
        .unwrap();
        assert_eq!(a, b);
        assert_eq!((a.runs[7], a.resumed), (49, 0));
        assert_eq!(
            calls.load(Ordering::Relaxed),
            51,
            "once at the start, once per run"
        );
    }

    #[test]
    fn a_batch_started_again_runs_only_what_is_missing() {
        let dir = tempfile::tempdir().unwrap();
        let store = RunStore::open(dir.path()).unwrap();
        let keys: Vec<u64> = (0..6).collect();
        let first = run(&squares(), &store, &keys, 2, |_| {}).unwrap();
        std::fs::remove_file(store.path("n/004")).unwrap();
        let again = squares();
        let last = Mutex::new(None);
        let second = run(&again, &store, &keys, 2, |p| {
            *last.lock().unwrap() = Some((
                p.done,
                p.total,
                p.resumed,
                p.finished.map(|(k, r)| (*k, *r)),
            ));
        })
        .unwrap();
        assert_eq!(first.runs, second.runs);
        assert_eq!(second.resumed, 5);
        assert_eq!(*again.ran.lock().unwrap(), [4]);
        assert_eq!(*last.lock().unwrap(), Some((6, 6, 5, Some((4, 16)))));
    }

    #[test]
    fn a_stored_run_of_another_batch_stops_it_before_anything_runs() {
        let dir = tempfile::tempdir().unwrap();
        let store = RunStore::open(dir.path()).unwrap();
        store.save("n/002", &5u64).unwrap();
        let batch = squares();
        let err = run(&batch, &store, &[1, 2, 3], 1, |_| {}).unwrap_err();
        assert!(err.ends_with("n/002.json"), "{err}");
        assert!(batch.ran.lock().unwrap().is_empty());
    }
}
