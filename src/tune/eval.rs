//! One experiment of the race: a candidate configuration on one instance, a full cleaning run
//! (Sect. 5), and irace's cost — the negated total area cleaned (irace minimises).

use domain_cleaning::experiment::{RunError, Scenario, run_cleaning};

use super::instances::Instance;
use super::space::Configuration;

/// What a race holds fixed: the swarm's size and the run's length.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Fixed {
    pub robots: usize,
    /// Decision intervals per run (Sect. 5.1: 50).
    pub iterations: u32,
    /// T, seconds (Table 1: 40).
    pub interval_s: f64,
}

impl Fixed {
    /// The scenario every candidate starts from: the project's defaults with these settings.
    pub fn base(&self) -> Scenario {
        let mut s = Scenario {
            robots: self.robots,
            ..Scenario::default()
        };
        s.swarm.iterations = self.iterations;
        s.swarm.interval_s = self.interval_s;
        s.map_iterations.clear();
        s
    }

    /// The same settings as `tune eval` flags, for the target runner.
    pub fn args(&self) -> Vec<String> {
        vec![
            "--robots".into(),
            self.robots.to_string(),
            "--iterations".into(),
            self.iterations.to_string(),
            "--interval-s".into(),
            self.interval_s.to_string(),
        ]
    }

    /// The scenario of `config` on `instance`, validated.
    pub fn scenario(
        &self,
        instance: Instance,
        config: &Configuration,
    ) -> Result<Scenario, RunError> {
        let mut s = self.base();
        s.layout = Some(instance.layout);
        s.seed = instance.seed;
        config.apply(&mut s);
        s.validate()?;
        Ok(s)
    }
}

/// irace's cost of `config` on `instance`: minus the total area cleaned, in unit areas.
pub fn cost(fixed: &Fixed, instance: Instance, config: &Configuration) -> Result<f64, RunError> {
    let scenario = fixed.scenario(instance, config)?;
    let outcome = run_cleaning(&scenario, |_| {}, |_| {})?;
    Ok(-outcome.summary.total_area_cleaned)
}

#[cfg(test)]
mod tests {
    use hh_swarm::sim::facade::Layout;

    use super::*;

    #[test]
    fn a_cost_is_minus_the_area_cleaned_and_repeats_exactly() {
        let fixed = Fixed {
            robots: 2,
            iterations: 2,
            interval_s: 2.0,
        };
        let instance = Instance {
            layout: Layout::Obstacles,
            seed: 9_000_000_001,
        };
        let config = Configuration::from_args(&["--gamma=0.1", "--selector=greedy"]).unwrap();
        let scenario = fixed.scenario(instance, &config).unwrap();
        assert_eq!(scenario.swarm.agent.learning.gamma, 0.1);
        assert_eq!((scenario.robots, scenario.seed), (2, 9_000_000_001));
        let a = cost(&fixed, instance, &config).unwrap();
        assert!(a < 0.0, "{a}");
        assert_eq!(a, cost(&fixed, instance, &config).unwrap());
    }

    #[test]
    fn bad_fixed_settings_are_run_errors() {
        let fixed = Fixed {
            robots: 0,
            iterations: 2,
            interval_s: 2.0,
        };
        let instance = Instance {
            layout: Layout::Flat,
            seed: 9_000_000_000,
        };
        let err = fixed
            .scenario(instance, &Configuration::default())
            .unwrap_err();
        assert!(err.to_string().contains("robots"), "{err}");
    }
}
