//! The parameter space irace searches: the hyper-heuristic's weights (Eq. 1–3), its reward scale
//! and selector, the vote's δ and round limit (Fig. 2), and the controller gains of Table 1
//! (flocking's S_x, S_z; avoidance's K_rise, K_ω, R_avoid, Sect. 4.3). Every range includes
//! Table 1's value.
//!
//! One table, [`SPACE`], is the single source of truth: irace's parameter file, the target
//! runner's command line and the tuned scenario's keys are all generated from it, and each
//! parameter reads and writes its own field of a [`Scenario`].

use std::collections::BTreeMap;
use std::fmt;

use domain_cleaning::experiment::Scenario;
use hh_core::{AnySelector, ChoiceFunction, CreditConfig, RewardScale};

/// A parameter's type and range, as irace's parameter file states it, with its accessors.
#[derive(Clone, Copy)]
pub enum Domain {
    /// `r (lo, hi)`, or `r,log (lo, hi)` when `log`.
    Real {
        lo: f64,
        hi: f64,
        log: bool,
        get: fn(&Scenario) -> Option<f64>,
        set: fn(&mut Scenario, f64),
    },
    /// `i (lo, hi)`.
    Integer {
        lo: i64,
        hi: i64,
        get: fn(&Scenario) -> Option<i64>,
        set: fn(&mut Scenario, i64),
    },
    /// `c (a, b, ...)`.
    Choice {
        options: &'static [&'static str],
        get: fn(&Scenario) -> Option<&'static str>,
        set: fn(&mut Scenario, &'static str),
    },
}

/// One tuned parameter.
#[derive(Clone, Copy)]
pub struct Parameter {
    /// irace's name, also the switch `--name=` the target runner receives.
    pub name: &'static str,
    /// What it is, with the paper's symbol and Table 1's value.
    pub doc: &'static str,
    pub domain: Domain,
    /// Active only when another (choice) parameter has this value (irace's `| p == "v"`).
    pub condition: Option<(&'static str, &'static str)>,
    /// Where it lives in a scenario file (a dotted path; tagged enums are kept whole).
    pub toml_key: &'static str,
}

/// A parameter's value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i64),
    Choice(&'static str),
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Real(x) => write!(f, "{x}"),
            Value::Integer(n) => write!(f, "{n}"),
            Value::Choice(s) => f.write_str(s),
        }
    }
}

/// A value that does not fit the space; each names the parameter.
#[derive(Debug, PartialEq, thiserror::Error)]
pub enum SpaceError {
    #[error("unknown parameter `{0}` (expected one of: {names})", names = names())]
    Unknown(String),
    #[error("parameter `{0}` is not of the form --name=value")]
    Malformed(String),
    #[error("parameter `{name}` given twice")]
    Duplicate { name: &'static str },
    #[error("parameter `{name}`: `{value}` is not {expected}")]
    BadValue {
        name: &'static str,
        value: String,
        expected: String,
    },
    #[error("parameter `{name}` applies only when {on} is {when}")]
    Inactive {
        name: &'static str,
        on: &'static str,
        when: &'static str,
    },
}

fn names() -> String {
    SPACE.iter().map(|p| p.name).collect::<Vec<_>>().join(", ")
}

/// One candidate configuration: a value for every active parameter it names.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Configuration(BTreeMap<&'static str, Value>);

impl Configuration {
    /// Parses irace's arguments (`--theta=0.29 --selector=greedy ...`).
    pub fn from_args<S: AsRef<str>>(args: &[S]) -> Result<Self, SpaceError> {
        let pairs = args.iter().map(|arg| {
            let arg = arg.as_ref();
            arg.strip_prefix("--")
                .and_then(|a| a.split_once('='))
                .ok_or_else(|| SpaceError::Malformed(arg.to_owned()))
        });
        Self::from_pairs(pairs)
    }

    /// Parses `(name, value)` pairs (irace's own table: `NA` marks an inactive parameter).
    pub fn from_pairs<'a>(
        pairs: impl IntoIterator<Item = Result<(&'a str, &'a str), SpaceError>>,
    ) -> Result<Self, SpaceError> {
        let mut values = BTreeMap::new();
        for pair in pairs {
            let (name, text) = pair?;
            let parameter = parameter(name)?;
            if text == "NA" {
                continue;
            }
            let value = parameter.parse(text)?;
            if values.insert(parameter.name, value).is_some() {
                return Err(SpaceError::Duplicate {
                    name: parameter.name,
                });
            }
        }
        let config = Self(values);
        config.check_conditions()?;
        Ok(config)
    }

