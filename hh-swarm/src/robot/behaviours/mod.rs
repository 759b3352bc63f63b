//! The heuristic repository of Sect. 4.3: sweeping, bridging, exploring, circling and flocking.
//!
//! Each behaviour is an [`hh_core::Heuristic`] over one robot's [`BehaviourIo`]: it reads only
//! that robot's own [`Sensors`] (no radio, no global state) and writes one [`Motion`] per control
//! tick. `begin` is called when the behaviour takes over (at the start, or when the vote chooses
//! it after another ran; not when the vote keeps it: hh-core's one meaning of
//! [`Heuristic::begin`]) and resets its phase; `apply` is called every tick. [`repository`] builds the five in a fixed order
//! ([`BehaviourKind::ALL`]); [`FixedBehaviour`] runs one of them as a plain [`Controller`].
//!
//! A swarm run is handed a [`Repository`] (`SwarmConfig::repository`): by default the five, or
//! any subset of them by name, or behaviours from another crate added with [`Repository::push`]
//! (see the root package's `examples/sixth_behaviour.rs`). Its order and names are the ones
//! agents, votes, records and traces use.
//!
//! How the pieces fit:
//! - every command passes through the shared avoidance of [`crate::robot::avoidance`] and the speed
//!   limits of Fig. 4 ([`Driver`]); free robots steer with [`Steering`] and [`Cruise`];
//! - the docking behaviours assemble by neighbour sensing alone (`formation`: lowest id anchors,
//!   nearest free robot claims each free slot, grip when in range and aligned), and move their
//!   rigid structure back and forth without radio (`shuttle`: a member reverses when its own
//!   sensors see the way blocked, or when the structure lags its command);
//! - the free behaviours (exploring, circling, flocking) release every gripper link they find.
//!
//! Docking takes real simulated time (a robot must drive to its slot, align and grip), so
//! switching to a docking behaviour has a real cost; releasing links costs little.
//!
//! [`Controller`]: crate::sim::controller::Controller

mod bridging;
mod circling;
mod exploring;
mod fixed;
mod flocking;
mod formation;
mod inching;
mod repository;
mod scout;
mod shuttle;
mod steering;
mod sweeping;
#[cfg(test)]
mod test_support;

pub use bridging::{Bridging, BridgingParams};
pub use circling::{Circling, CirclingParams};
pub use exploring::{Exploring, ExploringParams};
pub use fixed::FixedBehaviour;
pub use flocking::{Flocking, FlockingParams};
pub use formation::DockingParams;
pub use inching::InchingParams;
pub use repository::{BehaviourFactory, Repository, RepositoryError};
pub use scout::ScoutParams;
pub use shuttle::ShuttleParams;
pub use steering::{Cruise, Driver, Steering};
pub use sweeping::{Sweeping, SweepingParams};

use serde::{Deserialize, Serialize};

use crate::robot::avoidance::{AvoidanceParams, SpeedLimits};
use crate::sim::body::RobotParams;
use crate::sim::controller::{GripperCommand, RobotId, Sensors};
use hh_core::Heuristic;

/// What a behaviour commands in one tick.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Motion {
    /// Linear velocity, m/s, within the robot's limit.
    pub linear_mps: f64,
    /// Angular velocity, rad/s (positive to the left), within the robot's limit.
    pub angular_radps: f64,
    pub gripper: GripperCommand,
}

/// The context a behaviour acts on: one robot's identity and sensors, and its motion command.
#[derive(Debug)]
pub struct BehaviourIo<'a> {
    /// The robot's own id (its radio address), which the docking rules use to break ties.
    pub id: RobotId,
    pub sensors: &'a Sensors,
    pub motion: &'a mut Motion,
}

/// A behaviour of the repository: a heuristic over [`BehaviourIo`] of any lifetime.
pub trait Behaviour: for<'a> Heuristic<BehaviourIo<'a>> + Send + std::fmt::Debug {}

impl<T: for<'a> Heuristic<BehaviourIo<'a>> + Send + std::fmt::Debug> Behaviour for T {}

/// The five behaviours, in the repository's fixed order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BehaviourKind {
    Sweeping,
    Bridging,
    Exploring,
    Circling,
    Flocking,
}

impl BehaviourKind {
    /// All kinds, in repository order.
    pub const ALL: [BehaviourKind; 5] = [
        Self::Sweeping,
        Self::Bridging,
        Self::Exploring,
        Self::Circling,
        Self::Flocking,
    ];

