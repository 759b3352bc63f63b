//! The swarm run end to end: hyper-heuristic robots on a real simulated facade, voting by radio.

use hh_swarm::robot::hyper::{PeerTable, SwarmObjective};
use hh_swarm::run::{SwarmConfig, SwarmReport, SwarmRun};
use hh_swarm::sim::controller::Sensors;
use hh_swarm::sim::facade::{Layout, Placement, place_robots};

/// A simple objective: distance travelled per second over the interval.
#[derive(Clone, Default)]
struct Travel {
    metres: f64,
}

impl SwarmObjective for Travel {
    fn begin(&mut self, _sensors: &Sensors, _peers: &PeerTable) {
        self.metres = 0.0;
    }

    fn record(&mut self, sensors: &Sensors, _peers: &PeerTable) {
        self.metres += sensors.odometry_m;
    }

    fn finish(&mut self, _sensors: &Sensors, _peers: &PeerTable, interval_s: f64) -> f64 {
        self.metres / interval_s
    }
}

fn short_config(seed: u64) -> SwarmConfig {
    let mut config = SwarmConfig {
        iterations: 4,
        interval_s: 8.0,
        ..SwarmConfig::default()
    };
    config.sim.seed = seed;
    config
}

fn run(layout: Layout, robots: usize, config: SwarmConfig) -> SwarmReport {
    let facade = layout.generate(config.sim.seed).unwrap();
    let starts = place_robots(
        &facade,
        robots,
        config.robot.radius_m,
        0.1,
        Placement::OnSurface(facade.largest_surface()),
        config.sim.seed,
    )
    .unwrap();
    SwarmRun::new(facade, &starts, config, Travel::default())
        .unwrap()
        .run(&mut (), |_, _, _| {})
}

#[test]
fn without_faults_every_robot_commits_the_same_choice_each_interval() {
    let report = run(Layout::Flat, 8, short_config(1));
    assert_eq!(report.iterations.len(), 4);
    for r in &report.iterations {
        assert_eq!(r.uncommitted, 0, "{r:?}");
        assert_eq!(r.agreement, 1.0, "{r:?}");
        assert!(r.chosen.is_some());
        assert!(r.mean_value.is_finite() && r.mean_value >= 0.0);
    }
    assert_eq!(report.heuristic_usage.values().sum::<u32>(), 4);
}

#[test]
fn a_run_is_a_pure_function_of_its_seed() {
    let a = run(Layout::Obstacles, 6, short_config(7));
    let b = run(Layout::Obstacles, 6, short_config(7));
    assert_eq!(a, b);
    let c = run(Layout::Obstacles, 6, short_config(8));
    assert_ne!(a.iterations, c.iterations);
}

#[test]
fn with_half_the_messages_lost_and_three_of_ten_robots_killed_every_live_robot_commits() {
    let mut config = short_config(3);
    config.sim.radio.loss_probability = 0.5;
    config.faults.kill_share = 0.3;
    config.faults.kill_at_s = 1.0;
    let report = run(Layout::Flat, 10, config.clone());
    let deadline = u64::from(config.vote.deadline_ticks);
    for r in &report.iterations {
        assert_eq!(r.robots_alive, 7, "{r:?}");
        assert_eq!(r.uncommitted, 0, "{r:?}");
        assert!(r.vote_ticks <= deadline, "{r:?}");
        assert!(r.messages_lost > 0);
    }
    assert_eq!(report.robots_killed, 3);
    assert!(
        report.mean_agreement() >= 0.7,
        "agreement {}",
        report.mean_agreement()
    );
}

#[test]
fn a_proposer_killed_mid_vote_does_not_stall_the_swarm() {
    let mut config = short_config(5);
    config.faults.kill_proposer_in_iteration = Some(1);
    let report = run(Layout::Flat, 6, config);
    assert_eq!(report.robots_killed, 1);
    for r in &report.iterations[1..] {
        assert_eq!((r.robots_alive, r.uncommitted), (5, 0), "{r:?}");
    }
}
