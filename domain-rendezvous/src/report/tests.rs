use std::collections::BTreeMap;
use std::path::PathBuf;

use hh_swarm::sim::facade::Layout;

use super::*;
use crate::RendezvousRunConfig;

fn summary(learning: bool, seed: u64, gather: Option<u32>, final_m: f64) -> RendezvousSummary {
    let usage = |name: &str| {
        ["bridging", "circling", "exploring", "flocking", "sweeping"]
            .iter()
            .map(|&n| (n.to_owned(), if n == name { 4 } else { 0 }))
            .collect()
    };
    let chosen = if learning { "sweeping" } else { "circling" };
    RendezvousSummary {
        layout: Layout::Flat,
        robots: 4,
        seed,
        learning,
        selector: if learning { "roulette" } else { "random" }.to_owned(),
        iterations: 4,
        interval_s: 5.0,
        gather_threshold_m: 2.0,
        iterations_to_gather: gather,
        diameter_per_iteration: vec![8.0, 6.0, 4.0, 3.0, final_m],
        final_diameter: final_m,
        robots_lost: 0,
        heuristic_usage: usage(chosen),
        chosen_per_iteration: vec![Some(chosen.to_owned()); 4],
        mean_objective_per_iteration: vec![if learning { 0.02 } else { 0.01 }; 4],
        wall_seconds: 0.0,
    }
}

fn batch(cleaning_usage: Option<CleaningUsage>) -> BatchConfig {
    BatchConfig {
        layouts: vec![Layout::Flat],
        runs: 3,
        seed: 1,
        jobs: 1,
        out_dir: PathBuf::from("unused"),
        run: RendezvousRunConfig {
            robots: 4,
            iterations: 4,
            interval_s: 5.0,
            ..RendezvousRunConfig::default()
        },
        cleaning_usage,
        scenario: None,
    }
}

fn runs() -> Vec<RendezvousSummary> {
    vec![
        summary(true, 1, Some(2), 1.0),
        summary(true, 2, Some(4), 1.5),
        summary(true, 3, None, 2.5),
        summary(false, 1, None, 5.0),
        summary(false, 2, None, 6.0),
        summary(false, 3, Some(4), 1.9),
    ]
}

#[test]
fn arms_are_summarised_apart_and_never_counts_as_iterations_plus_one() {
    let r = RendezvousReport::from_runs(&batch(None), &runs()).unwrap();
    let c = &r.layouts[0];
    assert_eq!((c.learning.gathered, c.no_learning.gathered), (2, 1));
    assert_eq!(c.learning.mean_iterations_to_gather, Some(3.0));
    assert!((c.learning.mean_final_diameter_m - 5.0 / 3.0).abs() < 1e-12);
    assert_eq!(c.learning.usage["sweeping"], 1.0);
    assert_eq!(c.no_learning.usage["circling"], 1.0);
    // Times: learning [2, 4, 5], none [5, 5, 4]: U_learning = 0 + 0.5 + (0.5 + 0.5 + 1) = 2.5.
    assert_eq!(c.gather_time_test.u_learning, 2.5);
    assert!(c.gather_time_test.p > 0.05);
    assert!(
        c.finding.contains("gathered in 2 of 3 runs"),
        "{}",
        c.finding
    );
    assert!(
        c.finding.contains("do not differ significantly"),
        "{}",
        c.finding
    );
}

#[test]
fn the_markdown_shows_the_cleaning_contrast_only_when_given() {
    let without = RendezvousReport::from_runs(&batch(None), &runs()).unwrap();
    assert!(without.markdown().contains("No cleaning usage was given"));
    let cleaning: CleaningUsage = BTreeMap::from([(
        "flat".to_owned(),
        BTreeMap::from([("sweeping".to_owned(), 0.2), ("exploring".to_owned(), 0.7)]),
    )]);
    let with = RendezvousReport::from_runs(&batch(Some(cleaning)), &runs()).unwrap();
    let md = with.markdown();
    assert!(md.contains("| rendezvous, learning | rendezvous, no learning | cleaning |"));
    assert!(md.contains("| exploring | — | 0 % | 0 % | 70 % |"), "{md}");
    assert!(
        md.contains("| sweeping | 20.0 | 100 % | 0 % | 20 % |"),
        "{md}"
    );
    assert!(
        md.contains("ranks sweeping highest (mean f_t 20.0 mm/s)"),
        "{md}"
    );
    assert!(md.contains("learning concentrated on it"), "{md}");
    assert!(
        md.contains("rendezvous chose sweeping most (100 %)"),
        "{md}"
    );
    assert!(md.contains("Cleaning chose exploring most (70 %)"), "{md}");
    assert!(md.contains("distance between the two usages: 0.75"), "{md}");
    assert!(md.contains("the objective changed the usage"), "{md}");
}

