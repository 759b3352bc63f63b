//! Beyond one machine: `--shard K/N` shares of a batch writing one folder at once, a share
//! killed mid-run and run again, the job scripts of `swarm-hh slurm`, and — with a real Slurm
//! (`./scripts/test.sh` starts a one-node one) — a job array and its report job, compared byte
//! for byte with a local run.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use common::{TABLE_1, fresh_dir, read_json, swarm_hh, text};

/// A protocol small enough for CI: every layout and arm, 3 robots, 3 intervals (64 runs).
const TINY: [&str; 6] = ["--runs-scale", "0.01", "--robots", "3", "--iterations", "3"];

fn reproduce_args<'a>(out: &'a Path, extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec!["reproduce"];
    args.extend(TINY);
    args.extend(["--out", out.to_str().unwrap()]);
    args.extend(extra);
    args
}

fn spawn(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_swarm-hh"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts")
}

fn ok(o: Output) -> String {
    assert!(o.status.success(), "{}", text(&o.stderr));
    text(&o.stdout)
}

/// The tiny protocol run by one process, once for every test that compares with it.
fn local_reproduce() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = fresh_dir("local");
        ok(swarm_hh(&reproduce_args(&dir, &[])));
        dir
    })
}

/// Every file under `dir`, relative, sorted, temporary files included.
fn files(dir: &Path) -> Vec<PathBuf> {
    fn walk(root: &Path, dir: &Path, into: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(root, &path, into);
            } else {
                into.push(path.strip_prefix(root).unwrap().to_owned());
            }
        }
    }
    let mut all = Vec::new();
    if dir.exists() {
        walk(dir, dir, &mut all);
    }
    all.sort();
    all
}

/// A run file without its one timing field.
fn run_without_time(path: &Path) -> serde_json::Value {
    let mut run = read_json(path);
    let fields = run.as_object_mut().unwrap();
    assert!(
        fields.remove("wall_seconds").is_some(),
        "{}",
        path.display()
    );
    run
}

/// The report of `dir` is the local one: reproduce.json and every figure byte for byte, every
/// run file but for its wall time, and no other run file.
fn assert_same_report(dir: &Path, local: &Path) {
    for file in ["reproduce.json", "runs.csv"] {
        let (a, b) = (
            std::fs::read(dir.join(file)),
            std::fs::read(local.join(file)),
        );
        if file == "runs.csv" {
            // runs.csv holds each run's wall time: compare its other columns.
            let strip = |t: Vec<u8>| -> Vec<String> {
                text(&t)
                    .lines()
                    .map(|l| {
                        let mut cells: Vec<&str> = l.split(',').collect();
                        cells.remove(9);
                        cells.join(",")
                    })
                    .collect()
            };
            assert_eq!(strip(a.unwrap()), strip(b.unwrap()), "{file}");
        } else {
            assert!(a.unwrap() == b.unwrap(), "{file} differs");
        }
    }
    let figures = |d: &Path| files(&d.join("figures"));
    assert_eq!(figures(dir), figures(local));
    for figure in figures(local) {
        let path = Path::new("figures").join(&figure);
        assert!(
            std::fs::read(dir.join(&path)).unwrap() == std::fs::read(local.join(&path)).unwrap(),
            "{} differs",
            path.display()
        );
    }
    let runs = |d: &Path| files(&d.join("runs"));
    assert_eq!(
        runs(dir),
        runs(local),
        "the same run files, no temporary ones"
    );
    for run in runs(local) {
        let path = Path::new("runs").join(&run);
        assert_eq!(
            run_without_time(&dir.join(&path)),
            run_without_time(&local.join(&path)),
            "{}",
            path.display()
        );
    }
}

