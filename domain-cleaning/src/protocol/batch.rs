use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use hh_experiment::batch::{self, Batch, Finished, MAX_THREADS, Progress};
use hh_experiment::report::{write_csv, write_json, write_text};
use hh_experiment::shard::Shard;
use hh_experiment::store::{RunStore, Stored};
use hh_swarm::robot::behaviours::BehaviourKind;
use hh_swarm::run::SwarmConfig;
use hh_swarm::sim::facade::Layout;
use serde::{Deserialize, Serialize};

use hh_core::AnySelector;
use hh_swarm::run::parameters::HyperParameters;

use super::record::{ProtocolRun, STORE_FORMAT};
use super::{Arm, ProtocolError, RunKey};
use crate::experiment::{CleaningSummary, run_cleaning};
use crate::report::{
    ArmChoices, ExploitationRuns, Figures, LearningRuns, MapFigure, ReproduceRuns,
    ReproduceSummary, RunChoices, RunOutcome, SelectorRuns, SingleBehaviourRuns, render_report,
};
use crate::{CleaningParams, plots};

/// Sect. 5.2: runs per layout with and without learning.
pub const LEARNING_RUNS: u32 = 50;
/// Sect. 5.3: runs per layout and selector.
pub const SELECTOR_RUNS: u32 = 200;
/// Fig. 5: the iterations after which the maps are drawn.
pub const MAP_ITERATIONS: [u32; 3] = [5, 25, 50];

/// How to run the protocol. `Default`: the paper's full protocol, 10 robots, seed 0.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ProtocolConfig {
    /// Scales the run counts (0.1 for a quick look: 5 and 20 runs instead of 50 and 200).
    pub runs_scale: f64,
    pub robots: usize,
    pub iterations: u32,
    /// The batch seed every run's seed derives from.
    pub seed: u64,
    /// Worker threads (0: one per core). Results do not depend on it.
    pub jobs: usize,
    pub layouts: Vec<Layout>,
    pub out_dir: PathBuf,
    /// Every run's swarm hyper-parameters (Table 1, vote, behaviours, robot, radio); each run
    /// sets its own seed, iterations, selector and learning.
    pub swarm: SwarmConfig,
    /// The dirt's parameters.
    pub cleaning: CleaningParams,
    /// The scenario file the hyper-parameters came from, as given (`None`: the built-in defaults).
    /// Reports name it; whether two batches match is decided by the values, not the name.
    #[serde(default)]
    pub scenario: Option<String>,
    /// The run files' format ([`STORE_FORMAT`]; 1 for a folder written before the field existed).
    #[serde(default = "legacy_format")]
    pub format: u32,
}

fn legacy_format() -> u32 {
    1
}

impl Default for ProtocolConfig {
    fn default() -> Self {
        Self {
            runs_scale: 1.0,
            robots: 10,
            iterations: 50,
            seed: 0,
            jobs: 0,
            layouts: Layout::ALL.to_vec(),
            out_dir: PathBuf::from("out/reproduce"),
            swarm: SwarmConfig::default(),
            cleaning: CleaningParams::default(),
            scenario: None,
            format: STORE_FORMAT,
        }
    }
}

impl ProtocolConfig {
    /// Runs per layout of the learning comparison (at least 2, for the statistics).
    pub fn learning_runs(&self) -> u32 {
        scaled(LEARNING_RUNS, self.runs_scale)
    }

    /// Runs per layout and selector (at least the learning runs, which are their first ones).
    pub fn selector_runs(&self) -> u32 {
        scaled(SELECTOR_RUNS, self.runs_scale).max(self.learning_runs())
    }

    /// Runs per layout of each single-behaviour baseline: as many as each arm of the learning
    /// comparison, on the same seeds (run `i` meets the facade and start of run `i` of every arm).
    pub fn single_runs(&self) -> u32 {
        self.learning_runs()
    }

    /// The behaviours of the repository every arm chooses from, each also run alone.
    pub fn behaviours(&self) -> Vec<BehaviourKind> {
        let repository = &self.swarm.repository;
        (0..repository.len())
            .filter_map(|i| repository.kind(i))
            .collect()
    }

