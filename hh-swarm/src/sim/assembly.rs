//! Self-assembly (Sect. 4.3, bridging; Fig. 4 left): gripper links between robots, the docked
//! structures they make, and how a structure moves.
//!
//! **Links.** A link is a rapier fixed joint made at the two robots' relative pose when the
//! gripper closes, or a pin (a revolute joint at the gripper's reach, on the line between the
//! two centres) when the gripper is told to pin (see `physics`); each robot holds at most
//! `max_links` (2: lines and chains). Both kinds count for the fall rule.
//!
//! **Driving a structure.** A structure is what rigid links join; pinned robots each drive
//! themselves, the pin only holding them together. Every member's wheels push toward that member's commanded velocity.
//! Modelling each wheel pair as a stiff viscous drive (force ∝ commanded − actual velocity at the
//! robot, torque ∝ commanded − actual turn rate, weighted by the half track squared), the rigid
//! structure settles at the twist that balances those forces: the least-squares fit
//! `V = mean(v_i)`, `Ω = (Σ r_i × v_i + λ Σ ω_i) / (Σ |r_i|² + λ n)` about the centroid, with
//! `λ = wheel_half_track_m²`. Each member is then given the velocity of that twist at its
//! centre, so the joints only correct drift and contacts still push back within the step.

use nalgebra::{Point2, Vector2};

use crate::sim::controller::RobotId;
use crate::sim::physics::JointKey;

/// Who holds whom. Symmetric: a link appears in both robots' lists.
#[derive(Default)]
pub(crate) struct Links {
    partners: Vec<Vec<RobotId>>,
    joints: Vec<Vec<JointKey>>,
    /// Whether each link (parallel to `partners`) is a pin.
    pinned: Vec<Vec<bool>>,
    /// Structure label of each robot (the smallest member index); valid after `relabel`.
    structure: Vec<u32>,
    /// Assembly label of each robot: the smallest index of the robots it is joined to through
    /// links of either kind; valid after `relabel`.
    assembly: Vec<u32>,
    dirty: bool,
    queue: Vec<u32>,
    total: usize,
}

impl Links {
    pub(crate) fn new(robots: usize) -> Self {
        Self {
            partners: vec![Vec::new(); robots],
            joints: vec![Vec::new(); robots],
            pinned: vec![Vec::new(); robots],
            structure: (0..robots as u32).collect(),
            assembly: (0..robots as u32).collect(),
            dirty: false,
            queue: Vec::new(),
            total: 0,
        }
    }

    pub(crate) fn partners(&self, i: usize) -> &[RobotId] {
        &self.partners[i]
    }

    pub(crate) fn count(&self, i: usize) -> usize {
        self.partners[i].len()
    }

    /// Whether any link exists.
    pub(crate) fn any(&self) -> bool {
        self.total > 0
    }

    pub(crate) fn linked(&self, a: usize, b: usize) -> bool {
        !self.partners[a].is_empty() && self.partners[a].contains(&RobotId(b as u32))
    }

    /// Records a rigid link (a fixed joint).
    pub(crate) fn add(&mut self, a: usize, b: usize, joint: JointKey) {
        self.add_link(a, b, joint, false);
    }

    /// Records a pin (a revolute joint): the two robots stay linked (the fall rule counts the
    /// link) but each drives itself, so the pin does not join them into one rigid structure.
    pub(crate) fn add_pinned(&mut self, a: usize, b: usize, joint: JointKey) {
        self.add_link(a, b, joint, true);
    }

    fn add_link(&mut self, a: usize, b: usize, joint: JointKey, pinned: bool) {
        self.partners[a].push(RobotId(b as u32));
        self.joints[a].push(joint);
        self.pinned[a].push(pinned);
        self.partners[b].push(RobotId(a as u32));
        self.joints[b].push(joint);
        self.pinned[b].push(pinned);
        self.total += 1;
        self.dirty = true;
    }

    /// Removes the link between `a` and `b`, returning its joint.
    pub(crate) fn remove(&mut self, a: usize, b: usize) -> Option<JointKey> {
        let k = self.partners[a].iter().position(|p| p.index() == b)?;
        self.partners[a].remove(k);
        let joint = self.joints[a].remove(k);
        self.pinned[a].remove(k);
        if let Some(k) = self.partners[b].iter().position(|p| p.index() == a) {
            self.partners[b].remove(k);
            self.joints[b].remove(k);
            self.pinned[b].remove(k);
        }
        self.total -= 1;
        self.dirty = true;
        Some(joint)
    }

