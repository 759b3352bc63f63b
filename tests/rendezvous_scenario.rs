//! `rendezvous --runs N --scenario FILE.toml`: every run (and the cleaning contrast) takes the
//! scenario's hyper-parameters, the report names them and gives the usage distance, and a folder
//! made with other hyper-parameters is refused.

mod common;

use common::swarm_hh;

#[test]
fn a_rendezvous_batch_takes_the_scenarios_hyper_parameters_and_refuses_others() {
    let dir = std::env::temp_dir().join(format!("swarm-hh-rdv-scenario-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scenario = dir.join("low-gamma.toml");
    std::fs::write(
        &scenario,
        "robots = 3\n[swarm]\ninterval_s = 10.0\nagent.learning = { gamma = 0.1 }\nvote = { max_rounds = 3 }\n",
    )
    .unwrap();
    let out = dir.join("out");
    let args = |scenario: Option<&str>| {
        let mut a = vec![
            "rendezvous".to_owned(),
            "--layout".into(),
            "gaps".into(),
            "--runs".into(),
            "2".into(),
            "--iterations".into(),
            "2".into(),
            "--out".into(),
            out.to_str().unwrap().into(),
        ];
        if let Some(s) = scenario {
            a.extend(["--scenario".to_owned(), s.to_owned()]);
        }
        a
    };
    let run = |a: Vec<String>| swarm_hh(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let o = run(args(Some(scenario.to_str().unwrap())));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("rendezvous.json")).unwrap())
            .unwrap();
    assert_eq!(json["robots"], 3);
    assert_eq!(json["interval_s"].as_f64(), Some(10.0));
    assert_eq!(json["hyper_parameters"]["gamma"].as_f64(), Some(0.1));
    assert_eq!(json["hyper_parameters"]["vote_max_rounds"], 3);
    let d = json["usage_distance"]["gaps"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&d), "{d}");
    let cleaning: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("cleaning/gaps-000.json")).unwrap())
            .unwrap();
    assert_eq!(
        cleaning["robots"], 3,
        "the cleaning contrast runs the scenario too"
    );
    let report = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
    for needle in [
        "low-gamma.toml",
        "| γ (Eq. 1) | **0.1** | 0.9 |",
        "| vote max_rounds | **3** | 5 |",
        "## Does the objective change what the swarm chooses?",
        "| gaps | ",
    ] {
        assert!(report.contains(needle), "missing {needle:?} in\n{report}");
    }
    // Again with the same scenario: resumed. Without it (Table 1): another batch, refused.
    let o = run(args(Some(scenario.to_str().unwrap())));
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("(4 resumed)"),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    let o = run(args(None));
    assert!(!o.status.success());
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("describes another batch"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // A scenario with a custom facade cannot be a rendezvous layout.
    let facade = dir.join("facade.toml");
    std::fs::write(
        &facade,
        "[facade]\nwidth_m = 4.0\nheight_m = 4.0\nsurfaces = [{ x_min = 0.0, y_min = 0.0, x_max = 4.0, y_max = 4.0 }]\n",
    )
    .unwrap();
    let o = run(args(Some(facade.to_str().unwrap())));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("remove [facade]"), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}
