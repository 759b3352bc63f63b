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

/// Table 1 as irace passes it to the target runner (irace's first candidate,
/// `configurations.txt`).
pub const TABLE_1: [&str; 13] = [
    "--theta=0.29",
    "--alpha=0.99",
    "--beta=0.01",
    "--gamma=0.9",
    "--reward_scale=running-max",
    "--selector=roulette",
    "--delta=0.5",
    "--max_rounds=5",
    "--s_x=0.5",
    "--s_z=0.5",
    "--k_rise=1",
    "--k_omega=10",
    "--r_avoid=0.46",
];
