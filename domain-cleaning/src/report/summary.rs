//! From the runs of Sect. 5 to the numbers of `reproduce.json`.

use std::collections::BTreeMap;

use hh_experiment::report::stats::mann_whitney;
use hh_swarm::run::parameters::HyperParameters;
use hh_swarm::sim::facade::Layout;
use serde::{Deserialize, Serialize};

use super::paper::{COMPARISONS, GREEDY, RANDOM, ROULETTE};
use crate::CleaningError;
use crate::plots::{AreaCurves, BoxGroup, BoxPanel, GainCurve};
use crate::stats::{self, LinearTrend};

/// Sect. 5.2 in one layout: area cleaned per iteration (unit areas), one vector per run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LearningRuns {
    pub layout: Layout,
    /// With learning (roulette wheel).
    pub learning: Vec<Vec<f64>>,
    /// Without learning (a random heuristic at each decision).
    pub no_learning: Vec<Vec<f64>>,
}

/// Sect. 5.3 in one layout: total area cleaned per run (unit areas), by selector name.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SelectorRuns {
    pub layout: Layout,
    pub totals: BTreeMap<String, Vec<f64>>,
}

/// What one run chose and how its votes ended: the evidence of whether the swarm exploits.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunChoices {
    /// Behaviour → iterations in which the swarm chose it.
    pub usage: BTreeMap<String, u32>,
    /// Group decisions taken, and those accepted before the vote's binding last round.
    pub vote_decisions: u32,
    pub vote_accepted: u32,
}

/// Selector name → its runs' choices.
pub type ArmChoices = BTreeMap<String, Vec<RunChoices>>;

/// The choices of every run of one layout, by arm.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExploitationRuns {
    pub layout: Layout,
    pub arms: ArmChoices,
}

/// What one run achieved, for the baseline table.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunOutcome {
    /// Unit areas.
    pub total_area: f64,
    pub surfaces_reached: usize,
    pub surfaces: usize,
    pub robots_lost: usize,
}

/// The fixed-behaviour baselines of one layout: each behaviour alone, beside the learning and
/// no-learning arms on the same seeds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SingleBehaviourRuns {
    pub layout: Layout,
    /// Behaviour → its runs, in repository order of the names.
    pub behaviours: BTreeMap<String, Vec<RunOutcome>>,
    /// The learning arm's (roulette) and the no-learning arm's runs on the same seeds.
    pub learning: Vec<RunOutcome>,
    pub no_learning: Vec<RunOutcome>,
}

/// Everything the protocol of Sect. 5 measured, layouts in the order to report them.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ReproduceRuns {
    pub learning: Vec<LearningRuns>,
    pub selectors: Vec<SelectorRuns>,
    /// Per layout, what each run chose and how its votes ended (empty: not reported).
    #[serde(default)]
    pub exploitation: Vec<ExploitationRuns>,
    /// Behaviours in the repository the runs chose from (the entropy's maximum is log2 of it;
    /// 0: unknown).
    #[serde(default)]
    pub behaviours: usize,
    /// Per layout, each behaviour alone (empty: not run).
    #[serde(default)]
    pub single_behaviour: Vec<SingleBehaviourRuns>,
}

impl ReproduceRuns {
    /// The panels of Fig. 8: one per layout, boxes in the order roulette, greedy, random, then
    /// any other selector by name.
    pub fn box_panels(&self) -> Vec<BoxPanel> {
        self.selectors
            .iter()
            .map(|s| BoxPanel {
                title: s.layout.to_string(),
                groups: ordered(&s.totals)
                    .map(|(name, values)| BoxGroup {
                        label: name.clone(),
                        values: values.clone(),
                    })
                    .collect(),
            })
            .collect()
    }
}

/// The selectors of one layout, the paper's three first.
pub(super) fn ordered<V>(by_name: &BTreeMap<String, V>) -> impl Iterator<Item = (&String, &V)> {
    let rank = |name: &str| [ROULETTE, GREEDY, RANDOM].iter().position(|&n| n == name);
    let mut entries: Vec<_> = by_name.iter().collect();
    entries.sort_by_key(|(name, _)| (rank(name).unwrap_or(usize::MAX), name.as_str()));
    entries.into_iter()
}

