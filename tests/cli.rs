//! The `swarm-hh` command as a user meets it: short runs of each layout, bad input, resume.

mod common;

use std::path::Path;

use common::{fresh_dir, read_json, swarm_hh, text};

#[test]
fn a_short_run_of_each_layout_writes_a_complete_summary() {
    for layout in ["flat", "obstacles", "gaps", "gaps-obstacles"] {
        let out = fresh_dir(&format!("run-{layout}"));
        let o = swarm_hh(&[
            "run",
            "--layout",
            layout,
            "--robots",
            "4",
            "--iterations",
            "3",
            "--seed",
            "5",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{layout}: {}", text(&o.stderr));
        let s = read_json(&out.join("summary.json"));
        assert_eq!(s["layout"], layout);
        assert_eq!(
            (
                s["robots"].as_u64(),
                s["seed"].as_u64(),
                s["iterations"].as_u64()
            ),
            (Some(4), Some(5), Some(3))
        );
        assert_eq!(
            (s["selector"].as_str(), s["learning"].as_bool()),
            (Some("roulette"), Some(true))
        );
        let per_iteration = s["area_cleaned_per_iteration"].as_array().unwrap();
        assert_eq!(per_iteration.len(), 3);
        let sum: f64 = per_iteration.iter().map(|v| v.as_f64().unwrap()).sum();
        assert!((sum - s["total_area_cleaned"].as_f64().unwrap()).abs() < 1e-9);
        assert!(sum > 0.0);
        assert!(s["robots_lost"].as_u64().unwrap() <= 4);
        assert!(s["surfaces_reached"].as_u64().unwrap() >= 1);
        let first = s["first_reached_iteration"].as_array().unwrap();
        assert_eq!(Some(first.len() as u64), s["surfaces"].as_u64());
        let reached: Vec<u64> = first.iter().filter_map(|v| v.as_u64()).collect();
        assert_eq!(Some(reached.len() as u64), s["surfaces_reached"].as_u64());
        assert!(reached.contains(&1) && reached.iter().all(|&i| (1..=3).contains(&i)));
        let usage: u64 = s["heuristic_usage"]
            .as_object()
            .unwrap()
            .values()
            .map(|v| v.as_u64().unwrap())
            .sum();
        assert_eq!(usage, 3);
        assert!(s["wall_seconds"].as_f64().unwrap() > 0.0);
        let csv = std::fs::read_to_string(out.join("iterations.csv")).unwrap();
        assert_eq!(csv.lines().count(), 4, "{csv}");
        std::fs::remove_dir_all(out).unwrap();
    }
}

#[test]
fn maps_and_a_trace_are_written_when_asked() {
    let out = fresh_dir("maps");
    let o = swarm_hh(&[
        "run",
        "--robots",
        "3",
        "--iterations",
        "5",
        "--trace",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(out.join("map-05.png").metadata().unwrap().len() > 1000);
    let trace = std::fs::read_to_string(out.join("trace.jsonl")).unwrap();
    let first: serde_json::Value = serde_json::from_str(trace.lines().next().unwrap()).unwrap();
    assert_eq!(
        (first["kind"].as_str(), first["robots"].as_u64()),
        (Some("header"), Some(3))
    );
    let frame: serde_json::Value = serde_json::from_str(trace.lines().nth(1).unwrap()).unwrap();
    assert_eq!(
        (frame["kind"].as_str(), frame["tick"].as_u64()),
        (Some("frame"), Some(0))
    );
    assert_eq!(frame["robots"].as_array().unwrap().len(), 3);
    std::fs::remove_dir_all(out).unwrap();
}

#[test]
fn bad_input_is_one_line_exit_code_2_naming_the_flag_or_field_and_nothing_written() {
    let cases: [(&[&str], &str); 11] = [
        (&["run", "--layout", "moon"], "'--layout <LAYOUT>'"),
        (&["run", "--robots", "0"], "robots = 0"),
        (
            &["run", "--scenario", "does-not-exist.toml"],
            "--scenario does-not-exist.toml",
        ),
        (&["run", "--iterations", "0"], "iterations = 0"),
        (&["reproduce", "--runs-scale", "NaN"], "runs_scale = NaN"),
        (&["reproduce", "--runs-scale", "-1"], "runs_scale = -1"),
        (&["run", "--robots", "-1"], "'--robots <N>'"),
        (&["run", "--robots", "18446744073709551615"], "robots = "),
        (&["run", "--robots", "1000000000"], "in [1, 500]"),
        (
            &["reproduce", "--robots", "2", "--iterations", "1"],
            "iterations = 1",
        ),
        (&["reproduce", "--jobs", "1000000000"], "jobs = 1000000000"),
    ];
    for (args, named) in cases {
        let out = fresh_dir("bad");
        let mut full: Vec<&str> = args.to_vec();
        full.extend(["--out", out.to_str().unwrap()]);
        let o = swarm_hh(&full);
        let stderr = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.starts_with("error: "), "{args:?}: {stderr}");
        assert!(stderr.contains(named), "{args:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}

#[test]
fn a_malformed_or_hostile_scenario_names_the_problem_and_its_bound() {
    let dir = fresh_dir("scenario");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bad.toml");
    for (scenario, named) in [
        ("robots = -3", "robots"),
        ("[swarm]\ninterval_s = -40.0", "interval_s"),
        (
            "[facade]\nwidth_m = 8.0\nheight_m = 8.0\nsurfaces = []",
            "surfaces",
        ),
        (
            "[swarm.sim.radio]\nloss_probabilty = 0.5",
            "`loss_probability`",
        ),
        ("swarm = [1]", "`swarm` must be a table"),
        (
            "[swarm.behaviours.limits]\nlinear_mps = -1.0",
            "unknown field `limits`",
        ),
        (
            "[swarm.robot]\nmax_linear_mps = -1.0",
            "robot.max_linear_mps = -1",
        ),
        (
            "[swarm.behaviours.flocking]\ns_x = nan",
            "behaviours.flocking.s_x",
        ),
        (
            "[swarm]\ninterval_s = 1e9",
            "interval_s = 1000000000 is out of range",
        ),
        ("[swarm.sim]\ntick_s = 1e-9", "[0.001, 0.25]"),
        ("[swarm.sim]\nsolver_iterations = 1000000000", "[1, 16]"),
        ("[cleaning]\nswath_width_m = 5e-324", "swath_width_m"),
        (
            "[facade]\nwidth_m = 1e308\nheight_m = 8.0\nsurfaces = [{ x_min = 0.0, y_min = 0.0, x_max = 8.0, y_max = 8.0 }]",
            "width_m = 1e308 is out of range: expected a finite number in (0, 300]",
        ),
        (
            "[swarm.agent]\nchange_detection = { kind = \"page-hinkley\", delta = nan, lambda = 5.0 }",
            "page_hinkley.delta = NaN",
        ),
    ] {
        std::fs::write(&file, scenario).unwrap();
        let out = dir.join("out");
        let o = swarm_hh(&[
            "run",
            "--scenario",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let stderr = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{scenario}: {stderr}");
        assert!(stderr.contains(named), "{scenario}: {stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
        assert!(!out.exists());
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn rendezvous_runs_once_or_as_a_batch_with_the_cleaning_contrast() {
    let out = fresh_dir("rendezvous-one");
    let o = swarm_hh(&[
        "rendezvous",
        "--robots",
        "4",
        "--iterations",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let s = read_json(&out.join("summary.json"));
    for key in [
        "layout",
        "robots",
        "seed",
        "learning",
        "iterations_to_gather",
        "diameter_per_iteration",
        "robots_lost",
        "heuristic_usage",
    ] {
        assert!(s.get(key).is_some(), "summary.json lacks {key}");
    }
    std::fs::remove_dir_all(out).unwrap();

    let out = fresh_dir("rendezvous-batch");
    let args = [
        "rendezvous",
        "--layout",
        "gaps",
        "--runs",
        "2",
        "--robots",
        "3",
        "--iterations",
        "2",
        "--out",
        out.to_str().unwrap(),
    ];
    let o = swarm_hh(&args);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let report = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
    assert!(
        report.contains("cleaning"),
        "the usage contrast is in the report"
    );
    let json = read_json(&out.join("rendezvous.json"));
    assert!(!json["cleaning_usage"]["gaps"].is_null(), "{json}");
    // Run again: everything is resumed, nothing recomputed.
    let o = swarm_hh(&args);
    assert!(
        text(&o.stdout).contains("(4 resumed)"),
        "{}",
        text(&o.stdout)
    );
    std::fs::remove_dir_all(out).unwrap();

    let o = swarm_hh(&[
        "rendezvous",
        "--robots",
        "1",
        "--out",
        fresh_dir("rendezvous-bad").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn behaviours_pick_the_repository_and_one_is_the_fixed_baseline() {
    let out = fresh_dir("behaviours");
    let o = swarm_hh(&[
        "run",
        "--behaviours",
        "bridging",
        "--robots",
        "3",
        "--iterations",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let s = read_json(&out.join("summary.json"));
    assert_eq!(s["behaviours"], serde_json::json!(["bridging"]));
    assert_eq!(s["heuristic_usage"], serde_json::json!({ "bridging": 3 }));
    let o = swarm_hh(&[
        "run",
        "--behaviours",
        "circling, sweeping",
        "--robots",
        "3",
        "--iterations",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let s = read_json(&out.join("summary.json"));
    assert_eq!(s["behaviours"], serde_json::json!(["circling", "sweeping"]));
    for (name, _) in s["heuristic_usage"].as_object().unwrap() {
        assert!(name == "circling" || name == "sweeping", "{name}");
    }
    std::fs::remove_dir_all(out).unwrap();
}

#[test]
fn an_unknown_behaviour_is_exit_2_naming_it_and_the_valid_ones() {
    for list in ["sweeping,mopping", "mopping", "sweeping,,bridging", ""] {
        let out = fresh_dir("bad-behaviours");
        let o = swarm_hh(&["run", "--behaviours", list, "--out", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{list:?}");
        let stderr = text(&o.stderr);
        assert!(stderr.starts_with("error"), "{list:?}: {stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
        assert!(stderr.contains("--behaviours"), "{stderr}");
        if list.contains("mopping") {
            assert!(stderr.contains("`mopping`"), "{stderr}");
        }
        for valid in ["sweeping", "bridging", "exploring", "circling", "flocking"] {
            assert!(stderr.contains(valid), "{list:?}: {stderr}");
        }
        assert!(!out.exists());
    }
    let dir = fresh_dir("bad-repository");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bad.toml");
    std::fs::write(&file, "[swarm]\nrepository = [\"sweeping\", \"mopping\"]\n").unwrap();
    let o = swarm_hh(&["run", "--scenario", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let stderr = text(&o.stderr);
    assert!(
        stderr.contains("mopping") && stderr.contains("flocking"),
        "{stderr}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn every_example_scenario_runs() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/scenarios");
    let mut seen = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        seen += 1;
        let out = fresh_dir(&format!("scenario-{seen}"));
        let o = swarm_hh(&[
            "run",
            "--scenario",
            path.to_str().unwrap(),
            "--iterations",
            "1",
            "--robots",
            "3",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(
            o.status.success(),
            "{}: {}",
            path.display(),
            text(&o.stderr)
        );
        let s = read_json(&out.join("summary.json"));
        // A scenario with a [facade] runs it; one without (tuned.toml: hyper-parameters only)
        // runs the default layout.
        let custom = std::fs::read_to_string(&path).unwrap().contains("[facade]");
        let expected = if custom { "custom" } else { "flat" };
        assert_eq!(s["layout"], expected, "{}", path.display());
        std::fs::remove_dir_all(out).unwrap();
    }
    assert!(seen >= 4, "{seen} scenarios");
}

#[test]
fn an_out_that_cannot_be_a_folder_is_refused_before_the_run() {
    let dir = fresh_dir("out-file");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("a-file");
    std::fs::write(&file, "keep me").unwrap();
    for out in [file.clone(), file.join("below")] {
        let started = std::time::Instant::now();
        let o = swarm_hh(&["run", "--out", out.to_str().unwrap()]);
        let stderr = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{stderr}");
        assert!(stderr.starts_with("error: --out "), "{stderr}");
        // The default run takes far longer than this: the check came first.
        assert!(started.elapsed().as_secs() < 5);
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep me");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn more_robots_than_a_surface_holds_names_the_surface_and_its_capacity() {
    let out = fresh_dir("crowd");
    let o = swarm_hh(&["run", "--robots", "144", "--out", out.to_str().unwrap()]);
    let stderr = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("surface 0 (8 m × 8 m): room for at most 143 robots"),
        "{stderr}"
    );
    assert!(!out.exists());
}
