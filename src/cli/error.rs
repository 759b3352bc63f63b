use std::path::PathBuf;

/// The longest message printed, in characters: an error echoes the input it refuses, and that
/// input may be a 20 kB line.
const MAX_MESSAGE_CHARS: usize = 300;

/// What went wrong, and the exit code that says so: 2 for bad input (nothing was written),
/// 1 for a failure while working.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    #[error("{0}")]
    Input(String),
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{0}")]
    Failed(String),
}

/// A failure of the experiment layer (a file that could not be written, a batch's threads, a
/// figure) is a failure while working.
impl From<hh_experiment::ExperimentError> for CliError {
    fn from(e: hh_experiment::ExperimentError) -> Self {
        CliError::Failed(e.to_string())
    }
}

impl CliError {
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Input(_) => 2,
            CliError::Io { .. } | CliError::Failed(_) => 1,
        }
    }

    /// Bad input, from anything that describes itself.
    pub fn input(e: impl std::fmt::Display) -> Self {
        CliError::Input(e.to_string())
    }

    pub fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| CliError::Io { path, source }
    }

    /// A command-line parsing error as bad input: clap's first line (which names the flag and
    /// the value), without its `error:` prefix, tips and usage. A first line ending in `:`
    /// (`the following required arguments were not provided:`) takes the indented lines that
    /// list what it means.
    pub fn usage(e: &clap::Error) -> Self {
        Self::usage_text(&e.to_string())
    }

    fn usage_text(text: &str) -> Self {
        let mut lines = text.lines();
        let first = lines.next().unwrap_or_default();
        let mut line = first.strip_prefix("error: ").unwrap_or(first).to_owned();
        if line.ends_with(':') {
            let listed: Vec<&str> = lines
                .take_while(|l| l.starts_with(' '))
                .map(str::trim)
                .collect();
            line = format!("{} {}", line, listed.join(", "));
        }
        CliError::Input(line)
    }

    /// The message as one printable line of at most [`MAX_MESSAGE_CHARS`] characters: line
    /// breaks and other control characters escaped, a longer message cut with `…`.
    pub fn one_line(&self) -> String {
        let mut line = String::new();
        let mut count = 0;
        for c in self.to_string().chars() {
            let escaped: Vec<char> = if c.is_control() {
                c.escape_default().collect()
            } else {
                vec![c]
            };
            if count + escaped.len() > MAX_MESSAGE_CHARS {
                line.push('…');
                break;
            }
            count += escaped.len();
            line.extend(escaped);
        }
        line
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_argument_is_named_on_the_one_line() {
        let clap = "error: the following required arguments were not provided:\n  --array <N>\n  --x <X>\n\nUsage: swarm-hh slurm reproduce --array <N>\n";
        assert_eq!(
            CliError::usage_text(clap).to_string(),
            "the following required arguments were not provided: --array <N>, --x <X>"
        );
        let clap = "error: invalid value 'a/b' for '--shard <K/N>': expected K/N\n\nFor more information, try '--help'.\n";
        assert_eq!(
            CliError::usage_text(clap).to_string(),
            "invalid value 'a/b' for '--shard <K/N>': expected K/N"
        );
    }

    #[test]
    fn a_message_is_one_line_with_control_characters_escaped_and_cut_when_long() {
        let e = CliError::Input("bad `a\nb\u{1b}[31m`\r".into());
        assert_eq!(e.one_line(), "bad `a\\nb\\u{1b}[31m`\\r");
        for long in ["x".repeat(20_000), "\u{7}".repeat(20_000)] {
            let line = CliError::Input(long).one_line();
            assert!(line.chars().count() <= MAX_MESSAGE_CHARS + 1, "{line}");
            assert!(line.ends_with('…'));
        }
    }
}
