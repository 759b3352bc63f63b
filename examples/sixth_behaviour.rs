//! A sixth behaviour, written outside hh-swarm, run in a swarm beside the paper's five.
//!
//! `zigzag` is a boustrophedon: drive along x, tilted a little up or down, and at every gap,
//! facade edge or obstacle ahead turn round and come back on a new lane, the way a person mops
//! a floor. It is an ordinary [`hh_core::Heuristic`] over one robot's [`BehaviourIo`]: it reads the robot's own
//! sensors and steers through the shared avoidance ([`Driver`]), so it falls into no gap the
//! others would not. It joins the repository by name ([`Repository::push`]); the agents, the
//! vote, the records and `heuristic_usage` take k = 6 and its name from there.
//!
//! ```sh
//! cargo run --release --example sixth_behaviour -- [LAYOUT] [SEEDS] [ITERATIONS]
//! ```
//! runs a learning swarm of ten robots with the six on each seed (default: gaps, 3 seeds, 50
//! iterations), then zigzag alone (the fixed-behaviour baseline) on the same seeds, and prints
//! how often the swarm chose each behaviour and the area it cleaned.

use std::f64::consts::{FRAC_PI_2, PI};

use domain_cleaning::experiment::{CleaningSummary, Scenario, run_cleaning};
use hh_core::Heuristic;
use hh_swarm::robot::avoidance::Reaction;
use hh_swarm::robot::behaviours::{
    Behaviour, BehaviourIo, BehaviourParams, Driver, Repository, Steering,
};
use hh_swarm::sim::facade::Layout;
use rand::Rng;

/// The sixth behaviour: back and forth along x, shifting its lane at every turn.
#[derive(Clone, Debug)]
struct Zigzag {
    driver: Driver,
    /// +1 driving towards +x, −1 towards −x.
    direction: f64,
    /// Tilt of the current lane, radians: up or down by this much so successive lanes differ.
    tilt: f64,
}

impl Zigzag {
    fn new(params: &BehaviourParams) -> Self {
        let steering = Steering {
            limits: params.limits,
            heading_gain_per_s: params.steering.heading_gain_per_s,
        };
        Self {
            driver: Driver::new(steering, params.avoidance),
            direction: 1.0,
            tilt: 0.2,
        }
    }

    /// The heading of the current lane.
    fn heading(&self) -> f64 {
        if self.direction > 0.0 {
            self.tilt
        } else {
            PI - self.tilt
        }
    }
}

impl<'a> Heuristic<BehaviourIo<'a>> for Zigzag {
    fn name(&self) -> &str {
        "zigzag"
    }

    fn begin(&mut self, io: &mut BehaviourIo<'a>, rng: &mut dyn Rng) {
        self.driver.reset();
        // Carry on whichever way the robot faces; tilt up or down at random.
        self.direction = io.sensors.pose.heading.cos().signum();
        self.tilt = random_tilt(rng);
    }

    fn apply(&mut self, io: &mut BehaviourIo<'a>, rng: &mut dyn Rng) {
        let pose = io.sensors.pose;
        let steering = self.driver.steering;
        let desired =
            steering.steer_heading(self.heading() - pose.heading, steering.limits.linear_mps);
        match self.driver.drive_free(io, desired, rng) {
            Reaction::Clear => {}
            // Something ahead while on the lane: the next lane runs the other way, tilted up or
            // down at random (so a robot pressed against the facade's top or bottom edge soon
            // leaves it). Not while still turning onto a lane, or it would spin on the spot.
            reaction => {
                let on_lane = (self.heading() - pose.heading).cos() > 0.8;
                let ahead = match reaction {
                    Reaction::Obstacle(o) => o.bearing.abs() < FRAC_PI_2,
                    _ => true,
                };
                if on_lane && ahead {
                    self.direction = -self.direction;
                    self.tilt = random_tilt(rng);
                }
            }
        }
    }
}

/// ±0.2 rad, at random.
fn random_tilt(rng: &mut dyn Rng) -> f64 {
    if rng.next_u32().is_multiple_of(2) {
        0.2
    } else {
        -0.2
    }
}

/// The five of Sect. 4.3 and zigzag.
fn six() -> Repository {
    Repository::standard().with("zigzag", |p: &BehaviourParams| -> Box<dyn Behaviour> {
        Box::new(Zigzag::new(p))
    })
}