    /// The stable name used in reports, traces and votes.
    pub fn name(self) -> &'static str {
        match self {
            Self::Sweeping => "sweeping",
            Self::Bridging => "bridging",
            Self::Exploring => "exploring",
            Self::Circling => "circling",
            Self::Flocking => "flocking",
        }
    }

    /// Position in the repository (and in [`BehaviourKind::ALL`]).
    pub fn index(self) -> usize {
        self as usize
    }

    /// A fresh behaviour of this kind.
    pub fn build(self, params: &BehaviourParams) -> Box<dyn Behaviour> {
        match self {
            Self::Sweeping => Box::new(Sweeping::new(params)),
            Self::Bridging => Box::new(Bridging::new(params)),
            Self::Exploring => Box::new(Exploring::new(params)),
            Self::Circling => Box::new(Circling::new(params)),
            Self::Flocking => Box::new(Flocking::new(params)),
        }
    }
}

impl std::fmt::Display for BehaviourKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A behaviour name that is not one of the five.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown behaviour `{0}` (expected sweeping, bridging, exploring, circling or flocking)")]
pub struct UnknownBehaviour(pub String);

impl std::str::FromStr for BehaviourKind {
    type Err = UnknownBehaviour;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| UnknownBehaviour(s.to_owned()))
    }
}

/// The repository: one fresh behaviour of each kind, in [`BehaviourKind::ALL`] order.
pub fn repository(params: &BehaviourParams) -> Vec<Box<dyn Behaviour>> {
    BehaviourKind::ALL.iter().map(|k| k.build(params)).collect()
}

/// Every behaviour's parameters. `Default` is Table 1 where the paper gives a value (S_x, S_z,
/// K_rise, K_ω, R_avoid) and Fig. 4 for the robot's limits; the rest are our choices, documented
/// on each field.
///
/// The robot's own quantities (speed limits, body radius) are not behaviour parameters: a
/// scenario sets them once, in `[swarm.robot]` ([`RobotParams`]), and [`Self::for_robot`] copies
/// them here; they are not read from or written to a configuration file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BehaviourParams {
    /// Fig. 4: 0.5 m/s, 0.66 rad/s; always [`RobotParams`]' limits (see [`Self::for_robot`]).
    #[serde(skip)]
    pub limits: SpeedLimits,
    /// Sect. 4.3, Table 1.
    pub avoidance: AvoidanceParams,
    pub steering: SteeringParams,
    pub docking: DockingParams,
    pub sweeping: SweepingParams,
    pub bridging: BridgingParams,
    pub exploring: ExploringParams,
    pub circling: CirclingParams,
    pub flocking: FlockingParams,
}

/// A [`BehaviourParams`] field with a value it cannot take.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BehaviourParamsError {
    #[error("behaviours.{field} must be positive and finite, got {value:?}")]
    NotPositive { field: &'static str, value: f64 },
    #[error("behaviours.{field} must be non-negative and finite, got {value:?}")]
    Negative { field: &'static str, value: f64 },
    #[error("behaviours.{field} must be an interval 0 < lo <= hi, got ({lo:?}, {hi:?})")]
    BadInterval {
        field: &'static str,
        lo: f64,
        hi: f64,
    },
    #[error("behaviours.{field} must be in [0, 1], got {value:?}")]
    NotAFraction { field: &'static str, value: f64 },
    #[error("behaviours.bridging.min_chain_length must be at least 2, got {0}")]
    ChainTooShort(usize),
    #[error(
        "behaviours.bridging.disband_after_s must be less than behaviours.bridging.episode_s ({episode_s:?} s), got {disband_after_s:?}: a chain still forming when the next episode begins starts over and never disbands"
    )]
    DisbandsAfterEpisode {
        disband_after_s: f64,
        episode_s: f64,
    },
}

/// The heading controller every behaviour steers with.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SteeringParams {
    /// Turn rate per radian of heading error, 1/s (default 2.0: the 0.66 rad/s limit is reached
    /// beyond 0.33 rad of error).
    pub heading_gain_per_s: f64,
}

impl Default for SteeringParams {
    fn default() -> Self {
        Self {
            heading_gain_per_s: 2.0,
        }
    }
}

impl BehaviourParams {
    /// These parameters with the robot-dependent ones taken from `robot`: the speed limits, the
    /// body radius, and a grip range inside the gripper's docking range.
    pub fn for_robot(mut self, robot: &RobotParams) -> Self {
        self.limits = SpeedLimits {
            linear_mps: robot.max_linear_mps,
            angular_radps: robot.max_angular_radps,
        };
        self.avoidance.body_radius_m = robot.radius_m;
        self.docking.grip_range_m = self.docking.grip_range_m.min(0.9 * robot.dock_range_m);
        self
    }

