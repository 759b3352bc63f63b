//! Heuristic selection (Sect. 3.2, "Heuristic Selection"): turn the score table into a choice.
//!
//! Every selector has a selection distribution ([`Selector::probabilities`]) and samples from it
//! ([`Selector::select`]); ties are broken at random with the injected RNG, so a selection is a
//! pure function of the scores and the RNG state.

mod epsilon_greedy;
mod greedy;
mod random;
mod roulette;
mod softmax;

pub use epsilon_greedy::EpsilonGreedy;
pub use greedy::Greedy;
pub use random::Random;
pub use roulette::Roulette;
pub use softmax::Softmax;

use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

use crate::error::{ConfigError, ParseSelectorError};

/// Chooses one heuristic index from a table of finite scores (higher is better).
pub trait Selector {
    /// Picks an index in `0..scores.len()`. `scores` is never empty.
    fn select(&mut self, scores: &[f64], rng: &mut dyn Rng) -> usize;

    /// Writes the probability of each index being selected into `out` (same length as
    /// `scores`); the entries sum to one.
    fn probabilities(&self, scores: &[f64], out: &mut [f64]);
}

/// Samples an index from non-negative weights with a positive sum.
pub(crate) fn sample_weighted(
    weights: impl Iterator<Item = f64> + Clone,
    total: f64,
    rng: &mut dyn Rng,
) -> usize {
    let target = rng.random::<f64>() * total;
    let mut acc = 0.0;
    let mut last_positive = 0;
    for (i, w) in weights.enumerate() {
        if w > 0.0 {
            acc += w;
            last_positive = i;
            if target < acc {
                return i;
            }
        }
    }
    // Rounding left `target` at the very top of the wheel: the last slot with weight owns it.
    last_positive
}

/// Picks uniformly among the indices whose score equals the maximum. One pass finds the
/// maximum, how many hold it and the first that does; the RNG is drawn only for a tie.
pub(crate) fn argmax_random_tie(scores: &[f64], rng: &mut dyn Rng) -> usize {
    let (mut best, mut ties, mut first) = (f64::NEG_INFINITY, 0usize, 0usize);
    for (i, &s) in scores.iter().enumerate() {
        if s > best {
            (best, ties, first) = (s, 1, i);
        } else if s == best {
            ties += 1;
        }
    }
    if ties <= 1 {
        return first;
    }
    let pick = rng.random_range(0..ties);
    scores[first..]
        .iter()
        .enumerate()
        .filter(|&(_, &s)| s == best)
        .nth(pick)
        .map_or(first, |(i, _)| first + i)
}

