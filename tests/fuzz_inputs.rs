//! Fuzzing the command line as a hostile user would: scenario files that are valid, mutated
//! (a number made extreme, a key misspelt, a table written as an array, the text cut short,
//! control characters) or plain garbage, and flag sets with hostile values. Whatever the input:
//! no panic, and either a run that writes its results or exit code 2 with one printable line
//! that names what was wrong, nothing written; each case within a time bound.
//!
//! A few dozen cases by default (a few seconds); `SWARM_HH_FUZZ_CASES=2000` runs longer.

mod common;

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use common::{fresh_dir, text};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

/// Longest a single case may take: the valid scenarios are one short interval.
const CASE_TIMEOUT: Duration = Duration::from_secs(60);

fn cases() -> u32 {
    std::env::var("SWARM_HH_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(24)
}

fn runner() -> TestRunner {
    TestRunner::new(Config {
        cases: cases(),
        // A runner built by hand knows no source file to keep regressions beside; a failure
        // prints its minimal case instead.
        failure_persistence: None,
        ..Config::default()
    })
}

/// Runs the binary with `args`, killing it (and failing) past [`CASE_TIMEOUT`].
fn run_bounded(args: &[String]) -> Output {
    let started = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_swarm-hh"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    while child.try_wait().expect("the child can be polled").is_none() {
        if started.elapsed() > CASE_TIMEOUT {
            child.kill().ok();
            panic!("{args:?} took longer than {CASE_TIMEOUT:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().expect("the output is read")
}

/// The contract: a run with its summary, or exit 2 with one line naming the problem and the
/// output folder untouched.
fn check_outcome(args: &[String], out: &Path, o: &Output) -> Result<(), TestCaseError> {
    let stderr: String = text(&o.stderr).chars().take(400).collect();
    let args: Vec<String> = args.iter().map(|a| a.chars().take(80).collect()).collect();
    match o.status.code() {
        Some(0) => {
            prop_assert!(
                out.join("summary.json").is_file(),
                "{args:?}: success without a summary"
            );
        }
        Some(2) => {
            let line = stderr.strip_suffix('\n').unwrap_or(&stderr);
            prop_assert!(line.starts_with("error: "), "{args:?}: {stderr}");
            prop_assert!(
                !line.contains('\n'),
                "{args:?}: more than one line: {stderr}"
            );
            prop_assert!(
                !line.chars().any(char::is_control),
                "{args:?}: raw control characters: {line:?}"
            );
            prop_assert!(
                line.chars().count() <= 320,
                "{args:?}: {} chars",
                line.len()
            );
            prop_assert!(names_something(line), "{args:?}: names nothing: {line}");
            prop_assert!(!out.exists(), "{args:?} failed but wrote {}", out.display());
        }
        code => prop_assert!(false, "{args:?}: exit {code:?}: {stderr}"),
    }
    Ok(())
}

/// Whether an error line names what it refuses: a flag, a quoted key or value, an assignment,
/// a field (`sim.tick_s`, `removal_fraction`) or the scenario, surface or placement.
fn names_something(line: &str) -> bool {
    let field = |w: &str| {
        w.chars().next().is_some_and(char::is_alphabetic) && (w.contains('_') || w.contains('.'))
    };
    ["`", "--", " = ", "scenario", "placement", "surface"]
        .iter()
        .any(|s| line.contains(s))
        || line
            .split(|c: char| !(c.is_alphanumeric() || c == '_' || c == '.'))
            .any(|w| field(w.trim_end_matches('.')))
}

/// A small valid scenario: a few robots, one short interval.
fn valid_scenario() -> impl Strategy<Value = String> {
    let layout = prop_oneof![
        Just(String::new()),
        Just("layout = \"flat\"\n".to_owned()),
        Just("layout = \"gaps\"\n".to_owned()),
        Just("layout = \"obstacles\"\n".to_owned()),
        Just(
            "[facade]\nwidth_m = 4.0\nheight_m = 4.0\nsurfaces = [{ x_min = 0.0, y_min = 0.0, x_max = 1.8, y_max = 4.0 }, { x_min = 2.4, y_min = 0.0, x_max = 4.0, y_max = 4.0 }]\nobstacles = [{ shape = \"disk\", x = 3.2, y = 3.0, radius_m = 0.2 }]\n"
                .to_owned()
        ),
    ];
    (1usize..=3, 0u64..1000, layout, 0usize..3).prop_map(|(robots, seed, facade, extra)| {
        let tables = [
            "",
            "[swarm.sim.radio]\nloss_probability = 0.2\n",
            "[swarm.robot]\nmax_linear_mps = 0.4\n[swarm.behaviours.flocking]\ns_x = 0.6\n[cleaning]\nremoval_fraction = 0.3\n",
        ];
        // Top-level keys first, then the tables (TOML puts later keys in the last table).
        let (top, table) = match facade.strip_prefix("[facade]") {
            Some(_) => (String::new(), facade),
            None => (facade, String::new()),
        };
        format!(
            "robots = {robots}\nseed = {seed}\nmap_iterations = [1]\n{top}[swarm]\niterations = 1\ninterval_s = 2.0\nrepository = [\"sweeping\", \"flocking\"]\n{}{table}",
            tables[extra]
        )
    })
}

/// Numbers a hostile user tries.
fn hostile_number() -> impl Strategy<Value = &'static str> {
    prop::sample::select(vec![
        "nan",
        "inf",
        "-inf",
        "-1",
        "0",
        "-0.0",
        "1e308",
        "5e-324",
        "1000000000",
        "18446744073709551615",
        "3",
        "0.5",
        "[1]",
        "\"x\"",
    ])
}

/// A valid scenario with one thing broken.
fn mutated_scenario() -> impl Strategy<Value = String> {
    (
        valid_scenario(),
        any::<prop::sample::Index>(),
        hostile_number(),
        0..6u8,
    )
        .prop_map(|(text, at, number, how)| {
            let lines: Vec<&str> = text.lines().collect();
            let i = at.index(lines.len());
            let mut lines: Vec<String> = lines.iter().map(|l| (*l).to_owned()).collect();
            match how {
                // A value made extreme.
                0 => {
                    if let Some((key, _)) = lines[i].split_once(" = ") {
                        lines[i] = format!("{key} = {number}");
                    }
                }
                // A key or a table name misspelt.
                1 => {
                    if let Some((key, value)) = lines[i].split_once(" = ") {
                        lines[i] = format!("{key}x = {value}");
                    } else if let Some(name) = lines[i].strip_suffix(']') {
                        lines[i] = format!("{name}x]");
                    }
                }
                // A table written as an array.
                2 => lines.insert(0, "swarm = [1]".to_owned()),
                // Cut short.
                3 => {
                    let cut = lines[i].len() / 2;
                    lines[i].truncate(cut);
                }
                // Control characters and a very long echo.
                4 => lines.insert(
                    0,
                    format!("layout = \"\u{1b}[31m{}\"", "\u{7}".repeat(5000)),
                ),
                // Surfaces as bare numbers.
                _ => lines.push(
                    "[facade]\nwidth_m = 4.0\nheight_m = 4.0\nsurfaces = [[0.0, 0.0, 4.0, 4.0]]"
                        .to_owned(),
                ),
            }
            lines.join("\n")
        })
}

fn any_scenario() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => valid_scenario(),
        6 => mutated_scenario(),
        1 => "\\PC{0,200}",
        1 => ".{0,100}",
    ]
}