    /// Checks that every parameter is finite, that speeds, distances, times and gains are
    /// positive where zero would make a behaviour meaningless, that fractions lie in [0, 1] and
    /// that intervals are ordered.
    pub fn validate(&self) -> Result<(), BehaviourParamsError> {
        let positive = [
            ("limits.linear_mps", self.limits.linear_mps),
            (
                "bridging.inching.speed_mps",
                self.bridging.inching.speed_mps,
            ),
            ("limits.angular_radps", self.limits.angular_radps),
            ("avoidance.k_rise", self.avoidance.k_rise),
            ("avoidance.r_avoid_m", self.avoidance.r_avoid_m),
            ("avoidance.gap_turn_radps", self.avoidance.gap_turn_radps),
            ("avoidance.body_radius_m", self.avoidance.body_radius_m),
            (
                "avoidance.cruise_speed_mps",
                self.avoidance.cruise_speed_mps,
            ),
            (
                "steering.heading_gain_per_s",
                self.steering.heading_gain_per_s,
            ),
            ("docking.slot_tolerance_m", self.docking.slot_tolerance_m),
            ("docking.grip_range_m", self.docking.grip_range_m),
            ("docking.grip_lateral_m", self.docking.grip_lateral_m),
            ("docking.grip_heading_rad", self.docking.grip_heading_rad),
            ("sweeping.speed_mps", self.sweeping.speed_mps),
            ("bridging.speed_mps", self.bridging.speed_mps),
            ("bridging.scout.speed_mps", self.bridging.scout.speed_mps),
            ("bridging.episode_s", self.bridging.episode_s),
            ("bridging.disband_after_s", self.bridging.disband_after_s),
            ("exploring.max_spread_m", self.exploring.max_spread_m),
            (
                "circling.spiral_initial_radius_m",
                self.circling.spiral_initial_radius_m,
            ),
            ("flocking.arrive_radius_m", self.flocking.arrive_radius_m),
        ];
        let non_negative = [
            ("avoidance.k_omega", self.avoidance.k_omega),
            (
                "avoidance.gap_clearance_rad",
                self.avoidance.gap_clearance_rad,
            ),
            ("docking.slot_gap_m", self.docking.slot_gap_m),
            ("docking.queue_distance_m", self.docking.queue_distance_m),
            (
                "docking.assembly_timeout_s",
                self.docking.assembly_timeout_s,
            ),
            ("circling.spiral_pitch_m", self.circling.spiral_pitch_m),
            (
                "circling.spiral_duration_s",
                self.circling.spiral_duration_s,
            ),
            ("flocking.s_x", self.flocking.s_x),
            ("flocking.s_z", self.flocking.s_z),
            (
                "sweeping.shuttle.reverse_distance_m",
                self.sweeping.shuttle.reverse_distance_m,
            ),
            (
                "sweeping.shuttle.follow_after_s",
                self.sweeping.shuttle.follow_after_s,
            ),
            (
                "sweeping.shuttle.refractory_s",
                self.sweeping.shuttle.refractory_s,
            ),
            (
                "bridging.shuttle.reverse_distance_m",
                self.bridging.shuttle.reverse_distance_m,
            ),
            (
                "bridging.shuttle.follow_after_s",
                self.bridging.shuttle.follow_after_s,
            ),
            (
                "bridging.shuttle.refractory_s",
                self.bridging.shuttle.refractory_s,
            ),
            (
                "bridging.scout.blocked_distance_m",
                self.bridging.scout.blocked_distance_m,
            ),
            (
                "bridging.scout.robot_wait_s",
                self.bridging.scout.robot_wait_s,
            ),
            (
                "bridging.extra_member_wait_s",
                self.bridging.extra_member_wait_s,
            ),
            ("bridging.inching.until_s", self.bridging.inching.until_s),
        ];
        let fractions = [
            (
                "sweeping.shuttle.follow_fraction",
                self.sweeping.shuttle.follow_fraction,
            ),
            (
                "bridging.shuttle.follow_fraction",
                self.bridging.shuttle.follow_fraction,
            ),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(BehaviourParamsError::NotPositive { field, value });
            }
        }
        for (field, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(BehaviourParamsError::Negative { field, value });
            }
        }
        // Infinite is allowed: it leaves inching to chains with no room behind them.
        let after_s = self.bridging.inching.after_s;
        if after_s.is_nan() || after_s < 0.0 {
            return Err(BehaviourParamsError::Negative {
                field: "bridging.inching.after_s",
                value: after_s,
            });
        }
        for (field, value) in fractions {
            if !(0.0..=1.0).contains(&value) {
                return Err(BehaviourParamsError::NotAFraction { field, value });
            }
        }
        let intervals = [
            (
                "exploring.heading_interval_s",
                self.exploring.heading_interval_s,
            ),
            ("circling.line_interval_s", self.circling.line_interval_s),
            (
                "bridging.free_heading_interval_s",
                self.bridging.free_heading_interval_s,
            ),
        ];
        for (field, (lo, hi)) in intervals {
            if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo <= hi) {
                return Err(BehaviourParamsError::BadInterval { field, lo, hi });
            }
        }
        if self.bridging.min_chain_length < 2 {
            return Err(BehaviourParamsError::ChainTooShort(
                self.bridging.min_chain_length,
            ));
        }
        let (disband_after_s, episode_s) = (self.bridging.disband_after_s, self.bridging.episode_s);
        if disband_after_s >= episode_s {
            return Err(BehaviourParamsError::DisbandsAfterEpisode {
                disband_after_s,
                episode_s,
            });
        }
        Ok(())
    }

    /// The shared last stage for a behaviour built from these parameters.
    fn driver(&self) -> Driver {
        Driver::new(
            Steering {
                limits: self.limits,
                heading_gain_per_s: self.steering.heading_gain_per_s,
            },
            self.avoidance,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn repository_has_the_five_in_fixed_order_with_stable_names() {
        let names: Vec<String> = repository(&BehaviourParams::default())
            .iter()
            .map(|b| b.name().to_owned())
            .collect();
        assert_eq!(
            names,
            ["sweeping", "bridging", "exploring", "circling", "flocking"]
        );
        for kind in BehaviourKind::ALL {
            assert_eq!(kind.to_string().parse::<BehaviourKind>(), Ok(kind));
            assert_eq!(BehaviourKind::ALL[kind.index()], kind);
        }
        assert!("mopping".parse::<BehaviourKind>().is_err());
    }

    #[test]
    fn defaults_are_table_1() {
        let p = BehaviourParams::default();
        assert_eq!((p.flocking.s_x, p.flocking.s_z), (0.5, 0.5));
        assert_eq!(
            (
                p.avoidance.k_rise,
                p.avoidance.k_omega,
                p.avoidance.r_avoid_m
            ),
            (1.0, 10.0, 0.46)
        );
        assert_eq!((p.limits.linear_mps, p.limits.angular_radps), (0.5, 0.66));
    }

    #[test]
    fn validation_names_the_bad_field() {
        assert_eq!(BehaviourParams::default().validate(), Ok(()));
        let mut p = BehaviourParams::default();
        p.flocking.s_x = f64::NAN;
        assert!(matches!(
            p.validate(),
            Err(BehaviourParamsError::Negative {
                field: "flocking.s_x",
                ..
            })
        ));
        let mut p = BehaviourParams::default();
        p.exploring.heading_interval_s = (5.0, 1.0);
        assert!(
            p.validate()
                .unwrap_err()
                .to_string()
                .contains("exploring.heading_interval_s")
        );
        let mut p = BehaviourParams::default();
        p.sweeping.shuttle.follow_fraction = 2.0;
        assert!(p.validate().is_err());
        // Inching: a NaN wait and a standing inch are errors; an infinite wait is allowed.
        let mut p = BehaviourParams::default();
        p.bridging.inching.after_s = f64::NAN;
        let message = p.validate().unwrap_err().to_string();
        assert!(message.contains("bridging.inching.after_s"), "{message}");
        p.bridging.inching.after_s = f64::INFINITY;
        assert_eq!(p.validate(), Ok(()));
        p.bridging.inching.speed_mps = 0.0;
        let message = p.validate().unwrap_err().to_string();
        assert!(message.contains("bridging.inching.speed_mps"), "{message}");
        // A chain still forming when the next episode begins starts over: with 45 s of 40 it
        // never disbands, and bridging alone cleaned 2.6 unit areas on gaps-obstacles, not 18.6.
        let mut p = BehaviourParams::default();
        p.bridging.disband_after_s = p.bridging.episode_s + 5.0;
        let message = p.validate().unwrap_err().to_string();
        assert!(
            message.contains("bridging.disband_after_s") && message.contains("episode_s"),
            "{message}"
        );
    }

    #[test]
    fn robot_parameters_carry_over() {
        let robot = RobotParams {
            radius_m: 0.25,
            max_linear_mps: 0.3,
            dock_range_m: 0.02,
            ..RobotParams::default()
        };
        let p = BehaviourParams::default().for_robot(&robot);
        assert_eq!(
            (p.limits.linear_mps, p.avoidance.body_radius_m),
            (0.3, 0.25)
        );
        assert!(p.docking.grip_range_m < 0.02);
    }

    #[test]
    fn params_round_trip_through_toml_and_accept_partial_tables() {
        let p: BehaviourParams = toml::from_str("[flocking]\ns_x = 0.8\n").unwrap();
        assert_eq!(p.flocking.s_x, 0.8);
        assert_eq!(p.flocking.s_z, 0.5);
        let text = toml::to_string(&BehaviourParams::default()).unwrap();
        assert_eq!(
            toml::from_str::<BehaviourParams>(&text).unwrap(),
            BehaviourParams::default()
        );
    }
}