pub(crate) fn max_score(scores: &[f64]) -> f64 {
    scores.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

/// Uniform distribution over the argmax set.
pub(crate) fn argmax_probabilities(scores: &[f64], out: &mut [f64]) {
    let best = max_score(scores);
    let ties = scores.iter().filter(|&&s| s == best).count() as f64;
    for (p, &s) in out.iter_mut().zip(scores) {
        *p = if s == best { 1.0 / ties } else { 0.0 };
    }
}

/// The built-in selectors as one value, for configuration files and the command line. Each
/// variant is named as its selector type ([`Greedy`], [`Roulette`], [`Random`],
/// [`EpsilonGreedy`], [`Softmax`]) and spelled in files, on the command line and in reports by
/// [`AnySelector::name`]: `greedy`, `roulette`, `random`, `epsilon-greedy:ε`, `softmax:τ`
/// ([`std::str::FromStr`] and [`std::fmt::Display`] round-trip).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", from = "SelectorForm")]
pub enum AnySelector {
    /// [`Greedy`]: the highest score.
    Greedy,
    /// [`Roulette`]: probability in proportion to the (shifted) score. The paper's default.
    #[default]
    Roulette,
    /// [`Random`]: uniform, the no-learning baseline.
    Random,
    /// [`EpsilonGreedy`] with exploration probability `epsilon` in [0, 1].
    EpsilonGreedy {
        /// ε, in [0, 1] (suggested 0.05–0.2).
        epsilon: f64,
    },
    /// [`Softmax`] with temperature `temperature` > 0.
    Softmax {
        /// τ > 0, on the scale of the scores (suggested 0.1–1 with the default reward scale).
        temperature: f64,
    },
}

/// How an [`AnySelector`] is read: the same tags, every variant a table, so that a key beside
/// `kind` that the selector does not take is an error (serde ignores any key beside the tag of
/// a unit variant).
#[derive(Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
enum SelectorForm {
    Greedy {},
    Roulette {},
    Random {},
    EpsilonGreedy { epsilon: f64 },
    Softmax { temperature: f64 },
}

impl From<SelectorForm> for AnySelector {
    fn from(form: SelectorForm) -> Self {
        match form {
            SelectorForm::Greedy {} => Self::Greedy,
            SelectorForm::Roulette {} => Self::Roulette,
            SelectorForm::Random {} => Self::Random,
            SelectorForm::EpsilonGreedy { epsilon } => Self::EpsilonGreedy { epsilon },
            SelectorForm::Softmax { temperature } => Self::Softmax { temperature },
        }
    }
}

impl AnySelector {
    /// Checks the parameters of the parametrised selectors.
    pub fn validate(self) -> Result<Self, ConfigError> {
        match self {
            Self::EpsilonGreedy { epsilon } => EpsilonGreedy::new(epsilon).map(|_| self),
            Self::Softmax { temperature } => Softmax::new(temperature).map(|_| self),
            _ => Ok(self),
        }
    }

    /// The stable short name (`roulette`, `greedy`, `random`, `epsilon-greedy`, `softmax`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Greedy => "greedy",
            Self::Roulette => "roulette",
            Self::Random => "random",
            Self::EpsilonGreedy { .. } => "epsilon-greedy",
            Self::Softmax { .. } => "softmax",
        }
    }
}

impl Selector for AnySelector {
    fn select(&mut self, scores: &[f64], rng: &mut dyn Rng) -> usize {
        match *self {
            Self::Greedy => Greedy.select(scores, rng),
            Self::Roulette => Roulette.select(scores, rng),
            Self::Random => Random.select(scores, rng),
            Self::EpsilonGreedy { epsilon } => EpsilonGreedy { epsilon }.select(scores, rng),
            Self::Softmax { temperature } => Softmax { temperature }.select(scores, rng),
        }
    }

    fn probabilities(&self, scores: &[f64], out: &mut [f64]) {
        match *self {
            Self::Greedy => Greedy.probabilities(scores, out),
            Self::Roulette => Roulette.probabilities(scores, out),
            Self::Random => Random.probabilities(scores, out),
            Self::EpsilonGreedy { epsilon } => EpsilonGreedy { epsilon }.probabilities(scores, out),
            Self::Softmax { temperature } => Softmax { temperature }.probabilities(scores, out),
        }
    }
}

impl std::fmt::Display for AnySelector {
    /// The name, and for the parametrised selectors `:` and the parameter
    /// (`epsilon-greedy:0.1`, `softmax:0.5`): the form [`std::str::FromStr`] reads.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Self::EpsilonGreedy { epsilon } => write!(f, "{}:{epsilon}", self.name()),
            Self::Softmax { temperature } => write!(f, "{}:{temperature}", self.name()),
            _ => f.write_str(self.name()),
        }
    }
}

impl std::str::FromStr for AnySelector {
    type Err = ParseSelectorError;

    /// Parses every selector by its name: `roulette`, `greedy`, `random`,
    /// `epsilon-greedy:ε` and `softmax:τ`, the parameters checked as their constructors check
    /// them.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let (name, parameter) = match s.split_once(':') {
            Some((name, value)) => (name, Some(value)),
            None => (s, None),
        };
        let value = |example: &'static str| -> Result<f64, ParseSelectorError> {
            let text = parameter.ok_or(ParseSelectorError::MissingParameter {
                name: name.to_string(),
                example,
            })?;
            text.trim()
                .parse()
                .map_err(|_| ParseSelectorError::BadParameter {
                    name: name.to_string(),
                    value: text.to_string(),
                })
        };
        let selector = match name {
            "roulette" => Self::Roulette,
            "greedy" => Self::Greedy,
            "random" => Self::Random,
            "epsilon-greedy" => Self::EpsilonGreedy {
                epsilon: value("epsilon-greedy:0.1")?,
            },
            "softmax" => Self::Softmax {
                temperature: value("softmax:0.5")?,
            },
            other => {
                return Err(ParseSelectorError::Unknown {
                    name: other.to_string(),
                });
            }
        };
        if parameter.is_some() && matches!(selector, Self::Roulette | Self::Greedy | Self::Random) {
            return Err(ParseSelectorError::UnexpectedParameter {
                name: name.to_string(),
            });
        }
        Ok(selector.validate()?)
    }
}