    /// The values of every parameter active in `scenario`; an error if one is outside the space.
    pub fn read(scenario: &Scenario) -> Result<Self, SpaceError> {
        let mut values = BTreeMap::new();
        for p in &SPACE {
            if let Some(value) = p.get(scenario) {
                p.check(value)?;
                values.insert(p.name, value);
            }
        }
        let config = Self(values);
        config.check_conditions()?;
        Ok(config)
    }

    /// Writes every value into `scenario`, in [`SPACE`]'s order (a selector before its
    /// parameter).
    pub fn apply(&self, scenario: &mut Scenario) {
        for p in &SPACE {
            if let Some(&value) = self.0.get(p.name) {
                p.set(scenario, value);
            }
        }
    }

    /// The value of the parameter `name`, if active.
    pub fn get(&self, name: &str) -> Option<Value> {
        self.0.get(name).copied()
    }

    /// The arguments irace would pass for this configuration.
    #[cfg(test)]
    pub fn to_args(&self) -> Vec<String> {
        SPACE
            .iter()
            .filter_map(|p| self.get(p.name).map(|v| format!("--{}={v}", p.name)))
            .collect()
    }

    fn check_conditions(&self) -> Result<(), SpaceError> {
        for p in &SPACE {
            if let (Some((on, when)), true) = (p.condition, self.0.contains_key(p.name))
                && self.get(on) != Some(Value::Choice(when))
            {
                return Err(SpaceError::Inactive {
                    name: p.name,
                    on,
                    when,
                });
            }
        }
        Ok(())
    }
}

/// The parameter called `name`.
pub fn parameter(name: &str) -> Result<&'static Parameter, SpaceError> {
    SPACE
        .iter()
        .find(|p| p.name == name)
        .ok_or_else(|| SpaceError::Unknown(name.to_owned()))
}

impl Parameter {
    /// Parses and range-checks one value.
    pub fn parse(&self, text: &str) -> Result<Value, SpaceError> {
        let value = match self.domain {
            Domain::Real { .. } => text.parse().ok().map(Value::Real),
            Domain::Integer { .. } => text.parse().ok().map(Value::Integer),
            Domain::Choice { options, .. } => options
                .iter()
                .find(|&&o| o == text)
                .map(|&o| Value::Choice(o)),
        };
        let value = value.ok_or_else(|| self.bad(text))?;
        self.check(value)?;
        Ok(value)
    }

    /// The value fits the domain's type and range.
    fn check(&self, value: Value) -> Result<(), SpaceError> {
        let fits = match (self.domain, value) {
            (Domain::Real { lo, hi, .. }, Value::Real(x)) => (lo..=hi).contains(&x),
            (Domain::Integer { lo, hi, .. }, Value::Integer(n)) => (lo..=hi).contains(&n),
            (Domain::Choice { options, .. }, Value::Choice(s)) => options.contains(&s),
            _ => false,
        };
        if fits {
            Ok(())
        } else {
            Err(self.bad(&value.to_string()))
        }
    }

    fn bad(&self, text: &str) -> SpaceError {
        SpaceError::BadValue {
            name: self.name,
            value: text.to_owned(),
            expected: self.expected(),
        }
    }

    /// The domain in words, for error messages.
    pub fn expected(&self) -> String {
        match self.domain {
            Domain::Real { lo, hi, .. } => format!("a number in [{lo}, {hi}]"),
            Domain::Integer { lo, hi, .. } => format!("an integer in [{lo}, {hi}]"),
            Domain::Choice { options, .. } => format!("one of {}", options.join(", ")),
        }
    }

    fn get(&self, scenario: &Scenario) -> Option<Value> {
        match self.domain {
            Domain::Real { get, .. } => get(scenario).map(Value::Real),
            Domain::Integer { get, .. } => get(scenario).map(Value::Integer),
            Domain::Choice { get, .. } => get(scenario).map(Value::Choice),
        }
    }

    /// Writes a value of the domain's type; [`Configuration`] only holds checked values.
    fn set(&self, scenario: &mut Scenario, value: Value) {
        match (self.domain, value) {
            (Domain::Real { set, .. }, Value::Real(x)) => set(scenario, x),
            (Domain::Integer { set, .. }, Value::Integer(n)) => set(scenario, n),
            (Domain::Choice { set, .. }, Value::Choice(s)) => set(scenario, s),
            _ => {}
        }
    }
}

