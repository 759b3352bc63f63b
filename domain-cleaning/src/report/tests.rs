use std::collections::BTreeMap;

use hh_swarm::facade::Layout;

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
    ReproduceRuns {
        learning,
        selectors,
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
    };
    let s = ReproduceSummary::from_runs(&runs).unwrap();
    // Σ L = 6, Σ NL = 5 → 20 %; e(t) = [1, 0, 0.2], two of three above 0.
    assert!((s.improvement_percent["gaps"] - 20.0).abs() < 1e-12);
    assert!((s.improvement_percent["overall"] - 20.0).abs() < 1e-12);
    assert_eq!(s.learning[0].gain, vec![1.0, 0.0, 0.2]);
    assert!((s.e_positive_share - 2.0 / 3.0).abs() < 1e-12);
    assert_eq!(s.best_selector["gaps"], "random");
    assert_eq!(s.variance["gaps"]["roulette"], 1.0);
    // roulette wins no pair: U = 0; the normal approximation gives z = (4.5 − 0.5) / √5.25.
    assert_eq!(s.mann_whitney.len(), 1);
    assert_eq!(s.mann_whitney[0].u, 0.0);
    assert!(
        (s.mann_whitney[0].p - 0.080856).abs() < 1e-5,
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
