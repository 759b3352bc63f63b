//! The protocol of Sect. 5 at a tiny size: the report, and resuming a stopped batch.

mod common;

use std::path::{Path, PathBuf};

use common::swarm_hh;
use domain_cleaning::protocol::{ProtocolConfig, reproduce};
use hh_swarm::sim::facade::Layout;

fn tiny(name: &str, jobs: usize) -> ProtocolConfig {
    let out =
        std::env::temp_dir().join(format!("swarm-hh-reproduce-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    ProtocolConfig {
        runs_scale: 0.01,
        robots: 3,
        iterations: 2,
        seed: 11,
        jobs,
        layouts: vec![Layout::Flat, Layout::Gaps],
        out_dir: out,
        ..ProtocolConfig::default()
    }
}

/// The run files of a batch folder (`runs/<layout>/<arm>/<index>.json`), sorted.
fn run_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for layout in std::fs::read_dir(dir.join("runs")).unwrap() {
        for arm in std::fs::read_dir(layout.unwrap().path()).unwrap() {
            for run in std::fs::read_dir(arm.unwrap().path()).unwrap() {
                let path = run.unwrap().path();
                if path.extension().is_some_and(|e| e == "json") {
                    files.push(path);
                }
            }
        }
    }
    files.sort();
    files
}

#[test]
fn a_tiny_protocol_writes_the_report_the_json_and_the_figures() {
    let config = tiny("report", 2);
    let outcome = reproduce(&config, |_| {}).unwrap();
    // At least 2 runs per arm: 2 layouts × (3 selector arms + 5 behaviours alone) × 2.
    assert_eq!((outcome.runs, outcome.reused), (32, 0));
    let out = &config.out_dir;
    let report = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
    assert!(
        report.contains("28.86") && report.contains("21.51"),
        "the paper's figures stand beside ours"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("reproduce.json")).unwrap())
            .unwrap();
    for key in [
        "improvement_percent",
        "e_positive_share",
        "best_selector",
        "mann_whitney",
        "variance",
    ] {
        assert!(!json[key].is_null(), "reproduce.json lacks {key}");
    }
    assert!(json["improvement_percent"]["overall"].is_number());
    // Whether the swarm exploits, dirt saturation and the hyper-parameters, per layout.
    for layout in ["flat", "gaps"] {
        let accepted = json["vote_accepted_share"][layout].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&accepted), "{layout}: {accepted}");
        let entropy = json["selection_entropy"][layout].as_f64().unwrap();
        // Two iterations: at most 1 bit.
        assert!(
            (0.0..=1.0 + 1e-12).contains(&entropy),
            "{layout}: {entropy}"
        );
        assert!(
            json["late_to_early_area_ratio"][layout].is_number(),
            "{layout}"
        );
        for arm in ["roulette", "greedy", "random"] {
            assert!(
                json["exploitation_by_arm"][layout][arm]["selection_entropy"].is_number(),
                "{layout} {arm}"
            );
        }
    }
    assert_eq!(json["learning_arm"], "roulette");
    assert_eq!(json["hyper_parameters"]["gamma"].as_f64(), Some(0.9));
    for section in [
        "## Hyper-parameters of this batch",
        "no `--scenario`",
        "| K_ω | 10 | 10 |",
        "### Dirt saturation",
        "## Does the swarm exploit what it learns?",
        "| gaps | ",
    ] {
        assert!(report.contains(section), "REPORT.md lacks {section:?}");
    }
    // Every run file keeps the vote's record and the chosen behaviours.
    let run: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("runs/gaps/roulette/000.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(run["vote_decisions"].as_u64(), Some(2));
    assert!(run["vote_accepted"].as_u64().unwrap() <= 2);
    assert_eq!(run["chosen_per_iteration"].as_array().unwrap().len(), 2);
    for figure in [
        "area-per-iteration.png",
        "efficiency-gain.png",
        "selectors.png",
        "map-flat-02.png",
        "map-gaps-02.png",
    ] {
        assert!(
            out.join("figures").join(figure).metadata().unwrap().len() > 1000,
            "{figure}"
        );
    }
    assert_eq!(run_files(out).len(), 32);
    // The fixed-behaviour baseline: every behaviour alone, per layout.
    for layout in ["flat", "gaps"] {
        for behaviour in ["sweeping", "bridging", "exploring", "circling", "flocking"] {
            let area = json["single_behaviour"][layout][behaviour].as_f64();
            assert!(
                area.is_some_and(|a| a > 0.0),
                "{layout} {behaviour}: {area:?}"
            );
        }
        assert!(json["single_behaviour_detail"][layout]["learning_over_best_percent"].is_number());
    }
    assert!(report.contains("## Each behaviour alone (the fixed-behaviour baseline)"));
    assert!(report.contains("| bridging alone | 2 |"), "{report}");
    std::fs::remove_dir_all(out).unwrap();
}

