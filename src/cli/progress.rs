//! Progress bars for long work (indicatif), drawn on stderr and hidden when it is not a terminal.

use indicatif::{ProgressBar, ProgressStyle};

/// A bar of `total` steps with a `label` and a per-step unit.
pub fn bar(total: u64, label: &str, unit: &str) -> ProgressBar {
    let bar = ProgressBar::new(total);
    let template = format!(
        "{label} [{{elapsed_precise}}] {{bar:40}} {{pos}}/{{len}} {unit} (eta {{eta}}) {{msg}}"
    );
    bar.set_style(
        ProgressStyle::with_template(&template).unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}
