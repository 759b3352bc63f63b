//! The robots' sensors (Fig. 4 and Sect. 4.3), each a geometric query on the current state:
//!
//! - **IR ring**: `ir_ray_count` rays evenly spaced from straight ahead, each reporting the
//!   distance from the body's edge to the first obstacle, barrier or robot within `ir_range_m`.
//!   Robots this one is docked to are masked (the gripper holds them at the body's edge; a ray
//!   would always read 0 and stall the avoidance law of every structure).
//! - **Cliff probes**: three points `cliff_probe_ahead_m` beyond the body's edge, straight ahead
//!   and at ±`cliff_probe_bearing_rad`; a probe reads `true` when no surface is under it.
//! - **Range and bearing**: every robot within `neighbour_range_m`, centre to centre, with its
//!   offset, bearing, heading and whether it is docked to this one; nearest first.
//! - Own pose, odometry, speed, support and docking links, copied from the simulation state.
//!
//! Candidates come from uniform grids (robots: rebuilt each tick; obstacles and barriers: built
//! once); ray casts against them are exact.

mod cache;
mod grid;
mod ray;
mod statics;

use nalgebra::{Point2, Vector2};

use crate::assembly::Links;
use crate::controller::{CliffReading, IrRay, Neighbour, ObstacleReading, RobotId, Sensors};
use crate::facade::Facade;
use crate::robot::RobotParams;
use crate::sim::RobotState;
use cache::StaticCaches;
use grid::RobotGrid;
use ray::RayScratch;
use statics::{Candidates, StaticGrid};

/// Wraps an angle to (−π, π].
pub(crate) fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let mut a = a % TAU;
    if a > PI {
        a -= TAU;
    } else if a <= -PI {
        a += TAU;
    }
    a
}

/// The sensing pipeline with its grids and scratch buffers (reused from tick to tick).
pub(crate) struct Sensing {
    robots: RobotGrid,
    statics: StaticGrid,
    /// (cos, sin) of each IR ray's bearing, and the bearing.
    rays: Vec<(f64, f64, f64)>,
    /// Cliff probe offsets in the robot frame (left, centre, right), metres.
    probes: [Vector2<f64>; 3],
    near: Candidates,
    ray_scratch: RayScratch,
    caches: StaticCaches,
    /// Compact copy of each robot's position and heading for the neighbour queries.
    bodies: Vec<[f64; 3]>,
    params: RobotParams,
}

impl Sensing {
    pub(crate) fn new(facade: &Facade, params: &RobotParams) -> Self {
        // Cells as wide as the IR ring's reach for robots: a neighbour query visits a few rows
        // of contiguous cells, so narrow cells cost little and keep the candidates few.
        let robot_cell_m = 2.0 * params.radius_m + params.ir_range_m;
        let rays = (0..params.ir_ray_count)
            .map(|k| {
                let b = wrap_angle(std::f64::consts::TAU * k as f64 / params.ir_ray_count as f64);
                (b.cos(), b.sin(), b)
            })
            .collect();
        let d = params.radius_m + params.cliff_probe_ahead_m;
        let b = params.cliff_probe_bearing_rad;
        Self {
            robots: RobotGrid::new(facade.bounds(), robot_cell_m),
            statics: StaticGrid::new(facade, 1.0),
            rays,
            probes: [
                Vector2::new(d * b.cos(), d * b.sin()),
                Vector2::new(d, 0.0),
                Vector2::new(d * b.cos(), -d * b.sin()),
            ],
            near: Candidates::default(),
            ray_scratch: RayScratch::new(params.ir_ray_count),
            caches: StaticCaches::new(),
            bodies: Vec::new(),
            params: params.clone(),
        }
    }

