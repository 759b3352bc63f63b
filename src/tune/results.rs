//! What a race found, from irace's exported CSV files: the final elites with their mean costs
//! (`elites.csv`), the best of them as a scenario (`tuned.toml`) and a plot of the race
//! (`race.png`: per layout, every experiment's area cleaned and each iteration's best elite).

use std::collections::BTreeMap;
use std::path::Path;

use domain_cleaning::experiment::Scenario;
use domain_cleaning::plots::{LinePanel, Series, SeriesStyle, line_panels};
use hh_experiment::store::write_atomic;
use hh_swarm::sim::facade::Layout;
use serde::Deserialize;

use super::TuneError;
use super::eval::Fixed;
use super::instances::Instance;
use super::irace::{CONFIGURATIONS_CSV, ELITES_CSV, EXPERIMENTS_CSV};
use super::space::{Configuration, SPACE};

/// One experiment of the race.
#[derive(Clone, Debug, Deserialize)]
pub struct Experiment {
    pub iteration: u32,
    pub instance: String,
    pub configuration: u32,
    pub cost: f64,
}

#[derive(Debug, Deserialize)]
struct EliteRow {
    iteration: u32,
    rank: u32,
    configuration: u32,
}

/// An elite of the last iteration.
#[derive(Clone, Debug, PartialEq)]
pub struct Elite {
    pub id: u32,
    pub configuration: Configuration,
    pub mean_cost: f64,
    pub instances: usize,
}

/// The race as exported from irace.
pub struct Race {
    pub experiments: Vec<Experiment>,
    /// Configuration id → its values.
    pub configurations: BTreeMap<u32, Configuration>,
    /// Per iteration (from 1), its elites' ids, best first.
    pub elites: Vec<Vec<u32>>,
}

impl Race {
    /// Reads the three CSV files of [`super::irace::export`] in `dir`.
    pub fn read(dir: &Path) -> Result<Self, TuneError> {
        let experiments = read_rows(&dir.join(EXPERIMENTS_CSV))?;
        let mut rows: Vec<EliteRow> = read_rows(&dir.join(ELITES_CSV))?;
        rows.sort_by_key(|r| (r.iteration, r.rank));
        let mut elites: Vec<Vec<u32>> = Vec::new();
        for row in rows {
            let i = row.iteration.saturating_sub(1) as usize;
            elites.resize(elites.len().max(i + 1), Vec::new());
            elites[i].push(row.configuration);
        }
        Ok(Self {
            experiments,
            configurations: read_configurations(&dir.join(CONFIGURATIONS_CSV))?,
            elites,
        })
    }

    /// Mean cost and number of experiments of configuration `id`, over the experiments that
    /// `keep` keeps.
    fn mean_cost(&self, id: u32, keep: impl Fn(&Experiment) -> bool) -> Option<(f64, usize)> {
        let costs: Vec<f64> = self
            .experiments
            .iter()
            .filter(|e| e.configuration == id && keep(e))
            .map(|e| e.cost)
            .collect();
        (!costs.is_empty()).then(|| (costs.iter().sum::<f64>() / costs.len() as f64, costs.len()))
    }

    /// The last iteration's elites, best first, with their mean cost over every instance they
    /// ran on.
    pub fn final_elites(&self) -> Result<Vec<Elite>, TuneError> {
        let ids = self.elites.last().ok_or(TuneError::NoElites)?;
        ids.iter()
            .map(|&id| {
                let configuration = self
                    .configurations
                    .get(&id)
                    .cloned()
                    .ok_or(TuneError::NoElites)?;
                let (mean_cost, instances) = self.mean_cost(id, |_| true).unwrap_or((f64::NAN, 0));
                Ok(Elite {
                    id,
                    configuration,
                    mean_cost,
                    instances,
                })
            })
            .collect()
    }
}