#[test]
fn a_stopped_batch_resumes_with_nothing_lost_or_duplicated_and_jobs_do_not_matter() {
    let config = tiny("resume", 1);
    let first = reproduce(&config, |_| {}).unwrap();
    let files = run_files(&config.out_dir);
    let removed = &files[4];
    let kept = std::fs::read_to_string(&files[0]).unwrap();
    let before = std::fs::read_to_string(removed).unwrap();
    std::fs::remove_file(removed).unwrap();
    // What a writer killed mid-write leaves: its hidden temporary file, which is neither read
    // as the run nor removed (it may be another writer's).
    let name = removed.file_name().unwrap().to_string_lossy();
    let leftover = removed.with_file_name(format!(".{name}.x7Yq2b.tmp"));
    std::fs::write(&leftover, "{ \"half").unwrap();
    let again = ProtocolConfig {
        jobs: 2,
        ..config.clone()
    };
    let second = reproduce(&again, |_| {}).unwrap();
    assert_eq!((second.runs, second.reused), (32, 31));
    assert_eq!(run_files(&config.out_dir), files);
    assert!(leftover.exists());
    assert_eq!(
        std::fs::read_to_string(&files[0]).unwrap(),
        kept,
        "a stored run is not rewritten"
    );
    let strip_time = |text: &str| -> serde_json::Value {
        let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
        v["wall_seconds"] = serde_json::Value::Null;
        v
    };
    assert_eq!(
        strip_time(&std::fs::read_to_string(removed).unwrap()),
        strip_time(&before),
        "the recomputed run is the same run"
    );
    assert_eq!(first.summary, second.summary);
    std::fs::remove_dir_all(&config.out_dir).unwrap();
}

#[test]
fn the_maps_are_drawn_from_the_stored_run_not_from_a_second_one() {
    let config = tiny("maps", 2);
    reproduce(&config, |_| {}).unwrap();
    let out = &config.out_dir;
    let map = out.join("figures/map-gaps-02.png");
    let drawn = std::fs::read(&map).unwrap();
    // Only the first roulette run of each layout keeps its maps (Fig. 5).
    let stored = |path: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(out.join(path)).unwrap()).unwrap()
    };
    let maps = stored("runs/gaps/roulette/000.json")["maps"].clone();
    assert_eq!(maps.as_array().map(Vec::len), Some(1), "one map iteration");
    assert!(stored("runs/gaps/roulette/001.json").get("maps").is_none());
    // Everything resumed: nothing runs, and the map is drawn again from the store, the same.
    std::fs::remove_file(&map).unwrap();
    let again = reproduce(&config, |_| {}).unwrap();
    assert_eq!(again.reused, again.runs);
    assert_eq!(std::fs::read(&map).unwrap(), drawn);
    // A map run stored without its maps (by an earlier build) is run again, keeping them.
    let file = out.join("runs/gaps/roulette/000.json");
    let mut run = stored("runs/gaps/roulette/000.json");
    run.as_object_mut().unwrap().remove("maps");
    std::fs::write(&file, serde_json::to_string_pretty(&run).unwrap()).unwrap();
    let third = reproduce(&config, |_| {}).unwrap();
    assert_eq!(third.reused, third.runs - 1);
    assert_eq!(stored("runs/gaps/roulette/000.json")["maps"], maps);
    std::fs::remove_dir_all(out).unwrap();
}

