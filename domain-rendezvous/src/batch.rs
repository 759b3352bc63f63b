//! A batch of rendezvous runs: learning against no learning on each layout, over `runs` seeds
//! derived from the batch seed (after mahf: each run is seeded from its index, the configuration
//! is written beside the results, and the batch resumes where it stopped).
//!
//! Every run's summary is written atomically to `runs/<layout>-<arm>-<index>.json` as soon as the
//! run finishes; a run whose file is already there is read back instead of recomputed. Runs are
//! pure functions of their configuration, so the results do not depend on `jobs`. When all runs
//! are in, the report (`rendezvous.json`, `REPORT.md`, `rendezvous-usage.png`) is written. The
//! run store, the atomic writes and the thread pool are the experiment layer's
//! ([`hh_experiment::batch`]); [`run_share`] runs one share `K/N` of the runs, so that many
//! processes (a Slurm job array) fill one folder at once before `run_batch` reports.

use std::path::PathBuf;

use hh_experiment::batch::{self, Batch, Finished, MAX_THREADS, Progress};
use hh_experiment::report::write_json;
use hh_experiment::seeds::run_seed;
use hh_experiment::shard::Shard;
use hh_experiment::store::{RunStore, Stored};
use hh_swarm::sim::facade::Layout;
use serde::{Deserialize, Serialize};

use crate::report::{CleaningUsage, RendezvousReport};
use crate::{RendezvousError, RendezvousRunConfig, RendezvousSummary, run_rendezvous};

/// The folder of the run files, inside `out_dir`.
const RUNS_DIR: &str = "runs";

/// What a batch runs and where it writes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BatchConfig {
    /// The layouts to compare on, in report order.
    pub layouts: Vec<Layout>,
    /// Seeds per layout and arm (each seed runs once with learning and once without, on the same
    /// facade and start positions).
    pub runs: usize,
    /// Run `r` gets the seed `run_seed(seed, &[r])`.
    pub seed: u64,
    /// Worker threads of the batch's own pool (0: one per core); does not change the results.
    pub jobs: usize,
    /// The output folder.
    pub out_dir: PathBuf,
    /// Every run's configuration (robots, iterations, interval, selector, threshold, beacons,
    /// swarm); its `layout`, `learning` and `seed` are set per run.
    pub run: RendezvousRunConfig,
    /// The cleaning task's heuristic usage to show beside the rendezvous usage, if known.
    pub cleaning_usage: Option<CleaningUsage>,
    /// The scenario file `run.swarm`'s hyper-parameters came from, as given (`None`: the
    /// built-in defaults). Reports name it; whether two batches match is decided by the values.
    #[serde(default)]
    pub scenario: Option<String>,
}

/// One run of a batch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RunKey {
    pub layout: Layout,
    pub learning: bool,
    /// 0-based index of the run's seed.
    pub index: usize,
}

impl RunKey {
    /// The run's name in the batch's [`RunStore`]: `<layout>-<arm>-<index>`.
    fn store_key(self) -> String {
        let arm = if self.learning {
            "learning"
        } else {
            "no-learning"
        };
        format!("{}-{arm}-{:03}", self.layout, self.index)
    }
}

/// Reported once the stored runs are read back, then after each run.
pub type BatchProgress<'a> = Progress<'a, RunKey, RendezvousSummary>;

/// What a batch did.
#[derive(Clone, Debug, PartialEq)]
pub struct BatchOutcome {
    pub report: RendezvousReport,
    /// Every run, in the order of [`BatchConfig::keys`].
    pub summaries: Vec<RendezvousSummary>,
    /// Runs computed now, and runs read back from `out_dir`.
    pub computed: usize,
    pub resumed: usize,
}

impl BatchConfig {
    /// Every run of the batch: layouts in order, then seeds, learning before no learning.
    pub fn keys(&self) -> Vec<RunKey> {
        self.layouts
            .iter()
            .flat_map(|&layout| {
                (0..self.runs).flat_map(move |index| {
                    [true, false].map(|learning| RunKey {
                        layout,
                        learning,
                        index,
                    })
                })
            })
            .collect()
    }

