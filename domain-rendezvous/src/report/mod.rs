//! From a batch's runs to `rendezvous.json`, `REPORT.md` and `rendezvous-usage.png`: learning
//! against no learning per layout (time to gather, final diameter, Mann–Whitney p) and the
//! heuristic usage, beside the cleaning task's usage when it is given — the retargeting made
//! visible: the same engine choosing differently because the objective differs.

mod markdown;
mod plot;
pub mod stats;

use std::collections::BTreeMap;
use std::path::Path;

use hh_swarm::robot::behaviours::BehaviourKind;
use hh_swarm::run::parameters::HyperParameters;
use hh_swarm::sim::facade::Layout;
use serde::{Deserialize, Serialize};

use crate::{BatchConfig, RendezvousError, RendezvousSummary};
use hh_experiment::report::{write_json, write_text};
use stats::{MannWhitney, mann_whitney, mean};

/// Heuristic usage of the cleaning task: layout name → behaviour name → share of iterations.
pub type CleaningUsage = BTreeMap<String, BTreeMap<String, f64>>;

/// The level at which the report calls a difference significant.
pub const SIGNIFICANCE: f64 = 0.05;

/// The file names the report writes into the batch folder.
pub const REPORT_JSON: &str = "rendezvous.json";
pub const REPORT_MD: &str = "REPORT.md";
pub const USAGE_PNG: &str = "rendezvous-usage.png";

/// The whole comparison (`rendezvous.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RendezvousReport {
    /// Runs per layout and arm.
    pub runs: usize,
    pub robots: usize,
    pub iterations: u32,
    pub interval_s: f64,
    pub gather_threshold_m: f64,
    /// The selector of the learning arm.
    pub selector: String,
    pub seed: u64,
    pub layouts: Vec<LayoutComparison>,
    pub cleaning_usage: Option<CleaningUsage>,
    /// Per layout, the total-variation distance between the learning arm's usage and the
    /// cleaning task's, `½ Σ |p_i − q_i|` over the behaviours (0 identical, 1 disjoint); `None`
    /// without the cleaning usage.
    #[serde(default)]
    pub usage_distance: Option<BTreeMap<String, f64>>,
    /// The hyper-parameters every run took, the learning arm's selector included.
    pub hyper_parameters: HyperParameters,
    /// The scenario file they came from (`None`: the built-in defaults).
    #[serde(default)]
    pub scenario: Option<String>,
}

/// Learning against no learning on one layout.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LayoutComparison {
    pub layout: Layout,
    pub learning: ArmSummary,
    pub no_learning: ArmSummary,
    /// On the final diameters.
    pub final_diameter_test: MannWhitney,
    /// On the iterations to gather, a run that never gathered counting as `iterations + 1`.
    pub gather_time_test: MannWhitney,
    /// Behaviour → mean objective value `f_t` (m/s) over the iterations in which the swarm chose
    /// it, both arms pooled: how the objective ranks the behaviours.
    pub mean_objective_by_behaviour: BTreeMap<String, f64>,
    /// What the numbers say, in one plain paragraph.
    pub finding: String,
}

/// The runs of one arm on one layout.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArmSummary {
    pub runs: usize,
    /// Runs whose diameter reached the threshold.
    pub gathered: usize,
    pub gathered_share: f64,
    /// Mean iterations to gather over the runs that gathered (`None` if none did).
    pub mean_iterations_to_gather: Option<f64>,
    pub mean_initial_diameter_m: f64,
    pub mean_final_diameter_m: f64,
    pub mean_robots_lost: f64,
    /// Behaviour → share of the arm's iterations run (a run stops when the swarm has gathered)
    /// in which the swarm chose it.
    pub usage: BTreeMap<String, f64>,
}

impl ArmSummary {
    fn from_runs(runs: &[&RendezvousSummary]) -> Self {
        let gathered: Vec<f64> = runs
            .iter()
            .filter_map(|s| s.iterations_to_gather.map(f64::from))
            .collect();
        let total_iterations = runs
            .iter()
            .map(|s| s.chosen_per_iteration.len())
            .sum::<usize>() as f64;
        let mut usage: BTreeMap<String, f64> = BTreeMap::new();
        for (name, &count) in runs.iter().flat_map(|s| &s.heuristic_usage) {
            *usage.entry(name.clone()).or_default() += f64::from(count);
        }
        usage
            .values_mut()
            .for_each(|u| *u /= total_iterations.max(1.0));
        Self {
            runs: runs.len(),
            gathered: gathered.len(),
            gathered_share: gathered.len() as f64 / runs.len().max(1) as f64,
            mean_iterations_to_gather: mean(gathered),
            mean_initial_diameter_m: mean(
                runs.iter()
                    .filter_map(|s| s.diameter_per_iteration.first().copied()),
            )
            .unwrap_or(0.0),
            mean_final_diameter_m: mean(runs.iter().map(|s| s.final_diameter)).unwrap_or(0.0),
            mean_robots_lost: mean(runs.iter().map(|s| s.robots_lost as f64)).unwrap_or(0.0),
            usage,
        }
    }
}

