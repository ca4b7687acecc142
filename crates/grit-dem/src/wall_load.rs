//! The load the grains put on each wall body during a step (what grit-couple adds to the body
//! forces): the contact forces on the wall, time-averaged over the step, and their moment.

use glam::DVec3;

/// The grains' load on one wall over one step: force [N] and torque about the world origin
/// [N m], both the step's contact impulse (and angular impulse) divided by the step. Summed over
/// grains in ascending grain index (fixed chunks merged in order), so the same for any thread
/// count. The torque is the exact reaction of what the contacts do to the grains (force at the
/// grain centre plus the friction and rolling torques), so grains + walls conserve angular
/// momentum.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WallLoad {
    /// Mean force on the wall over the step [N].
    pub force: DVec3,
    /// Mean torque on the wall about the world origin over the step [N m].
    pub torque: DVec3,
}

impl WallLoad {
    /// The mean torque about `point` [m] (world frame) [N m]: torque - point x force.
    pub fn torque_about(&self, point: DVec3) -> DVec3 {
        self.torque - point.cross(self.force)
    }

    /// Adds the impulse of one contact evaluation held for `h` [s]: force `f_grain` [N] on a
    /// grain centred at `centre` [m] and torque `t_grain` [N m] about that centre; the wall gets
    /// the negatives.
    pub(crate) fn add_reaction(&mut self, centre: DVec3, f_grain: DVec3, t_grain: DVec3, h: f64) {
        self.force -= f_grain * h;
        self.torque -= (centre.cross(f_grain) + t_grain) * h;
    }

    pub(crate) fn add(&mut self, o: &WallLoad) {
        self.force += o.force;
        self.torque += o.torque;
    }
}