/// Sect. 5.2 in one layout, summarised.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LearningSummary {
    pub layout: Layout,
    pub learning_runs: usize,
    pub no_learning_runs: usize,
    /// Mean area cleaned in each iteration over the runs (unit areas): Fig. 6.
    pub learning_mean: Vec<f64>,
    pub no_learning_mean: Vec<f64>,
    pub improvement_percent: f64,
    /// e(t), t = 1..n: Fig. 7.
    pub gain: Vec<f64>,
    pub trend: LinearTrend,
    pub e_positive_share: f64,
}

/// One Mann–Whitney U test of Sect. 5.3 (`u` is U of sample `a`; `p` two-sided).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MannWhitneyRow {
    pub layout: Layout,
    pub a: String,
    pub b: String,
    pub u: f64,
    pub p: f64,
}

/// How one arm of one layout chose (`reproduce.json`'s `exploitation_by_arm`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArmExploitation {
    pub runs: usize,
    /// Σ decisions accepted before the binding last round / Σ decisions, over the runs.
    pub vote_accepted_share: Option<f64>,
    /// Mean over the runs of the entropy of the chosen behaviours over a run's iterations, bits.
    pub selection_entropy: f64,
}

/// One row of the fixed-behaviour baseline table: means over the runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BaselineRow {
    pub runs: usize,
    pub mean_total_area: f64,
    pub mean_surfaces_reached: f64,
    pub surfaces: usize,
    pub mean_robots_lost: f64,
}

impl BaselineRow {
    fn of(runs: &[RunOutcome]) -> Option<Self> {
        let n = runs.len();
        let mean = |f: fn(&RunOutcome) -> f64| runs.iter().map(f).sum::<f64>() / n as f64;
        (n > 0).then(|| Self {
            runs: n,
            mean_total_area: mean(|r| r.total_area),
            mean_surfaces_reached: mean(|r| r.surfaces_reached as f64),
            surfaces: runs.iter().map(|r| r.surfaces).max().unwrap_or(0),
            mean_robots_lost: mean(|r| r.robots_lost as f64),
        })
    }
}

/// The fixed-behaviour baselines of one layout, with learning and no learning on the same seeds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BaselineSummary {
    /// Behaviour → its row.
    pub behaviours: BTreeMap<String, BaselineRow>,
    /// The learning arm (roulette) and no learning (random) on the same seeds.
    pub learning: Option<BaselineRow>,
    pub no_learning: Option<BaselineRow>,
    /// The behaviour with the highest mean area alone.
    pub best_behaviour: Option<String>,
    /// `(learning − best alone) / best alone × 100` on the mean total area.
    pub learning_over_best_percent: Option<f64>,
}