fn read_rows<T: serde::de::DeserializeOwned>(path: &Path) -> Result<Vec<T>, TuneError> {
    let bad = |e: csv::Error| TuneError::Export {
        path: path.to_owned(),
        message: e.to_string(),
    };
    csv::Reader::from_path(path)
        .map_err(bad)?
        .deserialize()
        .collect::<Result<_, _>>()
        .map_err(bad)
}

/// irace's configuration table: `.ID.` and one column per parameter (`NA` when inactive).
fn read_configurations(path: &Path) -> Result<BTreeMap<u32, Configuration>, TuneError> {
    let bad = |message: String| TuneError::Export {
        path: path.to_owned(),
        message,
    };
    let mut reader = csv::Reader::from_path(path).map_err(|e| bad(e.to_string()))?;
    let header = reader.headers().map_err(|e| bad(e.to_string()))?.clone();
    let mut out = BTreeMap::new();
    for record in reader.records() {
        let record = record.map_err(|e| bad(e.to_string()))?;
        let id = record
            .get(0)
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| bad("a row without a configuration id".into()))?;
        let pairs = header.iter().zip(record.iter()).skip(1).map(Ok);
        let config = Configuration::from_pairs(pairs).map_err(|e| bad(e.to_string()))?;
        out.insert(id, config);
    }
    Ok(out)
}

/// `elites.csv`: rank, irace's id, mean cost, mean area, instances, then every parameter.
pub fn elites_csv(elites: &[Elite]) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec![
        "rank",
        "configuration",
        "mean_cost",
        "mean_area_cleaned",
        "instances",
    ];
    header.extend(SPACE.iter().map(|p| p.name));
    w.write_record(&header)?;
    for (rank, e) in elites.iter().enumerate() {
        let mut row = vec![
            (rank + 1).to_string(),
            e.id.to_string(),
            e.mean_cost.to_string(),
            (-e.mean_cost).to_string(),
            e.instances.to_string(),
        ];
        row.extend(SPACE.iter().map(|p| {
            e.configuration
                .get(p.name)
                .map_or(String::new(), |v| v.to_string())
        }));
        w.write_record(&row)?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

/// The keys a tuned scenario states: the race's fixed settings and every tuned parameter.
fn tuned_keys() -> impl Iterator<Item = &'static str> {
    ["robots", "swarm.iterations", "swarm.interval_s"]
        .into_iter()
        .chain(SPACE.iter().map(|p| p.toml_key))
}

/// `tuned.toml`: `header` as comments, then the fixed settings and the configuration's values,
/// and nothing else (every other key keeps its default).
pub fn tuned_toml(
    fixed: &Fixed,
    config: &Configuration,
    header: &str,
) -> Result<String, TuneError> {
    let mut scenario: Scenario = fixed.base();
    config.apply(&mut scenario);
    let full = toml::Table::try_from(&scenario).map_err(|e| TuneError::Toml(e.to_string()))?;
    let mut out = toml::Table::new();
    for key in tuned_keys() {
        copy_path(&full, &mut out, &key.split('.').collect::<Vec<_>>());
    }
    let body = toml::to_string(&out).map_err(|e| TuneError::Toml(e.to_string()))?;
    let comments: String = header.lines().map(|l| format!("# {l}\n")).collect();
    Ok(format!("{comments}\n{body}"))
}

/// Copies the value at `path` of `from` into `to`, creating tables on the way.
fn copy_path(from: &toml::Table, to: &mut toml::Table, path: &[&str]) {
    let Some((&first, rest)) = path.split_first() else {
        return;
    };
    let Some(value) = from.get(first) else {
        return;
    };
    match (rest.is_empty(), value) {
        (true, _) => {
            to.insert(first.to_owned(), value.clone());
        }
        (false, toml::Value::Table(inner)) => {
            let entry = to
                .entry(first)
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            if let toml::Value::Table(target) = entry {
                copy_path(inner, target, rest);
            }
        }
        (false, _) => {}
    }
}

