//! The robots' sensors (Fig. 4 and Sect. 4.3), each a geometric query on the current state:
//!
//! - **IR ring**: `ir_ray_count` rays evenly spaced from straight ahead, each reporting the
//!   distance from the body's edge to the first obstacle, barrier or robot within `ir_range_m`.
//!   Robots this one is docked to are masked (the gripper holds them at the body's edge; a ray
//!   would always read 0 and stall the avoidance law of every structure).
//! - **Wall ring**: the IR ring's rays from a second ring mounted above small obstacles and
//!   other robots, which only barriers reach: how a robot in a structure, which rides over
//!   obstacles, tells a wall from an obstacle. Cast for robots with a gripper link only (the
//!   others never read it; their list is empty).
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

use crate::sim::angle::wrap_angle;
use crate::sim::assembly::Links;
use crate::sim::body::RobotParams;
use crate::sim::controller::{CliffReading, IrRay, Neighbour, ObstacleReading, RobotId, Sensors};
use crate::sim::facade::Facade;
use crate::sim::parallel::{BLOCK, on_threads};
use crate::sim::state::RobotState;
use cache::StaticCaches;
use grid::RobotGrid;
use ray::RayScratch;
use statics::{Candidates, StaticGrid};

/// Scratch of one robot's neighbour query (reused from robot to robot).
#[derive(Default)]
struct NeighbourQuery {
    /// Robots in the grid cells near the robot, and their offsets and squared distances.
    candidates: Vec<u32>,
    offsets: Vec<(Vector2<f64>, f64)>,
    /// Indices into `candidates` of those in neighbour range and of those the IR ring may see.
    in_range: Vec<u32>,
    in_ir: Vec<u32>,
    /// The neighbours in candidate order.
    found: Vec<Neighbour>,
    ranks: Vec<u32>,
}

/// Swarms up to this size take the branchy neighbour search (see `NeighbourSearch::branchy`); larger
/// ones the branch-free one. Both give the same lists, bit for bit.
const BRANCHY_MAX_ROBOTS: usize = 200;

/// Lists up to this long are sorted by rank (branch-free); longer ones by comparison sort.
const RANK_SORT_MAX: usize = 24;

impl NeighbourQuery {
    /// Writes `found` into `out` nearest first, ties by id (distances are ≥ 0, so their bits
    /// order as the numbers do, and ids are distinct: the order is total).
    fn sort_into(&mut self, out: &mut Vec<Neighbour>) {
        out.clear();
        let n = self.found.len();
        if n > RANK_SORT_MAX {
            out.extend_from_slice(&self.found);
            out.sort_unstable_by(|a, b| {
                a.distance_m.total_cmp(&b.distance_m).then(a.id.cmp(&b.id))
            });
            return;
        }
        let key = |n: &Neighbour| (u128::from(n.distance_m.to_bits()) << 32) | u128::from(n.id.0);
        self.ranks.clear();
        for a in &self.found {
            let ka = key(a);
            let rank: u32 = self.found.iter().map(|b| u32::from(key(b) < ka)).sum();
            self.ranks.push(rank);
        }
        out.extend_from_slice(&self.found);
        for (a, &rank) in self.found.iter().zip(&self.ranks) {
            out[rank as usize] = *a;
        }
    }
}

/// The sensing pipeline with its grids and scratch buffers (reused from tick to tick).
pub(crate) struct Sensing {
    world: SensedWorld,
    /// One per block of [`BLOCK`] robots (see `sim::parallel`), whatever the threads.
    blocks: Vec<BlockScratch>,
}

/// What every query of a tick reads: the grids, the sensor layout, the robots' bodies.
struct SensedWorld {
    robots: RobotGrid,
    statics: StaticGrid,
    /// (cos, sin) of each IR ray's bearing, and the bearing.
    rays: Vec<(f64, f64, f64)>,
    /// Cliff probe offsets in the robot frame (left, centre, right), metres.
    probes: [Vector2<f64>; 3],
    /// Compact copy of each robot's position and heading for the neighbour queries.
    bodies: Vec<[f64; 3]>,
    /// [`BRANCHY_MAX_ROBOTS`], a field so tests can take either path.
    branchy_max_robots: usize,
    params: RobotParams,
}