    /// The arms of the protocol: the three selectors, then each behaviour alone.
    pub fn arms(&self) -> Vec<(Arm, u32)> {
        let selectors = Arm::ALL.map(|arm| (arm, self.selector_runs()));
        let singles = self
            .behaviours()
            .into_iter()
            .map(|kind| (Arm::Single(kind), self.single_runs()));
        selectors.into_iter().chain(singles).collect()
    }

    /// Every run of the protocol.
    pub fn keys(&self) -> Vec<RunKey> {
        let arms = self.arms();
        self.layouts
            .iter()
            .flat_map(|&layout| {
                arms.iter().flat_map(move |&(arm, n)| {
                    (0..n).map(move |index| RunKey { layout, arm, index })
                })
            })
            .collect()
    }

    /// Checks the fields; the error names the first bad one. Nothing is written before.
    pub fn validate(&self) -> Result<(), ProtocolError> {
        let field = |field, value: f64, expected| {
            Err(ProtocolError::Field {
                field,
                value,
                expected,
            })
        };
        if !(self.runs_scale.is_finite() && self.runs_scale > 0.0 && self.runs_scale <= 100.0) {
            return field("runs_scale", self.runs_scale, "a number in (0, 100]");
        }
        if self.iterations < 2 {
            return field(
                "iterations",
                f64::from(self.iterations),
                "at least 2 (the report fits a trend to the learning curve)",
            );
        }
        if self.jobs > MAX_THREADS {
            return field(
                "jobs",
                self.jobs as f64,
                "at most 256 worker threads (0: one per core)",
            );
        }
        if self.layouts.is_empty() {
            return field("layouts", 0.0, "at least one layout");
        }
        // The first run of each layout, set up in full (facade, dirt grid, start placement):
        // what every run of the batch would refuse is refused before anything is written.
        for &layout in &self.layouts {
            let probe = RunKey {
                layout,
                arm: Arm::Roulette,
                index: 0,
            };
            probe
                .scenario(self)
                .prepare()
                .map_err(|source| ProtocolError::Run {
                    key: probe.path(),
                    source,
                })?;
        }
        Ok(())
    }

    /// The hyper-parameters every run takes, its learning arm being the roulette wheel.
    pub fn hyper_parameters(&self) -> HyperParameters {
        HyperParameters::of(&self.swarm, AnySelector::Roulette)
    }

    /// The iterations after which the maps of Fig. 5 are kept: [`MAP_ITERATIONS`], or the
    /// last iteration for runs shorter than all of them.
    fn map_iterations(&self) -> Vec<u32> {
        let kept: Vec<u32> = MAP_ITERATIONS
            .into_iter()
            .filter(|&i| i <= self.iterations)
            .collect();
        if kept.is_empty() {
            vec![self.iterations]
        } else {
            kept
        }
    }
}

fn scaled(runs: u32, scale: f64) -> u32 {
    ((f64::from(runs) * scale).round() as u32).max(2)
}

/// Progress of the batch, for a progress bar.
pub type ProtocolProgress<'a> = Progress<'a, RunKey, ProtocolRun>;

/// What `reproduce` produced.
#[derive(Clone, Debug)]
pub struct ProtocolOutcome {
    pub summary: ReproduceSummary,
    pub runs: usize,
    pub reused: usize,
    pub wall_seconds: f64,
    pub report: PathBuf,
}

