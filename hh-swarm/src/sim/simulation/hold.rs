//! Holding hanging robots: what the structure does so that no member falls while an anchor
//! is within reach of it — a gripper whose link bears a hanging robot's hold stays shut, and a
//! structure whose motion would drop a hanging member, or sink one that nothing holds, stands
//! still (Sect. 4: a robot with less than half its footprint on a surface falls unless held).

use nalgebra::Vector2;

#[cfg(doc)]
use super::SOLE_SUPPORT_MARGIN;
use super::{Simulation, hanging_below, hops_from_anchors};
use crate::sim::assembly::Links;
use crate::sim::controller::Controller;
use crate::sim::state::RobotState;

/// Support above `anchor_support` by which a robot that loses support this tick still anchors
/// next tick for `Simulation::brace_structures`: a structure stops a centimetre or so before its
/// anchor would stop holding, not at the threshold.
const BRACE_MARGIN: f64 = 0.01;

/// A docked robot this close (metres, edge to edge) to another robot it is not linked to or a
/// barrier touches it, for `Simulation::brace_structures`.
const TOUCHING_M: f64 = 0.03;

impl<C: Controller> Simulation<C> {
    /// A gripper told to let go opens — unless its link bears a hanging robot's hold: a robot
    /// below `fall_below_support` plus [`SOLE_SUPPORT_MARGIN`] that is held now (an anchor within
    /// `max_unsupported_links`) and would not be, by an anchor with [`BRACE_MARGIN`] to spare,
    /// once the link is open. Its weight hangs on the link, and the gripper stays shut until
    /// the structure has moved it onto a surface or another anchor holds it firmly (a robot let
    /// go of at the very threshold sank below it in the tick the bodies parted, and dropped
    /// the robot it held). A member releasing a partner that stands on its own sees neither
    /// the robot that partner holds nor how that robot stands; the structure does.
    pub(super) fn release(&mut self, a: usize, b: usize) {
        if !self.bears_hold(a, b) {
            self.undock(a, b);
        }
    }

    /// [`Simulation::release`] for every link `a` holds, in the order it holds them.
    pub(super) fn release_all(&mut self, a: usize) {
        let mut k = 0;
        while let Some(b) = self.links.partners(a).get(k).map(|p| p.index()) {
            if self.bears_hold(a, b) {
                k += 1;
            } else {
                self.undock(a, b);
            }
        }
    }

    fn bears_hold(&mut self, a: usize, b: usize) -> bool {
        if !self.any_hanging || b >= self.robots.len() || !self.links.linked(a, b) {
            return false;
        }
        let (robots, anchor) = (&self.robots, self.params.anchor_support);
        hops_from_anchors(&mut self.links, robots, anchor, None, &mut self.hops);
        let firm = anchor + BRACE_MARGIN;
        hops_from_anchors(
            &mut self.links,
            robots,
            firm,
            Some((a, b)),
            &mut self.brace_hops,
        );
        let max_links = self.params.max_unsupported_links as u32;
        let hang_below = hanging_below(&self.params);
        (0..robots.len()).any(|i| {
            robots[i].alive
                && robots[i].support < hang_below
                && self.hops[i] <= max_links
                && self.brace_hops[i] > max_links
        })
    }

    /// Fills `locked`: every docked member of an assembly with a member that hangs (support
    /// below `fall_below_support` plus [`SOLE_SUPPORT_MARGIN`]). Its pins lock — a gripper that
    /// bears a hanging robot's weight does not let its joint turn — and the whole assembly moves
    /// as one rigid structure: otherwise the pins pass one member's motion to the next in ways
    /// no member's own command foretells, and [`Simulation::brace_structures`], which predicts
    /// each member's support from its command, let a pinned chain drag its anchors off their
    /// surface.
    pub(super) fn lock_hanging_assemblies(&mut self) {
        self.locked.clear();
        self.locked.resize(self.robots.len(), false);
        if !self.any_hanging {
            return;
        }
        let hang_below = hanging_below(&self.params);
        let (robots, links) = (&self.robots, &self.links);
        let docked = |i: usize| robots[i].alive && links.count(i) > 0;
        for (i, r) in robots.iter().enumerate() {
            self.locked[i] = docked(i) && r.support < hang_below;
        }
        links.spread_over_assemblies(docked, &mut self.locked);
    }