/// Zigzag alone: the fixed-behaviour baseline.
fn zigzag_alone() -> Repository {
    Repository::empty().with("zigzag", |p: &BehaviourParams| -> Box<dyn Behaviour> {
        Box::new(Zigzag::new(p))
    })
}

fn scenario(layout: Layout, seed: u64, iterations: u32, repository: Repository) -> Scenario {
    let mut s = Scenario::paper(layout, 10, seed);
    s.swarm.iterations = iterations;
    s.swarm.repository = repository;
    s.map_iterations.clear();
    s
}

fn run(s: &Scenario) -> CleaningSummary {
    run_cleaning(s, |_| {}, |_| {})
        .unwrap_or_else(|e| panic!("{e}"))
        .summary
}

fn main() {
    let mut args = std::env::args().skip(1);
    let layout: Layout = args
        .next()
        .map_or(Ok(Layout::Gaps), |a| a.parse())
        .unwrap_or_else(|e| panic!("{e}"));
    let seeds: u64 = args
        .next()
        .map_or(3, |a| a.parse().expect("SEEDS: a count"));
    let iterations: u32 = args
        .next()
        .map_or(50, |a| a.parse().expect("ITERATIONS: a count"));
    for (label, repository) in [
        ("learning over six", six()),
        ("zigzag alone", zigzag_alone()),
    ] {
        println!("{label} on {layout}, {seeds} seeds × {iterations} iterations:");
        let names: Vec<&str> = repository.names().collect();
        let mut usage = vec![0u32; names.len()];
        let (mut area, mut lost, mut reached) = (0.0, 0, 0);
        for seed in 1..=seeds {
            let s = run(&scenario(layout, seed, iterations, repository.clone()));
            for (i, name) in names.iter().enumerate() {
                usage[i] += s.heuristic_usage.get(*name).copied().unwrap_or(0);
            }
            area += s.total_area_cleaned;
            lost += s.robots_lost;
            reached += s.surfaces_reached;
            println!(
                "  seed {seed}: {:.2} unit areas, {} robots lost, {}/{} surfaces, zigzag chosen in {} iterations",
                s.total_area_cleaned,
                s.robots_lost,
                s.surfaces_reached,
                s.surfaces,
                s.heuristic_usage.get("zigzag").copied().unwrap_or(0)
            );
        }
        let total: u32 = usage.iter().sum();
        let shares: Vec<String> = names
            .iter()
            .zip(&usage)
            .map(|(n, &u)| {
                format!(
                    "{n} {:.0} %",
                    100.0 * f64::from(u) / f64::from(total.max(1))
                )
            })
            .collect();
        println!(
            "  usage: {}; mean {:.2} unit areas, {:.1} surfaces reached, {lost} robots lost",
            shares.join(", "),
            area / seeds as f64,
            reached as f64 / seeds as f64
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn short(repository: Repository) -> Scenario {
        let mut s = scenario(Layout::Flat, 2, 4, repository);
        s.robots = 4;
        s.swarm.interval_s = 10.0;
        s
    }

    #[test]
    fn the_six_run_together_and_the_records_name_zigzag() {
        let r = six();
        assert_eq!(r.len(), 6);
        let s = short(r).swarm_config();
        s.validate().unwrap();
        let outcome = run_cleaning(&short(six()), |_| {}, |_| {}).unwrap();
        assert_eq!(
            outcome.summary.behaviours,
            [
                "sweeping",
                "bridging",
                "exploring",
                "circling",
                "flocking",
                "zigzag"
            ]
        );
        assert_eq!(outcome.summary.heuristic_usage.values().sum::<u32>(), 4);
        for it in &outcome.iterations {
            let chosen = it.chosen.as_deref().unwrap();
            assert!(outcome.summary.behaviours.iter().any(|b| b == chosen));
        }
    }

    #[test]
    fn zigzag_alone_runs_every_iteration_and_cleans() {
        let s = run(&short(zigzag_alone()));
        assert_eq!(s.heuristic_usage.get("zigzag"), Some(&4));
        assert!(s.total_area_cleaned > 0.5, "{}", s.total_area_cleaned);
        assert_eq!(s.robots_lost, 0);
    }
}
