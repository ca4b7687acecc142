//! No-penetration guard for walls that move during the step. grit-couple moves a body's wall
//! set (`WallSet::set_rigid_motion`) after the fluid step, so over a step of length `dt` a
//! wall particle sweeps from its stored position `x_w` to about `x_w + v_w dt`. A guard that
//! tests the fluid drift against the frozen start-of-step wall misses every particle the wall
//! runs into (the wall jumps past it between steps, and from then on the particle sits behind
//! the surface where the wet-side test hides it from all wall forces). Here the drift is taken
//! relative to each surface sample, `(v_f - v_w) dt` (the sample's motion linearised over the
//! step: a rotating wall turns by `omega dt`, 2e-4 rad per step in the rotating Pelton case), and
//! a crossing particle is put back on the wet side of the sample's END-of-step position.
//! Unlike `wall_guard.rs` the put-back is NOT checked against the other patches: with that
//! check (the particle kept at `from + v_w dt` when the put-back crossed another patch) the
//! rotating Pelton preset had 2 fluid particles a few micrometres inside the cup bottom by
//! 4.5 ms, 0 without it (dev build, 1 thread); a rigid rotation is not the translation
//! `v_w dt` of one sample, so a kept particle drifts by about omega x (x - x_w) dt a step.

use crate::cell_grid::CellGrid;
use crate::wall::WallSet;
use glam::DVec3;

/// A drift stopped by a moving wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MovingCrossing {
    /// Where the particle is put back (wet side of the wall at the end of the step), m.
    pub position: DVec3,
    /// Patch normal into the fluid.
    pub normal: DVec3,
    /// Velocity of the wall at the patch, m/s.
    pub wall_velocity: DVec3,
}

/// If the drift `from -> to` over `dt` (s), taken relative to the moving surface samples of
/// `wall`, crosses a surface patch, returns the first crossing. For a wall at rest this is the
/// test of `wall_guard::first_crossing`
/// without its put-back check.
pub(crate) fn first_moving_crossing(
    wall: &WallSet,
    grid: &CellGrid,
    from: DVec3,
    to: DVec3,
    dt: f64,
    radius: f64,
) -> Option<MovingCrossing> {
    let mut best: Option<(f64, MovingCrossing)> = None;
    let half = 0.5 * wall.spacing;
    // Patch radius covering a square sample cell (diagonal / 2) with a margin.
    let patch = 0.75 * wall.spacing;
    let step = to - from;
    // The samples within `radius` (the support) of the drift's end: a wall moves far less
    // than that per step (CFL: |v_w| dt < 0.25 h).
    grid.for_each_within(&wall.position, to, radius, |w, _, _| {
        // Surface samples only: the first layer (depth <= spacing/2) or surface particles.
        if wall.depth[w] > half + 1e-12 * wall.spacing {
            return;
        }
        let a = wall.anchor(w);
        let n = wall.normal[w];
        let vw = wall.velocity[w];
        let rel = step - vw * dt;
        let r0 = grid.image(from - a);
        let d0 = r0.dot(n);
        let d1 = d0 + rel.dot(n);
        if d0 >= 0.0 && d1 < 0.0 {
            let t = d0 / (d0 - d1);
            let c = r0 + rel * t;
            let lateral = c - n * c.dot(n);
            if lateral.length() <= patch && best.is_none_or(|b| t < b.0) {
                // The crossing point in the wall's frame, carried to the end of the step.
                let position = from + rel * t + vw * dt + n * (0.05 * wall.spacing);
                best = Some((
                    t,
                    MovingCrossing {
                        position,
                        normal: n,
                        wall_velocity: vw,
                    },
                ));
            }
        }
    });
    best.map(|(_, c)| c)
}
