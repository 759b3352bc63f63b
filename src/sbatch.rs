//! Slurm's client commands (sbatch, squeue) as the binary meets them: present and talking to a
//! controller, or a sentence saying what is wrong and how to put it right.

use std::process::Command;

/// How to get Slurm's client commands.
pub const INSTALL_HINT: &str = "run this on the cluster's login node, or install Slurm (Debian/Ubuntu: `apt-get install slurm-wlm`)";

/// Fails, with what to do, unless each of `tools` runs and reaches a Slurm controller.
pub fn check(tools: &[&str]) -> Result<(), String> {
    for tool in tools {
        // `sbatch --version` reads the cluster's configuration first: it fails without one.
        match Command::new(tool).arg("--version").output() {
            Err(_) => return Err(format!("{tool} (Slurm) is missing: {INSTALL_HINT}")),
            Ok(o) if !o.status.success() => {
                let stderr = String::from_utf8_lossy(&o.stderr);
                let last = stderr.lines().rev().find(|l| !l.trim().is_empty());
                return Err(format!(
                    "{tool} is installed but finds no Slurm cluster (is SLURM_CONF set, does slurmctld run?): {}",
                    last.unwrap_or("no message")
                ));
            }
            Ok(_) => {}
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_tool_says_how_to_install_it_and_a_failing_one_what_it_said() {
        // coreutils' `true` and `false` stand in for a client that reaches a cluster and one
        // that does not.
        assert_eq!(check(&["true"]), Ok(()));
        let err = check(&["true", "swarm-hh-no-such-tool"]).unwrap_err();
        assert!(
            err.starts_with("swarm-hh-no-such-tool (Slurm) is missing")
                && err.contains("apt-get install slurm-wlm"),
            "{err}"
        );
        let err = check(&["false"]).unwrap_err();
        assert!(
            err.starts_with("false is installed but finds no Slurm cluster"),
            "{err}"
        );
    }
}