/// The content of `reproduce.json`. The first five fields are the ones the issue fixes; maps are
/// keyed by layout name (`flat`, `obstacles`, `gaps`, `gaps-obstacles`) and selector name.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReproduceSummary {
    /// Per layout and `overall` (pooled: Σ over layouts of the mean totals).
    pub improvement_percent: BTreeMap<String, f64>,
    /// Share of the points of e(t) above 0, over all layouts' curves together.
    pub e_positive_share: f64,
    /// The selector with the highest mean total area, per layout.
    pub best_selector: BTreeMap<String, String>,
    pub mann_whitney: Vec<MannWhitneyRow>,
    /// Sample variance of the total area per run, layout → selector (omitted below 2 runs).
    pub variance: BTreeMap<String, BTreeMap<String, f64>>,
    /// Mean total area per run (unit areas), layout → selector.
    pub mean_total_area: BTreeMap<String, BTreeMap<String, f64>>,
    /// Runs per layout and selector.
    pub selector_runs: BTreeMap<String, BTreeMap<String, usize>>,
    /// `(1 − Σ_layouts var(roulette) / Σ_layouts var(greedy)) × 100`: our reading of the paper's
    /// "48.19 % less variance over the four environments"; `None` without both variances.
    pub roulette_variance_reduction_percent: Option<f64>,
    /// Sect. 5.2 per layout, in report order.
    pub learning: Vec<LearningSummary>,
    /// The arm the next two maps describe: the learning arm of Sect. 5.2 (the roulette wheel).
    #[serde(default)]
    pub learning_arm: String,
    /// Per layout, the learning arm's share of group decisions accepted before the vote's
    /// binding last round (the rest ended in its fallback), pooled over its runs.
    #[serde(default)]
    pub vote_accepted_share: BTreeMap<String, f64>,
    /// Per layout, the learning arm's mean over runs of the entropy (bits) of the distribution
    /// of chosen behaviours over a run's iterations.
    #[serde(default)]
    pub selection_entropy: BTreeMap<String, f64>,
    /// log2 of the repository's size: the entropy of a uniform choice (5 behaviours: 2.32).
    #[serde(default)]
    pub max_selection_entropy: Option<f64>,
    /// Both measures for every arm, layout → selector.
    #[serde(default)]
    pub exploitation_by_arm: BTreeMap<String, BTreeMap<String, ArmExploitation>>,
    /// Dirt saturation per layout: mean area cleaned in the last `saturation_window` iterations
    /// over that in the first, on the mean curve of Sect. 5.2's two arms together (1: no
    /// saturation; near 0: little dirt left to clean late in a run).
    #[serde(default)]
    pub late_to_early_area_ratio: BTreeMap<String, f64>,
    /// Iterations at each end: min(10, iterations / 2).
    #[serde(default)]
    pub saturation_window: usize,
    /// The hyper-parameters every run took (set by the protocol; `None` when not known).
    #[serde(default)]
    pub hyper_parameters: Option<HyperParameters>,
    /// The scenario file they came from (`None`: the built-in defaults).
    #[serde(default)]
    pub scenario: Option<String>,
    /// The behaviour repository every arm chose from (set by the protocol; empty when not known).
    #[serde(default)]
    pub repository: Vec<String>,
    /// The classic single-heuristic baseline: layout → behaviour → mean total area (unit areas)
    /// of the swarm running that behaviour alone for the whole run.
    #[serde(default)]
    pub single_behaviour: BTreeMap<String, BTreeMap<String, f64>>,
    /// The same baselines in full (surfaces reached, robots lost), with learning and no learning
    /// on the same seeds, per layout.
    #[serde(default)]
    pub single_behaviour_detail: BTreeMap<String, BaselineSummary>,
}