#[cfg(test)]
pub(crate) mod test_support {
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    use super::Selector;

    /// Frequencies of each index over `draws` selections.
    pub fn frequencies(selector: &mut dyn Selector, scores: &[f64], draws: usize) -> Vec<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut counts = vec![0usize; scores.len()];
        for _ in 0..draws {
            counts[selector.select(scores, &mut rng)] += 1;
        }
        counts
            .into_iter()
            .map(|c| c as f64 / draws as f64)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_selector_parses_by_its_one_name_and_displays_back() {
        for selector in [
            AnySelector::Roulette,
            AnySelector::Greedy,
            AnySelector::Random,
            AnySelector::EpsilonGreedy { epsilon: 0.1 },
            AnySelector::Softmax { temperature: 0.5 },
        ] {
            let text = selector.to_string();
            assert!(text.starts_with(selector.name()), "{text}");
            assert_eq!(text.parse::<AnySelector>(), Ok(selector), "{text}");
        }
        assert_eq!("roulette".parse::<AnySelector>(), Ok(AnySelector::Roulette));
        assert_eq!(
            "epsilon-greedy:0.2".parse::<AnySelector>(),
            Ok(AnySelector::EpsilonGreedy { epsilon: 0.2 })
        );
    }

    #[test]
    fn a_bad_selector_name_or_parameter_says_what_is_wrong() {
        let err = |s: &str| s.parse::<AnySelector>().unwrap_err().to_string();
        assert!(err("best").contains("`best`"), "{}", err("best"));
        assert!(err("roulette-wheel").contains("unknown"));
        assert!(err("softmax").contains("softmax:0.5"), "{}", err("softmax"));
        assert!(
            err("softmax:hot").contains("`hot`"),
            "{}",
            err("softmax:hot")
        );
        assert!(err("epsilon-greedy:1.5").contains("epsilon = 1.5"));
        assert!(err("greedy:1").contains("greedy"));
    }

    #[test]
    fn a_key_the_selector_does_not_take_is_refused() {
        #[derive(Debug, Deserialize)]
        struct Config {
            selector: AnySelector,
        }
        let read = |text: &str| toml::from_str::<Config>(text).map(|c| c.selector);
        assert_eq!(
            read("selector = { kind = \"softmax\", temperature = 0.5 }").unwrap(),
            AnySelector::Softmax { temperature: 0.5 }
        );
        assert_eq!(
            read("selector = { kind = \"roulette\" }").unwrap(),
            AnySelector::Roulette
        );
        for bad in [
            "selector = { kind = \"roulette\", temprature = 1.0 }",
            "selector = { kind = \"softmax\", temperature = 0.5, epsilon = 0.1 }",
        ] {
            let err = read(bad).unwrap_err().to_string();
            assert!(err.contains("unknown field"), "{bad}: {err}");
        }
        for selector in [
            AnySelector::Greedy,
            AnySelector::Roulette,
            AnySelector::Random,
            AnySelector::EpsilonGreedy { epsilon: 0.1 },
            AnySelector::Softmax { temperature: 2.0 },
        ] {
            let json = serde_json::to_string(&selector).unwrap();
            assert_eq!(
                serde_json::from_str::<AnySelector>(&json).unwrap(),
                selector
            );
        }
    }

    #[test]
    fn parametrised_selectors_are_validated() {
        assert!(
            AnySelector::EpsilonGreedy { epsilon: 1.5 }
                .validate()
                .is_err()
        );
        assert!(
            AnySelector::Softmax { temperature: 0.0 }
                .validate()
                .is_err()
        );
        assert!(AnySelector::Softmax { temperature: 0.5 }.validate().is_ok());
    }
}