    /// The configuration of one run.
    pub fn run_config(&self, key: RunKey) -> RendezvousRunConfig {
        RendezvousRunConfig {
            layout: key.layout,
            learning: key.learning,
            seed: run_seed(self.seed, &[key.index as u64]),
            ..self.run.clone()
        }
    }

    /// Where one run's summary is written: `runs/<layout>-<arm>-<index>.json`.
    pub fn run_path(&self, key: RunKey) -> PathBuf {
        self.out_dir
            .join(RUNS_DIR)
            .join(format!("{}.json", key.store_key()))
    }

    /// Takes `out_dir` for this batch: refuses a folder whose `batch.json` describes a batch with
    /// other runs (another seed, or another run template: robots, iterations, interval,
    /// selector, threshold, beacons, hyper-parameters), else writes `batch.json` (before any run,
    /// so an interrupted batch's folder is claimed too). The layouts, run count, thread count,
    /// scenario file name and cleaning usage may differ.
    pub fn claim(&self) -> Result<(), RendezvousError> {
        let path = self.out_dir.join("batch.json");
        if let Ok(text) = std::fs::read_to_string(&path) {
            let same = serde_json::from_str::<BatchConfig>(&text).is_ok_and(|old| {
                old.seed == self.seed && template(&old.run) == template(&self.run)
            });
            if !same {
                return Err(RendezvousError::ForeignBatch { path });
            }
        }
        Ok(write_json(&path, self)?)
    }

    /// Checks the batch's own fields and the run template; the error names the first bad one.
    pub fn validate(&self) -> Result<(), RendezvousError> {
        let field = |field, expected| {
            Err(RendezvousError::Field {
                field,
                value: 0.0,
                expected,
            })
        };
        if self.layouts.is_empty() {
            return field("layouts", "at least one layout");
        }
        if !(1..=MAX_RUNS).contains(&self.runs) {
            return Err(RendezvousError::Field {
                field: "runs",
                value: self.runs as f64,
                expected: "1 to 10,000 runs per layout and arm",
            });
        }
        if self.jobs > MAX_THREADS {
            return Err(RendezvousError::Field {
                field: "jobs",
                value: self.jobs as f64,
                expected: "at most 256 worker threads (0: one per core)",
            });
        }
        // The first run of each layout, set up in full (facade and placement): what the batch's
        // runs would refuse is refused before anything is written.
        for &layout in &self.layouts {
            self.run_config(RunKey {
                layout,
                learning: true,
                index: 0,
            })
            .validate()?;
        }
        Ok(())
    }
}

/// The most runs per layout and arm a batch may ask for.
pub const MAX_RUNS: usize = 10_000;

