//! Checking a trace before anything shows it: a header of this format and version first, every
//! line a record, the end record last and in agreement with what came before.

use super::record::{TraceHeader, TraceLine};
use super::{FORMAT, VERSION};

/// Why a text is not a whole trace this build can read. Lines are 1-based.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TraceError {
    #[error("the trace is empty")]
    Empty,
    #[error("line 1 is not a {FORMAT} header: {0}")]
    NoHeader(String),
    #[error("trace format version {found}; this build reads version {VERSION}")]
    Version { found: u64 },
    #[error("line {line}: {message}")]
    BadLine { line: usize, message: String },
    #[error("truncated after line {lines}: no end record (was the run stopped?)")]
    Truncated { lines: usize },
    #[error("the end record counts {claimed} frames but the trace holds {found}")]
    FrameCount { claimed: u64, found: u64 },
}

/// What a checked trace holds.
#[derive(Clone, Debug, PartialEq)]
pub struct TraceSummary {
    pub header: TraceHeader,
    pub frames: u64,
    pub iterations: u32,
}

/// Checks that `text` is one whole trace of [`VERSION`], parsing every line.
pub fn check_trace(text: &str) -> Result<TraceSummary, TraceError> {
    let total = text.lines().count();
    let mut lines = text.lines().enumerate();
    let (_, first) = lines.next().ok_or(TraceError::Empty)?;
    let header = header(first)?;
    let (mut frames, mut count) = (0u64, 1usize);
    for (index, line) in lines {
        count = index + 1;
        let parsed = serde_json::from_str::<TraceLine>(line);
        let last = index + 1 == total;
        match parsed {
            Ok(TraceLine::Frame(_)) => frames += 1,
            Ok(TraceLine::End(end)) if last => {
                if end.frames != frames {
                    return Err(TraceError::FrameCount {
                        claimed: end.frames,
                        found: frames,
                    });
                }
                return Ok(TraceSummary {
                    header,
                    frames,
                    iterations: end.iterations,
                });
            }
            Ok(TraceLine::End(_)) | Ok(TraceLine::Header(_)) => {
                return Err(TraceError::BadLine {
                    line: index + 1,
                    message: "a header or end record in the middle of the trace".into(),
                });
            }
            Ok(_) => {}
            // A cut in the middle of the last line is a truncation, not a bad record.
            Err(e) if last && e.is_eof() => return Err(TraceError::Truncated { lines: index }),
            Err(e) => {
                return Err(TraceError::BadLine {
                    line: index + 1,
                    message: e.to_string(),
                });
            }
        }
    }
    Err(TraceError::Truncated { lines: count })
}

/// Parses the first line: the format and version are checked before the fields, so that a
/// trace of another version is named as such.
fn header(line: &str) -> Result<TraceHeader, TraceError> {
    let value: serde_json::Value = serde_json::from_str(line).map_err(|e| {
        if e.is_eof() {
            TraceError::Truncated { lines: 0 }
        } else {
            TraceError::NoHeader(e.to_string())
        }
    })?;
    if value.get("kind").and_then(|k| k.as_str()) != Some("header")
        || value.get("format").and_then(|f| f.as_str()) != Some(FORMAT)
    {
        return Err(TraceError::NoHeader(
            "no `\"kind\":\"header\"` with `\"format\":\"swarm-hh-trace\"`".into(),
        ));
    }
    match value.get("version").and_then(|v| v.as_u64()) {
        Some(v) if v == u64::from(VERSION) => {}
        Some(found) => return Err(TraceError::Version { found }),
        None => return Err(TraceError::NoHeader("no `version`".into())),
    }
    match serde_json::from_value::<TraceLine>(value) {
        Ok(TraceLine::Header(h)) => Ok(h),
        Ok(_) => Err(TraceError::NoHeader("not a header record".into())),
        Err(e) => Err(TraceError::NoHeader(e.to_string())),
    }
}
