use hh_core::AnySelector;
use hh_experiment::seeds::run_seed;
use hh_swarm::robot::behaviours::{BehaviourKind, Repository};
use hh_swarm::sim::facade::Layout;
use serde::{Deserialize, Serialize};

use super::ProtocolConfig;
use crate::experiment::Scenario;

/// One arm of the protocol: a selector of the comparison, or one behaviour alone.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Arm {
    Roulette,
    Greedy,
    /// Simple random selection: also the no-learning baseline.
    Random,
    /// The classic single-heuristic baseline: a repository of this behaviour alone, so the
    /// swarm runs it every iteration (no learning; every selector picks the only one).
    Single(BehaviourKind),
}

impl Arm {
    /// The three selectors of Sect. 5.3.
    pub const ALL: [Arm; 3] = [Arm::Roulette, Arm::Greedy, Arm::Random];

    /// The selector the robots run (simple random for a single behaviour, which has no choice).
    pub fn selector(self) -> AnySelector {
        match self {
            Arm::Roulette => AnySelector::Roulette,
            Arm::Greedy => AnySelector::Greedy,
            Arm::Random | Arm::Single(_) => AnySelector::Random,
        }
    }

    /// The arm's name, as in reports and paths: the selector's (`roulette`, `greedy`,
    /// `random`), or `single-<behaviour>`.
    pub fn name(self) -> String {
        match self {
            Arm::Single(kind) => format!("single-{}", kind.name()),
            _ => self.selector().name().to_owned(),
        }
    }

    /// Learning on: the roulette and greedy arms.
    pub fn learns(self) -> bool {
        matches!(self, Arm::Roulette | Arm::Greedy)
    }
}

/// One run of the protocol.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct RunKey {
    pub layout: Layout,
    pub arm: Arm,
    pub index: u32,
}

impl RunKey {
    /// The run whose cleaning maps the report draws (Fig. 5): the first of the roulette arm.
    pub fn map_run(layout: Layout) -> Self {
        Self {
            layout,
            arm: Arm::Roulette,
            index: 0,
        }
    }

    /// Whether this run keeps its cleaning maps for the report ([`RunKey::map_run`]).
    pub fn keeps_maps(&self) -> bool {
        *self == Self::map_run(self.layout)
    }

    /// Where its result is stored: `flat/roulette/007`.
    pub fn path(&self) -> String {
        format!("{}/{}/{:03}", self.layout, self.arm.name(), self.index)
    }

    /// Its seed: a function of the batch seed, the layout and the index only, so every arm of a
    /// layout meets the same facade and start with run `index` (a paired design), and the
    /// seed never depends on how many runs or threads the batch has.
    pub fn seed(&self, batch_seed: u64) -> u64 {
        let layout = Layout::ALL
            .iter()
            .position(|&l| l == self.layout)
            .unwrap_or(0) as u64;
        run_seed(batch_seed, &[layout, u64::from(self.index)])
    }

    /// The scenario of this run: the batch's robots, intervals and hyper-parameters on this
    /// layout, with this arm's selector (learning off for random: the paper's baseline), and
    /// for a single-behaviour arm a repository of that behaviour alone.
    pub fn scenario(&self, config: &ProtocolConfig) -> Scenario {
        let mut scenario = Scenario::paper(self.layout, config.robots, self.seed(config.seed));
        scenario.swarm = config.swarm.clone();
        scenario.cleaning = config.cleaning;
        scenario.swarm.iterations = config.iterations;
        scenario.swarm.agent.selector = self.arm.selector();
        scenario.swarm.learning = self.arm.learns();
        if let Arm::Single(kind) = self.arm {
            scenario.swarm.repository = Repository::of(&[kind]);
        }
        scenario.map_iterations.clear();
        scenario
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arms_of_one_layout_share_seeds_and_layouts_do_not() {
        let key = |layout, arm, index| RunKey { layout, arm, index };
        let a = key(Layout::Gaps, Arm::Roulette, 3).seed(9);
        assert_eq!(a, key(Layout::Gaps, Arm::Random, 3).seed(9));
        assert_ne!(a, key(Layout::Flat, Arm::Roulette, 3).seed(9));
        assert_ne!(a, key(Layout::Gaps, Arm::Roulette, 4).seed(9));
        assert_eq!(
            key(Layout::GapsObstacles, Arm::Greedy, 7).path(),
            "gaps-obstacles/greedy/007"
        );
    }

    #[test]
    fn the_random_arm_is_the_no_learning_baseline() {
        let s = RunKey {
            layout: Layout::Flat,
            arm: Arm::Random,
            index: 0,
        }
        .scenario(&ProtocolConfig::default());
        assert!(!s.swarm.learning);
        assert_eq!(s.swarm.effective_agent().selector, AnySelector::Random);
    }

    #[test]
    fn a_single_behaviour_arm_runs_that_behaviour_alone_on_the_paired_seed() {
        let key = RunKey {
            layout: Layout::Gaps,
            arm: Arm::Single(BehaviourKind::Bridging),
            index: 2,
        };
        let s = key.scenario(&ProtocolConfig::default());
        assert_eq!(
            s.swarm.repository,
            Repository::of(&[BehaviourKind::Bridging])
        );
        assert!(!s.swarm.learning);
        assert_eq!(key.path(), "gaps/single-bridging/002");
        let paired = RunKey {
            arm: Arm::Roulette,
            ..key
        };
        assert_eq!(key.seed(5), paired.seed(5));
        assert_eq!(s.seed, paired.scenario(&ProtocolConfig::default()).seed);
    }
}