#[test]
fn two_shards_at_once_fill_one_store_and_the_report_is_the_local_one() {
    let dir = fresh_dir("two-shards");
    let shards: Vec<Child> = ["1/2", "2/2"]
        .map(|k| spawn(&reproduce_args(&dir, &["--shard", k, "--jobs", "1"])))
        .into();
    let mut ran = 0;
    for (child, k) in shards.into_iter().zip(["1/2", "2/2"]) {
        let stdout = ok(child.wait_with_output().unwrap());
        assert!(
            stdout.starts_with(&format!("shard {k}: 32 runs (0 resumed)")),
            "{stdout}"
        );
        ran += 32;
    }
    assert_eq!(ran, 64);
    assert!(!dir.join("REPORT.md").exists(), "a share writes no report");
    let stdout = ok(swarm_hh(&reproduce_args(&dir, &[])));
    assert!(
        stdout.starts_with("64 runs (64 resumed)"),
        "the report ran nothing: {stdout}"
    );
    assert_same_report(&dir, local_reproduce());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_shard_killed_mid_run_and_run_again_loses_and_duplicates_nothing() {
    let dir = fresh_dir("killed");
    let args = reproduce_args(&dir, &["--shard", "1/2", "--jobs", "1"]);
    let mut child = spawn(&args);
    // Kill the share once some of its runs are in, and before all are.
    let runs = |d: &Path| {
        files(&d.join("runs"))
            .into_iter()
            .filter(|p| p.extension().is_some_and(|e| e == "json"))
            .count()
    };
    let started = Instant::now();
    while runs(&dir) < 4 {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the share ended before it was killed"
        );
        assert!(started.elapsed() < Duration::from_secs(300));
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let before: Vec<(PathBuf, Vec<u8>)> = files(&dir.join("runs"))
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .map(|p| {
            let bytes = std::fs::read(dir.join("runs").join(&p)).unwrap();
            (p, bytes)
        })
        .collect();
    assert!(
        before.len() < 32,
        "killed mid-share: {} runs in",
        before.len()
    );
    let stdout = ok(swarm_hh(&args));
    assert!(
        stdout.starts_with(&format!("shard 1/2: 32 runs ({} resumed)", before.len())),
        "the share resumed from what the killed one stored: {stdout}"
    );
    for (path, bytes) in &before {
        assert!(
            std::fs::read(dir.join("runs").join(path)).unwrap() == *bytes,
            "{} was rewritten",
            path.display()
        );
    }
    ok(swarm_hh(&reproduce_args(&dir, &["--shard", "2/2"])));
    // What a killed writer may leave is its own hidden temporary file: nothing else differs.
    for leftover in files(&dir.join("runs"))
        .into_iter()
        .filter(|p| p.extension().is_none_or(|e| e != "json"))
    {
        std::fs::remove_file(dir.join("runs").join(leftover)).unwrap();
    }
    ok(swarm_hh(&reproduce_args(&dir, &[])));
    assert_same_report(&dir, local_reproduce());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn rendezvous_shards_and_their_report_match_a_local_batch() {
    let batch = |dir: &Path, extra: &[&str]| {
        let mut args = vec![
            "rendezvous",
            "--runs",
            "2",
            "--layout",
            "gaps",
            "--robots",
            "3",
            "--iterations",
            "2",
            "--out",
        ];
        args.push(dir.to_str().unwrap());
        args.extend(extra);
        ok(swarm_hh(&args))
    };
    let (local, sharded) = (fresh_dir("rdv-local"), fresh_dir("rdv-sharded"));
    batch(&local, &[]);
    for k in ["1/3", "2/3", "3/3"] {
        let stdout = batch(&sharded, &["--shard", k]);
        assert!(stdout.starts_with(&format!("shard {k}: ")), "{stdout}");
    }
    assert!(!sharded.join("rendezvous.json").exists());
    let stdout = batch(&sharded, &[]);
    assert!(
        stdout.starts_with("4 rendezvous runs (4 resumed)"),
        "{stdout}"
    );
    assert!(
        std::fs::read(local.join("rendezvous.json")).unwrap()
            == std::fs::read(sharded.join("rendezvous.json")).unwrap(),
        "rendezvous.json differs"
    );
    assert_eq!(
        files(&local.join("cleaning")),
        files(&sharded.join("cleaning"))
    );
    for dir in [local, sharded] {
        std::fs::remove_dir_all(dir).unwrap();
    }
}

#[test]
fn bad_shards_and_slurm_options_are_one_line_exit_2_naming_the_flag() {
    let out = fresh_dir("bad");
    let o = out.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["reproduce", "--shard", "0/4", "--out", o], "--shard"),
        (vec!["reproduce", "--shard", "5/4", "--out", o], "--shard"),
        (vec!["reproduce", "--shard", "a/b", "--out", o], "--shard"),
        (
            vec!["rendezvous", "--runs", "2", "--shard", "3/2", "--out", o],
            "--shard",
        ),
        (vec!["rendezvous", "--shard", "1/2", "--out", o], "--runs"),
        (
            vec!["slurm", "reproduce", "--array", "0", "--out", o],
            "--array",
        ),
        (
            vec!["slurm", "reproduce", "--array", "1001", "--out", o],
            "--array",
        ),
        (vec!["slurm", "reproduce", "--out", o], "--array"),
        (
            vec![
                "slurm",
                "reproduce",
                "--array",
                "4",
                "--time",
                "1h",
                "--out",
                o,
            ],
            "--time",
        ),
        (
            vec![
                "slurm",
                "reproduce",
                "--array",
                "4",
                "--partition",
                "a b",
                "--out",
                o,
            ],
            "--partition",
        ),
        (
            vec![
                "slurm",
                "reproduce",
                "--array",
                "4",
                "--shard",
                "1/4",
                "--out",
                o,
            ],
            "--shard",
        ),
        (
            vec![
                "slurm",
                "reproduce",
                "--array",
                "4",
                "--robots",
                "0",
                "--out",
                o,
            ],
            "robots",
        ),
        (
            vec!["slurm", "rendezvous", "--array", "4", "--out", o],
            "--runs",
        ),
    ];
    for (args, named) in cases {
        let run = swarm_hh(&args);
        let stderr = text(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(named), "{args:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
        assert!(!out.exists(), "nothing written for {args:?}");
    }
}

#[test]
fn slurm_writes_an_array_a_report_job_and_a_submit_script_of_the_same_batch() {
    let out = fresh_dir("scripts");
    let stdout = ok(swarm_hh(&[
        "slurm",
        "rendezvous",
        "--runs",
        "3",
        "--array",
        "5",
        "--robots",
        "4",
        "--time",
        "1-00:30",
        "--out",
        out.to_str().unwrap(),
    ]));
    let slurm = std::fs::canonicalize(&out).unwrap().join("slurm");
    assert!(
        stdout.contains("5 array tasks") && stdout.contains("submit.sh"),
        "{stdout}"
    );
    let array = std::fs::read_to_string(slurm.join("array.sh")).unwrap();
    let binary = std::fs::canonicalize(env!("CARGO_BIN_EXE_swarm-hh")).unwrap();
    let forwarded = format!(
        "exec '{}' rendezvous '--runs' '3' '--robots' '4' '--out' '{}'",
        binary.display(),
        out.display()
    );
    assert!(
        array.contains(&format!("{forwarded} --shard \"$SLURM_ARRAY_TASK_ID/5\"\n")),
        "{array}"
    );
    for line in ["#SBATCH --array=1-5\n", "#SBATCH --time=1-00:30\n"] {
        assert!(array.contains(line), "{line}: {array}");
    }
    let report = std::fs::read_to_string(slurm.join("report.sh")).unwrap();
    assert!(report.ends_with(&format!("{forwarded}\n")), "{report}");
    for script in ["array.sh", "report.sh", "submit.sh"] {
        let check = Command::new("sh")
            .arg("-n")
            .arg(slurm.join(script))
            .output()
            .unwrap();
        assert!(check.status.success(), "{script}: {}", text(&check.stderr));
    }
    assert!(!out.join("runs").exists(), "slurm runs nothing itself");
    // --submit without sbatch: says how to get it, exit 2.
    let o = Command::new(env!("CARGO_BIN_EXE_swarm-hh"))
        .args(["slurm", "reproduce", "--array", "2", "--submit", "--out"])
        .arg(&out)
        .env("PATH", "")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("apt-get install slurm-wlm"),
        "{}",
        text(&o.stderr)
    );
    std::fs::remove_dir_all(&out).unwrap();
}

