//! The files irace reads, generated from [`SPACE`]: the parameter file, the instance list, the
//! initial configuration (Table 1), the scenario file and the target runner script.

use std::fmt::Write as _;
use std::path::Path;

use super::instances::Instance;
use super::space::{Configuration, Domain, SPACE};
use crate::shell::quote;

/// File names inside the output folder.
pub const PARAMETERS: &str = "parameters.txt";
pub const INSTANCES: &str = "instances.txt";
pub const CONFIGURATIONS: &str = "configurations.txt";
pub const SCENARIO: &str = "scenario.txt";
pub const TARGET_RUNNER: &str = "target-runner";
/// With `--slurm`: the target runner irace calls in its batch mode for Slurm, which submits
/// [`TARGET_RUNNER`] as a job, and the evaluator that reads the job's cost.
pub const SLURM_TARGET_RUNNER: &str = "slurm-target-runner";
pub const TARGET_EVALUATOR: &str = "target-evaluator";
/// With `--slurm`: the folder of the experiments' job output (`<config>-<instance>-<seed>.out`
/// and `.err`).
pub const EVALUATIONS_DIR: &str = "evaluations";
/// irace's own results (R data), written as it races; also its recovery state.
pub const LOG_FILE: &str = "irace.Rdata";

/// irace's parameter file: `name "--name=" type (range) [| condition]`, one line per
/// parameter, each with its meaning as a comment.
pub fn parameter_file() -> String {
    let mut text = String::from("# irace parameter file, written by `swarm-hh tune`.\n");
    for p in &SPACE {
        let (kind, range) = match p.domain {
            Domain::Real { lo, hi, log, .. } => {
                (if log { "r,log" } else { "r" }, format!("({lo:?}, {hi:?})"))
            }
            Domain::Integer { lo, hi, .. } => ("i", format!("({lo}, {hi})")),
            Domain::Choice { options, .. } => {
                let quoted: Vec<String> = options.iter().map(|o| format!("\"{o}\"")).collect();
                ("c", format!("({})", quoted.join(", ")))
            }
        };
        let condition = p
            .condition
            .map(|(on, when)| format!(" | {on} == \"{when}\""))
            .unwrap_or_default();
        let _ = writeln!(
            text,
            "# {}\n{:<13}\"--{}=\" {kind:<5} {range}{condition}",
            p.doc, p.name, p.name
        );
    }
    text
}

/// The instance list, one `LAYOUT:SEED` per line.
pub fn instance_file(instances: &[Instance]) -> String {
    instances.iter().map(|i| format!("{i}\n")).collect()
}

/// irace's table of initial configurations: a header of names, then one row per
/// configuration (`NA` for an inactive parameter).
pub fn configurations_file(configurations: &[Configuration]) -> String {
    let header: Vec<&str> = SPACE.iter().map(|p| p.name).collect();
    let mut text = header.join(" ") + "\n";
    for config in configurations {
        let row: Vec<String> = SPACE
            .iter()
            .map(|p| {
                config
                    .get(p.name)
                    .map_or("NA".into(), |v| format!("\"{v}\""))
            })
            .collect();
        text += &(row.join(" ") + "\n");
    }
    text
}

/// What the scenario file fixes.
#[derive(Clone, Debug, PartialEq)]
pub struct RaceSettings {
    /// irace's maxExperiments.
    pub budget: u32,
    /// Experiments at once: processes, or with `slurm` the jobs submitted at once.
    pub parallel: u32,
    pub seed: u64,
    /// Every experiment a Slurm job (irace's `batchmode = "slurm"`).
    pub slurm: bool,
}