impl ReproduceSummary {
    /// Computes every statistic of Sect. 5 from the runs. Needs at least one layout of each
    /// part, at least one run per arm, runs of equal length within a layout, and finite values.
    pub fn from_runs(runs: &ReproduceRuns) -> Result<Self, CleaningError> {
        if runs.learning.is_empty() {
            return Err(CleaningError::TooFewValues {
                what: "learning runs (layouts of Sect. 5.2)",
                needed: 1,
                got: 0,
            });
        }
        let learning = runs
            .learning
            .iter()
            .map(summarise_learning)
            .collect::<Result<Vec<_>, _>>()?;
        let mut improvement_percent: BTreeMap<String, f64> = learning
            .iter()
            .map(|l| (l.layout.to_string(), l.improvement_percent))
            .collect();
        let totals = |curve: &Vec<f64>| curve.iter().sum::<f64>();
        let (pooled_l, pooled_nl): (Vec<f64>, Vec<f64>) = learning
            .iter()
            .map(|l| (totals(&l.learning_mean), totals(&l.no_learning_mean)))
            .unzip();
        improvement_percent.insert(
            "overall".into(),
            stats::improvement_percent(&pooled_l, &pooled_nl)?,
        );
        let all_gain: Vec<f64> = learning
            .iter()
            .flat_map(|l| l.gain.iter().copied())
            .collect();
        let e_positive_share = stats::share_above_zero(&all_gain)?;

        if runs.selectors.is_empty() {
            return Err(CleaningError::TooFewValues {
                what: "selector runs (layouts of Sect. 5.3)",
                needed: 1,
                got: 0,
            });
        }
        let (mut best_selector, mut variance, mut mean_total_area, mut selector_runs) =
            <(ByLayout<_>, ByLayout<_>, ByLayout<_>, ByLayout<_>)>::default();
        let mut mann_whitney = Vec::new();
        for s in &runs.selectors {
            let layout = s.layout.to_string();
            let one = summarise_selectors(s)?;
            if let Some(best) = one.best {
                best_selector.insert(layout.clone(), best);
            }
            variance.insert(layout.clone(), one.variance);
            mean_total_area.insert(layout.clone(), one.means);
            selector_runs.insert(layout, one.runs);
            mann_whitney.extend(one.tests);
        }
        let roulette_variance_reduction_percent = variance_reduction(&variance);
        let exploitation_by_arm: BTreeMap<String, BTreeMap<String, ArmExploitation>> = runs
            .exploitation
            .iter()
            .map(|e| {
                let arms = e
                    .arms
                    .iter()
                    .map(|(arm, choices)| (arm.clone(), summarise_choices(choices)))
                    .collect();
                (e.layout.to_string(), arms)
            })
            .collect();
        let headline = |f: fn(&ArmExploitation) -> Option<f64>| -> BTreeMap<String, f64> {
            exploitation_by_arm
                .iter()
                .filter_map(|(layout, arms)| Some((layout.clone(), f(arms.get(ROULETTE)?)?)))
                .collect()
        };
        let vote_accepted_share = headline(|a| a.vote_accepted_share);
        let selection_entropy = headline(|a| (a.runs > 0).then_some(a.selection_entropy));
        let mut saturation_window = 0;
        let late_to_early_area_ratio = learning
            .iter()
            .filter_map(|l| {
                let pooled: Vec<f64> = l
                    .learning_mean
                    .iter()
                    .zip(&l.no_learning_mean)
                    .map(|(a, b)| (a + b) / 2.0)
                    .collect();
                let (window, ratio) = stats::late_to_early_ratio(&pooled)?;
                saturation_window = window;
                Some((l.layout.to_string(), ratio))
            })
            .collect();
        Ok(Self {
            improvement_percent,
            e_positive_share,
            best_selector,
            mann_whitney,
            variance,
            mean_total_area,
            selector_runs,
            roulette_variance_reduction_percent,
            learning,
            learning_arm: ROULETTE.to_owned(),
            vote_accepted_share,
            selection_entropy,
            max_selection_entropy: (runs.behaviours > 0).then(|| (runs.behaviours as f64).log2()),
            exploitation_by_arm,
            late_to_early_area_ratio,
            saturation_window,
            hyper_parameters: None,
            scenario: None,
            repository: Vec::new(),
            single_behaviour: runs
                .single_behaviour
                .iter()
                .map(|b| {
                    let means = b
                        .behaviours
                        .iter()
                        .filter_map(|(name, r)| {
                            Some((name.clone(), BaselineRow::of(r)?.mean_total_area))
                        })
                        .collect();
                    (b.layout.to_string(), means)
                })
                .collect(),
            single_behaviour_detail: runs
                .single_behaviour
                .iter()
                .map(|b| (b.layout.to_string(), summarise_baselines(b)))
                .collect(),
        })
    }

    /// The panels of Fig. 6.
    pub fn area_curves(&self) -> Vec<AreaCurves> {
        self.learning
            .iter()
            .map(|l| AreaCurves {
                title: l.layout.to_string(),
                learning: l.learning_mean.clone(),
                no_learning: l.no_learning_mean.clone(),
            })
            .collect()
    }

    /// The panels of Fig. 7.
    pub fn gain_curves(&self) -> Vec<GainCurve> {
        self.learning
            .iter()
            .map(|l| GainCurve {
                title: l.layout.to_string(),
                gain: l.gain.clone(),
                trend: l.trend,
            })
            .collect()
    }
}

fn summarise_baselines(runs: &SingleBehaviourRuns) -> BaselineSummary {
    let behaviours: BTreeMap<String, BaselineRow> = runs
        .behaviours
        .iter()
        .filter_map(|(name, r)| Some((name.clone(), BaselineRow::of(r)?)))
        .collect();
    let best = behaviours
        .iter()
        .max_by(|a, b| a.1.mean_total_area.total_cmp(&b.1.mean_total_area))
        .map(|(name, row)| (name.clone(), row.mean_total_area));
    let learning = BaselineRow::of(&runs.learning);
    let learning_over_best_percent = match (&learning, &best) {
        (Some(l), Some((_, b))) if *b > 0.0 => Some((l.mean_total_area - b) / b * 100.0),
        _ => None,
    };
    BaselineSummary {
        behaviours,
        learning,
        no_learning: BaselineRow::of(&runs.no_learning),
        best_behaviour: best.map(|(name, _)| name),
        learning_over_best_percent,
    }
}