/// Flags of `run`, each with a value a hostile user tries or a small valid one.
fn run_flags() -> impl Strategy<Value = Vec<String>> {
    let flag = prop_oneof![
        prop::sample::select(vec![
            "-1",
            "0",
            "2",
            "1000000000",
            "18446744073709551615",
            "x"
        ])
        .prop_map(|v| vec!["--robots".to_owned(), v.to_owned()]),
        prop::sample::select(vec!["-1", "0", "1", "2", "4294967296"])
            .prop_map(|v| vec!["--iterations".to_owned(), v.to_owned()]),
        prop::sample::select(vec!["flat", "gaps-obstacles", "moon", "\u{1b}[2J"])
            .prop_map(|v| vec!["--layout".to_owned(), v.to_owned()]),
        prop::sample::select(vec!["sweeping", "sweeping,bridging", "mop", ",", ""])
            .prop_map(|v| vec!["--behaviours".to_owned(), v.to_owned()]),
        prop::sample::select(vec!["greedy", "random", "roulette", "best"])
            .prop_map(|v| vec!["--selector".to_owned(), v.to_owned()]),
        prop::sample::select(vec!["-5", "7", "99999999999999999999999"])
            .prop_map(|v| vec!["--seed".to_owned(), v.to_owned()]),
        Just(vec!["--no-learning".to_owned()]),
        Just(vec!["--bogus".to_owned()]),
    ];
    prop::collection::vec(flag, 0..3).prop_map(|flags| {
        // Each flag at most once: a repeated one is a clap error worth a case of its own below.
        let mut seen = std::collections::BTreeSet::new();
        flags
            .into_iter()
            .filter(|f| seen.insert(f[0].clone()))
            .flatten()
            .collect()
    })
}

