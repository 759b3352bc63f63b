//! `swarm-hh tune` and its target runner as irace and a user meet them. The tests that race
//! need R and irace (`apt-get install r-cran-irace`); `./scripts/test.sh` installs them and
//! runs these too.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use common::{TABLE_1, fresh_dir, swarm_hh, text};

/// A race small enough for CI: 2 robots, 3 intervals of 4 s, 12 instances, irace's minimum
/// budget for this space.
fn tiny_race(out: &Path) -> Output {
    swarm_hh(&[
        "tune",
        "--budget",
        "300",
        "--robots",
        "2",
        "--iterations",
        "3",
        "--interval-s",
        "4",
        "--instances-per-layout",
        "3",
        "--parallel",
        "2",
        "--out",
        out.to_str().unwrap(),
    ])
}

const CONFIG: [&str; 14] = [
    "--theta=0.29",
    "--alpha=0.99",
    "--beta=0.01",
    "--gamma=0.1",
    "--reward_scale=running-max",
    "--selector=epsilon-greedy",
    "--epsilon=0.2",
    "--delta=0.5",
    "--max_rounds=5",
    "--s_x=0.5",
    "--s_z=0.5",
    "--k_rise=1",
    "--k_omega=10",
    "--r_avoid=0.46",
];

#[test]
fn the_target_runner_prints_one_cost_line_for_a_configuration_and_an_instance() {
    let mut args = vec![
        "tune",
        "eval",
        "--robots",
        "2",
        "--iterations",
        "2",
        "--interval-s",
        "3",
        "7",
        "3",
        "123456",
        "gaps-obstacles:9000000002",
    ];
    args.extend(CONFIG);
    let o = swarm_hh(&args);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    let cost: f64 = out.lines().last().unwrap().trim().parse().unwrap();
    assert!(cost < 0.0, "the cost is minus the area cleaned: {out}");
    // Deterministic: irace may race the same configuration on an instance only once.
    let again = text(&swarm_hh(&args).stdout);
    assert_eq!(out, again);
}