#[test]
fn the_report_files_are_written() {
    let dir = std::env::temp_dir().join(format!("rdv-report-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let r = RendezvousReport::from_runs(&batch(None), &runs()).unwrap();
    r.write(&dir).unwrap();
    let png = std::fs::read(dir.join(USAGE_PNG)).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let back: RendezvousReport =
        serde_json::from_slice(&std::fs::read(dir.join(REPORT_JSON)).unwrap()).unwrap();
    assert_eq!(back, r);
    assert!(
        std::fs::read_to_string(dir.join(REPORT_MD))
            .unwrap()
            .starts_with("# Rendezvous")
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_significant_difference_is_called_so_with_its_direction() {
    let mut all: Vec<RendezvousSummary> = (0..5)
        .map(|i| summary(true, i, Some(1), 1.0 + 0.1 * i as f64))
        .collect();
    all.extend((0..5).map(|i| summary(false, i, None, 5.0 + i as f64)));
    let config = BatchConfig {
        runs: 5,
        ..batch(None)
    };
    let c = &RendezvousReport::from_runs(&config, &all).unwrap().layouts[0];
    assert!(
        c.final_diameter_test.p < SIGNIFICANCE,
        "{:?}",
        c.final_diameter_test
    );
    assert!(
        c.finding
            .contains("final diameters differ significantly (p = 0.008): smaller with learning"),
        "{}",
        c.finding
    );
    assert!(
        c.finding.contains("learning gathers sooner"),
        "{}",
        c.finding
    );
}

#[test]
fn the_usage_distance_and_the_hyper_parameters_are_reported_up_front() {
    let cleaning: CleaningUsage = BTreeMap::from([(
        "flat".to_owned(),
        BTreeMap::from([("sweeping".to_owned(), 0.2), ("exploring".to_owned(), 0.8)]),
    )]);
    let mut config = batch(Some(cleaning));
    config.run.swarm.agent.learning.gamma = 0.1;
    config.scenario = Some("tuned.toml".into());
    let r = RendezvousReport::from_runs(&config, &runs()).unwrap();
    // Learning chose sweeping always: ½ (|1 − 0.2| + |0 − 0.8|) = 0.8.
    let d = r.usage_distance.as_ref().unwrap()["flat"];
    assert!((d - 0.8).abs() < 1e-12, "{d}");
    assert_eq!(r.hyper_parameters.gamma, 0.1);
    let json = serde_json::to_value(&r).unwrap();
    assert!((json["usage_distance"]["flat"].as_f64().unwrap() - 0.8).abs() < 1e-12);
    assert_eq!(json["scenario"], "tuned.toml");
    let md = r.markdown();
    let distance = md
        .find("## Does the objective change what the swarm chooses?")
        .unwrap();
    assert!(
        distance < md.find("## Time to gather").unwrap(),
        "the distance comes first"
    );
    for needle in [
        "Hyper-parameters from the scenario file `tuned.toml` (differing from Table 1: γ (Eq. 1))",
        "| γ (Eq. 1) | **0.1** | 0.9 |",
        "with the hyper-parameters of `tuned.toml`",
        "| flat | 0.80 | the objective changed the usage |",
    ] {
        assert!(md.contains(needle), "missing {needle:?} in\n{md}");
    }
    assert!(
        RendezvousReport::from_runs(&batch(None), &runs())
            .unwrap()
            .usage_distance
            .is_none()
    );
}

#[test]
fn total_variation_of_known_pairs() {
    let u = |pairs: &[(&str, f64)]| -> BTreeMap<String, f64> {
        pairs.iter().map(|&(n, s)| (n.to_owned(), s)).collect()
    };
    let a = u(&[("sweeping", 0.5), ("bridging", 0.5)]);
    assert_eq!(total_variation(&a, &a), 0.0);
    assert_eq!(total_variation(&a, &u(&[("flocking", 1.0)])), 1.0);
    assert!((total_variation(&a, &u(&[("sweeping", 1.0)])) - 0.5).abs() < 1e-12);
}