    /// Every link as `(a, b)` with `a < b`, in increasing order of `a`.
    pub(crate) fn pairs(&self) -> impl Iterator<Item = (RobotId, RobotId)> + '_ {
        self.partners.iter().enumerate().flat_map(|(a, ps)| {
            ps.iter()
                .filter(move |b| b.index() > a)
                .map(move |&b| (RobotId(a as u32), b))
        })
    }

    /// Recomputes the labels if links changed since the last call. A structure is what rigid
    /// links join (pins do not: pinned robots each drive themselves); an assembly is what links
    /// of either kind join (its members hold one another up, and brace as one).
    pub(crate) fn relabel(&mut self) {
        if !self.dirty {
            return;
        }
        self.dirty = false;
        let mut structure = std::mem::take(&mut self.structure);
        let mut assembly = std::mem::take(&mut self.assembly);
        self.label(&mut structure, false);
        self.label(&mut assembly, true);
        (self.structure, self.assembly) = (structure, assembly);
    }

    /// Labels each robot with the smallest index it is joined to, through rigid links only or
    /// (`through_pins`) through every link.
    fn label(&mut self, labels: &mut [u32], through_pins: bool) {
        labels.fill(u32::MAX);
        for start in 0..labels.len() {
            if labels[start] != u32::MAX {
                continue;
            }
            labels[start] = start as u32;
            self.queue.clear();
            self.queue.push(start as u32);
            while let Some(i) = self.queue.pop() {
                for k in 0..self.partners[i as usize].len() {
                    if self.pinned[i as usize][k] && !through_pins {
                        continue;
                    }
                    let j = self.partners[i as usize][k].index();
                    if labels[j] == u32::MAX {
                        labels[j] = start as u32;
                        self.queue.push(j as u32);
                    }
                }
            }
        }
    }

    /// The structure label of robot `i` (call `relabel` first).
    pub(crate) fn structure(&self, i: usize) -> usize {
        self.structure[i] as usize
    }

    /// The assembly label of robot `i` (call `relabel` first).
    pub(crate) fn assembly(&self, i: usize) -> usize {
        self.assembly[i] as usize
    }

    /// Spreads `flags` (one per robot) over each docked assembly: afterwards every robot for
    /// which `docked` holds has its flag set if any docked member of its assembly had (call
    /// `relabel` first). Other robots keep theirs.
    pub(crate) fn spread_over_assemblies(
        &self,
        docked: impl Fn(usize) -> bool,
        flags: &mut [bool],
    ) {
        // First onto each assembly's label (its smallest member index)...
        for i in 0..flags.len() {
            if flags[i] && docked(i) {
                flags[self.assembly(i)] = true;
            }
        }
        // ...then from the label to the members, in place: a label is never above its members'
        // indices, so its own entry is final when they read it.
        for i in 0..flags.len() {
            if docked(i) {
                flags[i] |= flags[self.assembly(i)];
            }
        }
    }

    /// Link distance from each robot to the nearest robot with `source[i]` true, through links;
    /// `u32::MAX` where none is reachable. Written into `distance` (resized).
    pub(crate) fn hops_from(&mut self, source: impl Fn(usize) -> bool, distance: &mut Vec<u32>) {
        self.hops_from_without(source, None, distance);
    }

    /// As [`Links::hops_from`], but as if the link `without` (if any) were open.
    pub(crate) fn hops_from_without(
        &mut self,
        source: impl Fn(usize) -> bool,
        without: Option<(usize, usize)>,
        distance: &mut Vec<u32>,
    ) {
        let n = self.partners.len();
        distance.clear();
        distance.resize(n, u32::MAX);
        self.queue.clear();
        for (i, d) in distance.iter_mut().enumerate() {
            if source(i) {
                *d = 0;
                self.queue.push(i as u32);
            }
        }
        // Breadth first: the queue is consumed from the front by index.
        let mut head = 0;
        while head < self.queue.len() {
            let i = self.queue[head] as usize;
            head += 1;
            for p in &self.partners[i] {
                let j = p.index();
                let open = without.is_some_and(|(a, b)| (i, j) == (a, b) || (j, i) == (a, b));
                if distance[j] == u32::MAX && !open {
                    distance[j] = distance[i] + 1;
                    self.queue.push(j as u32);
                }
            }
        }
    }
}

/// Which robots each hanging robot's hold rests on alone: reused buffers for
/// [`Links::sole_supports`].
#[derive(Default)]
pub(crate) struct SoleSupports {
    /// Per robot: how many supported robots lie within the hold's reach, and the last found.
    holders: Vec<(u32, u32)>,
    frontier: Vec<(u32, u32)>,
}

