//! hh-swarm's three layers import one way, `sim` ← `robot` ← `run`: the simulator knows neither
//! the robots' software nor hh-core, and the robots' software does not know the runner. Read
//! from the sources, so an import against the grain fails here, with the line that makes it.

use std::fs;
use std::path::{Path, PathBuf};

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// Every code line (comments skipped) of the layer's files that names one of `forbidden`. Test
/// files (`*tests.rs`) are exempt: the simulator's allocation test drives its hot loop with the
/// wander controller as the workload.
fn imports_against_the_grain(layer: &str, forbidden: &[&str]) -> Vec<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("src")
        .join(layer);
    let mut files = Vec::new();
    sources(&root, &mut files);
    assert!(!files.is_empty(), "no sources under {}", root.display());
    let mut found = Vec::new();
    for file in files {
        if file.to_string_lossy().ends_with("tests.rs") {
            continue;
        }
        for (n, line) in fs::read_to_string(&file).unwrap().lines().enumerate() {
            let code = line.trim_start();
            if code.starts_with("//") {
                continue;
            }
            if forbidden.iter().any(|f| code.contains(f)) {
                found.push(format!("{}:{}: {}", file.display(), n + 1, code));
            }
        }
    }
    found
}

#[test]
fn the_simulator_imports_neither_the_robots_software_nor_the_runner_nor_hh_core() {
    let found = imports_against_the_grain("sim", &["crate::robot", "crate::run", "hh_core"]);
    assert!(found.is_empty(), "{}", found.join("\n"));
}

#[test]
fn the_robots_software_does_not_import_the_runner() {
    let found = imports_against_the_grain("robot", &["crate::run"]);
    assert!(found.is_empty(), "{}", found.join("\n"));
}