#[test]
fn a_bad_configuration_is_an_error_naming_it_and_a_non_zero_exit() {
    for (params, named) in [
        (&["--theta=1.5"][..], "theta"),
        (&["--selector=best"][..], "selector"),
        (&["--selector=greedy", "--epsilon=0.1"][..], "epsilon"),
        (&["--speed=3"][..], "speed"),
    ] {
        let mut args = vec!["tune", "eval", "1", "1", "1", "flat:9000000000"];
        args.extend(params);
        let o = swarm_hh(&args);
        assert_eq!(o.status.code(), Some(2), "{params:?}");
        let err = text(&o.stderr);
        assert!(err.contains(named), "{params:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(o.stdout.is_empty());
    }
    let o = swarm_hh(&["tune", "eval", "1", "1", "1", "moon:3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("moon:3"));
}

#[test]
fn bad_input_or_missing_irace_is_one_line_exit_2_and_nothing_written() {
    let out = fresh_dir("bad-input");
    let o = swarm_hh(&["tune", "--interval-s", "0", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(err.contains("interval_s"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(!out.exists());

    let empty = fresh_dir("no-r-path");
    std::fs::create_dir_all(&empty).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_swarm-hh"))
        .args(["tune", "--out", out.to_str().unwrap()])
        .env("PATH", &empty)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(err.contains("apt-get install r-cran-irace"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(&empty);
}

#[test]
#[ignore = "needs R + irace: apt-get install r-cran-irace"]
fn irace_reads_the_parameter_file_as_the_space_states_it() {
    let out = fresh_dir("parameters");
    let o = tiny_race(&out);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let r = Command::new("Rscript")
        .args([
            "-e",
            "p <- irace::readParameters('parameters.txt'); for (n in p$names) \
             cat(n, p$types[[n]], paste(p$domain[[n]], collapse = ','), \
             if (isTRUE(p$conditions[[n]])) '-' else deparse(p$conditions[[n]]), '\\n')",
        ])
        .current_dir(&out)
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", text(&r.stderr));
    let lines = text(&r.stdout);
    for expected in [
        "theta r 0,1 -",
        "alpha r 0,1 -",
        "beta r 0,1 -",
        "gamma r 0,2 -",
        "reward_scale c raw,running-max,recent-mean -",
        "selector c roulette,greedy,epsilon-greedy,softmax -",
        "epsilon r 0.01,0.5 expression(selector == \"epsilon-greedy\")",
        "temperature r 0.01,2 expression(selector == \"softmax\")",
        "delta r 0,1 -",
        "max_rounds i 1,10 -",
        "s_x r 0.1,2 -",
        "s_z r 0.1,2 -",
        "k_rise r 0.1,5 -",
        "k_omega r 1,20 -",
        "r_avoid r 0.1,0.53 -",
    ] {
        assert!(
            lines.lines().any(|l| l.trim() == expected),
            "{expected:?} not in:\n{lines}"
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
#[ignore = "needs R + irace: apt-get install r-cran-irace"]
fn a_tiny_real_race_ships_a_scenario_run_and_reproduce_accept_resumes_and_shows_runner_errors() {
    let out = fresh_dir("race");
    let o = tiny_race(&out);
    assert!(o.status.success(), "{}", text(&o.stderr));
    for file in [
        "parameters.txt",
        "scenario.txt",
        "instances.txt",
        "target-runner",
        "irace.Rdata",
        "irace.log",
        "elites.csv",
        "tuned.toml",
        "race.png",
    ] {
        assert!(out.join(file).exists(), "{file}");
    }
    let tuned = std::fs::read_to_string(out.join("tuned.toml")).unwrap();
    assert!(
        tuned.starts_with("# Tuned by irace with:\n#   swarm-hh tune --budget 300"),
        "{tuned}"
    );
    let elites = std::fs::read_to_string(out.join("elites.csv")).unwrap();
    assert!(
        elites.starts_with("rank,configuration,mean_cost,"),
        "{elites}"
    );
    assert!(elites.lines().count() >= 2);
    assert!(
        std::fs::read(out.join("race.png"))
            .unwrap()
            .starts_with(b"\x89PNG")
    );
    assert!(text(&std::fs::read(out.join("irace.log")).unwrap()).contains("Best configurations"));

    let run_out = out.join("run");
    let scenario = out.join("tuned.toml");
    let o = swarm_hh(&[
        "run",
        "--scenario",
        scenario.to_str().unwrap(),
        "--layout",
        "gaps",
        "--iterations",
        "2",
        "--out",
        run_out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let o = swarm_hh(&[
        "reproduce",
        "--scenario",
        scenario.to_str().unwrap(),
        "--runs-scale",
        "0.01",
        "--iterations",
        "2",
        "--out",
        out.join("reproduce").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));

    // The target runner irace calls: one cost line; a bad configuration, an error and exit 2.
    let runner = out.join("target-runner");

    // The exported race names the instance each experiment ran on (irace shuffles its instance
    // list): rerunning Table 1, irace's first candidate, on each gives the cost recorded.
    let experiments = std::fs::read_to_string(out.join("race-experiments.csv")).unwrap();
    let table_1 = experiments
        .lines()
        .skip(1)
        .map(|line| line.split(',').collect::<Vec<_>>())
        .filter(|fields| fields[2] == "1");
    let mut checked = 0;
    for fields in table_1 {
        let instance = fields[1].trim_matches('"');
        let recorded: f64 = fields[3].parse().unwrap();
        let o = Command::new(&runner)
            .args(["1", "1", "5", instance])
            .args(TABLE_1)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", text(&o.stderr));
        let cost: f64 = text(&o.stdout).trim().parse().unwrap();
        assert!(
            (cost - recorded).abs() <= 1e-9 * recorded.abs().max(1.0),
            "{instance}: {cost} rerun, {recorded} recorded"
        );
        checked += 1;
    }
    assert!(checked >= 2, "Table 1 ran on {checked} instances");
    let o = Command::new(&runner)
        .args(["1", "1", "5", "flat:9000000001"])
        .args(CONFIG)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(text(&o.stdout).trim().parse::<f64>().unwrap() < 0.0);
    let o = Command::new(&runner)
        .args(["1", "1", "5", "flat:9000000001", "--delta=7"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("delta"));

    // Rerunning on the same folder does not race again; other settings are refused.
    let o = tiny_race(&out);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains("already complete"),
        "{}",
        text(&o.stdout)
    );
    let o = swarm_hh(&[
        "tune",
        "--budget",
        "400",
        "--robots",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(
        err.contains("another tuning") && err.contains("budget"),
        "{err}"
    );

    // irace shows a failing target runner's error: break the runner (zero robots) and race.
    let script = std::fs::read_to_string(&runner).unwrap();
    std::fs::write(&runner, script.replace("'--robots' '2'", "'--robots' '0'")).unwrap();
    std::fs::remove_file(out.join("irace.Rdata")).unwrap();
    let o = Command::new("Rscript")
        .args(["-e", "irace::irace.cmdline()", "--scenario", "scenario.txt"])
        .current_dir(&out)
        .output()
        .unwrap();
    assert!(!o.status.success());
    let all = text(&o.stdout) + &text(&o.stderr);
    assert!(all.contains("robots = 0 is out of range"), "{all}");
    let _ = std::fs::remove_dir_all(&out);
}
