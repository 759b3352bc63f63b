use std::collections::BTreeMap;

use hh_swarm::sim::facade::Layout;

use super::*;

/// Deterministic wiggle in [−1, 1].
fn wiggle(i: usize, t: usize) -> f64 {
    ((i * 31 + t * 17) as f64 * 0.7).sin()
}

fn curve(run: usize, base: f64, iterations: usize) -> Vec<f64> {
    (0..iterations)
        .map(|t| base + 0.01 * t as f64 + 0.3 * wiggle(run, t))
        .collect()
}

fn totals(centre: f64, spread: f64, runs: usize, salt: usize) -> Vec<f64> {
    (0..runs)
        .map(|i| centre + spread * wiggle(i, salt))
        .collect()
}

/// Learning better everywhere; greedy best in flat (as in the paper) and roulette best in
/// the other three (unlike the paper in obstacles); random worst.
fn synthetic() -> ReproduceRuns {
    let learning = Layout::ALL
        .iter()
        .enumerate()
        .map(|(k, &layout)| LearningRuns {
            layout,
            learning: (0..5).map(|i| curve(i, 5.0 + k as f64 * 0.2, 50)).collect(),
            no_learning: (0..5).map(|i| curve(i + 7, 4.0, 50)).collect(),
        })
        .collect();
    let selectors = Layout::ALL
        .iter()
        .map(|&layout| {
            let greedy_centre = if layout == Layout::Flat { 330.0 } else { 290.0 };
            let totals = BTreeMap::from([
                (paper::ROULETTE.to_string(), totals(300.0, 10.0, 20, 1)),
                (
                    paper::GREEDY.to_string(),
                    totals(greedy_centre, 30.0, 20, 2),
                ),
                (paper::RANDOM.to_string(), totals(250.0, 20.0, 20, 3)),
            ]);
            SelectorRuns { layout, totals }
        })
        .collect();
    let exploitation = Layout::ALL
        .iter()
        .map(|&layout| {
            // roulette: uniform over 4 of the 5 behaviours (2 bits), 3 of 4 decisions accepted;
            // greedy: one behaviour only (0 bits), every decision accepted; random: 1 bit.
            let run = |usage: &[(&str, u32)], accepted| RunChoices {
                usage: usage.iter().map(|&(n, c)| (n.to_owned(), c)).collect(),
                vote_decisions: 4,
                vote_accepted: accepted,
            };
            let arms = ArmChoices::from([
                (
                    paper::ROULETTE.to_string(),
                    vec![
                        run(
                            &[
                                ("sweeping", 1),
                                ("bridging", 1),
                                ("exploring", 1),
                                ("circling", 1)
                            ],
                            3
                        );
                        2
                    ],
                ),
                (paper::GREEDY.to_string(), vec![run(&[("sweeping", 4)], 4)]),
                (
                    paper::RANDOM.to_string(),
                    vec![
                        run(&[("sweeping", 2), ("flocking", 2)], 0),
                        run(&[("circling", 4)], 1),
                    ],
                ),
            ]);
            ExploitationRuns { layout, arms }
        })
        .collect();
    let outcome = |total_area, surfaces_reached, robots_lost| RunOutcome {
        total_area,
        surfaces_reached,
        surfaces: 5,
        robots_lost,
    };
    let single_behaviour = Layout::ALL
        .iter()
        .map(|&layout| SingleBehaviourRuns {
            layout,
            behaviours: BTreeMap::from([
                (
                    "sweeping".to_string(),
                    vec![outcome(200.0, 1, 0), outcome(220.0, 1, 0)],
                ),
                (
                    "bridging".to_string(),
                    vec![outcome(150.0, 3, 1), outcome(170.0, 2, 0)],
                ),
            ]),
            learning: vec![outcome(250.0, 2, 0), outcome(254.0, 2, 0)],
            no_learning: vec![outcome(200.0, 1, 0)],
        })
        .collect();
    ReproduceRuns {
        learning,
        selectors,
        exploitation,
        behaviours: 5,
        single_behaviour,
    }
}

#[test]
fn summary_has_every_field_of_reproduce_json() {
    let summary = ReproduceSummary::from_runs(&synthetic()).unwrap();
    let json = serde_json::to_value(&summary).unwrap();
    let keys = ["flat", "obstacles", "gaps", "gaps-obstacles", "overall"];
    for key in keys {
        assert!(
            json["improvement_percent"][key].as_f64().unwrap() > 0.0,
            "{key}"
        );
    }
    assert_eq!(json["e_positive_share"].as_f64(), Some(1.0));
    assert_eq!(json["best_selector"]["flat"], "greedy");
    assert_eq!(json["best_selector"]["gaps-obstacles"], "roulette");
    let tests = json["mann_whitney"].as_array().unwrap();
    assert_eq!(tests.len(), 12);
    assert_eq!(tests[9]["layout"], "gaps-obstacles");
    for field in ["a", "b", "u", "p"] {
        assert!(!tests[0][field].is_null(), "{field}");
    }
    assert_eq!(json["variance"]["gaps"].as_object().unwrap().len(), 3);
    // Roulette's spread (10) is a third of greedy's (30): about 89 % less variance.
    let reduction = summary.roulette_variance_reduction_percent.unwrap();
    assert!((80.0..95.0).contains(&reduction), "{reduction}");
    let back: ReproduceSummary = serde_json::from_value(json).unwrap();
    assert_eq!(back, summary);
}