const fn real(
    lo: f64,
    hi: f64,
    get: fn(&Scenario) -> Option<f64>,
    set: fn(&mut Scenario, f64),
) -> Domain {
    Domain::Real {
        lo,
        hi,
        log: false,
        get,
        set,
    }
}

/// The choice-function weights (α, β) of the scenario, if it uses the choice function.
fn choice_weights(s: &Scenario) -> Option<(f64, f64)> {
    match s.swarm.agent.credit {
        CreditConfig::ChoiceFunction { alpha, beta } => Some((alpha, beta)),
        CreditConfig::MeanReward => None,
    }
}

/// Sets one choice-function weight (switching to the choice function, Table 1's other weight).
fn set_choice_weight(s: &mut Scenario, update: impl FnOnce(&mut f64, &mut f64)) {
    let (mut alpha, mut beta) =
        choice_weights(s).unwrap_or((ChoiceFunction::PAPER_ALPHA, ChoiceFunction::PAPER_BETA));
    update(&mut alpha, &mut beta);
    s.swarm.agent.credit = CreditConfig::ChoiceFunction { alpha, beta };
}

/// ε of an ε-greedy selector, and the temperature of softmax, before irace sets them.
const DEFAULT_EPSILON: f64 = 0.1;
const DEFAULT_TEMPERATURE: f64 = 0.1;