/// Runs (or resumes) the whole protocol into `config.out_dir`: `runs/` (one JSON file per run,
/// written as it finishes), `runs.csv`, `reproduce.json`, `REPORT.md`, `figures/` (PNG).
pub fn reproduce(
    config: &ProtocolConfig,
    on_progress: impl Fn(ProtocolProgress<'_>) + Sync,
) -> Result<ProtocolOutcome, ProtocolError> {
    let started = Instant::now();
    let out = &config.out_dir;
    let store = open_batch(config)?;
    let keys = config.keys();
    let finished = batch::run(config, &store, &keys, config.jobs, on_progress)?;
    let reused = finished.resumed;
    let mut results = Results::with_capacity(keys.len());
    for (key, run) in keys.iter().zip(finished.runs) {
        results.push(*key, run);
    }

    write_runs_csv(&out.join("runs.csv"), &results)?;
    let runs = collect_runs(config, &results);
    let mut summary = ReproduceSummary::from_runs(&runs)?;
    summary.hyper_parameters = Some(config.hyper_parameters());
    summary.scenario = config.scenario.clone();
    summary.repository = config.swarm.repository.names().map(str::to_owned).collect();
    write_json(&out.join("reproduce.json"), &summary)?;
    let figures = draw_figures(config, &results, &runs, &summary)?;
    let mut report = render_report(&summary, &figures);
    report.push_str(&provenance(
        config,
        results.keys.len(),
        reused,
        started.elapsed().as_secs_f64(),
    ));
    let report_path = out.join("REPORT.md");
    write_text(&report_path, &report)?;
    Ok(ProtocolOutcome {
        summary,
        runs: results.keys.len(),
        reused,
        wall_seconds: started.elapsed().as_secs_f64(),
        report: report_path,
    })
}

/// Runs (or resumes) `shard`'s share of the protocol's runs into `config.out_dir/runs/`, and
/// nothing else: the report is made afterwards by [`reproduce`] on the same folder, once every
/// share is in (it then runs nothing). Any number of shares may run at once on one folder, on
/// one machine or on many sharing a file system. Returns the share's runs, in key order.
pub fn reproduce_share(
    config: &ProtocolConfig,
    shard: Shard,
    on_progress: impl Fn(ProtocolProgress<'_>) + Sync,
) -> Result<Finished<ProtocolRun>, ProtocolError> {
    let store = open_batch(config)?;
    let keys = shard.select(&config.keys());
    batch::run(config, &store, &keys, config.jobs, on_progress)
}

/// Takes `config.out_dir` for the batch, before any run: checks the configuration, refuses a
/// folder of another batch, writes `config.json` (atomically: shares writing it at once write
/// the same batch) and opens the run store `runs/`.
fn open_batch(config: &ProtocolConfig) -> Result<RunStore, ProtocolError> {
    config.validate()?;
    refuse_other_batch(config)?;
    let store = RunStore::open(config.out_dir.join("runs"))?;
    write_json(&config.out_dir.join("config.json"), config)?;
    Ok(store)
}

/// Refuses a folder whose `config.json` describes a batch with other runs (another seed, robots,
/// intervals or hyper-parameters) or was written by a build with another run-file format; the
/// run count, thread count, folder and scenario file name may differ.
fn refuse_other_batch(config: &ProtocolConfig) -> Result<(), ProtocolError> {
    let path = config.out_dir.join("config.json");
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(());
    };
    let format = serde_json::from_str::<serde_json::Value>(&text)
        .ok()
        .map(|v| v.get("format").and_then(|f| f.as_u64()).unwrap_or(1) as u32);
    if let Some(found) = format.filter(|&f| f != STORE_FORMAT) {
        return Err(ProtocolError::OldStore {
            path,
            found,
            expected: STORE_FORMAT,
        });
    }
    let same = serde_json::from_str::<ProtocolConfig>(&text).is_ok_and(|old| {
        (
            old.seed,
            old.robots,
            old.iterations,
            &old.swarm,
            old.cleaning,
        ) == (
            config.seed,
            config.robots,
            config.iterations,
            &config.swarm,
            config.cleaning,
        )
    });
    if same {
        Ok(())
    } else {
        Err(ProtocolError::ForeignRun { path })
    }
}

/// The protocol as a batch of runs: each stored as `runs/<layout>/<arm>/<index>.json`.
impl Batch for ProtocolConfig {
    type Key = RunKey;
    type Run = ProtocolRun;
    type Error = ProtocolError;

    fn name(&self, key: &RunKey) -> String {
        key.path()
    }

    /// A stored run is reused when it was made with this batch's settings; one of another
    /// batch's settings is an error, and so is a file this build cannot read (an older build's
    /// format: a run without the vote's record).
    fn check(
        &self,
        key: &RunKey,
        stored: Stored<ProtocolRun>,
        store: &RunStore,
    ) -> Result<Option<ProtocolRun>, ProtocolError> {
        let path = store.path(&key.path());
        let run = match stored {
            Stored::Missing => return Ok(None),
            Stored::Unreadable => {
                return Err(ProtocolError::OldStore {
                    path,
                    found: 1,
                    expected: STORE_FORMAT,
                });
            }
            Stored::Found(run) => run,
        };
        if key.keeps_maps() && run.maps.is_empty() {
            // Stored by a build that drew the maps from a second run: run it again, keeping them.
            return Ok(None);
        }
        let s = &run.summary;
        let behaviours: Vec<String> = match key.arm {
            Arm::Single(kind) => vec![kind.name().to_owned()],
            _ => self.swarm.repository.names().map(str::to_owned).collect(),
        };
        let own = s.seed == key.seed(self.seed)
            && s.robots == self.robots
            && s.iterations == self.iterations
            && s.selector == key.arm.selector().name()
            && s.learning == key.arm.learns()
            && s.behaviours == behaviours
            && s.layout == key.layout.to_string();
        if own {
            Ok(Some(run))
        } else {
            Err(ProtocolError::ForeignRun { path })
        }
    }

    /// Runs `key`; the run whose maps the report draws keeps them (keeping them only watches:
    /// the run is the same).
    fn run(&self, key: &RunKey) -> Result<ProtocolRun, ProtocolError> {
        let mut scenario = key.scenario(self);
        if key.keeps_maps() {
            scenario.map_iterations = self.map_iterations();
        }
        let outcome =
            run_cleaning(&scenario, |_| {}, |_| {}).map_err(|source| ProtocolError::Run {
                key: key.path(),
                source,
            })?;
        Ok(ProtocolRun::from_outcome(&outcome))
    }
}

fn collect_runs(config: &ProtocolConfig, results: &Results) -> ReproduceRuns {
    let arm_runs = |layout, arm, n: u32| (0..n).map(move |index| RunKey { layout, arm, index });
    let mut runs = ReproduceRuns::default();
    for &layout in &config.layouts {
        let curves = |arm| {
            arm_runs(layout, arm, config.learning_runs())
                .map(|k| results.get(&k).area_cleaned_per_iteration.clone())
                .collect()
        };
        runs.learning.push(LearningRuns {
            layout,
            learning: curves(Arm::Roulette),
            no_learning: curves(Arm::Random),
        });
        let totals = Arm::ALL
            .into_iter()
            .map(|arm| {
                (
                    arm.name(),
                    arm_runs(layout, arm, config.selector_runs())
                        .map(|k| results.get(&k).total_area_cleaned)
                        .collect(),
                )
            })
            .collect();
        runs.selectors.push(SelectorRuns { layout, totals });
        let arms = Arm::ALL
            .into_iter()
            .map(|arm| {
                let choices = arm_runs(layout, arm, config.selector_runs())
                    .map(|k| choices(results.run(&k)))
                    .collect();
                (arm.name(), choices)
            })
            .collect::<ArmChoices>();
        runs.exploitation.push(ExploitationRuns { layout, arms });
        let outcomes = |arm, n| -> Vec<RunOutcome> {
            arm_runs(layout, arm, n)
                .map(|k| outcome(results.get(&k)))
                .collect()
        };
        let n = config.single_runs();
        runs.single_behaviour.push(SingleBehaviourRuns {
            layout,
            behaviours: config
                .behaviours()
                .into_iter()
                .map(|kind| (kind.name().to_owned(), outcomes(Arm::Single(kind), n)))
                .collect(),
            learning: outcomes(Arm::Roulette, n),
            no_learning: outcomes(Arm::Random, n),
        });
    }
    runs.behaviours = config.swarm.repository.len();
    runs
}

fn outcome(s: &CleaningSummary) -> RunOutcome {
    RunOutcome {
        total_area: s.total_area_cleaned,
        surfaces_reached: s.surfaces_reached,
        surfaces: s.surfaces,
        robots_lost: s.robots_lost,
    }
}

fn choices(run: &ProtocolRun) -> RunChoices {
    RunChoices {
        usage: run.summary.heuristic_usage.clone(),
        vote_decisions: run.vote_decisions,
        vote_accepted: run.vote_accepted,
    }
}

fn draw_figures(
    config: &ProtocolConfig,
    results: &Results,
    runs: &ReproduceRuns,
    summary: &ReproduceSummary,
) -> Result<Figures, ProtocolError> {
    let dir = config.out_dir.join("figures");
    let figures = Figures {
        area_per_iteration: "figures/area-per-iteration.png".into(),
        efficiency_gain: "figures/efficiency-gain.png".into(),
        selectors: "figures/selectors.png".into(),
        maps: Vec::new(),
    };
    plots::area_per_iteration(&dir.join("area-per-iteration.png"), &summary.area_curves())?;
    plots::efficiency_gain(&dir.join("efficiency-gain.png"), &summary.gain_curves())?;
    plots::selector_boxplots(&dir.join("selectors.png"), &runs.box_panels())?;
    let mut maps = Vec::new();
    for &layout in &config.layouts {
        for (iteration, grid) in &results.run(&RunKey::map_run(layout)).maps {
            let name = format!("map-{layout}-{iteration:02}.png");
            plots::cleaning_map(
                &dir.join(&name),
                &format!("{layout}, iteration {iteration}"),
                grid,
            )?;
            maps.push(MapFigure {
                layout,
                iteration: *iteration as usize,
                path: format!("figures/{name}"),
            });
        }
    }
    Ok(Figures { maps, ..figures })
}

/// One line of `runs.csv`: the numbers with the decimals the file has always had.
#[derive(Serialize)]
struct CsvRun<'a> {
    layout: String,
    selector: &'a str,
    learning: bool,
    run: u32,
    seed: u64,
    total_area_cleaned: String,
    robots_lost: usize,
    surfaces_reached: usize,
    mean_agreement: String,
    wall_seconds: String,
    arm: String,
}

