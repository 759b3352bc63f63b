//! Bad input is an error naming the field, never a panic.

use domain_rendezvous::{
    BatchConfig, RendezvousError, RendezvousRunConfig, run_batch, run_rendezvous,
};
use hh_swarm::sim::facade::{Layout, PlacementError};

fn field_of(config: RendezvousRunConfig) -> &'static str {
    match run_rendezvous(&config) {
        Err(RendezvousError::Field { field, .. }) => field,
        other => panic!("expected a field error, got {other:?}"),
    }
}

#[test]
fn bad_run_fields_are_named() {
    let base = RendezvousRunConfig::default;
    assert_eq!(
        field_of(RendezvousRunConfig {
            robots: 0,
            ..base()
        }),
        "robots"
    );
    assert_eq!(
        field_of(RendezvousRunConfig {
            gather_threshold_m: -0.5,
            ..base()
        }),
        "gather_threshold_m"
    );
    assert_eq!(
        field_of(RendezvousRunConfig {
            gather_threshold_m: f64::NAN,
            ..base()
        }),
        "gather_threshold_m"
    );
    assert_eq!(
        field_of(RendezvousRunConfig {
            interval_s: f64::INFINITY,
            ..base()
        }),
        "interval_s"
    );
    assert_eq!(
        field_of(RendezvousRunConfig {
            iterations: 0,
            ..base()
        }),
        "iterations"
    );
}

#[test]
fn more_robots_than_fit_is_a_placement_error() {
    let err = run_rendezvous(&RendezvousRunConfig {
        robots: 500,
        iterations: 1,
        ..RendezvousRunConfig::default()
    })
    .unwrap_err();
    assert!(matches!(
        err,
        RendezvousError::Placement(PlacementError::NoRoom { requested: 500, .. })
    ));
}

#[test]
fn a_bad_batch_is_refused_before_anything_is_written() {
    let dir = std::env::temp_dir().join(format!("rdv-bad-batch-{}", std::process::id()));
    let config = BatchConfig {
        layouts: vec![Layout::Flat],
        runs: 0,
        seed: 0,
        jobs: 1,
        out_dir: dir.clone(),
        run: RendezvousRunConfig::default(),
        cleaning_usage: None,
        scenario: None,
    };
    let err = run_batch(&config, |_| {}).unwrap_err();
    assert!(err.to_string().starts_with("`runs` = 0"), "{err}");
    assert!(!dir.exists());
}