fn summarise_choices(runs: &[RunChoices]) -> ArmExploitation {
    let entropies: Vec<f64> = runs
        .iter()
        .map(|r| stats::entropy_bits(r.usage.values().copied()))
        .collect();
    ArmExploitation {
        runs: runs.len(),
        vote_accepted_share: stats::pooled_share(
            runs.iter().map(|r| (r.vote_accepted, r.vote_decisions)),
        ),
        selection_entropy: if entropies.is_empty() {
            0.0
        } else {
            entropies.iter().sum::<f64>() / entropies.len() as f64
        },
    }
}

fn summarise_learning(runs: &LearningRuns) -> Result<LearningSummary, CleaningError> {
    let learning_mean = mean_curve(&runs.learning, "learning runs")?;
    let no_learning_mean = mean_curve(&runs.no_learning, "no_learning runs")?;
    let run_totals = |arm: &[Vec<f64>]| arm.iter().map(|r| r.iter().sum()).collect::<Vec<f64>>();
    let improvement_percent =
        stats::improvement_percent(&run_totals(&runs.learning), &run_totals(&runs.no_learning))?;
    let gain = stats::efficiency_gain(&learning_mean, &no_learning_mean)?;
    Ok(LearningSummary {
        layout: runs.layout,
        learning_runs: runs.learning.len(),
        no_learning_runs: runs.no_learning.len(),
        improvement_percent,
        trend: stats::linear_trend(&gain)?,
        e_positive_share: stats::share_above_zero(&gain)?,
        gain,
        learning_mean,
        no_learning_mean,
    })
}

/// Mean over runs of each iteration's value; every run must have the same length.
fn mean_curve(runs: &[Vec<f64>], what: &'static str) -> Result<Vec<f64>, CleaningError> {
    let first = runs.first().ok_or(CleaningError::TooFewValues {
        what,
        needed: 1,
        got: 0,
    })?;
    let mut sum = vec![0.0; first.len()];
    for run in runs {
        if run.len() != first.len() {
            return Err(CleaningError::LengthMismatch {
                what,
                left: first.len(),
                right: run.len(),
            });
        }
        stats::mean(run, what)?;
        sum.iter_mut().zip(run).for_each(|(s, v)| *s += v);
    }
    Ok(sum.into_iter().map(|s| s / runs.len() as f64).collect())
}

type ByLayout<V> = BTreeMap<String, V>;

/// Sect. 5.3 in one layout; maps keyed by selector name.
struct SelectorSummary {
    best: Option<String>,
    variance: BTreeMap<String, f64>,
    means: BTreeMap<String, f64>,
    runs: BTreeMap<String, usize>,
    tests: Vec<MannWhitneyRow>,
}

fn summarise_selectors(runs: &SelectorRuns) -> Result<SelectorSummary, CleaningError> {
    let mut summary = SelectorSummary {
        best: None,
        variance: BTreeMap::new(),
        means: BTreeMap::new(),
        runs: BTreeMap::new(),
        tests: Vec::new(),
    };
    let mut best_mean = f64::NEG_INFINITY;
    for (name, totals) in ordered(&runs.totals) {
        let mean = stats::mean(totals, "selector totals")?;
        if mean > best_mean {
            (summary.best, best_mean) = (Some(name.clone()), mean);
        }
        summary.means.insert(name.clone(), mean);
        if totals.len() >= 2 {
            let v = stats::sample_variance(totals, "selector totals")?;
            summary.variance.insert(name.clone(), v);
        }
        summary.runs.insert(name.clone(), totals.len());
    }
    for (a, b) in COMPARISONS {
        if let (Some(xa), Some(xb)) = (runs.totals.get(a), runs.totals.get(b)) {
            let what = format!("{a} vs {b} in {}", runs.layout);
            let r = mann_whitney(xa, xb, &what)?;
            summary.tests.push(MannWhitneyRow {
                layout: runs.layout,
                a: a.into(),
                b: b.into(),
                u: r.u,
                p: r.p,
            });
        }
    }
    Ok(summary)
}

/// `(1 − Σ var(roulette) / Σ var(greedy)) × 100` over the layouts that have both.
fn variance_reduction(variance: &ByLayout<BTreeMap<String, f64>>) -> Option<f64> {
    let (rw, greedy) = variance
        .values()
        .filter_map(|v| Some((*v.get(ROULETTE)?, *v.get(GREEDY)?)))
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    (greedy > 0.0).then(|| (1.0 - rw / greedy) * 100.0)
}
