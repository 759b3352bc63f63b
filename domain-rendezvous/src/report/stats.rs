//! The two statistics the report needs: means, and the two-sided Mann–Whitney U test of the
//! learning runs against the no-learning runs — the experiment layer's test
//! ([`hh_experiment::report::stats::mann_whitney`]: exact for small samples without ties, else
//! the tie-corrected normal approximation), reported with U named for the learning sample.

use serde::{Deserialize, Serialize};

use crate::RendezvousError;

/// A two-sided Mann–Whitney U test of the learning runs against the no-learning runs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MannWhitney {
    /// U of the learning sample: the pairs in which learning is larger, ties counting one half.
    pub u_learning: f64,
    /// Two-sided p-value.
    pub p: f64,
}

/// Tests `learning` against `no_learning`; `what` names the comparison in errors.
pub fn mann_whitney(
    learning: &[f64],
    no_learning: &[f64],
    what: &str,
) -> Result<MannWhitney, RendezvousError> {
    let r = hh_experiment::report::stats::mann_whitney(learning, no_learning, what)?;
    Ok(MannWhitney {
        u_learning: r.u,
        p: r.p,
    })
}

/// The arithmetic mean, `None` for no values.
pub fn mean(values: impl IntoIterator<Item = f64>) -> Option<f64> {
    let (sum, n) = values
        .into_iter()
        .fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    (n > 0).then(|| sum / n as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn u_is_the_learning_samples_and_p_the_kits() {
        // scipy.stats.mannwhitneyu(male, female) → U = 17, p = 0.1111111111111111 (exact).
        let male = [19.0, 22.0, 16.0, 29.0, 24.0];
        let female = [20.0, 11.0, 17.0, 12.0];
        let r = mann_whitney(&male, &female, "t").unwrap();
        assert_eq!(r.u_learning, 17.0);
        assert!((r.p - 0.1111111111111111).abs() < 1e-12, "{}", r.p);
        assert_eq!(mann_whitney(&female, &male, "t").unwrap().u_learning, 3.0);
        let e = mann_whitney(&[f64::NAN, 1.0], &[2.0], "final diameter").unwrap_err();
        assert!(e.to_string().contains("final diameter"), "{e}");
    }

    #[test]
    fn the_mean_of_nothing_is_none() {
        assert_eq!(mean([]), None);
        assert_eq!(mean([1.0, 2.0, 6.0]), Some(3.0));
    }
}
