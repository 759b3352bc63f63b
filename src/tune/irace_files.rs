//! The files irace reads, generated from [`SPACE`]: the parameter file, the instance list, the
//! initial configuration (Table 1), the scenario file and the target runner script.

use std::fmt::Write as _;
use std::path::Path;

use super::instances::Instance;
use super::space::{Configuration, Domain, SPACE};

/// File names inside the output folder.
pub const PARAMETERS: &str = "parameters.txt";
pub const INSTANCES: &str = "instances.txt";
pub const CONFIGURATIONS: &str = "configurations.txt";
pub const SCENARIO: &str = "scenario.txt";
pub const TARGET_RUNNER: &str = "target-runner";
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
    pub parallel: u32,
    pub seed: u64,
}

/// irace's scenario file; paths are relative to the output folder, where irace runs.
pub fn scenario_file(settings: &RaceSettings, command: &str) -> String {
    format!(
        "## irace scenario, written by `swarm-hh tune`:\n## {command}\n\
         parameterFile = \"{PARAMETERS}\"\n\
         trainInstancesDir = \"\"\n\
         trainInstancesFile = \"{INSTANCES}\"\n\
         configurationsFile = \"{CONFIGURATIONS}\"\n\
         targetRunner = \"./{TARGET_RUNNER}\"\n\
         execDir = \".\"\n\
         logFile = \"{LOG_FILE}\"\n\
         maxExperiments = {}\n\
         ## An evaluation is a pure function of its configuration and instance.\n\
         deterministic = 1\n\
         parallel = {}\n\
         seed = {}\n\
         digits = 4\n",
        settings.budget, settings.parallel, settings.seed
    )
}

/// The target runner: a shell script that hands irace's arguments to `swarm-hh tune eval`
/// with the race's fixed settings (robots, intervals).
pub fn target_runner(binary: &Path, fixed_args: &[String]) -> String {
    let mut words = vec![shell_quote(&binary.to_string_lossy()), "tune eval".into()];
    words.extend(fixed_args.iter().map(|a| shell_quote(a)));
    format!(
        "#!/bin/sh\n\
         # irace's target runner, written by `swarm-hh tune`. irace calls it as\n\
         #   target-runner CONFIG_ID INSTANCE_ID SEED INSTANCE PARAMS...\n\
         # and reads the cost (the negated total area cleaned) from its last line.\n\
         exec {} \"$@\"\n",
        words.join(" ")
    )
}

/// `s` in single quotes, safe for sh.
fn shell_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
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