    /// No structure drives a member to its fall: the whole assembly (what links of either kind
    /// join: pinned structures hold one another up) stands still this tick — its anchors'
    /// suction cups hold, and the hanging robot stays held — when this tick's twist
    /// would leave a member that hangs (support below `fall_below_support` plus
    /// [`SOLE_SUPPORT_MARGIN`]) without an anchor within `max_unsupported_links` that it has now,
    /// or would lower the support of one that hangs with no anchor in reach (or might: a
    /// structure that touches another body is pushed aside by it whatever its command). An
    /// anchor next tick is a robot with at least `anchor_support` plus [`BRACE_MARGIN`], or one
    /// at `anchor_support` or more whose support this tick's motion does not lower, in a
    /// structure that touches nothing ([`Simulation::mark_pushed_structures`]): motion back onto
    /// the surface goes ahead. Without this, a structure jostled by its own members (a hanging
    /// member driving on, a partner braking against a robot ahead) crept its anchors over their
    /// edge a few millimetres a second until the hanging robot fell; an anchor driving into a
    /// robot that stood against a barrier slid along it, off its surface.
    pub(super) fn brace_structures(&mut self) {
        if !self.any_hanging {
            return;
        }
        let hang_below = hanging_below(&self.params);
        let docked =
            |robots: &[RobotState], links: &Links, i: usize| robots[i].alive && links.count(i) > 0;
        self.mark_pushed_structures();
        let robots = &self.robots;
        let (dt, radius) = (self.config.tick_s, self.params.radius_m);
        self.predicted.clear();
        for (i, r) in robots.iter().enumerate() {
            let next = r.pose.position + self.commands[i].linear * dt;
            let support = if docked(robots, &self.links, i) {
                self.facade.support(next, radius)
            } else {
                r.support
            };
            self.predicted.push(support);
        }
        let (anchor, predicted) = (self.params.anchor_support, &self.predicted);
        let max_links = self.params.max_unsupported_links as u32;
        hops_from_anchors(&mut self.links, robots, anchor, None, &mut self.hops);
        let pushed = |i: usize| self.pushed[i];
        self.links.hops_from(
            |i| {
                robots[i].alive
                    && (predicted[i] >= anchor + BRACE_MARGIN
                        || (predicted[i] >= robots[i].support
                            && robots[i].support >= anchor
                            && !pushed(i)))
            },
            &mut self.brace_hops,
        );
        self.braced.clear();
        for i in (0..robots.len()).filter(|&i| docked(robots, &self.links, i)) {
            let sinks = predicted[i] < robots[i].support || pushed(i);
            let dropped = predicted[i] < hang_below
                && self.brace_hops[i] > max_links
                && (self.hops[i] <= max_links || sinks);
            if dropped {
                self.braced.push(self.links.assembly(i));
            }
        }
        if self.braced.is_empty() {
            return;
        }
        for (i, c) in self.commands.iter_mut().enumerate() {
            if docked(robots, &self.links, i) && self.braced.contains(&self.links.assembly(i)) {
                c.linear = Vector2::zeros();
                c.angular_radps = 0.0;
            }
        }
    }

    /// Marks in `pushed` every docked robot whose assembly (its links of either kind) has a
    /// member that touches a robot it is not linked to or a barrier (within [`TOUCHING_M`];
    /// docked robots ride over obstacles, `Physics`): the contact may push the assembly aside
    /// whatever its members command. Barriers are measured on the facade, not read from the IR
    /// ring, which reads a body touching the robot between two rays several centimetres off.
    fn mark_pushed_structures(&mut self) {
        let radius = self.params.radius_m;
        let docked = |i: usize| self.robots[i].alive && self.links.count(i) > 0;
        let reach = radius + TOUCHING_M;
        self.pushed.clear();
        self.pushed
            .extend(self.sensors.iter().enumerate().map(|(i, s)| {
                // Linked now: a partner released this tick is a body like any other (and may
                // drive into its old partner at once).
                let robot = s
                    .neighbours
                    .iter()
                    .find(|n| !self.links.linked(i, n.id.index()));
                docked(i)
                    && (robot.is_some_and(|n| n.distance_m - 2.0 * radius < TOUCHING_M)
                        || self
                            .facade
                            .barrier_within(self.robots[i].pose.position, reach))
            }));
        self.links.spread_over_assemblies(docked, &mut self.pushed);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::SimConfig;
    use crate::sim::body::RobotParams;
    use crate::sim::controller::{Actuators, Inbox, Pose, RobotId, Sensors};
    use crate::sim::facade::{Facade, FacadeSpec, Obstacle, Rect};
    use nalgebra::Point2;

    /// A robot that stands still.
    struct Still;

    impl Controller for Still {
        type Message = ();
        type DomainReading = ();

        fn init(&mut self, _id: RobotId, _seed: u64) {}

        fn control_step(
            &mut self,
            _sensors: &Sensors,
            _domain: &(),
            _inbox: Inbox<'_, ()>,
            _actuators: &mut Actuators<()>,
        ) {
        }

        fn reset(&mut self) {}
    }

    /// Whether a docked pair, the upper robot at `(3, y0)` and its partner 0.62 m below, counts
    /// as pushed with `obstacles` on an 8 m × 4 m facade with barriers round it.
    fn pair_pushed(y0: f64, obstacles: Vec<Obstacle>) -> bool {
        let (p0, p1) = (Point2::new(3.0, y0), Point2::new(3.0, y0 - 0.62));
        let spec = FacadeSpec {
            width_m: 8.0,
            height_m: 4.0,
            surfaces: vec![Rect::new(0.0, 0.0, 8.0, 4.0)],
            obstacles,
            barrier_thickness_m: 0.2,
            barriers: Default::default(),
        };
        let starts = [Pose::new(p0.x, p0.y, 0.0), Pose::new(p1.x, p1.y, 0.0)];
        let mut s = Simulation::new(
            Facade::from_spec(spec).unwrap(),
            RobotParams::default(),
            SimConfig::default(),
            &starts,
            vec![Still, Still],
        )
        .unwrap();
        s.dock(1, 0, false);
        s.links.relabel();
        s.sense();
        s.mark_pushed_structures();
        assert_eq!(s.pushed[0], s.pushed[1], "the whole structure or none");
        s.pushed[0]
    }

    #[test]
    fn a_barrier_touching_a_structure_pushes_it_and_an_obstacle_does_not() {
        // 2 cm from the top barrier, whichever IR ray passes it.
        assert!(pair_pushed(4.0 - 0.32, Vec::new()));
        assert!(!pair_pushed(2.0, Vec::new()));
        // An obstacle 1 cm off the upper robot's edge: docked robots ride over obstacles.
        for bearing in [0.0, 22.5f64.to_radians(), 67.5f64.to_radians()] {
            let disk = Point2::new(3.0, 2.0) + Vector2::new(bearing.cos(), bearing.sin()) * 0.44;
            let obstacle = Obstacle::Disk {
                x: disk.x,
                y: disk.y,
                radius_m: 0.13,
            };
            assert!(!pair_pushed(2.0, vec![obstacle]), "{bearing}");
        }
    }
}