/// `race.png`: one panel per layout, every experiment's area cleaned (blue points, by
/// irace iteration) and the mean area of each iteration's best elite on that layout (red line).
pub fn plot(path: &Path, race: &Race) -> Result<(), TuneError> {
    let layout_of = |e: &Experiment| e.instance.parse::<Instance>().ok().map(|i| i.layout);
    let panels: Vec<LinePanel> = Layout::ALL
        .iter()
        .map(|&layout| {
            let on_layout = |e: &Experiment| layout_of(e) == Some(layout);
            let best: Vec<(f64, f64)> = race
                .elites
                .iter()
                .enumerate()
                .filter_map(|(i, ids)| {
                    let (mean, _) = race.mean_cost(*ids.first()?, on_layout)?;
                    Some(((i + 1) as f64, -mean))
                })
                .collect();
            let all: Vec<(f64, f64)> = race
                .experiments
                .iter()
                .enumerate()
                .filter(|(_, e)| on_layout(e))
                .map(|(k, e)| (f64::from(e.iteration) + jitter(k), -e.cost))
                .collect();
            LinePanel {
                title: layout.to_string(),
                x_label: "irace iteration".into(),
                y_label: "total area cleaned (unit areas)".into(),
                series: vec![
                    Series {
                        label: "every experiment".into(),
                        points: all,
                        style: SeriesStyle::Points,
                    },
                    Series {
                        label: "best elite of the iteration (mean)".into(),
                        points: best,
                        style: SeriesStyle::Line,
                    },
                ],
            }
        })
        .collect();
    line_panels(
        path,
        "The race: area cleaned per experiment, by irace iteration",
        &panels,
    )
    .map_err(|e| TuneError::Plot(e.to_string()))
}

/// A small deterministic spread of points around their iteration, so they do not all overlap.
fn jitter(k: usize) -> f64 {
    ((k % 9) as f64 - 4.0) * 0.05
}

/// Writes `bytes` to `dir/name` atomically.
pub fn write(dir: &Path, name: &str, bytes: &[u8]) -> Result<(), TuneError> {
    let path = dir.join(name);
    write_atomic(&path, bytes).map_err(|source| TuneError::Io { path, source })
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::tune::space::tests::any_configuration;

    const FIXED: Fixed = Fixed {
        robots: 3,
        iterations: 4,
        interval_s: 5.0,
    };

    #[test]
    fn a_tuned_scenario_states_the_fixed_settings_and_the_header() {
        let config =
            Configuration::from_args(&["--gamma=0.1", "--selector=softmax", "--temperature=0.5"])
                .unwrap();
        let text = tuned_toml(&FIXED, &config, "swarm-hh tune --budget 9\nbudget 9").unwrap();
        assert!(
            text.starts_with("# swarm-hh tune --budget 9\n# budget 9\n"),
            "{text}"
        );
        let s = Scenario::from_toml_str(&text).unwrap();
        assert_eq!(
            (s.robots, s.swarm.iterations, s.swarm.interval_s),
            (3, 4, 5.0)
        );
        assert_eq!(s.layout, None);
        assert!(!text.contains("seed"), "{text}");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn tuned_scenarios_round_trip(config in any_configuration()) {
            let text = tuned_toml(&FIXED, &config, "h").unwrap();
            let s = Scenario::from_toml_str(&text).unwrap();
            prop_assert!(s.validate().is_ok());
            prop_assert_eq!(Configuration::read(&s).unwrap(), config);
        }
    }

    #[test]
    fn elites_list_every_parameter() {
        let config = Configuration::from_args(&["--theta=0.5", "--selector=greedy"]).unwrap();
        let elites = [Elite {
            id: 7,
            configuration: config,
            mean_cost: -12.5,
            instances: 4,
        }];
        let text = String::from_utf8(elites_csv(&elites).unwrap()).unwrap();
        let mut lines = text.lines();
        assert!(
            lines
                .next()
                .unwrap()
                .starts_with("rank,configuration,mean_cost,mean_area_cleaned,instances,theta,")
        );
        assert!(
            lines
                .next()
                .unwrap()
                .starts_with("1,7,-12.5,12.5,4,0.5,,,,,greedy")
        );
    }
}
