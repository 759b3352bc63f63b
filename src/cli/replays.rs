//! `--trace-runs N` of `reproduce` and `rendezvous --runs`: the first N runs of the learning
//! arm on each layout are run again with a trace (one seed gives the same run, bit for bit, and
//! the trace only watches, so each is the run the report counts), each is replayed in
//! `traces/<name>/replay.html`, and REPORT.md gets a section linking the replays. A replay
//! already in the folder is kept, so a resumed batch does not make it again.

use std::fmt::Write as _;
use std::path::Path;

use hh_experiment::store::write_atomic;
use hh_swarm::run::trace::TraceTo;

use super::CliError;
use super::trace_file::{self, DEFAULT_EVERY_TICKS};

/// The folder under a batch's output folder that holds the replays.
pub const TRACES_DIR: &str = "traces";

/// A run that streams its trace where it is told.
pub type TracedRun<'a> = Box<dyn FnOnce(TraceTo<'_>) -> Result<(), CliError> + 'a>;

/// One run to replay: its folder name, a caption for the report, and the run itself.
pub struct Replay<'a> {
    pub name: String,
    pub caption: String,
    pub run: TracedRun<'a>,
}

/// Makes the replays missing under `out/traces/` and appends their links to `out/REPORT.md`.
pub fn write(out: &Path, replays: Vec<Replay<'_>>) -> Result<(), CliError> {
    if replays.is_empty() {
        return Ok(());
    }
    let mut section = String::from(
        "\n## Replays\n\nTraced runs, each one HTML page that replays it in the browser \
         (`swarm-hh view` made them; open them from disk):\n\n",
    );
    for replay in replays {
        let dir = out.join(TRACES_DIR).join(&replay.name);
        let page = dir.join("replay.html");
        if !page.exists() {
            trace_file::traced(&dir, DEFAULT_EVERY_TICKS, replay.run, Err)?;
            let html = super::view::render(&dir)?;
            write_atomic(&page, html.as_bytes()).map_err(CliError::io(&page))?;
        }
        let _ = writeln!(
            section,
            "- [{name}]({TRACES_DIR}/{name}/replay.html): {}",
            replay.caption,
            name = replay.name
        );
    }
    let report = out.join("REPORT.md");
    let mut text = std::fs::read_to_string(&report).map_err(CliError::io(&report))?;
    text.push_str(&section);
    write_atomic(&report, text.as_bytes()).map_err(CliError::io(&report))
}
