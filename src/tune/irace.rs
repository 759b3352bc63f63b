//! Driving the real irace (the R package, López-Ibáñez et al.) through `Rscript`: checking that
//! it is installed, starting or resuming a race in the output folder, and exporting what it
//! found from its R data file as CSV.

use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use super::TuneError;
use super::irace_files::{LOG_FILE, SCENARIO};

/// How to get irace, for the error that says it is missing.
pub const INSTALL_HINT: &str = "apt-get install r-cran-irace";
/// irace's console output, kept in the output folder.
pub const CONSOLE_LOG: &str = "irace.log";
/// A copy of the interrupted race's log file that irace resumes from (irace wants the two to
/// differ).
const RECOVERY_FILE: &str = "irace-recovery.Rdata";

/// Fails with [`TuneError::IraceMissing`] unless `Rscript` runs and loads irace.
pub fn check_installed() -> Result<(), TuneError> {
    let loaded = Command::new("Rscript")
        .args(["-e", "suppressPackageStartupMessages(library(irace))"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if loaded {
        Ok(())
    } else {
        Err(TuneError::IraceMissing)
    }
}

/// Where a race in a folder stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RaceState {
    /// No race yet.
    New,
    /// Interrupted: resume from irace's recovery state.
    Interrupted,
    /// Finished: nothing left to run.
    Complete,
}

/// Reads the state irace saved in `dir`.
pub fn state(dir: &Path) -> Result<RaceState, TuneError> {
    if !dir.join(LOG_FILE).exists() {
        return Ok(RaceState::New);
    }
    let script = format!(
        "load('{LOG_FILE}'); s <- iraceResults$state$completed; \
         cat(if (is.null(s) || identical(s, 'Incomplete')) 'interrupted' else 'complete')"
    );
    let out = rscript(dir, &script)?;
    Ok(if out.trim() == "complete" {
        RaceState::Complete
    } else {
        RaceState::Interrupted
    })
}

/// Runs irace in `dir` on its scenario file (resuming an interrupted race), with its console
/// output in `irace.log`; `on_line` sees every line as it comes.
pub fn race(dir: &Path, resume: bool, mut on_line: impl FnMut(&str)) -> Result<(), TuneError> {
    let mut args = vec!["--scenario".to_owned(), SCENARIO.to_owned()];
    if resume {
        let recovery = dir.join(RECOVERY_FILE);
        std::fs::copy(dir.join(LOG_FILE), &recovery).map_err(io(&recovery))?;
        args.extend(["--recovery-file".to_owned(), RECOVERY_FILE.to_owned()]);
    }
    let log_path = dir.join(CONSOLE_LOG);
    let mut log = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&log_path)
        .map_err(io(&log_path))?;
    let mut child = Command::new("Rscript")
        .args(["-e", "irace::irace.cmdline()"])
        .args(&args)
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|_| TuneError::IraceMissing)?;
    let stderr = child.stderr.take().map(|mut e| {
        std::thread::spawn(move || {
            let mut text = String::new();
            let _ = e.read_to_string(&mut text);
            text
        })
    });
    if let Some(stdout) = child.stdout.take() {
        for line in BufReader::new(stdout).lines() {
            let line = line.map_err(io(&log_path))?;
            writeln!(log, "{line}").map_err(io(&log_path))?;
            on_line(&line);
        }
    }
    let status = child.wait().map_err(io(&log_path))?;
    let errors = stderr.and_then(|t| t.join().ok()).unwrap_or_default();
    log.write_all(errors.as_bytes()).map_err(io(&log_path))?;
    if status.success() {
        Ok(())
    } else {
        let last = last_error(&errors);
        Err(TuneError::Irace {
            log: log_path,
            message: last,
        })
    }
}

/// CSV files exported from irace's R data: every experiment in order, every configuration,
/// and the elites of every iteration.
pub const EXPERIMENTS_CSV: &str = "race-experiments.csv";
pub const CONFIGURATIONS_CSV: &str = "race-configurations.csv";
pub const ELITES_CSV: &str = "race-elites.csv";