#[test]
fn a_folder_of_another_batch_is_refused_not_mixed_in() {
    let config = tiny("foreign", 2);
    reproduce(&config, |_| {}).unwrap();
    let other = ProtocolConfig {
        seed: 12,
        ..config.clone()
    };
    let err = reproduce(&other, |_| {}).unwrap_err().to_string();
    assert!(err.contains("another batch"), "{err}");
    let mut other = config.clone();
    other.swarm.agent.learning.gamma = 0.1;
    let err = reproduce(&other, |_| {}).unwrap_err().to_string();
    assert!(
        err.contains("another batch"),
        "other hyper-parameters are another batch: {err}"
    );
    std::fs::remove_dir_all(&config.out_dir).unwrap();
}

#[test]
fn a_folder_of_an_older_build_is_refused_not_misread() {
    let config = tiny("old-store", 2);
    reproduce(&config, |_| {}).unwrap();
    let out = &config.out_dir;
    // A run file of the first format: the bare summary, without the vote's record.
    let file = out.join("runs/flat/greedy/001.json");
    let mut run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    let fields = run.as_object_mut().unwrap();
    for field in ["vote_decisions", "vote_accepted", "chosen_per_iteration"] {
        fields.remove(field);
    }
    std::fs::write(&file, serde_json::to_string(&run).unwrap()).unwrap();
    let err = reproduce(&config, |_| {}).unwrap_err().to_string();
    assert!(
        err.contains("older swarm-hh") && err.contains("flat/greedy/001.json"),
        "{err}"
    );
    // A config.json of the first format (no `format` field) is refused before any run.
    let path = out.join("config.json");
    let mut old: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    old.as_object_mut().unwrap().remove("format");
    std::fs::write(&path, serde_json::to_string(&old).unwrap()).unwrap();
    let err = reproduce(&config, |_| {}).unwrap_err().to_string();
    assert!(
        err.contains("config.json") && err.contains("store format 1"),
        "{err}"
    );
    std::fs::remove_dir_all(out).unwrap();
}

#[test]
fn behaviours_restrict_every_arm_and_a_bad_list_is_refused_naming_the_name() {
    let out = std::env::temp_dir().join(format!("swarm-hh-reproduce-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let dir = out.to_str().unwrap();
    let tiny = [
        "reproduce",
        "--runs-scale",
        "0.01",
        "--robots",
        "3",
        "--iterations",
        "2",
        "--out",
        dir,
    ];
    for (list, named) in [
        ("sweeping,mop", "`mop`"),
        ("Bridging", "`Bridging`"),
        ("", "``"),
    ] {
        let o = swarm_hh(&[&tiny[..], &["--behaviours", list]].concat());
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{list}: {stderr}");
        assert!(
            stderr.contains(named)
                && stderr.contains("sweeping, bridging, exploring, circling or flocking"),
            "{list}: {stderr}"
        );
        assert!(!out.exists(), "nothing written for {list:?}");
    }
    let o = swarm_hh(&[&tiny[..], &["--behaviours", "sweeping, bridging"]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("reproduce.json")).unwrap())
            .unwrap();
    // log2 of a repository of two.
    assert_eq!(json["max_selection_entropy"].as_f64(), Some(1.0));
    assert_eq!(
        json["repository"],
        serde_json::json!(["sweeping", "bridging"])
    );
    for layout in ["flat", "obstacles", "gaps", "gaps-obstacles"] {
        let alone = json["single_behaviour"][layout].as_object().unwrap();
        assert_eq!(alone.len(), 2, "{layout}: {alone:?}");
        assert!(json["vote_accepted_share"][layout].is_number(), "{layout}");
    }
    let run: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("runs/gaps/greedy/000.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(
        run["behaviours"],
        serde_json::json!(["sweeping", "bridging"])
    );
    // Another subset is another batch: refused, not mixed in.
    let o = swarm_hh(&[&tiny[..], &["--behaviours", "sweeping"]].concat());
    assert!(!o.status.success());
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("another batch"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    std::fs::remove_dir_all(&out).unwrap();
}