/// irace's scenario file; paths are relative to the output folder, where irace runs.
pub fn scenario_file(settings: &RaceSettings, command: &str) -> String {
    format!(
        "## irace scenario, written by `swarm-hh tune`:\n## {command}\n\
         parameterFile = \"{PARAMETERS}\"\n\
         trainInstancesDir = \"\"\n\
         trainInstancesFile = \"{INSTANCES}\"\n\
         configurationsFile = \"{CONFIGURATIONS}\"\n\
         {runner}\
         execDir = \".\"\n\
         logFile = \"{LOG_FILE}\"\n\
         maxExperiments = {}\n\
         ## An evaluation is a pure function of its configuration and instance.\n\
         deterministic = 1\n\
         parallel = {}\n\
         seed = {}\n\
         digits = 4\n",
        settings.budget,
        settings.parallel,
        settings.seed,
        runner = if settings.slurm {
            format!(
                "## Every experiment a Slurm job: the runner submits it and prints its job id, irace\n\
                 ## waits for the job (squeue) and reads its cost with the evaluator.\n\
                 batchmode = \"slurm\"\n\
                 targetRunner = \"./{SLURM_TARGET_RUNNER}\"\n\
                 targetEvaluator = \"./{TARGET_EVALUATOR}\"\n"
            )
        } else {
            format!("targetRunner = \"./{TARGET_RUNNER}\"\n")
        },
    )
}

/// The target runner: a shell script that hands irace's arguments to `swarm-hh tune eval`
/// with the race's fixed settings (robots, intervals).
pub fn target_runner(binary: &Path, fixed_args: &[String]) -> String {
    let mut words = vec![quote(&binary.to_string_lossy()), "tune eval".into()];
    words.extend(fixed_args.iter().map(|a| quote(a)));
    format!(
        "#!/bin/sh\n\
         # irace's target runner, written by `swarm-hh tune`. irace calls it as\n\
         #   target-runner CONFIG_ID INSTANCE_ID SEED INSTANCE PARAMS...\n\
         # and reads the cost (the negated total area cleaned) from its last line.\n\
         exec {} \"$@\"\n",
        words.join(" ")
    )
}

/// irace's target runner in batch mode for Slurm: submits [`TARGET_RUNNER`] with irace's
/// arguments as a job whose output goes to [`EVALUATIONS_DIR`], and prints only the job id.
/// sbatch takes the partition, time limit and account from its environment
/// (`SBATCH_PARTITION`, `SBATCH_TIMELIMIT`, `SBATCH_ACCOUNT`).
pub fn slurm_target_runner() -> String {
    format!(
        "#!/bin/sh\n\
         # irace's target runner in its batch mode for Slurm, written by `swarm-hh tune --slurm`.\n\
         # irace calls it as\n\
         #   {SLURM_TARGET_RUNNER} CONFIG_ID INSTANCE_ID SEED INSTANCE PARAMS...\n\
         # It submits the experiment ({TARGET_RUNNER}) as a job and prints only its job id.\n\
         mkdir -p {EVALUATIONS_DIR} || exit 1\n\
         out=\"{EVALUATIONS_DIR}/$1-$2-$3\"\n\
         job=$(sbatch --parsable --job-name=swarm-hh-tune --output=\"$out.out\" --error=\"$out.err\" \\\n\
         \x20   ./{TARGET_RUNNER} \"$@\") || exit 1\n\
         echo \"${{job%%;*}}\"\n"
    )
}

/// irace's target evaluator in batch mode: prints the cost the experiment's job printed last,
/// or fails with the job's last error line.
pub fn target_evaluator() -> String {
    format!(
        "#!/bin/sh\n\
         # irace's target evaluator, written by `swarm-hh tune --slurm`. irace calls it as\n\
         #   {TARGET_EVALUATOR} CONFIG_ID INSTANCE_ID SEED INSTANCE NUM_CONFIGS ALL_CONFIG_IDS\n\
         # once the experiment's job has left the queue, and reads the cost from its last line.\n\
         out=\"{EVALUATIONS_DIR}/$1-$2-$3\"\n\
         cost=$(tail -n 1 \"$out.out\" 2>/dev/null)\n\
         if [ -z \"$cost\" ]; then\n\
         \x20   echo \"configuration $1 on instance $2: the job left no cost in $out.out: $(tail -n 1 \"$out.err\" 2>/dev/null)\" >&2\n\
         \x20   exit 1\n\
         fi\n\
         echo \"$cost\"\n"
    )
}