/// Exports the race's data from `irace.Rdata` into the three CSV files.
pub fn export(dir: &Path) -> Result<(), TuneError> {
    let script = format!(
        r#"load('{LOG_FILE}'); r <- iraceResults
log <- as.data.frame(r$experimentLog)
cost <- r$experiments[cbind(as.character(log$instance), as.character(log$configuration))]
# log$instance indexes irace's (shuffled) instance list, whose `instance` column indexes the
# instance file's lines.
named <- r$scenario$instances[r$state$.irace$instancesList$instance[log$instance]]
write.csv(data.frame(iteration = log$iteration, instance = named,
  configuration = log$configuration, cost = cost), '{EXPERIMENTS_CSV}', row.names = FALSE)
conf <- r$allConfigurations[, c('.ID.', r$parameters$names)]
write.csv(conf, '{CONFIGURATIONS_CSV}', row.names = FALSE, na = 'NA')
el <- r$allElites
write.csv(data.frame(iteration = rep(seq_along(el), lengths(el)),
  rank = unlist(lapply(el, seq_along)), configuration = unlist(el)),
  '{ELITES_CSV}', row.names = FALSE)"#
    );
    rscript(dir, &script).map(|_| ())
}

/// Runs an R snippet in `dir`; its stdout, or an error with its last message.
fn rscript(dir: &Path, script: &str) -> Result<String, TuneError> {
    let out = Command::new("Rscript")
        .args(["-e", script])
        .current_dir(dir)
        .output()
        .map_err(|_| TuneError::IraceMissing)?;
    if out.status.success() {
        Ok(String::from_utf8_lossy(&out.stdout).into_owned())
    } else {
        Err(TuneError::Rscript(last_error(&String::from_utf8_lossy(
            &out.stderr,
        ))))
    }
}

/// R's error message in `stderr`: its last line that starts with `Error`, or its last line.
fn last_error(stderr: &str) -> String {
    let lines = || {
        stderr
            .lines()
            .rev()
            .map(str::trim)
            .filter(|l| !l.is_empty())
    };
    lines()
        .find(|l| l.starts_with("Error"))
        .or_else(|| lines().next())
        .unwrap_or("no message")
        .to_owned()
}

/// Follows irace's console output to count the experiments done: each iteration's header
/// states `experimentsUsedSoFar`, and its race table's "Exp so far" column counts within it.
#[derive(Debug, Default)]
pub struct ExperimentCounter {
    before_this_race: u64,
}

impl ExperimentCounter {
    /// The experiments done so far, if `line` tells.
    pub fn line(&mut self, line: &str) -> Option<u64> {
        if let Some(n) = line.strip_prefix("# experimentsUsedSoFar:") {
            self.before_this_race = n.trim().parse().ok()?;
            return Some(self.before_this_race);
        }
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        // |x|  Instance|  Alive|  Best|  Mean best| Exp so far|  W time| ...
        if cells.len() < 8 || !cells[0].is_empty() {
            return None;
        }
        let in_race: u64 = cells[6].parse().ok()?;
        Some(self.before_this_race + in_race)
    }
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> TuneError + '_ {
    move |source| TuneError::Io {
        path: PathBuf::from(path),
        source,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_console_output_counts_the_experiments() {
        let mut count = ExperimentCounter::default();
        let row = "|x|          7|          5|          3|   -12.3456|         38|00:00:02|+0.20|0.40|0.1234|";
        assert_eq!(count.line(row), Some(38));
        assert_eq!(count.line("# experimentsUsedSoFar: 60"), Some(60));
        assert_eq!(count.line(row), Some(98));
        assert_eq!(count.line("# Iteration: 1"), None);
        assert_eq!(count.line("+-+-----+"), None);
    }
}
