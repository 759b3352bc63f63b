//! Injected faults: a robot that dies where it stands.

use super::Simulation;
use crate::sim::controller::{Controller, RobotId};

impl<C: Controller> Simulation<C> {
    /// Kills robot `id` (a hardware fault, not a fall): it releases its gripper links, leaves
    /// the physics and stops sensing, acting and talking; it is not counted as lost, but
    /// as killed ([`Simulation::killed_count`]). Returns whether it was alive.
    pub fn kill(&mut self, id: RobotId) -> bool {
        let i = id.index();
        if !self.robots.get(i).is_some_and(|r| r.alive) {
            return false;
        }
        self.undock_all(i);
        self.physics.remove_robot(i);
        self.robots[i].alive = false;
        self.killed += 1;
        true
    }
}