/// The space, in the order parameters are applied.
pub static SPACE: [Parameter; 15] = [
    Parameter {
        name: "theta",
        doc: "θ, learning rate of Eq. 3 (Table 1: 0.29)",
        domain: real(
            0.0,
            1.0,
            |s| Some(s.swarm.agent.learning.theta),
            |s, x| s.swarm.agent.learning.theta = x,
        ),
        condition: None,
        toml_key: "swarm.agent.learning.theta",
    },
    Parameter {
        name: "alpha",
        doc: "α, weight of the last objective value in Eq. 1 (Table 1: 0.99)",
        domain: real(
            0.0,
            1.0,
            |s| choice_weights(s).map(|w| w.0),
            |s, x| set_choice_weight(s, |alpha, _| *alpha = x),
        ),
        condition: None,
        toml_key: "swarm.agent.credit",
    },
    Parameter {
        name: "beta",
        doc: "β, weight of the pairwise objective value f^{ij} in Eq. 1 (Table 1: 0.01)",
        domain: real(
            0.0,
            1.0,
            |s| choice_weights(s).map(|w| w.1),
            |s, x| set_choice_weight(s, |_, beta| *beta = x),
        ),
        condition: None,
        toml_key: "swarm.agent.credit",
    },
    Parameter {
        name: "gamma",
        doc: "γ, weight of the bandit term M of Eq. 1–2 (Table 1: 0.9)",
        domain: real(
            0.0,
            2.0,
            |s| Some(s.swarm.agent.learning.gamma),
            |s, x| s.swarm.agent.learning.gamma = x,
        ),
        condition: None,
        toml_key: "swarm.agent.learning.gamma",
    },
    Parameter {
        name: "reward_scale",
        doc: "how f enters Eq. 1: raw, divided by its running maximum (the project's default) or by its recent mean",
        domain: Domain::Choice {
            options: &["raw", "running-max", "recent-mean"],
            get: |s| Some(s.swarm.agent.learning.reward_scale.name()),
            set: |s, v| {
                s.swarm.agent.learning.reward_scale = RewardScale::ALL
                    .into_iter()
                    .find(|scale| scale.name() == v)
                    .unwrap_or_default()
            },
        },
        condition: None,
        toml_key: "swarm.agent.learning.reward_scale",
    },
    Parameter {
        name: "selector",
        doc: "heuristic selection (Table 1: roulette wheel)",
        domain: Domain::Choice {
            options: &["roulette", "greedy", "epsilon-greedy", "softmax"],
            get: |s| Some(s.swarm.agent.selector.name()),
            set: |s, v| {
                s.swarm.agent.selector = match v {
                    "greedy" => AnySelector::Greedy,
                    "epsilon-greedy" => AnySelector::EpsilonGreedy {
                        epsilon: DEFAULT_EPSILON,
                    },
                    "softmax" => AnySelector::Softmax {
                        temperature: DEFAULT_TEMPERATURE,
                    },
                    _ => AnySelector::Roulette,
                }
            },
        },
        condition: None,
        toml_key: "swarm.agent.selector",
    },
    Parameter {
        name: "epsilon",
        doc: "ε of ε-greedy selection: the share of uniformly random choices",
        domain: real(
            0.01,
            0.5,
            |s| match s.swarm.agent.selector {
                AnySelector::EpsilonGreedy { epsilon } => Some(epsilon),
                _ => None,
            },
            |s, epsilon| s.swarm.agent.selector = AnySelector::EpsilonGreedy { epsilon },
        ),
        condition: Some(("selector", "epsilon-greedy")),
        toml_key: "swarm.agent.selector",
    },
    Parameter {
        name: "temperature",
        doc: "temperature of softmax selection over the scores ĥ",
        domain: Domain::Real {
            lo: 0.01,
            hi: 2.0,
            log: true,
            get: |s| match s.swarm.agent.selector {
                AnySelector::Softmax { temperature } => Some(temperature),
                _ => None,
            },
            set: |s, temperature| s.swarm.agent.selector = AnySelector::Softmax { temperature },
        },
        condition: Some(("selector", "softmax")),
        toml_key: "swarm.agent.selector",
    },
    Parameter {
        name: "delta",
        doc: "δ, the group acceptance threshold Σ d_n / N ≥ δ (Table 1: 0.5)",
        domain: real(
            0.0,
            1.0,
            |s| Some(s.swarm.vote.delta),
            |s, x| s.swarm.vote.delta = x,
        ),
        condition: None,
        toml_key: "swarm.vote.delta",
    },
    Parameter {
        name: "max_rounds",
        doc: "vote rounds before the binding fallback (Fig. 2's bound; project default 5)",
        domain: Domain::Integer {
            lo: 1,
            hi: 10,
            get: |s| Some(i64::from(s.swarm.vote.max_rounds)),
            set: |s, n| s.swarm.vote.max_rounds = u32::try_from(n).unwrap_or(1),
        },
        condition: None,
        toml_key: "swarm.vote.max_rounds",
    },
    Parameter {
        name: "s_x",
        doc: "S_x of flocking's alignment vector, metres (Table 1: 0.5)",
        domain: real(
            0.1,
            2.0,
            |s| Some(s.swarm.behaviours.flocking.s_x),
            |s, x| s.swarm.behaviours.flocking.s_x = x,
        ),
        condition: None,
        toml_key: "swarm.behaviours.flocking.s_x",
    },
    Parameter {
        name: "s_z",
        doc: "S_z of flocking's alignment vector, metres (Table 1: 0.5)",
        domain: real(
            0.1,
            2.0,
            |s| Some(s.swarm.behaviours.flocking.s_z),
            |s, x| s.swarm.behaviours.flocking.s_z = x,
        ),
        condition: None,
        toml_key: "swarm.behaviours.flocking.s_z",
    },
    Parameter {
        name: "k_rise",
        doc: "K_rise of avoidance, v_multi = 1 − exp(−K_rise d / R_avoid) (Table 1: 1.0)",
        domain: real(
            0.1,
            5.0,
            |s| Some(s.swarm.behaviours.avoidance.k_rise),
            |s, x| s.swarm.behaviours.avoidance.k_rise = x,
        ),
        condition: None,
        toml_key: "swarm.behaviours.avoidance.k_rise",
    },
    Parameter {
        name: "k_omega",
        doc: "K_ω of avoidance's turn law, rad/s per radian (Table 1: 10)",
        domain: real(
            1.0,
            20.0,
            |s| Some(s.swarm.behaviours.avoidance.k_omega),
            |s, x| s.swarm.behaviours.avoidance.k_omega = x,
        ),
        condition: None,
        toml_key: "swarm.behaviours.avoidance.k_omega",
    },
    Parameter {
        name: "r_avoid",
        doc: "R_avoid, metres from the body's edge, at most the IR range 0.53 m (Table 1: 0.46)",
        domain: real(
            0.1,
            0.53,
            |s| Some(s.swarm.behaviours.avoidance.r_avoid_m),
            |s, x| s.swarm.behaviours.avoidance.r_avoid_m = x,
        ),
        condition: None,
        toml_key: "swarm.behaviours.avoidance.r_avoid_m",
    },
];