/// The scratch buffers and static caches of one block of robots' queries.
struct BlockScratch {
    near: Candidates,
    ray_scratch: RayScratch,
    caches: StaticCaches,
    query: NeighbourQuery,
}

impl BlockScratch {
    fn new(rays: usize) -> Self {
        Self {
            near: Candidates::default(),
            ray_scratch: RayScratch::new(rays),
            caches: StaticCaches::new(),
            query: NeighbourQuery::default(),
        }
    }
}

/// The state one tick senses.
struct Frame<'a> {
    facade: &'a Facade,
    robots: &'a [RobotState],
    links: &'a Links,
    tick: u64,
    time_s: f64,
    reach: Reach,
}

impl Sensing {
    pub(crate) fn new(facade: &Facade, params: &RobotParams) -> Self {
        // Cells as wide as the query (the neighbour range, or the IR ring's reach for robots if
        // longer): a query then visits at most three rows of three contiguous cells. Narrower
        // cells give fewer candidates but more rows, and candidates are cheap to reject: at
        // N = 1000, 3 m cells sense ~8 % faster than 1.13 m ones (2–4 m are alike).
        let robot_cell_m = params
            .neighbour_range_m
            .max(2.0 * params.radius_m + params.ir_range_m);
        let rays = (0..params.ir_ray_count)
            .map(|k| {
                let b = wrap_angle(std::f64::consts::TAU * k as f64 / params.ir_ray_count as f64);
                (b.cos(), b.sin(), b)
            })
            .collect();
        let d = params.radius_m + params.cliff_probe_ahead_m;
        let b = params.cliff_probe_bearing_rad;
        let world = SensedWorld {
            robots: RobotGrid::new(facade.bounds(), robot_cell_m),
            statics: StaticGrid::new(facade, 1.0),
            rays,
            probes: [
                Vector2::new(d * b.cos(), d * b.sin()),
                Vector2::new(d, 0.0),
                Vector2::new(d * b.cos(), -d * b.sin()),
            ],
            bodies: Vec::new(),
            branchy_max_robots: BRANCHY_MAX_ROBOTS,
            params: params.clone(),
        };
        Self {
            world,
            blocks: Vec::new(),
        }
    }

    /// Fills `sensors[i]` for every live robot `i`: its own state, then the range-and-bearing
    /// sensor (by one of two neighbour searches), the IR ring and the cliff probes; a block of
    /// robots at a time, on several threads for a large swarm (`sim::parallel`).
    pub(crate) fn sense(
        &mut self,
        facade: &Facade,
        robots: &[RobotState],
        links: &Links,
        tick: u64,
        time_s: f64,
        sensors: &mut [Sensors],
    ) {
        let world = &mut self.world;
        world
            .robots
            .rebuild(robots.iter().map(|r| r.alive.then_some(r.pose.position)));
        world.bodies.clear();
        world.bodies.extend(
            robots
                .iter()
                .map(|r| [r.pose.position.x, r.pose.position.y, r.pose.heading]),
        );
        let frame = Frame {
            facade,
            robots,
            links,
            tick,
            time_s,
            reach: Reach::of(&world.params),
        };
        let world = &self.world;
        let rays = world.rays.len();
        self.blocks
            .resize_with(robots.len().div_ceil(BLOCK).max(1), || {
                BlockScratch::new(rays)
            });
        let work = |(b, (sensors, scratch)): (usize, (&mut [Sensors], &mut BlockScratch))| {
            world.sense_block(&frame, b * BLOCK, sensors, scratch);
        };
        if on_threads(robots.len()) {
            use rayon::prelude::*;
            let blocks = sensors.par_chunks_mut(BLOCK).zip(&mut self.blocks);
            blocks.enumerate().for_each(work);
        } else {
            let blocks = sensors.chunks_mut(BLOCK).zip(&mut self.blocks);
            blocks.enumerate().for_each(work);
        }
    }
}

