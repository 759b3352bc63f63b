//! The job scripts `slurm` writes into `<out>/slurm/`: the array (task K runs shard K/N of the
//! batch), the report job (the same command without `--shard`, once every task succeeded),
//! and `submit.sh`, which submits the two with the dependency between them.

use std::path::PathBuf;

use crate::shell::quote;

/// The folder under the batch's output folder that holds the scripts and the jobs' logs.
pub const SLURM_DIR: &str = "slurm";
pub const ARRAY_SCRIPT: &str = "array.sh";
pub const REPORT_SCRIPT: &str = "report.sh";
pub const SUBMIT_SCRIPT: &str = "submit.sh";

/// What the scripts run, and where.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The subcommand every job runs: `reproduce` or `rendezvous`.
    pub command: &'static str,
    /// The batch's flags, as given (relative paths resolve in `workdir`).
    pub flags: Vec<String>,
    /// The `swarm-hh` binary, absolute: every node must see it at this path.
    pub binary: PathBuf,
    /// The jobs' working folder: where `slurm` was run.
    pub workdir: PathBuf,
    /// `<out>/slurm`, absolute.
    pub dir: PathBuf,
    pub tasks: u32,
    pub partition: Option<String>,
    pub time: Option<String>,
    pub cpus_per_task: u32,
    /// The command line that wrote the scripts, for their headers.
    pub origin: String,
}

impl Plan {
    /// The job array: task K runs `--shard K/N`, its log `task-<array job>_<K>.log`.
    pub fn array_script(&self) -> String {
        let directives = [
            format!("--array=1-{}", self.tasks),
            format!("--cpus-per-task={}", self.cpus_per_task),
            format!("--output={}", self.log("task-%A_%a.log")),
        ];
        let shard = format!("--shard \"$SLURM_ARRAY_TASK_ID/{}\"", self.tasks);
        self.script(
            &format!(
                "Array task K runs shard K/{} of the batch into its output folder. Submitted again,\n\
                 # the array resumes: each task runs only what its shard still misses.",
                self.tasks
            ),
            "",
            &directives,
            &shard,
        )
    }

    /// The report job: the batch without `--shard`, which runs only what is missing (nothing,
    /// once every task has succeeded) and writes the report; its log `report-<job>.log`.
    pub fn report_script(&self) -> String {
        let directives = [format!("--output={}", self.log("report-%j.log"))];
        self.script(
            "The report, once every array task has succeeded (submit.sh makes it wait with\n\
             # --dependency=afterok): it runs what is still missing, then writes the report.",
            "-report",
            &directives,
            "",
        )
    }

    /// Submits the array, then the report job to start when every array task has succeeded,
    /// and prints both job ids.
    pub fn submit_script(&self) -> String {
        let array = quote(&self.dir.join(ARRAY_SCRIPT).to_string_lossy());
        let report = quote(&self.dir.join(REPORT_SCRIPT).to_string_lossy());
        format!(
            "#!/bin/sh\n\
             # Submits {ARRAY_SCRIPT}, then {REPORT_SCRIPT} to run once every array task has succeeded.\n\
             # Written by: {origin}\n\
             set -e\n\
             array=$(sbatch --parsable {array})\n\
             array=${{array%%;*}}\n\
             report=$(sbatch --parsable --dependency=afterok:\"$array\" {report})\n\
             echo \"array job $array\"\n\
             echo \"report job ${{report%%;*}}\"\n",
            origin = self.origin,
        )
    }

    /// Where a job's log goes: `<out>/slurm/<name>`.
    fn log(&self, name: &str) -> String {
        self.dir.join(name).to_string_lossy().into_owned()
    }

    /// A batch script: a header saying what it is, the `#SBATCH` lines, then the command.
    fn script(&self, what: &str, name_suffix: &str, directives: &[String], extra: &str) -> String {
        let mut lines = vec![
            format!("--job-name=swarm-hh-{}{name_suffix}", self.command),
            format!("--chdir={}", self.workdir.to_string_lossy()),
        ];
        lines.extend(directives.iter().cloned());
        lines.extend(self.partition.iter().map(|p| format!("--partition={p}")));
        lines.extend(self.time.iter().map(|t| format!("--time={t}")));
        let sbatch: String = lines.iter().map(|l| format!("#SBATCH {l}\n")).collect();
        let mut words = vec![
            quote(&self.binary.to_string_lossy()),
            self.command.to_owned(),
        ];
        words.extend(self.flags.iter().map(|f| quote(f)));
        if !extra.is_empty() {
            words.push(extra.to_owned());
        }
        format!(
            "#!/bin/sh\n\
             # swarm-hh {command} on Slurm, written by: {origin}\n\
             # {what}\n\
             {sbatch}\
             exec {}\n",
            words.join(" "),
            command = self.command,
            origin = self.origin,
        )
    }

    /// The three scripts with their file names.
    pub fn scripts(&self) -> [(&'static str, String); 3] {
        [
            (ARRAY_SCRIPT, self.array_script()),
            (REPORT_SCRIPT, self.report_script()),
            (SUBMIT_SCRIPT, self.submit_script()),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan() -> Plan {
        Plan {
            command: "reproduce",
            flags: vec![
                "--runs-scale".into(),
                "0.02".into(),
                "--out".into(),
                "o'x".into(),
            ],
            binary: "/opt/bin/swarm-hh".into(),
            workdir: "/home/me".into(),
            dir: "/home/me/o'x/slurm".into(),
            tasks: 4,
            partition: Some("short".into()),
            time: None,
            cpus_per_task: 2,
            origin: "swarm-hh slurm reproduce …".into(),
        }
    }

    #[test]
    fn task_k_runs_shard_k_of_n_and_the_report_runs_the_same_batch_without_one() {
        let p = plan();
        let array = p.array_script();
        for line in [
            "#SBATCH --array=1-4\n",
            "#SBATCH --cpus-per-task=2\n",
            "#SBATCH --chdir=/home/me\n",
            "#SBATCH --partition=short\n",
            "#SBATCH --output=/home/me/o'x/slurm/task-%A_%a.log\n",
            "exec '/opt/bin/swarm-hh' reproduce '--runs-scale' '0.02' '--out' 'o'\\''x' --shard \"$SLURM_ARRAY_TASK_ID/4\"\n",
        ] {
            assert!(array.contains(line), "{line}\n{array}");
        }
        assert!(!array.contains("--time"));
        let report = p.report_script();
        assert!(
            report.ends_with(
                "exec '/opt/bin/swarm-hh' reproduce '--runs-scale' '0.02' '--out' 'o'\\''x'\n"
            ),
            "{report}"
        );
        assert!(report.contains("#SBATCH --job-name=swarm-hh-reproduce-report\n"));
        assert!(!report.contains("--array") && !report.contains("--shard"));
        let submit = p.submit_script();
        assert!(
            submit.contains("--dependency=afterok:\"$array\" '/home/me/o'\\''x/slurm/report.sh'"),
            "{submit}"
        );
    }

    #[test]
    fn sbatch_reads_the_directives_before_the_first_command() {
        // sbatch stops reading #SBATCH lines at the first line that is not a comment.
        for script in [plan().array_script(), plan().report_script()] {
            let lines: Vec<&str> = script.lines().collect();
            let first_command = lines.iter().position(|l| !l.starts_with('#')).unwrap();
            let last_directive = lines
                .iter()
                .rposition(|l| l.starts_with("#SBATCH"))
                .unwrap();
            assert!(last_directive < first_command, "{script}");
        }
    }
}
