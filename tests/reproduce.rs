//! The protocol of Sect. 5 at a tiny size: the report, and resuming a stopped batch.

use std::path::{Path, PathBuf};

use domain_cleaning::protocol::{ProtocolConfig, reproduce};
use hh_swarm::facade::Layout;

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

fn run_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for layout in std::fs::read_dir(dir.join("runs")).unwrap() {
        for arm in std::fs::read_dir(layout.unwrap().path()).unwrap() {
            for run in std::fs::read_dir(arm.unwrap().path()).unwrap() {
                files.push(run.unwrap().path());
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
    // At least 2 runs per arm: 2 layouts × 3 arms × 2.
    assert_eq!((outcome.runs, outcome.reused), (12, 0));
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
    assert_eq!(run_files(out).len(), 12);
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
    // A half-written file of a killed batch is swept away.
    std::fs::write(removed.with_extension("json.partial"), "{ \"half").unwrap();
    let again = ProtocolConfig {
        jobs: 2,
        ..config.clone()
    };
    let second = reproduce(&again, |_| {}).unwrap();
    assert_eq!((second.runs, second.reused), (12, 11));
    assert_eq!(run_files(&config.out_dir), files);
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