impl Links {
    /// Marks in `sole` (resized) every robot for which `supported` holds that is the only such
    /// robot within `max_links` links of some robot for which `hangs` holds: were it to lose its
    /// footing, that robot would fall.
    pub(crate) fn sole_supports(
        &self,
        supported: impl Fn(usize) -> bool,
        hangs: impl Fn(usize) -> bool,
        max_links: usize,
        buffers: &mut SoleSupports,
        sole: &mut Vec<bool>,
    ) {
        let n = self.partners.len();
        sole.clear();
        sole.resize(n, false);
        let holders = &mut buffers.holders;
        holders.clear();
        holders.resize(n, (0, u32::MAX));
        for source in (0..n).filter(|&i| !self.partners[i].is_empty() && supported(i)) {
            // Depth-limited search from the supported robot: links form lines and chains, so a
            // robot is reached at most once per source except around a loop, which the
            // `last found` check skips.
            let frontier = &mut buffers.frontier;
            frontier.clear();
            frontier.push((source as u32, 0));
            while let Some((i, depth)) = frontier.pop() {
                let i = i as usize;
                if i != source && hangs(i) && holders[i].1 != source as u32 {
                    holders[i].0 += 1;
                    holders[i].1 = source as u32;
                }
                if (depth as usize) < max_links {
                    for p in &self.partners[i] {
                        if p.index() != source {
                            frontier.push((p.0, depth + 1));
                        }
                    }
                }
            }
        }
        for &(count, holder) in holders.iter() {
            if count == 1 {
                sole[holder as usize] = true;
            }
        }
    }
}

/// Per-structure sums for the twist fit; reused buffers indexed by structure label.
#[derive(Default)]
pub(crate) struct TwistSolver {
    count: Vec<f64>,
    centroid: Vec<Vector2<f64>>,
    velocity: Vec<Vector2<f64>>,
    omega: Vec<f64>,
    cross: Vec<f64>,
    spread: Vec<f64>,
}

/// One member's commanded velocity: position, linear velocity (facade frame), angular velocity.
pub(crate) struct Command {
    pub position: Point2<f64>,
    pub linear: Vector2<f64>,
    pub angular_radps: f64,
}