    /// Fills `sensors[i]` for every live robot `i`.
    pub(crate) fn sense(
        &mut self,
        facade: &Facade,
        robots: &[RobotState],
        links: &Links,
        tick: u64,
        time_s: f64,
        sensors: &mut [Sensors],
    ) {
        self.robots
            .rebuild(robots.iter().map(|r| r.alive.then_some(r.pose.position)));
        let params = &self.params;
        let r = params.radius_m;
        let ir_reach = r + params.ir_range_m;
        let neighbour_range2 = params.neighbour_range_m * params.neighbour_range_m;
        let robot_ir_range2 = (ir_reach + r) * (ir_reach + r);
        let query_m = params.neighbour_range_m.max(ir_reach + r);
        let query2 = query_m * query_m;
        self.bodies.clear();
        self.bodies.extend(
            robots
                .iter()
                .map(|r| [r.pose.position.x, r.pose.position.y, r.pose.heading]),
        );
        let bodies = &self.bodies;
        // Robots are visited in grid order (only live robots are in the grid).
        for &i in self.robots.in_cell_order() {
            let i = i as usize;
            let (state, s) = (&robots[i], &mut sensors[i]);
            let p = state.pose.position;
            let (cos_h, sin_h) = (state.forward.x, state.forward.y);
            s.tick = tick;
            s.time_s = time_s;
            s.pose = state.pose;
            s.odometry_m = state.odometry_m;
            s.speed_mps = state.speed_mps;
            s.support = state.support;
            s.domain_reading = state.domain_reading;
            s.docked_to.clear();
            s.docked_to.extend_from_slice(links.partners(i));

            // Range and bearing, and the robots the IR ring may see.
            s.neighbours.clear();
            self.near.clear();
            let near = &mut self.near;
            self.robots.for_each_near(p, query_m, |j| {
                if j == i {
                    return;
                }
                let [x, y, heading] = bodies[j];
                let offset = Vector2::new(x - p.x, y - p.y);
                let d2 = offset.norm_squared();
                if d2 > query2 {
                    return;
                }
                let docked = links.linked(i, j);
                if d2 <= robot_ir_range2 && !docked {
                    near.disks.push([-offset.x, -offset.y, d2 - r * r]);
                }
                if d2 <= neighbour_range2 {
                    // Bearing in the robot's frame: atan2 of the rotated offset, in (−π, π].
                    let ahead = cos_h * offset.x + sin_h * offset.y;
                    let left = cos_h * offset.y - sin_h * offset.x;
                    let bearing = crate::angle::atan2(left, ahead);
                    s.neighbours.push(Neighbour {
                        id: RobotId(j as u32),
                        offset,
                        distance_m: d2.sqrt(),
                        bearing,
                        heading,
                        docked,
                    });
                }
            });
            s.neighbours.sort_unstable_by(|a, b| {
                a.distance_m.total_cmp(&b.distance_m).then(a.id.cmp(&b.id))
            });

            // IR ring.
            let shapes = self
                .caches
                .near(&mut self.statics, robots.len(), i, p, ir_reach);
            self.near.add_statics(p, shapes);
            s.ir.resize(
                self.rays.len(),
                IrRay {
                    bearing: 0.0,
                    distance_m: None,
                },
            );
            // Every ray against every candidate, a candidate at a time so the inner loop over
            // the rays is branch-free and vectorises.
            let rays = &mut self.ray_scratch;
            for (k, &(cb, sb, _)) in self.rays.iter().enumerate() {
                rays.dx[k] = cos_h * cb - sin_h * sb;
                rays.dy[k] = sin_h * cb + cos_h * sb;
                rays.t[k] = ir_reach;
            }
            for &mc in &self.near.disks {
                rays.cast_disk(mc);
            }
            for (b, circle) in &self.near.boxes {
                for k in 0..rays.t.len() {
                    let dir = Vector2::new(rays.dx[k], rays.dy[k]);
                    if ray::ray_disk_from(*circle, dir).is_some_and(|enter| enter < rays.t[k])
                        && let Some(hit) = ray::ray_box(p, dir, b)
                    {
                        rays.t[k] = rays.t[k].min(hit);
                    }
                }
            }
            let mut nearest: Option<ObstacleReading> = None;
            for ((ray, &(_, _, bearing)), &t) in s.ir.iter_mut().zip(&self.rays).zip(&rays.t) {
                ray.bearing = bearing;
                ray.distance_m = (t < ir_reach).then(|| (t - r).max(0.0));
                if let Some(d) = ray.distance_m
                    && nearest.is_none_or(|n| d < n.distance_m)
                {
                    nearest = Some(ObstacleReading {
                        distance_m: d,
                        bearing,
                    });
                }
            }
            s.nearest_obstacle = nearest;

            // Cliff probes.
            let probe = |v: &Vector2<f64>| {
                let q = Point2::new(
                    p.x + cos_h * v.x - sin_h * v.y,
                    p.y + sin_h * v.x + cos_h * v.y,
                );
                !facade.is_over_surface(q)
            };
            s.cliff = CliffReading {
                left: probe(&self.probes[0]),
                centre: probe(&self.probes[1]),
                right: probe(&self.probes[2]),
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_angle_maps_into_half_open_interval() {
        use std::f64::consts::PI;
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(0.5) - 0.5).abs() < 1e-12);
        assert!((wrap_angle(-7.0) - (-7.0 + 2.0 * PI)).abs() < 1e-12);
    }

    /// Brute force: the IR distance of one ray against every obstacle, barrier and robot.
    fn brute_ray(facade: &Facade, robots: &[RobotState], i: usize, bearing: f64) -> Option<f64> {
        use crate::facade::Obstacle;
        let (r, reach): (f64, f64) = (0.3, 0.3 + 0.53);
        let p = robots[i].pose.position;
        let h = robots[i].pose.heading + bearing;
        let dir = Vector2::new(h.cos(), h.sin());
        let mut t = reach;
        for o in facade.obstacles() {
            let hit = match *o {
                Obstacle::Disk { x, y, radius_m } => {
                    ray::ray_disk(p, dir, Point2::new(x, y), radius_m)
                }
                Obstacle::Box { .. } => ray::ray_box(p, dir, &o.bounds()),
            };
            t = hit.map_or(t, |h| t.min(h));
        }
        for b in facade.barriers() {
            t = ray::ray_box(p, dir, &b).map_or(t, |h| t.min(h));
        }
        for (j, other) in robots.iter().enumerate() {
            if j != i && other.alive {
                t = ray::ray_disk(p, dir, other.pose.position, r).map_or(t, |h| t.min(h));
            }
        }
        (t < reach).then(|| (t - r).max(0.0))
    }

    #[test]
    fn grid_and_cache_give_the_brute_force_ir_and_neighbours_as_robots_move() {
        let facade = crate::facade::Layout::GapsObstacles.generate(5).unwrap();
        let params = RobotParams::default();
        let starts = crate::facade::place_robots(
            &facade,
            40,
            0.3,
            0.0,
            crate::facade::Placement::Scattered,
            5,
        )
        .unwrap();
        let mut robots: Vec<RobotState> = starts
            .iter()
            .map(|p| RobotState {
                pose: *p,
                forward: p.forward(),
                alive: true,
                odometry_m: 0.0,
                speed_mps: 0.0,
                support: 1.0,
                domain_reading: 0.0,
            })
            .collect();
        robots[7].alive = false;
        let links = Links::new(robots.len());
        let mut sensing = Sensing::new(&facade, &params);
        let mut sensors = vec![Sensors::default(); robots.len()];
        for tick in 0..60u64 {
            // Drift every robot 4 cm a tick along its heading (robots may overlap: geometry only).
            for r in robots.iter_mut() {
                r.pose.position += r.forward * 0.04;
                r.pose.heading += 0.01;
                r.forward = r.pose.forward();
            }
            sensing.sense(&facade, &robots, &links, tick, 0.0, &mut sensors);
            for (i, s) in sensors.iter().enumerate().filter(|(i, _)| robots[*i].alive) {
                for ray in &s.ir {
                    let expected = brute_ray(&facade, &robots, i, ray.bearing);
                    match (ray.distance_m, expected) {
                        (None, None) => {}
                        (Some(a), Some(b)) => {
                            assert!((a - b).abs() < 1e-9, "tick {tick} robot {i}")
                        }
                        other => panic!("tick {tick} robot {i} ray {}: {other:?}", ray.bearing),
                    }
                }
                let mut expected: Vec<u32> = (0..robots.len())
                    .filter(|&j| {
                        j != i
                            && robots[j].alive
                            && (robots[j].pose.position - robots[i].pose.position).norm() <= 3.0
                    })
                    .map(|j| j as u32)
                    .collect();
                let mut got: Vec<u32> = s.neighbours.iter().map(|n| n.id.0).collect();
                assert!(
                    s.neighbours
                        .windows(2)
                        .all(|w| w[0].distance_m <= w[1].distance_m)
                );
                got.sort();
                expected.sort();
                assert_eq!(got, expected, "tick {tick} robot {i}");
            }
        }
    }
}
