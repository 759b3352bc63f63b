//! A batch writes one file per run, resumes from them, and refuses a folder of another batch.

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use domain_rendezvous::report::{REPORT_JSON, REPORT_MD, USAGE_PNG};
use domain_rendezvous::{
    BatchConfig, RendezvousError, RendezvousRunConfig, RendezvousSummary, run_batch,
};
use hh_swarm::sim::facade::Layout;

fn tiny(out_dir: PathBuf, jobs: usize) -> BatchConfig {
    BatchConfig {
        layouts: vec![Layout::Flat, Layout::Gaps],
        runs: 2,
        seed: 11,
        jobs,
        out_dir,
        run: RendezvousRunConfig {
            robots: 3,
            iterations: 2,
            interval_s: 4.0,
            ..RendezvousRunConfig::default()
        },
        cleaning_usage: None,
        scenario: None,
    }
}

fn without_wall_time(summaries: &[RendezvousSummary]) -> Vec<RendezvousSummary> {
    summaries
        .iter()
        .map(|s| RendezvousSummary {
            wall_seconds: 0.0,
            ..s.clone()
        })
        .collect()
}

#[test]
fn a_batch_resumes_recomputing_only_the_missing_run_and_gives_the_same_results() {
    let dir = std::env::temp_dir().join(format!("rdv-resume-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let first = run_batch(&tiny(dir.clone(), 2), |_| {}).unwrap();
    assert_eq!((first.computed, first.resumed), (8, 0));
    for name in [REPORT_JSON, REPORT_MD, USAGE_PNG, "batch.json"] {
        assert!(dir.join(name).is_file(), "{name}");
    }
    let config = tiny(dir.clone(), 1);
    let missing = config.keys()[5];
    std::fs::remove_file(config.run_path(missing)).unwrap();

    let recomputed = AtomicUsize::new(0);
    let second = run_batch(&config, |p| {
        if let Some((key, _)) = p.finished {
            assert_eq!(*key, missing);
            recomputed.fetch_add(1, Ordering::Relaxed);
        }
    })
    .unwrap();
    assert_eq!((second.computed, second.resumed), (1, 7));
    assert_eq!(recomputed.load(Ordering::Relaxed), 1);
    assert!(config.run_path(missing).is_file());
    assert_eq!(
        without_wall_time(&second.summaries),
        without_wall_time(&first.summaries)
    );
    assert_eq!(second.report, first.report);

    let other = BatchConfig {
        run: RendezvousRunConfig {
            robots: 4,
            ..config.run.clone()
        },
        ..config
    };
    assert!(matches!(
        run_batch(&other, |_| {}),
        Err(RendezvousError::ForeignBatch { .. })
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}