#[cfg(test)]
pub(crate) mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::tune::table1_scenario as table1;

    #[test]
    fn table1_lies_in_the_space() {
        let config = Configuration::read(&table1()).unwrap();
        let expect = [
            ("theta", Value::Real(0.29)),
            ("alpha", Value::Real(0.99)),
            ("beta", Value::Real(0.01)),
            ("gamma", Value::Real(0.9)),
            ("selector", Value::Choice("roulette")),
            ("delta", Value::Real(0.5)),
            ("s_x", Value::Real(0.5)),
            ("s_z", Value::Real(0.5)),
            ("k_rise", Value::Real(1.0)),
            ("k_omega", Value::Real(10.0)),
            ("r_avoid", Value::Real(0.46)),
        ];
        for (name, value) in expect {
            assert_eq!(config.get(name), Some(value), "{name}");
        }
        assert_eq!(config.get("epsilon"), None);
    }

    #[test]
    fn every_parameter_reads_back_what_it_writes() {
        for p in &SPACE {
            let mut s = table1();
            let value = match p.domain {
                Domain::Real { lo, hi, .. } => Value::Real(lo + (hi - lo) * 0.37),
                Domain::Integer { hi, .. } => Value::Integer(hi),
                Domain::Choice { options, .. } => Value::Choice(options[options.len() - 1]),
            };
            if let Some((on, when)) = p.condition {
                parameter(on).unwrap().set(&mut s, Value::Choice(when));
            }
            p.set(&mut s, value);
            assert_eq!(p.get(&s), Some(value), "{}", p.name);
            s.validate()
                .unwrap_or_else(|e| panic!("{} = {value}: {e}", p.name));
        }
    }

    #[test]
    fn bad_arguments_name_the_parameter() {
        let err = |args: &[&str]| Configuration::from_args(args).unwrap_err().to_string();
        assert!(err(&["--theta=2"]).contains("theta"));
        assert!(err(&["--theta=abc"]).contains("`abc`"));
        assert!(err(&["--thetta=0.1"]).contains("thetta"));
        assert!(err(&["theta"]).contains("--name=value"));
        assert!(err(&["--selector=best"]).contains("roulette, greedy"));
        assert!(err(&["--max_rounds=1.5"]).contains("max_rounds"));
        assert!(err(&["--delta=0.1", "--delta=0.2"]).contains("twice"));
        assert!(err(&["--selector=greedy", "--epsilon=0.1"]).contains("epsilon-greedy"));
        assert!(err(&["--epsilon=0.1"]).contains("epsilon"));
    }

    /// Any configuration of the space.
    pub(crate) fn any_configuration() -> impl Strategy<Value = Configuration> {
        let values: Vec<BoxedStrategy<(&'static str, Value)>> = SPACE
            .iter()
            .filter(|p| p.condition.is_none())
            .map(|p| value_of(p).prop_map(move |v| (p.name, v)).boxed())
            .collect();
        (
            values,
            value_of(parameter("epsilon").unwrap()),
            value_of(parameter("temperature").unwrap()),
        )
            .prop_map(|(pairs, epsilon, temperature)| {
                let mut map: BTreeMap<_, _> = pairs.into_iter().collect();
                match map["selector"] {
                    Value::Choice("epsilon-greedy") => map.insert("epsilon", epsilon),
                    Value::Choice("softmax") => map.insert("temperature", temperature),
                    _ => None,
                };
                Configuration(map)
            })
    }

    /// Any value of one parameter, rounded to irace's 4 digits as irace passes it.
    fn value_of(p: &'static Parameter) -> BoxedStrategy<Value> {
        match p.domain {
            Domain::Real { lo, hi, .. } => (lo..=hi)
                .prop_map(move |x| Value::Real(((x * 1e4).round() / 1e4).clamp(lo, hi)))
                .boxed(),
            Domain::Integer { lo, hi, .. } => (lo..=hi).prop_map(Value::Integer).boxed(),
            Domain::Choice { options, .. } => prop::sample::select(options)
                .prop_map(Value::Choice)
                .boxed(),
        }
    }

    proptest! {
        #[test]
        fn arguments_and_scenarios_round_trip(config in any_configuration()) {
            let parsed = Configuration::from_args(&config.to_args()).unwrap();
            prop_assert_eq!(&parsed, &config);
            let mut s = table1();
            config.apply(&mut s);
            prop_assert!(s.validate().is_ok());
            prop_assert_eq!(Configuration::read(&s).unwrap(), config);
        }
    }
}
