//! Words for the shell scripts the binary writes (irace's target runner, Slurm job scripts)
//! and the command lines their headers record.

use std::path::{Path, PathBuf};

/// `s` in single quotes, safe for sh whatever it holds.
pub fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// `s` as it is when sh reads it so, else [`quote`]d: for command lines shown to people.
pub fn quote_if_needed(s: &str) -> String {
    let plain = !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./=:".contains(c));
    if plain { s.to_owned() } else { quote(s) }
}

/// This process's command line, the program by its file name, each word quoted where needed.
pub fn command_line() -> String {
    let mut args = std::env::args_os().map(|a| a.to_string_lossy().into_owned());
    let program = args.next().map(|p| {
        PathBuf::from(&p)
            .file_name()
            .map_or(p.clone(), |n| n.to_string_lossy().into_owned())
    });
    program
        .into_iter()
        .chain(args.map(|a| quote_if_needed(&a)))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Lets everyone run the script at `path` (mode 755).
pub fn make_executable(path: &Path) -> std::io::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_are_quoted_so_sh_reads_them_back_unchanged() {
        for word in ["plain", "it's", "a b", "$HOME", "", "--x=1;rm"] {
            let out = std::process::Command::new("sh")
                .args(["-c", &format!("printf %s {}", quote(word))])
                .output()
                .unwrap();
            assert_eq!(String::from_utf8_lossy(&out.stdout), word);
        }
        assert_eq!(quote_if_needed("--out=out/x"), "--out=out/x");
        assert_eq!(quote_if_needed("a b"), "'a b'");
        assert_eq!(quote_if_needed(""), "''");
    }
}