#[cfg(test)]
pub(crate) mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::tune::space::tests::any_configuration;
    use crate::tune::space::{Parameter, Value, parameter};

    /// One line of a parameter file, read back.
    #[derive(Debug, PartialEq)]
    struct Line {
        name: String,
        switch: String,
        kind: String,
        range: Vec<String>,
        condition: Option<(String, String)>,
    }

    fn parse_line(line: &str) -> Line {
        let (main, condition) = match line.split_once(" | ") {
            Some((m, c)) => {
                let (on, when) = c.split_once(" == ").unwrap();
                (m, Some((on.to_owned(), when.trim_matches('"').to_owned())))
            }
            None => (line, None),
        };
        let (name, rest) = main.split_once(' ').unwrap();
        let rest = rest.trim_start();
        let (switch, rest) = rest[1..].split_once('"').unwrap();
        let (kind, range) = rest.trim().split_once(' ').unwrap();
        let range = range.trim().trim_start_matches('(').trim_end_matches(')');
        Line {
            name: name.to_owned(),
            switch: switch.to_owned(),
            kind: kind.to_owned(),
            range: range
                .split(", ")
                .map(|s| s.trim_matches('"').to_owned())
                .collect(),
            condition,
        }
    }

    fn parsed_lines() -> Vec<Line> {
        parameter_file()
            .lines()
            .filter(|l| !l.starts_with('#'))
            .map(parse_line)
            .collect()
    }

    #[test]
    fn the_parameter_file_states_every_parameter_of_the_space() {
        let lines = parsed_lines();
        assert_eq!(lines.len(), SPACE.len());
        for (line, p) in lines.iter().zip(&SPACE) {
            assert_eq!(line.name, p.name);
            assert_eq!(line.switch, format!("--{}=", p.name));
            match p.domain {
                Domain::Real { lo, hi, log, .. } => {
                    assert_eq!(line.kind, if log { "r,log" } else { "r" });
                    assert_eq!(p.parse(&line.range[0]), Ok(Value::Real(lo)));
                    assert_eq!(p.parse(&line.range[1]), Ok(Value::Real(hi)));
                }
                Domain::Integer { lo, hi, .. } => {
                    assert_eq!(line.kind, "i");
                    assert_eq!(p.parse(&line.range[0]), Ok(Value::Integer(lo)));
                    assert_eq!(p.parse(&line.range[1]), Ok(Value::Integer(hi)));
                }
                Domain::Choice { options, .. } => {
                    assert_eq!(line.kind, "c");
                    assert_eq!(line.range, options);
                }
            }
            let condition = p.condition.map(|(a, b)| (a.to_owned(), b.to_owned()));
            assert_eq!(line.condition, condition);
        }
    }

    /// What irace passes for `config`: each active parameter's switch from the parameter
    /// file, followed by its value.
    fn irace_args(config: &Configuration) -> Vec<String> {
        parsed_lines()
            .iter()
            .filter_map(|line| {
                let p: &Parameter = parameter(&line.name).unwrap();
                config.get(p.name).map(|v| format!("{}{v}", line.switch))
            })
            .collect()
    }

    #[test]
    fn the_initial_configuration_row_holds_every_value() {
        let table1 = Configuration::read(&crate::tune::table1_scenario()).unwrap();
        let text = configurations_file(std::slice::from_ref(&table1));
        let mut rows = text.lines().map(|l| l.split(' ').collect::<Vec<_>>());
        let header = rows.next().unwrap();
        let row = rows.next().unwrap();
        let pairs = header
            .iter()
            .zip(&row)
            .map(|(&n, v)| Ok((n, v.trim_matches('"'))));
        assert_eq!(Configuration::from_pairs(pairs), Ok(table1));
    }

    proptest! {
        #[test]
        fn parameter_file_switches_round_trip(config in any_configuration()) {
            prop_assert_eq!(Configuration::from_args(&irace_args(&config)), Ok(config));
        }
    }

    /// Runs `script` (text) as `name` in `dir` with `args`, a fake `sbatch` first on PATH.
    fn run_script(dir: &Path, name: &str, script: &str, args: &[&str]) -> std::process::Output {
        let path = dir.join(name);
        std::fs::write(&path, script).unwrap();
        crate::shell::make_executable(&path).unwrap();
        let path_var = format!(
            "{}:{}",
            dir.display(),
            std::env::var("PATH").unwrap_or_default()
        );
        std::process::Command::new(&path)
            .args(args)
            .current_dir(dir)
            .env("PATH", path_var)
            .output()
            .unwrap()
    }

    #[test]
    fn in_slurm_batch_mode_the_runner_prints_the_job_id_and_the_evaluator_the_cost() {
        let dir = tempfile::tempdir().unwrap();
        // sbatch as a cluster with several clusters answers --parsable: `id;cluster`. This one
        // also records what it was asked to run.
        let fake = "#!/bin/sh\necho \"$@\" > sbatch-args\necho '4242;main'\n";
        run_script(dir.path(), "sbatch", fake, &[]);
        let args = ["7", "3", "123", "gaps:9000000002", "--theta=0.5"];
        let o = run_script(
            dir.path(),
            SLURM_TARGET_RUNNER,
            &slurm_target_runner(),
            &args,
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert_eq!(
            String::from_utf8_lossy(&o.stdout),
            "4242\n",
            "only the job id"
        );
        let asked = std::fs::read_to_string(dir.path().join("sbatch-args")).unwrap();
        assert!(
            asked.contains("--output=evaluations/7-3-123.out")
                && asked.ends_with("./target-runner 7 3 123 gaps:9000000002 --theta=0.5\n"),
            "{asked}"
        );
        let evaluate =
            |args: &[&str]| run_script(dir.path(), TARGET_EVALUATOR, &target_evaluator(), args);
        let out = dir.path().join(EVALUATIONS_DIR);
        std::fs::write(out.join("7-3-123.out"), "a progress line\n-12.5\n").unwrap();
        let o = evaluate(&["7", "3", "123", "gaps:9000000002", "1", "7"]);
        assert_eq!(String::from_utf8_lossy(&o.stdout), "-12.5\n");
        std::fs::write(out.join("8-3-123.err"), "error: robots = 0 is invalid\n").unwrap();
        let o = evaluate(&["8", "3", "123", "gaps:9000000002", "1", "8"]);
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("no cost") && err.contains("robots = 0"),
            "{err}"
        );
    }

    #[test]
    fn only_a_slurm_race_names_the_batch_mode_and_the_evaluator() {
        let mut settings = RaceSettings {
            budget: 300,
            parallel: 50,
            seed: 1,
            slurm: false,
        };
        let local = scenario_file(&settings, "swarm-hh tune");
        assert!(local.contains("targetRunner = \"./target-runner\"\n"));
        assert!(!local.contains("batchmode") && !local.contains("targetEvaluator"));
        settings.slurm = true;
        let slurm = scenario_file(&settings, "swarm-hh tune --slurm");
        for line in [
            "batchmode = \"slurm\"\n",
            "targetRunner = \"./slurm-target-runner\"\n",
            "targetEvaluator = \"./target-evaluator\"\n",
            "parallel = 50\n",
        ] {
            assert!(slurm.contains(line), "{line}: {slurm}");
        }
    }

    #[test]
    fn the_target_runner_quotes_its_arguments() {
        let text = target_runner(
            Path::new("/a b/swarm-hh"),
            &["--robots".into(), "it's".into()],
        );
        assert!(text.starts_with("#!/bin/sh\n"));
        assert!(text.contains("exec '/a b/swarm-hh' tune eval '--robots' 'it'\\''s' \"$@\"\n"));
    }
}