impl TwistSolver {
    /// Resolves the commands of docked robots in place: `commands[i]` of each member `i` of a
    /// structure (given by `structure_of(i)`, `None` for robots to leave alone) becomes the
    /// structure's twist at that member. `lambda_m2` weighs turning against driving.
    pub(crate) fn resolve(
        &mut self,
        commands: &mut [Command],
        structure_of: impl Fn(usize) -> Option<usize>,
        lambda_m2: f64,
    ) {
        let n = commands.len();
        for buf in [
            &mut self.count,
            &mut self.omega,
            &mut self.cross,
            &mut self.spread,
        ] {
            buf.clear();
            buf.resize(n, 0.0);
        }
        for buf in [&mut self.centroid, &mut self.velocity] {
            buf.clear();
            buf.resize(n, Vector2::zeros());
        }
        for (i, c) in commands.iter().enumerate() {
            if let Some(s) = structure_of(i) {
                self.count[s] += 1.0;
                self.centroid[s] += c.position.coords;
                self.velocity[s] += c.linear;
                self.omega[s] += c.angular_radps;
            }
        }
        for s in 0..n {
            if self.count[s] > 0.0 {
                self.centroid[s] /= self.count[s];
            }
        }
        for (i, c) in commands.iter().enumerate() {
            if let Some(s) = structure_of(i) {
                let r = c.position.coords - self.centroid[s];
                self.cross[s] += r.x * c.linear.y - r.y * c.linear.x;
                self.spread[s] += r.norm_squared();
            }
        }
        for (i, c) in commands.iter_mut().enumerate() {
            if let Some(s) = structure_of(i) {
                let omega = (self.cross[s] + lambda_m2 * self.omega[s])
                    / (self.spread[s] + lambda_m2 * self.count[s]);
                let v = self.velocity[s] / self.count[s];
                let r = c.position.coords - self.centroid[s];
                c.linear = v + Vector2::new(-r.y, r.x) * omega;
                c.angular_radps = omega;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `robots` robots joined by rigid links between each pair of `pairs`; joints are opaque
    /// keys, so one serves for the bookkeeping.
    fn joined(robots: usize, pairs: &[(usize, usize)]) -> Links {
        let key = crate::sim::physics::tests_support::joint_key();
        let mut links = Links::new(robots);
        for &(a, b) in pairs {
            links.add(a, b, key);
        }
        links
    }

    #[test]
    fn identical_commands_give_a_pure_translation() {
        let mut cmds: Vec<Command> = (0..3)
            .map(|i| Command {
                position: Point2::new(i as f64 * 0.6, 0.0),
                linear: Vector2::new(0.4, 0.0),
                angular_radps: 0.0,
            })
            .collect();
        TwistSolver::default().resolve(&mut cmds, |_| Some(0), 0.0625);
        for c in &cmds {
            assert!((c.linear - Vector2::new(0.4, 0.0)).norm() < 1e-12);
            assert_eq!(c.angular_radps, 0.0);
        }
    }

    #[test]
    fn opposite_pushes_turn_the_structure_rigidly() {
        let mut cmds = vec![
            Command {
                position: Point2::new(-0.3, 0.0),
                linear: Vector2::new(0.0, -0.2),
                angular_radps: 0.0,
            },
            Command {
                position: Point2::new(0.3, 0.0),
                linear: Vector2::new(0.0, 0.2),
                angular_radps: 0.0,
            },
        ];
        TwistSolver::default().resolve(&mut cmds, |_| Some(0), 0.0625);
        let omega = cmds[0].angular_radps;
        assert!(omega > 0.0);
        // Rigid: the relative velocity is ω × the relative position.
        let rel_v = cmds[1].linear - cmds[0].linear;
        assert!((rel_v - Vector2::new(0.0, 0.6 * omega)).norm() < 1e-12);
    }

    #[test]
    fn a_supported_robot_is_the_sole_support_of_a_hanging_robot_only_it_holds() {
        // A chain 0-1-2-3: 0 and 3 supported, 1 and 2 hanging.
        let links = joined(4, &[(0, 1), (1, 2), (2, 3)]);
        let (mut buffers, mut sole) = (SoleSupports::default(), Vec::new());
        let supported = |i: usize| i == 0 || i == 3;
        links.sole_supports(supported, |i| i == 1 || i == 2, 2, &mut buffers, &mut sole);
        assert_eq!(sole, vec![false; 4], "each hanging robot has two holders");
        // Only robot 1 hangs, and within one link only robot 0 holds it.
        links.sole_supports(supported, |i| i == 1, 1, &mut buffers, &mut sole);
        assert_eq!(sole, vec![true, false, false, false]);
        // With 3 no longer supported, 0 is the only holder of both.
        links.sole_supports(|i| i == 0, |i| i == 1 || i == 2, 2, &mut buffers, &mut sole);
        assert_eq!(sole, vec![true, false, false, false]);
    }

    #[test]
    fn hops_count_links_from_the_sources() {
        // A chain 0-1-2-3.
        let mut links = joined(4, &[(0, 1), (1, 2), (2, 3)]);
        let mut d = Vec::new();
        links.hops_from(|i| i == 0, &mut d);
        assert_eq!(d, vec![0, 1, 2, 3]);
        links.hops_from_without(|i| i == 0 || i == 3, Some((2, 1)), &mut d);
        assert_eq!(d, vec![0, 1, 1, 0], "as if 1-2 were open");
        links.remove(1, 2);
        links.hops_from(|i| i == 0, &mut d);
        assert_eq!(d, vec![0, 1, u32::MAX, u32::MAX]);
    }

    #[test]
    fn pins_join_assemblies_but_not_structures() {
        // Rigid 0-1, pinned 1-2, rigid 2-3; robot 4 alone.
        let mut links = joined(5, &[(0, 1), (2, 3)]);
        links.add_pinned(1, 2, crate::sim::physics::tests_support::joint_key());
        links.relabel();
        let structures: Vec<usize> = (0..5).map(|i| links.structure(i)).collect();
        let assemblies: Vec<usize> = (0..5).map(|i| links.assembly(i)).collect();
        assert_eq!(structures, vec![0, 0, 2, 2, 4]);
        assert_eq!(assemblies, vec![0, 0, 0, 0, 4]);
        // A flag spreads across the pin, to the robots a pinned chain holds up.
        let mut flags = vec![false, false, false, true, false];
        links.spread_over_assemblies(|i| links.count(i) > 0, &mut flags);
        assert_eq!(flags, vec![true, true, true, true, false]);
        // Opening the pin splits the assembly again.
        links.remove(1, 2);
        links.relabel();
        assert_eq!(links.assembly(2), 2);
    }

    #[test]
    fn a_flag_spreads_over_its_docked_structure_only() {
        // Structures 1-2-3 and 4-5; robot 0 alone.
        let mut links = joined(6, &[(1, 2), (2, 3), (4, 5)]);
        links.relabel();
        let docked = |i: usize| links.count(i) > 0;
        let mut flags = vec![true, false, false, true, false, false];
        links.spread_over_assemblies(docked, &mut flags);
        assert_eq!(flags, vec![true, true, true, true, false, false]);
        // A flag on a robot that is not docked stays its own.
        let mut flags = vec![false, false, false, false, false, true];
        links.spread_over_assemblies(|i| docked(i) && i != 5, &mut flags);
        assert_eq!(flags, vec![false, false, false, false, false, true]);
    }
}
