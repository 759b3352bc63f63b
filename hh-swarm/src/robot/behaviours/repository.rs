//! The behaviour repository a swarm run is given: named factories, in order.
//!
//! A [`Repository`] is data. Its heuristic count k, its order (the index every agent, vote and
//! record uses) and its names (in records, traces and `heuristic_usage`) all come from it; the
//! swarm never assumes the five. The five of Sect. 4.3 serialise by name, so a scenario can pick
//! a subset (`[swarm] repository = ["sweeping", "bridging"]`; one name is the fixed-behaviour
//! baseline). A behaviour written in another crate joins by [`Repository::push`]; such a
//! repository still serialises (by name), but only the five deserialise.

use std::fmt;
use std::sync::Arc;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::{Behaviour, BehaviourKind, BehaviourParams, UnknownBehaviour};

/// Builds one fresh behaviour from the run's behaviour parameters.
pub type BehaviourFactory = Arc<dyn Fn(&BehaviourParams) -> Box<dyn Behaviour> + Send + Sync>;

#[derive(Clone)]
struct Entry {
    name: String,
    /// `Some` for one of the five (so the repository serialises and compares by kind).
    kind: Option<BehaviourKind>,
    build: BehaviourFactory,
}

/// The behaviours a swarm chooses from, in order. `Default` is the five of Sect. 4.3 in
/// [`BehaviourKind::ALL`] order. Compares and prints by name.
#[derive(Clone)]
pub struct Repository {
    entries: Vec<Entry>,
}

/// A repository that cannot be run.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum RepositoryError {
    #[error(
        "the behaviour repository is empty: give at least one of {}",
        valid_names()
    )]
    Empty,
    #[error("behaviour `{0}` appears twice in the repository")]
    Duplicate(String),
    #[error("a behaviour name must be non-empty, without commas or spaces, got `{0}`")]
    BadName(String),
}

/// The five names, comma-separated, for error messages.
pub(super) fn valid_names() -> String {
    BehaviourKind::ALL.map(BehaviourKind::name).join(", ")
}

impl Default for Repository {
    fn default() -> Self {
        Self::of(&BehaviourKind::ALL)
    }
}

impl Repository {
    /// The five behaviours of Sect. 4.3, in repository order.
    pub fn standard() -> Self {
        Self::default()
    }

    /// No behaviours yet (push some before running).
    pub fn empty() -> Self {
        Self {
            entries: Vec::new(),
        }
    }

    /// These of the five, in this order.
    pub fn of(kinds: &[BehaviourKind]) -> Self {
        Self {
            entries: kinds
                .iter()
                .map(|&kind| Entry {
                    name: kind.name().to_owned(),
                    kind: Some(kind),
                    build: Arc::new(move |p: &BehaviourParams| kind.build(p)),
                })
                .collect(),
        }
    }

    /// The subset named in `list`, comma-separated (`"sweeping,bridging"`; spaces around names
    /// are ignored). An unknown name is an error naming it and listing the five.
    pub fn parse_list(list: &str) -> Result<Self, UnknownBehaviour> {
        let kinds = list
            .split(',')
            .map(|name| name.trim().parse::<BehaviourKind>())
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self::of(&kinds))
    }

    /// Adds a behaviour (of any crate) under `name`; `build` makes a fresh one for each robot
    /// (and again whenever a robot is reset).
    pub fn push(
        &mut self,
        name: impl Into<String>,
        build: impl Fn(&BehaviourParams) -> Box<dyn Behaviour> + Send + Sync + 'static,
    ) -> &mut Self {
        self.entries.push(Entry {
            name: name.into(),
            kind: None,
            build: Arc::new(build),
        });
        self
    }

    /// [`Repository::push`] by value.
    pub fn with(
        mut self,
        name: impl Into<String>,
        build: impl Fn(&BehaviourParams) -> Box<dyn Behaviour> + Send + Sync + 'static,
    ) -> Self {
        self.push(name, build);
        self
    }

    /// The heuristic count k.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The names, in repository order.
    pub fn names(&self) -> impl Iterator<Item = &str> + '_ {
        self.entries.iter().map(|e| e.name.as_str())
    }

    /// The name of heuristic `index`.
    pub fn name(&self, index: usize) -> Option<&str> {
        self.entries.get(index).map(|e| e.name.as_str())
    }

    /// The position of `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.entries.iter().position(|e| e.name == name)
    }

    /// Which of the five heuristic `index` is (`None` for a behaviour pushed by a user).
    pub fn kind(&self, index: usize) -> Option<BehaviourKind> {
        self.entries.get(index).and_then(|e| e.kind)
    }

    /// One fresh behaviour of each entry, in order.
    pub fn build(&self, params: &BehaviourParams) -> Vec<Box<dyn Behaviour>> {
        self.entries.iter().map(|e| (e.build)(params)).collect()
    }

    /// At least one behaviour, names non-empty and distinct.
    pub fn validate(&self) -> Result<(), RepositoryError> {
        if self.entries.is_empty() {
            return Err(RepositoryError::Empty);
        }
        for (i, e) in self.entries.iter().enumerate() {
            if e.name.is_empty() || e.name.contains([',', ' ']) {
                return Err(RepositoryError::BadName(e.name.clone()));
            }
            if self.entries[..i].iter().any(|o| o.name == e.name) {
                return Err(RepositoryError::Duplicate(e.name.clone()));
            }
        }
        Ok(())
    }
}