impl SensedWorld {
    /// Senses robots `first..first + sensors.len()` into `sensors`, in index order, so each
    /// robot's own state, sensors and static list stream through memory; the neighbour queries
    /// read only the compact `bodies` and the grid, which stay in cache.
    fn sense_block(
        &self,
        frame: &Frame<'_>,
        first: usize,
        sensors: &mut [Sensors],
        scratch: &mut BlockScratch,
    ) {
        let (robots, links, reach) = (frame.robots, frame.links, &frame.reach);
        let block = sensors.len();
        for (k, s) in sensors.iter_mut().enumerate() {
            let i = first + k;
            let state = &robots[i];
            if !state.alive {
                continue;
            }
            own_state(s, i, robots, links, frame.tick, frame.time_s);
            // Range and bearing, and the robots the IR ring may see, nearest first.
            scratch.near.clear();
            let me = Me::new(i, state, links.partners(i));
            let search = NeighbourSearch {
                grid: &self.robots,
                bodies: &self.bodies,
                me: &me,
                reach,
            };
            if robots.len() <= self.branchy_max_robots {
                search.branchy(&mut scratch.near, s);
            } else {
                search.branch_free(&mut scratch.query, &mut scratch.near, s);
            }
            let shapes =
                scratch
                    .caches
                    .near(&self.statics, block, k, me.position, reach.ir_reach_m);
            scratch
                .near
                .add_statics(me.position, reach.ir_reach_m, shapes);
            self.ir_ring(&me, reach, scratch, s);
            self.wall_ring(frame.facade, &me, reach, &scratch.ray_scratch, s);
            s.cliff = self.cliff_probes(frame.facade, state);
        }
    }

    /// The IR ring: every ray against every candidate near the robot (the robots and statics
    /// `scratch.near` holds), and the nearest reading.
    fn ir_ring(&self, me: &Me<'_>, reach: &Reach, scratch: &mut BlockScratch, s: &mut Sensors) {
        let (p, (cos_h, sin_h)) = (me.position, me.cos_sin);
        let (r, ir_reach) = (reach.radius_m, reach.ir_reach_m);
        s.ir.resize(
            self.rays.len(),
            IrRay {
                bearing: 0.0,
                distance_m: None,
            },
        );
        // Every ray against every candidate, a candidate at a time so the inner loop over
        // the rays is branch-free and vectorises.
        let (rays, near) = (&mut scratch.ray_scratch, &scratch.near);
        for (k, &(cb, sb, _)) in self.rays.iter().enumerate() {
            rays.dx[k] = cos_h * cb - sin_h * sb;
            rays.dy[k] = sin_h * cb + cos_h * sb;
            rays.t[k] = ir_reach;
        }
        for &mc in &near.disks {
            rays.cast_disk(mc);
        }
        if !near.boxes.is_empty() {
            rays.invert();
        }
        for (b, circle) in &near.boxes {
            rays.cast_box(p, b, *circle);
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
    }

    /// The wall ring (module docs): the IR ring's rays (their directions as [`Self::ir_ring`]
    /// left them in `rays`) against the barriers alone, for a robot with a gripper link; empty
    /// for any other.
    fn wall_ring(
        &self,
        facade: &Facade,
        me: &Me<'_>,
        reach: &Reach,
        rays: &RayScratch,
        s: &mut Sensors,
    ) {
        s.walls.clear();
        if me.partners.is_empty() {
            return;
        }
        let p = me.position;
        let (r, ir_reach) = (reach.radius_m, reach.ir_reach_m);
        let directions = rays.dx.iter().zip(&rays.dy);
        s.walls.extend(
            self.rays
                .iter()
                .zip(directions)
                .map(|(&(_, _, bearing), (&dx, &dy))| {
                    let dir = Vector2::new(dx, dy);
                    let t = facade
                        .barriers()
                        .iter()
                        .filter_map(|b| ray::ray_box(p, dir, b))
                        .fold(ir_reach, f64::min);
                    IrRay {
                        bearing,
                        distance_m: (t < ir_reach).then(|| (t - r).max(0.0)),
                    }
                }),
        );
    }

    /// The cliff probes: `true` where no surface is under a probe.
    fn cliff_probes(&self, facade: &Facade, state: &RobotState) -> CliffReading {
        let p = state.pose.position;
        let (cos_h, sin_h) = (state.forward.x, state.forward.y);
        let probe = |v: &Vector2<f64>| {
            let q = Point2::new(
                p.x + cos_h * v.x - sin_h * v.y,
                p.y + sin_h * v.x + cos_h * v.y,
            );
            !facade.is_over_surface(q)
        };
        CliffReading {
            left: probe(&self.probes[0]),
            centre: probe(&self.probes[1]),
            right: probe(&self.probes[2]),
        }
    }
}

/// The distances every query of a tick uses, from the robot parameters.
struct Reach {
    radius_m: f64,
    /// From a robot's centre to the end of its IR rays.
    ir_reach_m: f64,
    neighbour_range2: f64,
    /// Squared centre distance within which another robot's body may meet an IR ray.
    robot_ir_range2: f64,
    /// Radius of the neighbour query: the neighbour range, or the IR ring's reach for robots.
    query_m: f64,
}

impl Reach {
    fn of(params: &RobotParams) -> Self {
        let r = params.radius_m;
        let ir_reach = r + params.ir_range_m;
        Self {
            radius_m: r,
            ir_reach_m: ir_reach,
            neighbour_range2: params.neighbour_range_m * params.neighbour_range_m,
            robot_ir_range2: (ir_reach + r) * (ir_reach + r),
            query_m: params.neighbour_range_m.max(ir_reach + r),
        }
    }
}

/// The robot being sensed.
struct Me<'a> {
    index: usize,
    position: Point2<f64>,
    /// (cos, sin) of its heading.
    cos_sin: (f64, f64),
    /// The robots it is docked to.
    partners: &'a [RobotId],
}