#[test]
fn summary_numbers_by_hand() {
    let runs = ReproduceRuns {
        learning: vec![LearningRuns {
            layout: Layout::Gaps,
            learning: vec![vec![2.0, 1.0, 3.0]],
            no_learning: vec![vec![1.0, 2.0, 2.0]],
        }],
        selectors: vec![SelectorRuns {
            layout: Layout::Gaps,
            totals: BTreeMap::from([
                ("roulette".to_string(), vec![1.0, 2.0, 3.0]),
                ("random".to_string(), vec![4.0, 5.0, 6.0]),
            ]),
        }],
        ..ReproduceRuns::default()
    };
    let s = ReproduceSummary::from_runs(&runs).unwrap();
    // Σ L = 6, Σ NL = 5 → 20 %; e(t) = [1, 0, 0.2], two of three above 0.
    assert!((s.improvement_percent["gaps"] - 20.0).abs() < 1e-12);
    assert!((s.improvement_percent["overall"] - 20.0).abs() < 1e-12);
    assert_eq!(s.learning[0].gain, vec![1.0, 0.0, 0.2]);
    assert!((s.e_positive_share - 2.0 / 3.0).abs() < 1e-12);
    assert_eq!(s.best_selector["gaps"], "random");
    assert_eq!(s.variance["gaps"]["roulette"], 1.0);
    // roulette wins no pair: U = 0; samples this small, without ties, get the exact p: two of
    // the 20 arrangements of 3 against 3 are as extreme (scipy: 0.1).
    assert_eq!(s.mann_whitney.len(), 1);
    assert_eq!(s.mann_whitney[0].u, 0.0);
    assert!(
        (s.mann_whitney[0].p - 0.1).abs() < 1e-12,
        "{}",
        s.mann_whitney[0].p
    );
    assert_eq!(s.roulette_variance_reduction_percent, None);
}

#[test]
fn runs_of_unequal_length_are_an_error() {
    let runs = ReproduceRuns {
        learning: vec![LearningRuns {
            layout: Layout::Flat,
            learning: vec![vec![1.0, 2.0], vec![1.0]],
            no_learning: vec![vec![1.0, 2.0]],
        }],
        selectors: vec![],
        ..ReproduceRuns::default()
    };
    let err = ReproduceSummary::from_runs(&runs).unwrap_err();
    assert!(err.to_string().contains("learning runs"), "{err}");
}

#[test]
fn report_shows_ours_beside_the_papers_and_names_each_difference() {
    let summary = ReproduceSummary::from_runs(&synthetic()).unwrap();
    let figures = Figures {
        area_per_iteration: "area_per_iteration.png".into(),
        efficiency_gain: "efficiency_gain.png".into(),
        selectors: "selectors.png".into(),
        maps: vec![MapFigure {
            layout: Layout::Gaps,
            iteration: 25,
            path: "maps/gaps_25.png".into(),
        }],
    };
    let text = render_report(&summary, &figures);
    for needle in [
        "| flat |",
        "28.86 %",
        "37.34 %",
        "21.51 %",
        "18.86 %",
        "27.52 %",
        "the paper 95 %",
        "48.19 %",
        "![Mean area cleaned per iteration, learning vs no learning (cf. Fig. 6)](area_per_iteration.png)",
        "(efficiency_gain.png)",
        "(selectors.png)",
        "![gaps, iteration 25](maps/gaps_25.png)",
        "| gaps-obstacles | roulette vs greedy |",
    ] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }
    // Our synthetic best selector in obstacles is roulette; the paper's is greedy: said plainly,
    // in the list of differences at the top.
    let differences = text
        .split("## Where our results differ from the paper")
        .nth(1)
        .and_then(|rest| rest.split("\n## ").next())
        .unwrap();
    assert!(
        differences.contains("In obstacles, our best selector is roulette; the paper's is greedy."),
        "{differences}"
    );
    assert!(
        !differences.contains("In flat, our best selector"),
        "{differences}"
    );
    // e(t) is above 0 everywhere here: 100 % against 95 % is within the tolerance.
    assert!(!differences.contains("e(t) is above 0"), "{differences}");
}

