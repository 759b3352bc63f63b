//! The run trace: what a replay viewer needs to show a run, as JSON Lines streamed to disk while
//! the run goes (memory stays flat in the run's length). The format is specified for readers in
//! `docs/trace-format.md`; in short, every line is one object whose `kind` says what it is:
//!
//! ```text
//! {"kind":"header","format":"swarm-hh-trace","version":1,"domain":"cleaning",...,"facade":{...}}
//! {"kind":"frame","tick":0,"time_s":0.0,"lost":0,"robots":[[0,1.0,2.0,0.5,"sweeping"]],"links":[]}
//! {"kind":"grid","name":"dirt","iteration":0,"tick":0,...,"levels":"<base64>"}
//! {"kind":"fall","tick":312,"robot":3,"x":3.71,"y":2.05,"cause":"fell"}
//! {"kind":"iteration","iteration":1,"tick":1251,"chosen":"sweeping",...,"metric":0.93}
//! {"kind":"end","frames":7814,"iterations":50}
//! ```
//!
//! The header comes first, the end record last: a trace without it was cut short. Frames are
//! recorded on ticks that are multiples of the frame period, tick 0 (the start) included.

mod reader;
mod record;
mod writer;

pub use reader::{TraceError, TraceSummary, check_trace};
pub use record::{
    NO_CELL, TraceEnd, TraceFacade, TraceFall, TraceFrame, TraceGrid, TraceHeader, TraceIteration,
    TraceLine, TraceMetric, TraceRobot,
};
pub use writer::{RunLabel, TraceTo, TraceWriter};

/// The `format` every header carries.
pub const FORMAT: &str = "swarm-hh-trace";
/// The format version this build writes and reads.
pub const VERSION: u32 = 1;
