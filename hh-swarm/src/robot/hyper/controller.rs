use hh_core::{Agent, AgentConfig, ConfigError, HeuristicRun, ObjectiveError};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::robot::behaviours::{
    Behaviour, BehaviourIo, BehaviourKind, BehaviourParams, Motion, Repository,
};
use crate::robot::hyper::{Beacon, IntervalEnd, SwarmMessage, SwarmObjective};
use crate::robot::vote::{Commit, GroupDecision, VoteMessage, VoteParams};
use crate::sim::controller::{Actuators, Controller, Inbox, RobotId, Sensors};
use crate::sim::derive_seed;

/// What one robot made of one decision interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IntervalOutcome {
    pub interval: u32,
    /// The heuristic the robot ran once the interval's vote ended (before that, the previous
    /// interval's heuristic keeps running).
    pub heuristic: usize,
    /// Its objective value `f_t`, or why it was refused.
    pub value: Result<f64, ObjectiveError>,
    /// How the interval's vote ended on this robot (`None`: it never committed).
    pub commit: Option<Commit>,
}

/// The hyper-heuristic controller every robot runs (Fig. 1 on a robot): its own agent, the
/// behaviour repository, the group-decision protocol and the domain's objective.
///
/// Each control tick: read the radio (beacons go to the objective, vote messages to the vote);
/// at an interval boundary score the interval that ended (`f_t`, Eq. 1–3) and open the vote on
/// the next; advance the vote and, on a commit, switch behaviour; run the current behaviour;
/// record the tick for the objective.
///
/// A behaviour's `begin` is called when it takes over — at the first tick, and whenever the vote
/// commits a behaviour other than the one running — not when the vote keeps the one running:
/// hh-core's one meaning of [`hh_core::Heuristic::begin`].
pub struct HyperHeuristicRobot<O> {
    settings: RobotSettings,
    /// The id and seed `init` was given, so `reset` can start over.
    identity: Option<(RobotId, u64)>,
    /// The objective as given, which `reset` starts over from.
    fresh_objective: O,
    objective: O,
    behaviours: Vec<Box<dyn Behaviour>>,
    brain: Option<Brain>,
    motion: Motion,
    votes_out: Vec<(Option<RobotId>, VoteMessage)>,
    outcomes: Vec<IntervalOutcome>,
    pending_commit: Option<Commit>,
}

/// What a robot's software is configured with (the run builds it from its configuration:
/// `SwarmConfig::robot_settings`).
#[derive(Clone, Debug)]
pub struct RobotSettings {
    /// The agent the robot runs (already simple random when `learning` is off).
    pub agent: AgentConfig,
    /// The group vote's parameters (δ, rounds, timings).
    pub vote: VoteParams,
    /// The behaviours it chooses from, in order.
    pub repository: Repository,
    /// The behaviours' parameters, with the robot's own quantities filled in.
    pub behaviours: BehaviourParams,
    /// Whether the agent learns from `f_t` (off: values are recorded, not observed).
    pub learning: bool,
    /// Decision intervals in the run: no vote opens at the last boundary.
    pub iterations: u32,
    /// Length T of one decision interval, seconds.
    pub interval_s: f64,
    /// Ticks in one decision interval (at least one).
    pub ticks_per_interval: u64,
    /// Broadcast a position beacon every this many ticks (`None`: no beacons).
    pub beacon_period_ticks: Option<u32>,
    /// Robots in the swarm (the vote's back-off window grows with it).
    pub swarm_size: usize,
}

/// The state built in `init`, once the robot knows its id and seed.
struct Brain {
    id: RobotId,
    agent: Agent,
    vote: GroupDecision,
    rng: ChaCha8Rng,
    running: usize,
    begun: bool,
}

impl<O: SwarmObjective> HyperHeuristicRobot<O> {
    /// A robot with `settings`, scoring with `objective`. The agent's configuration (for the
    /// repository's size) and the vote's parameters are checked here, so that `init` cannot fail.
    pub fn new(settings: RobotSettings, objective: O) -> Result<Self, ConfigError> {
        Agent::new(settings.repository.len(), &settings.agent, 0)?;
        settings.vote.validate()?;
        Ok(Self {
            behaviours: settings.repository.build(&settings.behaviours),
            settings,
            identity: None,
            fresh_objective: objective.clone(),
            objective,
            brain: None,
            motion: Motion::default(),
            votes_out: Vec::new(),
            outcomes: Vec::new(),
            pending_commit: None,
        })
    }

    /// The intervals this robot has finished, in order.
    pub fn outcomes(&self) -> &[IntervalOutcome] {
        &self.outcomes
    }

    /// The robot's agent (scores, counts), once initialised.
    pub fn agent(&self) -> Option<&Agent> {
        self.brain.as_ref().map(|b| &b.agent)
    }

    /// The repository's index of the behaviour running now.
    pub fn running_index(&self) -> Option<usize> {
        self.brain.as_ref().map(|b| b.running)
    }

    /// The behaviour running now, if it is one of the five.
    pub fn running(&self) -> Option<BehaviourKind> {
        self.running_index()
            .and_then(|i| self.settings.repository.kind(i))
    }

    /// The name of the behaviour running now.
    pub fn running_name(&self) -> Option<&str> {
        self.running_index()
            .and_then(|i| self.settings.repository.name(i))
    }

