//! Change detection: notice that the rewards of the running heuristic shifted, so the learned
//! statistics are stale and should be forgotten (DaCosta et al., the paper's reference 5: the
//! "dynamic" bandit).

mod page_hinkley;

pub use page_hinkley::PageHinkley;

use serde::{Deserialize, Serialize};

use crate::error::ConfigError;

/// Watches the stream of rewards; `observe` returns true when a change is detected.
pub trait ChangeDetector {
    /// Takes one reward (an agent passes the raw objective value `f_t`).
    fn observe(&mut self, reward: f64) -> bool;
    /// Forget everything seen (called after a detected change restarts the statistics).
    fn reset(&mut self);
}

/// The change detectors by name, for configuration.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", from = "DetectorForm")]
pub enum AnyDetector {
    /// Never detects a change: the paper's setting.
    #[default]
    None,
    /// The Page–Hinkley test.
    PageHinkley(PageHinkley),
}

/// How an [`AnyDetector`] is read: the same tags, `none` a table of its own, so that a key
/// beside `kind = "none"` is an error (serde ignores any key beside the tag of a unit variant).
#[derive(Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
enum DetectorForm {
    None {},
    PageHinkley(PageHinkley),
}

impl From<DetectorForm> for AnyDetector {
    fn from(form: DetectorForm) -> Self {
        match form {
            DetectorForm::None {} => Self::None,
            DetectorForm::PageHinkley(ph) => Self::PageHinkley(ph),
        }
    }
}

impl AnyDetector {
    /// Page–Hinkley with tolerance `delta` and threshold `lambda`, both ≥ 0 and in the
    /// objective's units (see [`PageHinkley::new`] for suggested values).
    pub fn page_hinkley(delta: f64, lambda: f64) -> Result<Self, ConfigError> {
        PageHinkley::new(delta, lambda).map(Self::PageHinkley)
    }
}

impl ChangeDetector for AnyDetector {
    fn observe(&mut self, reward: f64) -> bool {
        match self {
            Self::None => false,
            Self::PageHinkley(ph) => ph.observe(reward),
        }
    }

    fn reset(&mut self) {
        if let Self::PageHinkley(ph) = self {
            ph.reset();
        }
    }
}