impl RendezvousReport {
    /// Summarises a batch's runs, layout by layout in the batch's order.
    pub fn from_runs(
        config: &BatchConfig,
        summaries: &[RendezvousSummary],
    ) -> Result<Self, RendezvousError> {
        let layouts: Vec<LayoutComparison> = config
            .layouts
            .iter()
            .map(|&layout| compare(layout, summaries))
            .collect::<Result<_, _>>()?;
        Ok(Self {
            runs: config.runs,
            robots: config.run.robots,
            iterations: config.run.iterations,
            interval_s: config.run.interval_s,
            gather_threshold_m: config.run.gather_threshold_m,
            selector: config.run.selector.name().to_owned(),
            seed: config.seed,
            usage_distance: config
                .cleaning_usage
                .as_ref()
                .map(|cleaning| layouts_distance(&layouts, cleaning)),
            layouts,
            cleaning_usage: config.cleaning_usage.clone(),
            hyper_parameters: HyperParameters::of(&config.run.swarm, config.run.selector),
            scenario: config.scenario.clone(),
        })
    }

    /// Writes `rendezvous.json`, `REPORT.md` and `rendezvous-usage.png` into `dir`.
    pub fn write(&self, dir: &Path) -> Result<(), RendezvousError> {
        write_json(&dir.join(REPORT_JSON), self)?;
        write_text(&dir.join(REPORT_MD), &markdown::render(self))?;
        plot::usage_plot(self, &dir.join(USAGE_PNG))
    }

    /// The report as Markdown (what `REPORT.md` holds).
    pub fn markdown(&self) -> String {
        markdown::render(self)
    }
}

/// Total-variation distance between two usages (behaviour → share), `½ Σ |p_i − q_i|` over every
/// behaviour either names.
pub fn total_variation(p: &BTreeMap<String, f64>, q: &BTreeMap<String, f64>) -> f64 {
    let share = |u: &BTreeMap<String, f64>, n: &str| u.get(n).copied().unwrap_or(0.0);
    let names: std::collections::BTreeSet<&String> = p.keys().chain(q.keys()).collect();
    0.5 * names
        .into_iter()
        .map(|n| (share(p, n) - share(q, n)).abs())
        .sum::<f64>()
}

/// Per layout with a cleaning usage, the distance of the learning arm's usage to it.
fn layouts_distance(
    layouts: &[LayoutComparison],
    cleaning: &CleaningUsage,
) -> BTreeMap<String, f64> {
    layouts
        .iter()
        .filter_map(|c| {
            let name = c.layout.to_string();
            let q = cleaning.get(&name)?;
            Some((name, total_variation(&c.learning.usage, q)))
        })
        .collect()
}

/// The behaviours in repository order, the order of every table and plot.
fn behaviour_names() -> impl Iterator<Item = &'static str> {
    BehaviourKind::ALL.iter().map(|k| k.name())
}

fn compare(
    layout: Layout,
    summaries: &[RendezvousSummary],
) -> Result<LayoutComparison, RendezvousError> {
    let arm = |learning: bool| -> Vec<&RendezvousSummary> {
        summaries
            .iter()
            .filter(|s| s.layout == layout && s.learning == learning)
            .collect()
    };
    let (with, without) = (arm(true), arm(false));
    let finals = |runs: &[&RendezvousSummary]| -> Vec<f64> {
        runs.iter().map(|s| s.final_diameter).collect()
    };
    let times = |runs: &[&RendezvousSummary]| -> Vec<f64> {
        runs.iter()
            .map(|s| f64::from(s.iterations_to_gather.unwrap_or(s.iterations + 1)))
            .collect()
    };
    let final_diameter_test = mann_whitney(
        &finals(&with),
        &finals(&without),
        &format!("{layout}: final diameter"),
    )?;
    let gather_time_test = mann_whitney(
        &times(&with),
        &times(&without),
        &format!("{layout}: iterations to gather"),
    )?;
    let (learning, no_learning) = (
        ArmSummary::from_runs(&with),
        ArmSummary::from_runs(&without),
    );
    let finding = markdown::finding(
        &learning,
        &no_learning,
        &final_diameter_test,
        &gather_time_test,
    );
    Ok(LayoutComparison {
        layout,
        learning,
        no_learning,
        final_diameter_test,
        gather_time_test,
        mean_objective_by_behaviour: objective_by_behaviour(with.iter().chain(&without)),
        finding,
    })
}

/// Mean `f_t` per behaviour over the iterations in which the swarm chose it, m/s.
fn objective_by_behaviour<'a>(
    runs: impl Iterator<Item = &'a &'a RendezvousSummary>,
) -> BTreeMap<String, f64> {
    let mut sums: BTreeMap<String, (f64, f64)> = BTreeMap::new();
    for s in runs {
        let pairs = s
            .chosen_per_iteration
            .iter()
            .zip(&s.mean_objective_per_iteration);
        for (name, &f) in pairs.filter_map(|(c, f)| c.as_ref().map(|c| (c, f))) {
            let e = sums.entry(name.clone()).or_default();
            *e = (e.0 + f, e.1 + 1.0);
        }
    }
    sums.into_iter().map(|(k, (sum, n))| (k, sum / n)).collect()
}

#[cfg(test)]
mod tests;