    /// The repository this robot chooses from.
    pub fn repository(&self) -> &Repository {
        &self.settings.repository
    }

    /// Whether this robot is proposing in a vote right now.
    pub fn is_proposing(&self) -> bool {
        self.brain.as_ref().is_some_and(|b| b.vote.is_proposing())
    }

    /// The interval whose vote this robot is in (or last finished).
    pub fn vote_interval(&self) -> Option<u32> {
        self.brain.as_ref().map(|b| b.vote.interval())
    }

    /// The robot's objective, as it stands now.
    pub fn objective(&self) -> &O {
        &self.objective
    }
}

impl<O: SwarmObjective> Controller for HyperHeuristicRobot<O> {
    type Message = SwarmMessage;
    type DomainReading = O::Reading;

    fn init(&mut self, id: RobotId, seed: u64) {
        self.identity = Some((id, seed));
        let agent = Agent::new(self.behaviours.len(), &self.settings.agent, seed)
            .expect("the agent configuration was validated when the robot was built");
        let vote = GroupDecision::new(
            id,
            self.settings.vote,
            self.settings.swarm_size,
            derive_seed(seed, 1),
        )
        .expect("the vote parameters were validated when the robot was built");
        let running = agent.current();
        self.brain = Some(Brain {
            id,
            agent,
            vote,
            rng: ChaCha8Rng::seed_from_u64(derive_seed(seed, 2)),
            running,
            begun: false,
        });
    }

    fn control_step(
        &mut self,
        sensors: &Sensors,
        reading: &O::Reading,
        inbox: Inbox<'_, SwarmMessage>,
        actuators: &mut Actuators<SwarmMessage>,
    ) {
        let Some(brain) = self.brain.as_mut() else {
            return;
        };
        let tick = sensors.tick;
        let mut commit = None;
        {
            let votes_out = &mut self.votes_out;
            let mut send = |to: Option<RobotId>, m: VoteMessage| votes_out.push((to, m));
            for envelope in inbox {
                match envelope.payload {
                    SwarmMessage::Beacon { position } => self.objective.hear_beacon(Beacon {
                        from: envelope.from,
                        position,
                        sent_tick: envelope.sent_tick,
                    }),
                    SwarmMessage::Vote(m) => {
                        if let Some(c) = brain.vote.on_message(
                            &mut brain.agent,
                            envelope.from,
                            m,
                            tick,
                            &mut send,
                        ) {
                            commit = Some(c);
                        }
                    }
                }
            }
            if tick.is_multiple_of(self.settings.ticks_per_interval) {
                let boundary =
                    u32::try_from(tick / self.settings.ticks_per_interval).unwrap_or(u32::MAX);
                if boundary > 0 {
                    let end = IntervalEnd {
                        sensors,
                        interval_s: self.settings.interval_s,
                    };
                    let ran = HeuristicRun {
                        index: brain.running,
                        name: self.settings.repository.name(brain.running).unwrap_or(""),
                        iteration: u64::from(boundary),
                    };
                    let f = self.objective.evaluate(&end, ran);
                    let value = if self.settings.learning {
                        brain.agent.observe(f).map(|()| f)
                    } else if f.is_finite() {
                        Ok(f)
                    } else {
                        Err(ObjectiveError::NotFinite {
                            iteration: u64::from(boundary),
                            value: f,
                        })
                    };
                    self.outcomes.push(IntervalOutcome {
                        interval: boundary - 1,
                        heuristic: brain.running,
                        value,
                        commit: self.pending_commit.take(),
                    });
                }
                if boundary < self.settings.iterations {
                    brain.vote.start(boundary, tick);
                    self.objective.begin(sensors);
                }
            }
            if let Some(c) = brain.vote.on_tick(&mut brain.agent, tick, &mut send) {
                commit = Some(c);
            }
        }
        self.motion = Motion::default();
        let mut io = BehaviourIo {
            id: brain.id,
            sensors,
            motion: &mut self.motion,
        };
        if let Some(c) = commit
            && brain.agent.commit(c.heuristic).is_ok()
        {
            self.pending_commit = Some(c);
            if c.heuristic != brain.running {
                brain.running = c.heuristic;
                brain.begun = false;
            }
        }
        let behaviour = &mut self.behaviours[brain.running];
        if !brain.begun {
            behaviour.begin(&mut io, &mut brain.rng);
            brain.begun = true;
        }
        behaviour.apply(&mut io, &mut brain.rng);
        actuators.set_velocity(self.motion.linear_mps, self.motion.angular_radps);
        actuators.gripper = self.motion.gripper;
        self.objective.record(sensors, reading);
        if let Some(period) = self.settings.beacon_period_ticks
            && tick.is_multiple_of(u64::from(period))
        {
            actuators.broadcast(SwarmMessage::Beacon {
                position: sensors.pose.position,
            });
        }
        actuators.outbox.extend(
            self.votes_out
                .drain(..)
                .map(|(to, m)| (to, SwarmMessage::Vote(m))),
        );
    }

    fn reset(&mut self) {
        self.behaviours = self.settings.repository.build(&self.settings.behaviours);
        self.objective = self.fresh_objective.clone();
        self.outcomes.clear();
        self.pending_commit = None;
        self.votes_out.clear();
        if let Some((id, seed)) = self.identity {
            self.init(id, seed);
        }
    }

    fn tag(&self) -> &str {
        self.running_name().unwrap_or("")
    }
}