#[test]
fn run_with_any_scenario_and_flags_runs_or_refuses_cleanly() {
    let dir = fresh_dir("run");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("scenario.toml");
    let case = AtomicUsize::new(0);
    let runs = AtomicUsize::new(0);
    runner()
        .run(&(any_scenario(), run_flags()), |(scenario, flags)| {
            let case = case.fetch_add(1, Ordering::Relaxed);
            std::fs::write(&file, &scenario).unwrap();
            let out = dir.join(format!("out-{case}"));
            let mut args: Vec<String> = ["run", "--scenario", file.to_str().unwrap()]
                .map(str::to_owned)
                .to_vec();
            args.extend(flags);
            args.extend(["--out".to_owned(), out.to_str().unwrap().to_owned()]);
            let o = run_bounded(&args);
            if o.status.success() {
                runs.fetch_add(1, Ordering::Relaxed);
            }
            check_outcome(&args, &out, &o).map_err(|e| {
                let shown: String = scenario.escape_debug().take(600).collect();
                TestCaseError::fail(format!("{e}\nscenario (cut to 600 chars):\n{shown}"))
            })?;
            let _ = std::fs::remove_dir_all(&out);
            Ok(())
        })
        .unwrap();
    std::fs::remove_dir_all(dir).unwrap();
    // The generators reach both sides of the contract.
    let (runs, cases) = (runs.into_inner(), case.into_inner());
    assert!(0 < runs && runs < cases, "{runs} of {cases} cases ran");
}

/// Flags of the batch commands, at least one of them bad, so that no batch runs.
fn bad_batch_flags() -> impl Strategy<Value = Vec<String>> {
    let command = prop::sample::select(vec!["reproduce", "rendezvous"]);
    let bad = prop::sample::select(vec![
        ("--robots", "-1"),
        ("--robots", "1000000000"),
        ("--robots", "18446744073709551615"),
        ("--iterations", "0"),
        ("--jobs", "1000000000"),
        ("--jobs", "-2"),
        ("--seed", "-1"),
        ("--runs-scale", "nan"),
        ("--gather-threshold", "-inf"),
        ("--runs", "0"),
        ("--layout", "\u{1}"),
    ]);
    (command, bad).prop_map(|(command, (flag, value))| {
        let mut flags = vec![command.to_owned(), flag.to_owned(), value.to_owned()];
        if command == "reproduce" && flag == "--iterations" {
            // One iteration is too few for the report's trend.
            flags[2] = "1".to_owned();
        }
        if command == "rendezvous" {
            // A batch, so that --jobs is read (a repeated --runs is itself an error).
            flags.extend(["--runs".to_owned(), "1".to_owned()]);
        }
        flags
    })
}

#[test]
fn batch_commands_with_a_bad_flag_refuse_cleanly_and_write_nothing() {
    let dir = fresh_dir("batch");
    let case = AtomicUsize::new(0);
    runner()
        .run(&bad_batch_flags(), |flags| {
            let case = case.fetch_add(1, Ordering::Relaxed);
            let out = dir.join(format!("out-{case}"));
            let mut args = flags;
            args.extend(["--out".to_owned(), out.to_str().unwrap().to_owned()]);
            let o = run_bounded(&args);
            // Bad for both commands or refused by clap as unknown to one: exit 2 either way.
            prop_assert_eq!(o.status.code(), Some(2), "{:?}: {}", args, text(&o.stderr));
            check_outcome(&args, &out, &o)
        })
        .unwrap();
    let _ = std::fs::remove_dir_all(dir);
}
