//! How far bridging alone carries a swarm: ten robots start on the largest surface of a layout
//! and run bridging (a [`FixedBehaviour`], so one `begin` and bridging's own episodes) for 50
//! decision intervals of 40 s. Prints, per seed, the surfaces some robot stood on wholly and the
//! robots lost, then the means.
//!
//! ```sh
//! cargo run --release -p hh-swarm --example bridging_survey -- gaps 1 10 [iterations]
//! ```

use hh_swarm::robot::behaviours::{BehaviourKind, BehaviourParams, FixedBehaviour};
use hh_swarm::sim::body::RobotParams;
use hh_swarm::sim::facade::{Layout, Placement, place_robots};
use hh_swarm::sim::{SimConfig, Simulation};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let layout: Layout = args.first().map_or("gaps", String::as_str).parse()?;
    let first: u64 = args.get(1).map_or(Ok(1), |s| s.parse())?;
    let count: u64 = args.get(2).map_or(Ok(10), |s| s.parse())?;
    let iterations: u64 = args.get(3).map_or(Ok(50), |s| s.parse())?;
    let kind: BehaviourKind = args.get(4).map_or("bridging", String::as_str).parse()?;
    let debug = std::env::var_os("DEBUG").is_some();
    let watch: Option<(f64, f64)> = std::env::var("WATCH").ok().map(|w| {
        let (a, b) = w.split_once(',').expect("WATCH=from,to");
        (a.parse().unwrap(), b.parse().unwrap())
    });
    let (mut reached_sum, mut lost_sum) = (0usize, 0usize);
    for seed in first..first + count {
        let facade = layout.generate(seed)?;
        let start = Placement::OnSurface(facade.largest_surface());
        let starts = place_robots(&facade, 10, 0.3, 0.1, start, seed)?;
        let params = BehaviourParams::default();
        let controllers = starts
            .iter()
            .map(|_| FixedBehaviour::new(kind, &params))
            .collect();
        let config = SimConfig {
            seed,
            ..SimConfig::default()
        };
        let mut sim =
            Simulation::new(facade, RobotParams::default(), config, &starts, controllers)?;
        let surfaces = sim.facade().surfaces().len();
        if debug {
            eprintln!("seed {seed} surfaces {:?}", sim.facade().surfaces());
        }
        let mut reached = vec![false; surfaces];
        let mut first_reached = vec![None; surfaces];
        let ticks = (40.0 / sim.config().tick_s).round() as u64;
        for iteration in 0..iterations {
            for _ in 0..ticks / 8 {
                if debug {
                    for _ in 0..8 {
                        let before: Vec<_> = sim.live_robots().map(|r| (r.id, r.pose)).collect();
                        let lost = sim.lost_count();
                        sim.step();
                        if let Some((a, b)) = watch
                            && sim.time_s() >= a
                            && sim.time_s() <= b
                            && sim.tick() % 8 == 0
                        {
                            let poses: Vec<String> = sim
                                .live_robots()
                                .map(|r| {
                                    format!(
                                        "{}:({:.2},{:.2},{:.2}|{:.2})",
                                        r.id.0,
                                        r.pose.position.x,
                                        r.pose.position.y,
                                        r.pose.heading,
                                        sim.sensors(r.id).map_or(0.0, |s| s.support)
                                    )
                                })
                                .collect();
                            let links: Vec<_> = sim.links().map(|(a, b)| (a.0, b.0)).collect();
                            eprintln!("t={:.2} {} {links:?}", sim.time_s(), poses.join(" "));
                        }
                        if sim.lost_count() > lost {
                            for (id, pose) in &before {
                                if !sim.is_alive(*id) {
                                    let s = sim.sensors(*id).unwrap();
                                    eprintln!(
                                        "seed {seed} t={:.1} lost {id} at ({:.2},{:.2},{:.2}) support {:.2} docked {:?} speed {:.2}",
                                        sim.time_s(),
                                        pose.position.x,
                                        pose.position.y,
                                        pose.heading,
                                        s.support,
                                        s.docked_to,
                                        s.speed_mps
                                    );
                                    for n in &s.neighbours {
                                        eprintln!(
                                            "    {} off ({:.2},{:.2}) h {:.2} docked {}",
                                            n.id, n.offset.x, n.offset.y, n.heading, n.docked
                                        );
                                    }
                                }
                            }
                        }
                    }
                } else {
                    sim.run(8, &mut ());
                }
                for r in sim.live_robots() {
                    if let Some(s) = sim.facade().surface_at(r.pose.position)
                        && sim.facade().support(r.pose.position, 0.3) > 0.99
                        && !reached[s]
                    {
                        reached[s] = true;
                        first_reached[s] = Some(iteration);
                    }
                }
            }
        }
        let n = reached.iter().filter(|&&r| r).count();
        println!(
            "{layout} seed {seed}: surfaces reached {n}/{surfaces} (first at {:?}), robots lost {}",
            first_reached,
            sim.lost_count()
        );
        reached_sum += n;
        lost_sum += sim.lost_count();
    }
    println!(
        "{layout} {kind}: mean surfaces reached {:.2}, robots lost {lost_sum} over {count} seeds",
        reached_sum as f64 / count as f64
    );
    Ok(())
}
