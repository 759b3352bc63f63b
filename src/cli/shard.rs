//! `--shard K/N` of `reproduce` and `rendezvous --runs`: a process runs only its share of the
//! batch's runs into the output folder, so that N processes — a Slurm job array, or any
//! processes on machines sharing the folder — run one batch at once. The same command without
//! `--shard` on the folder afterwards runs what is still missing (nothing, once every share is
//! in) and writes the report.

use std::path::Path;

use clap::Args;
use hh_experiment::shard::Shard;

#[derive(Debug, Args)]
pub struct ShardArgs {
    /// Run only share K of N of the batch's runs (1 ≤ K ≤ N; runs K, K+N, K+2N, … in batch
    /// order) into --out, and no report. Shares may run at once, on one machine or on many
    /// sharing the folder; a share run again resumes. Then run the same command without
    /// --shard for the report: it runs only what is missing.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<Shard>,
}

/// What a share prints when its runs are in.
pub fn done_line(shard: Shard, runs: usize, resumed: usize, out: &Path) -> String {
    format!(
        "shard {shard}: {runs} runs ({resumed} resumed) in {}; the report: the same command without --shard",
        out.display()
    )
}