/// Waits until Slurm no longer lists `job` (finished, failed or cancelled).
fn wait_for_job(job: &str, limit: Duration) {
    let started = Instant::now();
    loop {
        let q = Command::new("squeue")
            .args(["--noheader", "--jobs", job, "--format=%i %T %r"])
            .output()
            .expect("squeue runs");
        let listed = text(&q.stdout);
        if q.status.success() && listed.trim().is_empty() {
            return;
        }
        assert!(
            started.elapsed() < limit,
            "job {job} still queued after {limit:?}: {listed}"
        );
        assert!(
            !listed.contains("DependencyNeverSatisfied"),
            "the report job can never start (an array task failed): {listed}"
        );
        std::thread::sleep(Duration::from_millis(500));
    }
}

/// Fails, saying how to get one, unless a Slurm answers here.
fn require_slurm() {
    let sinfo = Command::new("sinfo").arg("--noheader").output();
    assert!(
        sinfo.as_ref().is_ok_and(|o| o.status.success()),
        "no Slurm answers here (sinfo: {:?}): run ./scripts/test.sh, which installs slurm-wlm and \
         munge and starts a one-node Slurm (scripts/slurm-local.sh), or export SLURM_CONF of a \
         running one",
        sinfo.map(|o| text(&o.stderr))
    );
}

