//! `swarm-hh tune`: the paper's tuning method for our system. Table 1 was found with irace
//! (iterated racing) "with the whole system integrated"; so here the real irace drives
//! `swarm-hh` itself. This module writes irace's files into the output folder — the parameter
//! space ([`space`]), the training instances ([`instances`]), the scenario and the target
//! runner ([`irace_files`]) — starts or resumes irace ([`irace`]), and turns what it found into
//! `elites.csv`, `tuned.toml` and `race.png` ([`results`]). The target runner calls back into
//! `swarm-hh tune eval`, which runs one experiment ([`eval`]).

pub mod eval;
pub mod instances;
pub mod irace;
pub mod irace_files;
pub mod results;
pub mod space;

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use eval::Fixed;
use instances::Instance;
use irace::RaceState;
use irace_files::RaceSettings;
use results::{Elite, Race};
use space::Configuration;

/// What can go wrong while tuning.
#[derive(Debug, thiserror::Error)]
pub enum TuneError {
    #[error("{0}")]
    Input(String),
    #[error(
        "R or its irace package is missing: install them with `{}`",
        irace::INSTALL_HINT
    )]
    IraceMissing,
    #[error(
        "{dir} holds another tuning ({fields} differ): use another --out folder",
        dir = dir.display()
    )]
    OtherTuning { dir: PathBuf, fields: String },
    #[error("irace failed ({}): {message}", log.display())]
    Irace { log: PathBuf, message: String },
    #[error("--slurm: {0}")]
    Slurm(String),
    #[error("Rscript failed: {0}")]
    Rscript(String),
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: {message}", path.display())]
    Export { path: PathBuf, message: String },
    #[error("irace's results hold no elite configuration")]
    NoElites,
    #[error("tuned.toml: {0}")]
    Toml(String),
    #[error("race.png: {0}")]
    Plot(String),
    /// A file written through the experiment layer's report kit.
    #[error(transparent)]
    Experiment(#[from] hh_experiment::ExperimentError),
}

impl TuneError {
    /// Bad input (exit code 2: nothing was written) rather than a failure while working.
    pub fn is_input(&self) -> bool {
        matches!(
            self,
            TuneError::Input(_)
                | TuneError::IraceMissing
                | TuneError::Slurm(_)
                | TuneError::OtherTuning { .. }
        )
    }
}

/// What identifies a tuning: a folder holding another one is refused (saved as `tune.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TuneSettings {
    /// irace's maxExperiments.
    pub budget: u32,
    pub fixed: Fixed,
    pub instances_per_layout: u32,
    /// irace's seed.
    pub seed: u64,
}

const SETTINGS_FILE: &str = "tune.json";

/// One tuning job.
pub struct Tune {
    pub settings: TuneSettings,
    /// Experiments irace runs at once (with `slurm`: submits at once).
    pub parallel: u32,
    /// Every experiment a Slurm job, in irace's batch mode for Slurm.
    pub slurm: bool,
    pub out: PathBuf,
    /// The command line, for the scenario's header.
    pub command: String,
    /// The `swarm-hh` binary the target runner calls.
    pub binary: PathBuf,
}

/// What a finished tuning reports.
pub struct Outcome {
    pub elites: Vec<Elite>,
    pub experiments: usize,
    /// The race had finished before: nothing was run.
    pub already_complete: bool,
}

impl Tune {
    /// Checks everything that can be checked before anything is written.
    pub fn check(&self) -> Result<(), TuneError> {
        self.settings
            .fixed
            .base()
            .prepare()
            .map_err(|e| TuneError::Input(e.to_string()))?;
        irace::check_installed()?;
        if self.slurm {
            crate::sbatch::check(&["sbatch", "squeue"]).map_err(TuneError::Slurm)?;
        }
        let path = self.out.join(SETTINGS_FILE);
        let Ok(text) = std::fs::read_to_string(&path) else {
            return Ok(());
        };
        let old: TuneSettings = serde_json::from_str(&text).map_err(|e| TuneError::Export {
            path: path.clone(),
            message: e.to_string(),
        })?;
        let new = &self.settings;
        let fields: Vec<&str> = [
            ("budget", old.budget != new.budget),
            ("robots", old.fixed.robots != new.fixed.robots),
            ("iterations", old.fixed.iterations != new.fixed.iterations),
            ("interval-s", old.fixed.interval_s != new.fixed.interval_s),
            (
                "instances-per-layout",
                old.instances_per_layout != new.instances_per_layout,
            ),
            ("seed", old.seed != new.seed),
        ]
        .into_iter()
        .filter_map(|(name, differs)| differs.then_some(name))
        .collect();
        if fields.is_empty() {
            Ok(())
        } else {
            Err(TuneError::OtherTuning {
                dir: self.out.clone(),
                fields: fields.join(", "),
            })
        }
    }

