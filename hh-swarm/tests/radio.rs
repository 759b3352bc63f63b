//! The radio inside the simulation: a broadcast at tick t is read at tick t + 1.

mod common;

use common::{Scripted, flat_facade};
use hh_swarm::sim::body::RobotParams;
use hh_swarm::sim::controller::{Pose, RobotId};
use hh_swarm::sim::radio::RadioConfig;
use hh_swarm::sim::{SimConfig, Simulation};

fn three_broadcasters(radio: RadioConfig) -> Simulation<Scripted> {
    let starts = [
        Pose::new(1.0, 1.0, 0.0),
        Pose::new(4.0, 4.0, 0.0),
        Pose::new(7.0, 7.0, 0.0),
    ];
    let controllers = vec![
        Scripted {
            broadcast: true,
            ..Scripted::default()
        };
        3
    ];
    let config = SimConfig {
        radio,
        ..SimConfig::default()
    };
    Simulation::new(
        flat_facade(8.0, 8.0, vec![]),
        RobotParams::default(),
        config,
        &starts,
        controllers,
    )
    .unwrap()
}

#[test]
fn broadcasts_reach_every_other_robot_next_tick() {
    let mut s = three_broadcasters(RadioConfig::default());
    s.run(3, &mut ());
    let got: Vec<Vec<(u64, RobotId)>> =
        s.controllers().iter().map(|c| c.received.clone()).collect();
    assert_eq!(got[0], vec![(1, RobotId(1)), (1, RobotId(2))]);
    assert_eq!(got[2], vec![(1, RobotId(0)), (1, RobotId(1))]);
    let stats = s.radio_stats();
    assert_eq!((stats.sent, stats.delivered, stats.lost), (3, 6, 0));
}

#[test]
fn latency_delays_and_loss_drops_messages() {
    let mut s = three_broadcasters(RadioConfig {
        latency_ticks: 4,
        ..RadioConfig::default()
    });
    s.run(6, &mut ());
    assert!(
        s.controllers()
            .iter()
            .all(|c| c.received.iter().all(|&(t, _)| t == 5))
    );
    let mut s = three_broadcasters(RadioConfig {
        loss_probability: 1.0,
        ..RadioConfig::default()
    });
    s.run(3, &mut ());
    assert!(s.controllers().iter().all(|c| c.received.is_empty()));
    assert_eq!(s.radio_stats().lost, 6);
}

#[test]
fn out_of_range_robots_hear_nothing() {
    let mut s = three_broadcasters(RadioConfig {
        range_m: 5.0,
        ..RadioConfig::default()
    });
    s.run(2, &mut ());
    assert_eq!(
        s.controller(RobotId(0)).unwrap().received,
        vec![(1, RobotId(1))]
    );
}