/// Runs the batch (skipping runs already in `out_dir`), writes the report and returns it.
/// `progress` is called once the stored runs are read back, then from the worker threads after
/// each run.
pub fn run_batch(
    config: &BatchConfig,
    progress: impl Fn(BatchProgress<'_>) + Sync,
) -> Result<BatchOutcome, RendezvousError> {
    config.validate()?;
    config.claim()?;
    let store = RunStore::open(config.out_dir.join(RUNS_DIR))?;
    let finished = batch::run(config, &store, &config.keys(), config.jobs, progress)?;
    let summaries = finished.runs;
    let report = RendezvousReport::from_runs(config, &summaries)?;
    report.write(&config.out_dir)?;
    Ok(BatchOutcome {
        report,
        computed: summaries.len() - finished.resumed,
        resumed: finished.resumed,
        summaries,
    })
}

/// Runs (or resumes) `shard`'s share of the batch's runs into `out_dir/runs/`, and nothing
/// else: [`run_batch`] on the same folder makes the report once every share is in (it then
/// runs nothing). Shares may run at once, anywhere the folder is shared. Returns the share's
/// runs, in key order.
pub fn run_share(
    config: &BatchConfig,
    shard: Shard,
    progress: impl Fn(BatchProgress<'_>) + Sync,
) -> Result<Finished<RendezvousSummary>, RendezvousError> {
    config.validate()?;
    config.claim()?;
    let store = RunStore::open(config.out_dir.join(RUNS_DIR))?;
    batch::run(
        config,
        &store,
        &shard.select(&config.keys()),
        config.jobs,
        progress,
    )
}

/// The run template without the fields each run sets itself.
fn template(run: &RendezvousRunConfig) -> RendezvousRunConfig {
    RendezvousRunConfig {
        layout: Layout::Flat,
        learning: true,
        seed: 0,
        ..run.clone()
    }
}

/// The batch's runs, each stored as `runs/<layout>-<arm>-<index>.json`.
impl Batch for BatchConfig {
    type Key = RunKey;
    type Run = RendezvousSummary;
    type Error = RendezvousError;

    fn name(&self, key: &RunKey) -> String {
        key.store_key()
    }

    /// A stored run of another configuration (a different batch wrote into this folder) is an
    /// error; a file that does not parse is recomputed.
    fn check(
        &self,
        key: &RunKey,
        stored: Stored<RendezvousSummary>,
        store: &RunStore,
    ) -> Result<Option<RendezvousSummary>, RendezvousError> {
        let Stored::Found(summary) = stored else {
            return Ok(None);
        };
        let run = self.run_config(*key);
        let matches = summary.layout == run.layout
            && summary.robots == run.robots
            && summary.seed == run.seed
            && summary.learning == run.learning
            && summary.iterations == run.iterations
            && summary.interval_s == run.interval_s
            && summary.gather_threshold_m == run.gather_threshold_m;
        if matches {
            Ok(Some(summary))
        } else {
            Err(RendezvousError::ForeignRun {
                path: store.path(&key.store_key()),
            })
        }
    }

    fn run(&self, key: &RunKey) -> Result<RendezvousSummary, RendezvousError> {
        run_rendezvous(&self.run_config(*key))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config(runs: usize) -> BatchConfig {
        BatchConfig {
            layouts: vec![Layout::Flat, Layout::Gaps],
            runs,
            seed: 4,
            jobs: 1,
            out_dir: PathBuf::from("unused"),
            run: RendezvousRunConfig::default(),
            cleaning_usage: None,
            scenario: None,
        }
    }

    #[test]
    fn every_seed_runs_in_both_arms_on_the_same_world() {
        let c = config(3);
        let keys = c.keys();
        assert_eq!(keys.len(), 12);
        let (a, b) = (c.run_config(keys[0]), c.run_config(keys[1]));
        assert_eq!((a.learning, b.learning), (true, false));
        assert_eq!((a.seed, a.layout), (b.seed, b.layout));
        assert_ne!(a.seed, c.run_config(keys[2]).seed);
        assert_eq!(
            c.run_path(keys[1]),
            PathBuf::from("unused/runs/flat-no-learning-000.json")
        );
    }

    #[test]
    fn a_folder_of_other_hyper_parameters_is_refused_and_other_layouts_are_not() {
        let dir = std::env::temp_dir().join(format!("rdv-claim-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let mut c = config(2);
        c.out_dir = dir.clone();
        c.claim().unwrap();
        let mut more = c.clone();
        more.runs = 5;
        more.layouts = vec![Layout::Obstacles];
        more.run.layout = Layout::Obstacles;
        more.scenario = Some("same-values.toml".into());
        more.claim().unwrap();
        let mut other = c.clone();
        other.run.swarm.agent.learning.gamma = 0.1;
        let err = other.claim().unwrap_err();
        assert!(matches!(err, RendezvousError::ForeignBatch { .. }), "{err}");
        assert!(err.to_string().contains("hyper-parameters"), "{err}");
        let mut other = c.clone();
        other.seed += 1;
        assert!(other.claim().is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn empty_batches_are_refused_by_field() {
        let mut c = config(0);
        assert!(c.validate().unwrap_err().to_string().starts_with("`runs`"));
        c.runs = 1;
        c.layouts.clear();
        assert!(
            c.validate()
                .unwrap_err()
                .to_string()
                .starts_with("`layouts`")
        );
    }
}