impl<'a> Me<'a> {
    fn new(index: usize, state: &RobotState, partners: &'a [RobotId]) -> Self {
        Self {
            index,
            position: state.pose.position,
            cos_sin: (state.forward.x, state.forward.y),
            partners,
        }
    }

    fn docked_to(&self, j: u32) -> bool {
        !self.partners.is_empty() && self.partners.contains(&RobotId(j))
    }
}

/// Copies the robot's own state into its sensors: time, pose, odometry, speed, support and
/// docking links (with the partners' support).
fn own_state(
    s: &mut Sensors,
    i: usize,
    robots: &[RobotState],
    links: &Links,
    tick: u64,
    time_s: f64,
) {
    let state = &robots[i];
    s.tick = tick;
    s.time_s = time_s;
    s.pose = state.pose;
    s.odometry_m = state.odometry_m;
    s.speed_mps = state.speed_mps;
    s.support = state.support;
    s.docked_to.clear();
    s.docked_to.extend_from_slice(links.partners(i));
    s.sole_support = state.sole_support;
    s.partner_support.clear();
    s.partner_support
        .extend(links.partners(i).iter().map(|p| robots[p.index()].support));
}

/// `offset` (facade frame) in the frame of a robot heading along `(cos_h, sin_h)`: ahead, left.
fn own_frame(offset: Vector2<f64>, cos_h: f64, sin_h: f64) -> Vector2<f64> {
    Vector2::new(
        cos_h * offset.x + sin_h * offset.y,
        cos_h * offset.y - sin_h * offset.x,
    )
}

/// One robot's neighbour query: the grid of robots, their compact bodies, the robot and the
/// tick's distances.
struct NeighbourSearch<'a> {
    grid: &'a RobotGrid,
    bodies: &'a [[f64; 3]],
    me: &'a Me<'a>,
    reach: &'a Reach,
}

