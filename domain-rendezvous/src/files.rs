//! Atomic output, through hh-swarm's [`hh_swarm::batch::write_atomic`]: a reader — or a batch
//! interrupted and resumed — never sees half a file.

use std::path::Path;

use hh_swarm::batch::write_atomic;
use serde::Serialize;

use crate::RendezvousError;

/// Writes `text` to `path` atomically.
pub(crate) fn write_text(path: &Path, text: &str) -> Result<(), RendezvousError> {
    write_atomic(path, text.as_bytes()).map_err(RendezvousError::io(path))
}

/// Writes `value` as pretty JSON to `path` atomically.
pub(crate) fn write_json(path: &Path, value: &impl Serialize) -> Result<(), RendezvousError> {
    let json = serde_json::to_string_pretty(value).map_err(|source| RendezvousError::Json {
        path: path.to_owned(),
        source,
    })?;
    write_text(path, &json)
}
