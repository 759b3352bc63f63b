//! What `slurm` itself takes — the array's size and the jobs' Slurm options — and how the
//! batch's own flags are told from them on the command line.

use clap::Args;

/// Slurm's default MaxArraySize is 1001: array indices 0 to 1000.
const MAX_TASKS: u32 = 1000;

#[derive(Debug, Args)]
pub struct JobArgs {
    /// Array tasks, one shard of the batch each (task K runs `--shard K/N`); at most 1000,
    /// Slurm's default MaxArraySize.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_TASKS)))]
    pub array: u32,
    /// The partition (queue) of every job, or a comma-separated list [default: the cluster's].
    #[arg(long, value_name = "P", value_parser = partition)]
    pub partition: Option<String>,
    /// Each job's time limit, in a form sbatch takes: MINUTES, MM:SS, HH:MM:SS, D-HH, D-HH:MM or
    /// D-HH:MM:SS [default: the partition's].
    #[arg(long, value_name = "T", value_parser = time_limit)]
    pub time: Option<String>,
    /// CPUs of each array task (its --jobs threads default to one per CPU it gets).
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub cpus_per_task: u32,
    /// Submit the array and the report job with sbatch and print their job ids (without it,
    /// submit them later with `sh DIR/slurm/submit.sh`).
    #[arg(long)]
    pub submit: bool,
}

/// The flags above, each with whether it takes a value.
const OWN_FLAGS: [(&str, bool); 5] = [
    ("--array", true),
    ("--partition", true),
    ("--time", true),
    ("--cpus-per-task", true),
    ("--submit", false),
];

/// `args` — what follows `slurm <command>` on a command line clap has accepted — without
/// `slurm`'s own flags: the batch's flags, as the user wrote them, for every task and the
/// report job. Once clap has accepted the line, a word spelling one of those flags is that
/// flag: the batch's flags take no value that starts with `--` except numbers.
pub fn batch_flags(args: &[String]) -> Vec<String> {
    let mut kept = Vec::new();
    let mut words = args.iter();
    while let Some(word) = words.next() {
        let own = OWN_FLAGS.iter().find(|(flag, _)| {
            word == flag
                || word
                    .strip_prefix(flag)
                    .is_some_and(|rest| rest.starts_with('='))
        });
        match own {
            Some(&(flag, true)) if word == flag => {
                words.next();
            }
            Some(_) => {}
            None => kept.push(word.clone()),
        }
    }
    kept
}

/// A partition name, or a comma-separated list of them.
fn partition(s: &str) -> Result<String, String> {
    let name = |p: &str| {
        !p.is_empty()
            && p.chars()
                .all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c))
    };
    if s.split(',').all(name) {
        Ok(s.to_owned())
    } else {
        Err("expected a partition name (letters, digits, _ - .), or a comma-separated list".into())
    }
}

/// A time limit in one of the forms sbatch takes.
fn time_limit(s: &str) -> Result<String, String> {
    let digits = |t: &str| !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit());
    let (days, clock) = match s.split_once('-') {
        Some((days, clock)) => (Some(days), clock),
        None => (None, s),
    };
    let parts: Vec<&str> = clock.split(':').collect();
    let ok = days.is_none_or(digits) && parts.len() <= 3 && parts.iter().all(|p| digits(p));
    if ok || ["infinite", "unlimited"].contains(&s.to_ascii_lowercase().as_str()) {
        Ok(s.to_owned())
    } else {
        Err(
            "expected a Slurm time limit: MINUTES, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS"
                .into(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(line: &str) -> Vec<String> {
        line.split(' ').map(str::to_owned).collect()
    }

    #[test]
    fn the_batch_keeps_its_flags_and_slurm_takes_its_own_in_either_spelling() {
        let line = "--runs-scale 0.02 --array 4 --out=o --partition=short --time 10 --submit \
                    --jobs 2 --cpus-per-task 2 --robots 3";
        assert_eq!(
            batch_flags(&words(line)),
            words("--runs-scale 0.02 --out=o --jobs 2 --robots 3")
        );
        assert_eq!(batch_flags(&words("--arrays 3")), words("--arrays 3"));
    }

    #[test]
    fn time_limits_take_sbatchs_forms_and_partitions_plain_names() {
        for good in [
            "30",
            "30:00",
            "2:30:00",
            "1-12",
            "1-12:30",
            "1-12:30:00",
            "UNLIMITED",
        ] {
            assert_eq!(time_limit(good).as_deref(), Ok(good));
        }
        for bad in [
            "",
            "1h",
            "1:2:3:4",
            "-5",
            "1-",
            "10 min",
            "1-2-3",
            "5\n#SBATCH",
        ] {
            assert!(time_limit(bad).is_err(), "{bad:?}");
        }
        assert!(partition("short,long").is_ok());
        for bad in ["", "a b", "a,", "q\n#SBATCH --x", "a;rm"] {
            assert!(partition(bad).is_err(), "{bad:?}");
        }
    }
}
