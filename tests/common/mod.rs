//! What the root package's integration tests share: the `swarm-hh` binary, fresh folders, JSON
//! and text. Each test file uses its own subset, so unused items are expected.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the `swarm-hh` binary built for these tests.
pub fn swarm_hh(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_swarm-hh"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// A folder under the system's temp dir, named for the test file, `name` and this process,
/// removed if a previous run left it.
pub fn fresh_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "swarm-hh-{}-{name}-{}",
        env!("CARGO_CRATE_NAME"),
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

pub fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}