#[test]
fn vote_acceptance_entropy_and_saturation_by_hand() {
    let summary = ReproduceSummary::from_runs(&synthetic()).unwrap();
    assert_eq!(summary.learning_arm, "roulette");
    assert!((summary.max_selection_entropy.unwrap() - 5f64.log2()).abs() < 1e-12);
    for layout in Layout::ALL {
        let name = layout.to_string();
        assert_eq!(summary.vote_accepted_share[&name], 0.75, "{name}");
        assert!(
            (summary.selection_entropy[&name] - 2.0).abs() < 1e-12,
            "{name}"
        );
        let arms = &summary.exploitation_by_arm[&name];
        assert_eq!(arms["greedy"].vote_accepted_share, Some(1.0));
        assert_eq!(arms["greedy"].selection_entropy, 0.0);
        // (1 bit + 0 bits) / 2 runs; 1 of 8 decisions accepted.
        assert!((arms["random"].selection_entropy - 0.5).abs() < 1e-12);
        assert_eq!(arms["random"].vote_accepted_share, Some(0.125));
        assert_eq!(arms["roulette"].runs, 2);
        // The synthetic curves rise by 0.01 per iteration: the last 10 clean a little more.
        let r = summary.late_to_early_area_ratio[&name];
        assert!((1.0..1.2).contains(&r), "{name}: {r}");
    }
    assert_eq!(summary.saturation_window, 10);
    let json = serde_json::to_value(&summary).unwrap();
    assert_eq!(json["vote_accepted_share"]["gaps"].as_f64(), Some(0.75));
    assert_eq!(json["selection_entropy"]["flat"].as_f64(), Some(2.0));
    assert!(json["late_to_early_area_ratio"]["obstacles"].is_number());
    assert!(json["exploitation_by_arm"]["flat"]["random"]["selection_entropy"].is_number());
}

#[test]
fn report_shows_the_hyper_parameters_the_vote_the_entropy_and_saturation() {
    let mut summary = ReproduceSummary::from_runs(&synthetic()).unwrap();
    let mut swarm = hh_swarm::run::SwarmConfig::default();
    swarm.agent.learning.gamma = 0.1;
    summary.hyper_parameters = Some(hh_swarm::run::parameters::HyperParameters::of(
        &swarm,
        hh_core::AnySelector::Roulette,
    ));
    summary.scenario = Some("examples/scenarios/tuned.toml".into());
    let text = render_report(&summary, &Figures::default());
    for needle in [
        "## Hyper-parameters of this batch",
        "scenario file `examples/scenarios/tuned.toml`",
        "| γ (Eq. 1) | **0.1** | 0.9 |",
        "| R_avoid (m) | 0.46 | 0.46 |",
        "| vote max_rounds | 5 | 5 |",
        "## Does the swarm exploit what it learns?",
        "gives 2.32 bits",
        "the learning arm (roulette)",
        "| gaps | 75.0 % | 2.00 | 100.0 % | 0.00 | 12.5 % | 0.50 |",
        "### Dirt saturation",
        "last 10 iterations",
        "| gaps-obstacles | 1.",
        "Reading: over the layouts the learning arm's votes were accepted before the last round in 75.0 % of decisions, and its choices carried 2.00 bits of a possible 2.32: partly concentrated.",
    ] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }
    // Without the protocol's hyper-parameters the section is left out, not invented.
    summary.hyper_parameters = None;
    assert!(!render_report(&summary, &Figures::default()).contains("## Hyper-parameters"));
}

#[test]
fn the_fixed_behaviour_baselines_by_hand() {
    let summary = ReproduceSummary::from_runs(&synthetic()).unwrap();
    assert_eq!(summary.single_behaviour["gaps"]["sweeping"], 210.0);
    assert_eq!(summary.single_behaviour["gaps"]["bridging"], 160.0);
    let b = &summary.single_behaviour_detail["gaps"];
    assert_eq!(b.best_behaviour.as_deref(), Some("sweeping"));
    assert_eq!(b.behaviours["bridging"].mean_surfaces_reached, 2.5);
    assert_eq!(b.behaviours["bridging"].mean_robots_lost, 0.5);
    // Learning 252 against the best alone, 210: +20 %.
    assert!((b.learning_over_best_percent.unwrap() - 20.0).abs() < 1e-9);
    let json = serde_json::to_value(&summary).unwrap();
    assert_eq!(
        json["single_behaviour"]["flat"]["sweeping"].as_f64(),
        Some(210.0)
    );
    let text = render_report(&summary, &Figures::default());
    for needle in [
        "## Each behaviour alone (the fixed-behaviour baseline)",
        "| sweeping alone | 2 | 210.00 | 1.00 of 5 | 0.00 |",
        "| bridging alone | 2 | 160.00 | 2.50 of 5 | 0.50 |",
        "| learning (roulette) | 2 | 252.00 | 2.00 of 5 | 0.00 |",
        "| no learning (random) | 1 | 200.00 | 1.00 of 5 | 0.00 |",
        "Learning beats the best behaviour alone, sweeping: +20.0 % on the mean area.",
    ] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }
    // Sweeping listed before bridging: repository order, not alphabetical.
    assert!(text.find("| sweeping alone").unwrap() < text.find("| bridging alone").unwrap());
}