impl NeighbourSearch<'_> {
    /// The neighbour search for a few robots: their distances change little from tick to tick,
    /// so the branches are predicted well. Fills `s.neighbours` nearest first (ties by id) and
    /// puts the robots the IR ring may see into `near`.
    fn branchy(&self, near: &mut Candidates, s: &mut Sensors) {
        let (me, reach, bodies) = (self.me, self.reach, self.bodies);
        let (i, p, (cos_h, sin_h), r) = (me.index, me.position, me.cos_sin, reach.radius_m);
        s.neighbours.clear();
        self.grid.for_each_near(p, reach.query_m, |j| {
            if j == i {
                return;
            }
            let [x, y, heading] = bodies[j];
            let offset = Vector2::new(x - p.x, y - p.y);
            let d2 = offset.norm_squared();
            let docked = me.docked_to(j as u32);
            if d2 <= reach.robot_ir_range2 && !docked {
                near.disks.push([-offset.x, -offset.y, d2 - r * r]);
            }
            if d2 <= reach.neighbour_range2 {
                s.neighbours.push(Neighbour {
                    id: RobotId(j as u32),
                    offset,
                    distance_m: d2.sqrt(),
                    local: own_frame(offset, cos_h, sin_h),
                    heading,
                    docked,
                });
            }
        });
        s.neighbours
            .sort_unstable_by(|a, b| a.distance_m.total_cmp(&b.distance_m).then(a.id.cmp(&b.id)));
    }

    /// The neighbour search for many robots: the outcomes are as good as random, so the
    /// candidates in range are picked without branching on their distances and short lists
    /// are sorted by rank. Gives the same lists as [`NeighbourSearch::branchy`], bit for bit;
    /// `q` is its scratch.
    fn branch_free(&self, q: &mut NeighbourQuery, near: &mut Candidates, s: &mut Sensors) {
        let (me, reach, bodies) = (self.me, self.reach, self.bodies);
        let (i, p, (cos_h, sin_h), r) = (me.index, me.position, me.cos_sin, reach.radius_m);
        q.candidates.clear();
        self.grid.extend_near(p, reach.query_m, &mut q.candidates);
        let count = q.candidates.len();
        // Written by index, not pushed: a push per candidate reloads and stores the length.
        q.offsets.resize(count, (Vector2::zeros(), 0.0));
        q.in_range.resize(count, 0);
        q.in_ir.resize(count, 0);
        let (mut in_range, mut in_ir) = (0, 0);
        for (k, &j) in q.candidates.iter().enumerate() {
            let [x, y, _] = bodies[j as usize];
            let offset = Vector2::new(x - p.x, y - p.y);
            let d2 = offset.norm_squared();
            q.offsets[k] = (offset, d2);
            let other = j as usize != i;
            let docked = me.docked_to(j);
            q.in_range[in_range] = k as u32;
            in_range += usize::from(other & (d2 <= reach.neighbour_range2));
            q.in_ir[in_ir] = k as u32;
            in_ir += usize::from(other & (d2 <= reach.robot_ir_range2) & !docked);
        }
        for &k in &q.in_ir[..in_ir] {
            let (offset, d2) = q.offsets[k as usize];
            near.disks.push([-offset.x, -offset.y, d2 - r * r]);
        }
        q.found.clear();
        for &k in &q.in_range[..in_range] {
            let (offset, d2) = q.offsets[k as usize];
            let j = q.candidates[k as usize];
            q.found.push(Neighbour {
                id: RobotId(j),
                offset,
                distance_m: d2.sqrt(),
                local: own_frame(offset, cos_h, sin_h),
                heading: bodies[j as usize][2],
                docked: me.docked_to(j),
            });
        }
        q.sort_into(&mut s.neighbours);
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
        use crate::sim::facade::Obstacle;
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
            t = ray::ray_box(p, dir, b).map_or(t, |h| t.min(h));
        }
        for (j, other) in robots.iter().enumerate() {
            if j != i && other.alive {
                t = ray::ray_disk(p, dir, other.pose.position, r).map_or(t, |h| t.min(h));
            }
        }
        (t < reach).then(|| (t - r).max(0.0))
    }

    #[test]
    fn the_wall_ring_of_a_docked_robot_sees_barriers_not_obstacles() {
        use crate::sim::facade::{FacadeSpec, Obstacle, Rect};
        use std::f64::consts::PI;
        let facade = Facade::from_spec(FacadeSpec {
            width_m: 10.0,
            height_m: 10.0,
            surfaces: vec![Rect::new(0.0, 0.0, 10.0, 10.0)],
            obstacles: vec![Obstacle::Disk {
                x: 1.2,
                y: 5.6,
                radius_m: 0.15,
            }],
            barrier_thickness_m: 0.2,
            barriers: Default::default(),
        })
        .unwrap();
        let state = |x: f64| RobotState {
            pose: crate::sim::controller::Pose::new(x, 5.0, 0.0),
            forward: Vector2::new(1.0, 0.0),
            alive: true,
            odometry_m: 0.0,
            speed_mps: 0.0,
            support: 1.0,
            sole_support: false,
        };
        // Robot 0, 0.3 m from the left barrier, the obstacle 45° to its left; robot 1 docked
        // to it; robot 2 on its own.
        let robots = vec![state(0.6), state(1.24), state(5.0)];
        let mut links = Links::new(robots.len());
        links.add(0, 1, crate::sim::physics::tests_support::joint_key());
        let mut sensing = Sensing::new(&facade, &RobotParams::default());
        let mut sensors = vec![Sensors::default(); robots.len()];
        sensing.sense(&facade, &robots, &links, 0, 0.0, &mut sensors);
        let reading = |rays: &[IrRay], bearing: f64| {
            rays.iter()
                .find(|r| (wrap_angle(r.bearing - bearing)).abs() < 1e-9)
                .and_then(|r| r.distance_m)
        };
        let (ir, walls) = (&sensors[0].ir, &sensors[0].walls);
        let behind = reading(walls, PI).expect("the barrier behind");
        assert!((behind - 0.3).abs() < 1e-9, "{behind}");
        assert_eq!(reading(ir, PI), Some(behind));
        assert!(
            reading(ir, PI / 4.0).is_some(),
            "the IR ring sees the obstacle"
        );
        assert_eq!(reading(walls, PI / 4.0), None, "the wall ring does not");
        assert_eq!(sensors[1].walls.len(), sensors[1].ir.len());
        assert!(sensors[2].walls.is_empty(), "no link, no wall ring");
    }

    /// `n` robots scattered over the gaps-and-obstacles layout of `seed`, fully supported.
    fn scattered(seed: u64, n: usize) -> (Facade, Vec<RobotState>) {
        let facade = crate::sim::facade::Layout::GapsObstacles
            .generate(seed)
            .unwrap();
        let starts = crate::sim::facade::place_robots(
            &facade,
            n,
            0.3,
            0.0,
            crate::sim::facade::Placement::Scattered,
            seed,
        )
        .unwrap();
        let robots = starts
            .iter()
            .map(|p| RobotState {
                pose: *p,
                forward: p.forward(),
                alive: true,
                odometry_m: 0.0,
                speed_mps: 0.0,
                support: 1.0,
                sole_support: false,
            })
            .collect();
        (facade, robots)
    }

    #[test]
    fn branchy_and_branch_free_neighbour_searches_agree_bit_for_bit() {
        let (facade, mut robots) = scattered(3, 60);
        let params = RobotParams::default();
        robots[3].alive = false;
        let mut links = Links::new(robots.len());
        links.add(10, 11, crate::sim::physics::tests_support::joint_key());
        let mut branchy = Sensing::new(&facade, &params);
        branchy.world.branchy_max_robots = usize::MAX;
        let mut branch_free = Sensing::new(&facade, &params);
        branch_free.world.branchy_max_robots = 0;
        let mut a = vec![Sensors::default(); robots.len()];
        let mut b = vec![Sensors::default(); robots.len()];
        for tick in 0..40u64 {
            for r in robots.iter_mut() {
                r.pose.position += r.forward * 0.05;
                r.pose.heading += 0.02;
                r.forward = r.pose.forward();
            }
            branchy.sense(&facade, &robots, &links, tick, 0.0, &mut a);
            branch_free.sense(&facade, &robots, &links, tick, 0.0, &mut b);
            for (sa, sb) in a.iter().zip(&b) {
                assert_eq!(sa.neighbours.len(), sb.neighbours.len());
                for (na, nb) in sa.neighbours.iter().zip(&sb.neighbours) {
                    assert_eq!(na.id, nb.id);
                    assert_eq!(na.docked, nb.docked);
                    assert_eq!(na.distance_m.to_bits(), nb.distance_m.to_bits());
                    assert_eq!(na.local, nb.local);
                    assert_eq!(na.heading.to_bits(), nb.heading.to_bits());
                }
                let bits = |s: &Sensors| -> Vec<Option<u64>> {
                    s.ir.iter()
                        .map(|r| r.distance_m.map(f64::to_bits))
                        .collect()
                };
                assert_eq!(bits(sa), bits(sb), "tick {tick}");
            }
        }
    }

    #[test]
    fn grid_and_cache_give_the_brute_force_ir_and_neighbours_as_robots_move() {
        let (facade, mut robots) = scattered(5, 40);
        let params = RobotParams::default();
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