#[test]
#[ignore = "needs a running Slurm: ./scripts/test.sh starts a one-node one (slurm-wlm, munge)"]
fn a_slurm_job_array_and_its_report_job_give_the_local_reproduce_json() {
    require_slurm();
    let local = fresh_dir("slurm-local");
    let dir = fresh_dir("slurm-array");
    let scale = ["--runs-scale", "0.02", "--robots", "3", "--iterations", "3"];
    let with = |out: &Path, extra: &[&str]| -> Vec<String> {
        let mut args: Vec<String> = extra.iter().map(|s| s.to_string()).collect();
        args.extend(scale.iter().map(|s| s.to_string()));
        args.extend(["--out".to_owned(), out.to_str().unwrap().to_owned()]);
        args
    };
    let started = Instant::now();
    let submitted = ok(Command::new(env!("CARGO_BIN_EXE_swarm-hh"))
        .args(with(
            &dir,
            &["slurm", "reproduce", "--array", "4", "--submit"],
        ))
        .output()
        .unwrap());
    let id = |what: &str| -> String {
        submitted
            .lines()
            .find_map(|l| l.strip_prefix(what))
            .unwrap_or_else(|| panic!("no {what:?} in {submitted}"))
            .trim()
            .to_owned()
    };
    let (array, report) = (id("array job "), id("report job "));
    // Meanwhile, the same batch by one local process.
    let reference = Command::new(env!("CARGO_BIN_EXE_swarm-hh"))
        .args(with(&local, &["reproduce"]))
        .output()
        .unwrap();
    ok(reference);
    wait_for_job(&report, Duration::from_secs(600));
    let elapsed = started.elapsed();
    let slurm = dir.join("slurm");
    let report_log = std::fs::read_to_string(slurm.join(format!("report-{report}.log")))
        .unwrap_or_else(|e| panic!("the report job's log: {e}"));
    // 4 layouts × (3 selector arms × 4 runs + 5 behaviours × 2 runs) = 88 runs, all from the array.
    assert!(
        report_log.contains("88 runs (88 resumed)"),
        "the report job ran after every task and ran nothing itself: {report_log}"
    );
    for k in 1..=4 {
        let log = std::fs::read_to_string(slurm.join(format!("task-{array}_{k}.log"))).unwrap();
        assert!(
            log.contains(&format!("shard {k}/4: 22 runs")),
            "task {k}: {log}"
        );
    }
    assert!(
        std::fs::read(dir.join("reproduce.json")).unwrap()
            == std::fs::read(local.join("reproduce.json")).unwrap(),
        "reproduce.json of the job array differs from the local one"
    );
    eprintln!("job array of 4 and its report job: {elapsed:.1?} from submission to report");
    for d in [local, dir] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
#[ignore = "needs a running Slurm and R + irace: ./scripts/test.sh installs them and starts a one-node Slurm"]
fn tune_slurm_makes_an_experiment_a_job_whose_cost_the_evaluator_reads() {
    require_slurm();
    let out = fresh_dir("tune-slurm");
    let fixed = ["--robots", "2", "--iterations", "2", "--interval-s", "3"];
    // A whole race waits minutes for job turnaround (docs/cluster.md), so this meets irace's
    // contract one experiment at a time: irace refuses a budget of 10 for this space, after
    // `tune --slurm` has written the files a race on Slurm runs with.
    let mut args = vec![
        "tune",
        "--slurm",
        "--budget",
        "10",
        "--instances-per-layout",
        "2",
    ];
    args.extend(fixed);
    args.extend(["--out", out.to_str().unwrap()]);
    let o = swarm_hh(&args);
    assert!(
        text(&o.stderr).contains("Insufficient budget"),
        "{}",
        text(&o.stderr)
    );
    let scenario = std::fs::read_to_string(out.join("scenario.txt")).unwrap();
    assert!(scenario.contains("batchmode = \"slurm\"\n"), "{scenario}");
    // As irace runs an experiment in batch mode: the runner prints only the job's id ...
    let experiment = ["4", "2", "77", "gaps:9000000001"];
    let submitted = Command::new(out.join("slurm-target-runner"))
        .args(experiment)
        .args(TABLE_1)
        .current_dir(&out)
        .output()
        .unwrap();
    let job = ok(submitted).trim().to_owned();
    assert!(
        job.bytes().all(|b| b.is_ascii_digit()) && !job.is_empty(),
        "{job:?}"
    );
    // ... irace waits for the job to leave the queue, and the evaluator reads its cost.
    wait_for_job(&job, Duration::from_secs(120));
    let evaluated = Command::new(out.join("target-evaluator"))
        .args(experiment)
        .args(["1", "4"])
        .current_dir(&out)
        .output()
        .unwrap();
    let cost = ok(evaluated);
    let mut local = vec!["tune", "eval"];
    local.extend(fixed);
    local.extend(experiment);
    local.extend(TABLE_1);
    let expected = ok(swarm_hh(&local));
    assert_eq!(cost.trim(), expected.lines().last().unwrap().trim());
    assert!(cost.trim().parse::<f64>().unwrap() < 0.0, "{cost}");
    std::fs::remove_dir_all(&out).unwrap();
}