fn write_runs_csv(path: &Path, results: &Results) -> Result<(), ProtocolError> {
    let rows = results
        .keys
        .iter()
        .zip(results.runs.iter().map(|r| &r.summary))
        .map(|(key, s)| CsvRun {
            layout: key.layout.to_string(),
            selector: &s.selector,
            learning: s.learning,
            run: key.index,
            seed: s.seed,
            total_area_cleaned: format!("{:.6}", s.total_area_cleaned),
            robots_lost: s.robots_lost,
            surfaces_reached: s.surfaces_reached,
            mean_agreement: format!("{:.4}", s.mean_agreement),
            wall_seconds: format!("{:.3}", s.wall_seconds),
            arm: key.arm.name(),
        });
    Ok(write_csv(path, rows)?)
}

fn provenance(config: &ProtocolConfig, runs: usize, reused: usize, wall_seconds: f64) -> String {
    let behaviours: Vec<&str> = config.behaviours().iter().map(|k| k.name()).collect();
    format!(
        "\n## How this report was made\n\n\
         {runs} distinct runs ({} per layout and selector; the learning comparison uses the first {} of the \
         roulette and random arms; {} per layout for each behaviour alone, on the same seeds), behaviour \
         repository {}, {} robots, {} iterations of {} s, batch seed {}; {reused} runs were \
         resumed from an earlier batch. Wall time of this invocation: {wall_seconds:.1} s with {} worker threads. \
         Every parameter of the batch (Table 1's hyper-parameters included) is in `config.json`.\n",
        config.selector_runs(),
        config.learning_runs(),
        config.single_runs(),
        behaviours.join(", "),
        config.robots,
        config.iterations,
        config.swarm.interval_s,
        config.seed,
        batch::threads(config.jobs),
    )
}

/// Every run's summary, in protocol order, found by key.
struct Results {
    keys: Vec<RunKey>,
    runs: Vec<ProtocolRun>,
    index: HashMap<RunKey, usize>,
}

impl Results {
    fn with_capacity(n: usize) -> Self {
        Self {
            keys: Vec::with_capacity(n),
            runs: Vec::with_capacity(n),
            index: HashMap::with_capacity(n),
        }
    }

    fn push(&mut self, key: RunKey, run: ProtocolRun) {
        self.index.insert(key, self.keys.len());
        self.keys.push(key);
        self.runs.push(run);
    }

    /// The summary of a run of the protocol (every key of `ProtocolConfig::keys` is present).
    fn get(&self, key: &RunKey) -> &CleaningSummary {
        &self.run(key).summary
    }

    /// The stored run, vote record included.
    fn run(&self, key: &RunKey) -> &ProtocolRun {
        &self.runs[self.index[key]]
    }
}
