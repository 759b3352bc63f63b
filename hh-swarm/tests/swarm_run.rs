//! The swarm run end to end: hyper-heuristic robots on a real simulated facade, voting by radio.

use std::cell::Cell;
use std::ops::ControlFlow;
use std::rc::Rc;

use hh_core::{IterationEvent, StopReason, Until};
use hh_swarm::robot::hyper::Travel;
use hh_swarm::run::{SwarmConfig, SwarmReport, SwarmRun};
use hh_swarm::sim::facade::{Layout, Placement, place_robots};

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
        .run(&mut ())
}

#[test]
fn hh_core_terminations_and_observers_stop_and_watch_the_swarm_run() {
    let config = short_config(2);
    let facade = Layout::Flat.generate(2).unwrap();
    let starts = place_robots(&facade, 6, 0.3, 0.1, Placement::Scattered, 2).unwrap();
    let seen = Rc::new(Cell::new(0u64));
    let watch = Rc::clone(&seen);
    let mut run = SwarmRun::new(facade.clone(), &starts, config.clone(), Travel::default())
        .unwrap()
        .terminate_when(Until::new("two done", |s| s.iteration >= 2))
        .observe_with(move |e: &IterationEvent<'_>| {
            assert_eq!(e.scores.len(), 5);
            assert!(e.value.is_ok_and(f64::is_finite));
            watch.set(e.iteration);
            ControlFlow::Continue(())
        });
    while run.run_iteration(&mut (), |_| {}).is_some() {}
    assert_eq!(run.report().iterations.len(), 2);
    assert_eq!(seen.get(), 2, "observers see every iteration, 1-based");
    assert_eq!(
        run.stop_reason(),
        Some(&StopReason::Condition("two done".into()))
    );
    let mut run = SwarmRun::new(facade, &starts, config, Travel::default())
        .unwrap()
        .observe_with(|e: &IterationEvent<'_>| {
            if e.iteration == 3 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        });
    while run.run_iteration(&mut (), |_| {}).is_some() {}
    assert_eq!(run.report().iterations.len(), 3);
    assert_eq!(run.stop_reason(), Some(&StopReason::Observer));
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