impl fmt::Debug for Repository {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list().entries(self.names()).finish()
    }
}

impl PartialEq for Repository {
    fn eq(&self, other: &Self) -> bool {
        self.entries.len() == other.entries.len()
            && self
                .entries
                .iter()
                .zip(&other.entries)
                .all(|(a, b)| a.name == b.name && a.kind == b.kind)
    }
}

impl Serialize for Repository {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(self.names())
    }
}

impl<'de> Deserialize<'de> for Repository {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let names = Vec::<String>::deserialize(deserializer)?;
        let kinds = names
            .iter()
            .map(|n| n.parse::<BehaviourKind>())
            .collect::<Result<Vec<_>, _>>()
            .map_err(serde::de::Error::custom)?;
        let repository = Self::of(&kinds);
        repository.validate().map_err(serde::de::Error::custom)?;
        Ok(repository)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::behaviours::{BehaviourIo, Exploring};
    use hh_core::Heuristic;

    #[test]
    fn the_default_is_the_five_in_order() {
        let r = Repository::default();
        assert_eq!(
            r.names().collect::<Vec<_>>(),
            ["sweeping", "bridging", "exploring", "circling", "flocking"]
        );
        let built = r.build(&BehaviourParams::default());
        assert_eq!(built.len(), 5);
        for (i, b) in built.iter().enumerate() {
            assert_eq!(Some(b.name()), r.name(i));
            assert_eq!(r.kind(i), Some(BehaviourKind::ALL[i]));
        }
        r.validate().unwrap();
    }

    #[test]
    fn a_list_parses_and_unknown_names_are_named_with_the_valid_ones() {
        let r = Repository::parse_list("bridging, sweeping").unwrap();
        assert_eq!(r.names().collect::<Vec<_>>(), ["bridging", "sweeping"]);
        let err = Repository::parse_list("sweeping,mopping")
            .unwrap_err()
            .to_string();
        assert!(err.contains("`mopping`"), "{err}");
        for name in ["sweeping", "bridging", "exploring", "circling", "flocking"] {
            assert!(err.contains(name), "{err}");
        }
        assert!(Repository::parse_list("sweeping,,bridging").is_err());
        assert!(Repository::parse_list("").is_err());
    }

    #[test]
    fn serialises_by_name_and_refuses_unknown_duplicate_or_no_names() {
        #[derive(Serialize, Deserialize)]
        struct T {
            repository: Repository,
        }
        let t: T = toml::from_str("repository = [\"circling\"]").unwrap();
        assert_eq!(t.repository, Repository::of(&[BehaviourKind::Circling]));
        let text = toml::to_string(&T {
            repository: Repository::default(),
        })
        .unwrap();
        let back: T = toml::from_str(&text).unwrap();
        assert_eq!(back.repository, Repository::default());
        let err = toml::from_str::<T>("repository = [\"mopping\"]")
            .err()
            .unwrap()
            .to_string();
        assert!(err.contains("mopping") && err.contains("flocking"), "{err}");
        assert!(toml::from_str::<T>("repository = []").is_err());
        assert!(toml::from_str::<T>("repository = [\"sweeping\", \"sweeping\"]").is_err());
    }

    #[test]
    fn a_user_behaviour_joins_under_its_name() {
        #[derive(Debug)]
        struct Still;
        impl<'a> Heuristic<BehaviourIo<'a>> for Still {
            fn name(&self) -> &str {
                "still"
            }
            fn apply(&mut self, _io: &mut BehaviourIo<'a>, _rng: &mut dyn rand::Rng) {}
        }
        let r = Repository::default()
            .with("still", |_| Box::new(Still))
            .with("roam", |p| Box::new(Exploring::new(p)));
        assert_eq!(r.len(), 7);
        assert_eq!((r.index_of("still"), r.kind(5)), (Some(5), None));
        r.validate().unwrap();
        assert_ne!(r, Repository::default());
        let dup = Repository::default().with("sweeping", |_| Box::new(Still));
        assert_eq!(
            dup.validate(),
            Err(RepositoryError::Duplicate("sweeping".into()))
        );
        assert_eq!(Repository::empty().validate(), Err(RepositoryError::Empty));
    }
}
