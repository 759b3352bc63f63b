//! `swarm-hh bench`: a small benchmark writes its whole report and resumes; bad input is one
//! line, exit code 2, and nothing written.

mod common;

use common::{fresh_dir, read_json, swarm_hh, text};

#[test]
fn a_small_benchmark_writes_its_report_and_resumes_to_the_same_numbers() {
    let out = fresh_dir("small");
    let files = fresh_dir("small-configs");
    std::fs::create_dir_all(&files).unwrap();
    let toml = files.join("greedy-low.toml");
    std::fs::write(
        &toml,
        "learning = { gamma = 0.1 }\nselector = { kind = \"greedy\" }\n",
    )
    .unwrap();
    let configs = format!("default,random,ucb1,{}", toml.display());
    let args = [
        "bench",
        "--domains",
        "maxsat,binpacking",
        "--configs",
        &configs,
        "--seeds",
        "3",
        "--out",
        out.to_str().unwrap(),
    ];
    let first = swarm_hh(&args);
    assert!(first.status.success(), "{}", text(&first.stderr));
    for file in [
        "REPORT.md",
        "summary.json",
        "runs.csv",
        "runs.json",
        "bench.json",
        "cd.png",
        "cd.svg",
        "cd-instances.png",
        "cd-instances.svg",
    ] {
        assert!(out.join(file).exists(), "{file} missing");
    }
    let stored = std::fs::read_dir(out.join("runs/maxsat/greedy-low"))
        .unwrap()
        .count();
    assert_eq!(stored, 3, "one file per seed of the TOML configuration");
    let csv = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 2 * 4 * 3);
    let summary = read_json(&out.join("summary.json"));
    let overall = summary["overall"].as_array().unwrap();
    assert_eq!(overall.len(), 4);
    // Two domains, four configurations: 10 + 8 + 6 + 5 = 29 points per domain in all.
    let total: f64 = overall.iter().map(|s| s["points"].as_f64().unwrap()).sum();
    assert_eq!(total, 58.0);
    let report = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
    let winner = summary["winner"].as_str().unwrap();
    assert!(
        report.contains(&format!("**{winner} wins overall**")),
        "{report}"
    );
    assert!(report.contains("`AgentConfig::default()` (`default`) places"));
    assert!(report.contains("Friedman test over 2 domains"));
    assert!(report.contains("## binpacking"));
    let again = swarm_hh(&args);
    assert!(again.status.success());
    assert!(
        text(&again.stdout).contains("(24 resumed)"),
        "{}",
        text(&again.stdout)
    );
    let resumed = read_json(&out.join("summary.json"));
    assert_eq!(resumed["overall"], summary["overall"]);
    assert_eq!(
        resumed["domains"][0]["rows"][0]["median"],
        summary["domains"][0]["rows"][0]["median"]
    );
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_dir_all(&files);
}

#[test]
fn bad_input_is_one_line_exit_code_2_naming_it_and_nothing_written() {
    let out = fresh_dir("bad");
    let bad_toml = out.with_extension("bad.toml");
    std::fs::write(&bad_toml, "selector = { kind = \"fastest\" }\n").unwrap();
    let bad_list = format!("paper,{}", bad_toml.display());
    for (args, expected) in [
        (vec!["--domains", "maxsat,tsp"], "unknown domain `tsp`"),
        (
            vec!["--configs", "paper,roulette"],
            "unknown configuration `roulette`",
        ),
        (vec!["--seeds", "0"], "--seeds"),
        (vec!["--configs", &bad_list], "bad.toml: line 1"),
        (vec!["--configs", "nowhere.toml"], "--configs nowhere.toml"),
        (vec!["--domains", "cleaning,cleaning"], "given twice"),
        (vec!["--jobs", "257"], "--jobs"),
    ] {
        let mut all = vec!["bench", "--out", out.to_str().unwrap()];
        all.extend(&args);
        let o = swarm_hh(&all);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(expected), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
    let _ = std::fs::remove_file(&bad_toml);
}

#[test]
fn help_lists_every_domain_and_built_in_configuration() {
    let o = swarm_hh(&["bench", "--help"]);
    assert!(o.status.success());
    let help = text(&o.stdout);
    for word in [
        "maxsat",
        "binpacking",
        "cleaning",
        "rendezvous",
        "default",
        "paper",
        "greedy",
        "random",
        "epsilon",
        "softmax",
        "ucb1",
        "dmab",
        "--seeds",
        "--out",
        "--jobs",
        "Formula-1",
        "Friedman",
    ] {
        assert!(help.contains(word), "{word} missing from --help");
    }
}