    /// Writes irace's files, runs (or resumes) the race, and writes what it found.
    /// `on_experiments` hears the number of experiments done as irace reports it.
    pub fn run(&self, mut on_experiments: impl FnMut(u64)) -> Result<Outcome, TuneError> {
        self.check()?;
        self.write_inputs()?;
        let state = irace::state(&self.out)?;
        if state != RaceState::Complete {
            let mut counter = irace::ExperimentCounter::default();
            irace::race(&self.out, state == RaceState::Interrupted, |line| {
                if let Some(n) = counter.line(line) {
                    on_experiments(n);
                }
            })?;
        }
        irace::export(&self.out)?;
        let race = Race::read(&self.out)?;
        let elites = race.final_elites()?;
        let best = elites.first().ok_or(TuneError::NoElites)?;
        let header = format!(
            "Tuned by irace with:\n  {}\nBudget: {} experiments (irace's maxExperiments), {} run; best of {} elites, \
             mean cost {:.4} (minus the total area cleaned, unit areas) over {} instances.\n\
             Instances: the four layouts on training seeds {}.. ({} per layout), disjoint from every report's seeds.\n\
             Run it: swarm-hh run --scenario tuned.toml --layout gaps; swarm-hh reproduce --scenario tuned.toml",
            self.command,
            self.settings.budget,
            race.experiments.len(),
            elites.len(),
            best.mean_cost,
            best.instances,
            instances::TRAINING_SEED_BASE,
            self.settings.instances_per_layout,
        );
        let toml = results::tuned_toml(&self.settings.fixed, &best.configuration, &header)?;
        results::write(&self.out, "tuned.toml", toml.as_bytes())?;
        let csv = results::elites_csv(&elites).map_err(|e| TuneError::Export {
            path: self.out.join("elites.csv"),
            message: e.to_string(),
        })?;
        results::write(&self.out, "elites.csv", &csv)?;
        results::plot(&self.out.join("race.png"), &race)?;
        Ok(Outcome {
            experiments: race.experiments.len(),
            elites,
            already_complete: state == RaceState::Complete,
        })
    }

    fn write_inputs(&self) -> Result<(), TuneError> {
        let dir = &self.out;
        std::fs::create_dir_all(dir).map_err(|source| TuneError::Io {
            path: dir.clone(),
            source,
        })?;
        hh_experiment::report::write_json(&dir.join(SETTINGS_FILE), &self.settings)?;
        let table1 = Configuration::read(&table1_scenario())
            .map_err(|e| TuneError::Input(format!("Table 1 outside the tuned space: {e}")))?;
        let race = RaceSettings {
            budget: self.settings.budget,
            parallel: self.parallel,
            seed: self.settings.seed,
            slurm: self.slurm,
        };
        let instances = Instance::training(self.settings.instances_per_layout);
        let mut files = vec![
            (irace_files::PARAMETERS, irace_files::parameter_file()),
            (
                irace_files::INSTANCES,
                irace_files::instance_file(&instances),
            ),
            (
                irace_files::CONFIGURATIONS,
                irace_files::configurations_file(&[table1]),
            ),
            (
                irace_files::SCENARIO,
                irace_files::scenario_file(&race, &self.command),
            ),
            (
                irace_files::TARGET_RUNNER,
                irace_files::target_runner(&self.binary, &self.settings.fixed.args()),
            ),
        ];
        let mut scripts = vec![irace_files::TARGET_RUNNER];
        if self.slurm {
            files.push((
                irace_files::SLURM_TARGET_RUNNER,
                irace_files::slurm_target_runner(),
            ));
            files.push((
                irace_files::TARGET_EVALUATOR,
                irace_files::target_evaluator(),
            ));
            scripts.extend([
                irace_files::SLURM_TARGET_RUNNER,
                irace_files::TARGET_EVALUATOR,
            ]);
        }
        for (name, text) in files {
            results::write(dir, name, text.as_bytes())?;
        }
        for script in scripts {
            let path = dir.join(script);
            crate::shell::make_executable(&path)
                .map_err(|source| TuneError::Io { path, source })?;
        }
        Ok(())
    }
}

/// Table 1 on the project's scenario: irace's first candidate.
pub(crate) fn table1_scenario() -> domain_cleaning::experiment::Scenario {
    let mut s = domain_cleaning::experiment::Scenario::default();
    s.swarm.agent = hh_core::AgentConfig::paper();
    s
}
