//! No-penetration guard for walls that move during the step. grit-couple moves a body's wall
//! set (`WallSet::set_rigid_motion`) after the fluid step, so over a step of length `dt` a
//! wall particle sweeps from its stored position `x_w` to about `x_w + v_w dt`. A guard that
//! tests the fluid drift against the frozen start-of-step wall misses every particle the wall
//! runs into (the wall jumps past it between steps, and from then on the particle sits behind
//! the surface where the wet-side test hides it from all wall forces). Here the drift is taken
//! relative to each surface sample, `(v_f - v_w) dt`, and a crossing particle is put back on
//! the wet side of the sample's END-of-step plane.
//!
//! A rigid rotation also TURNS the plane: at a point `p` of the plane of a sample at anchor
//! `a`, the plane moves along its normal by `n . (v_a + omega x (p - a)) dt`, not by the
//! sample's `n . v_a dt`. A test that only translates the plane is off by up to
//! `|omega| |p - a| dt` (0.2 um per step at 0.5 dx from the sample in the rotating Pelton case,
//! omega = 141 rad/s, dt 1.5 us). Measured (`tests/rotating_wall_guard.rs`): a particle
//! pressed onto a plate turning at 141 rad/s, 0.05 dx inside its leading edge (where every
//! patch covering it belongs to a sample behind it), ended 0.2 um behind the plate and stayed
//! there, the same sub-micrometre creep as the three-bucket runner's cup-bottom sighting.
//! So the end-of-step plane is the sample's plane carried rigidly: anchor
//! `a + v_a dt + (omega x v_a) dt^2 / 2` (on its circle to second order: without the
//! centripetal term a plate turning at 1000 rad/s at R = 5 cm let the particle 0.3 um through,
//! `omega^2 R dt^2 / 2`; 2 nm in the Pelton case), normal turned by `omega dt`, with omega
//! fitted to the velocities of the wall particles around the drift's end (exact for a rigid
//! body; zero, i.e. the translation test, where they do not determine it). `omega x v_a` is
//! the acceleration of a rotation about a fixed axis (or a constant screw), the grit-couple
//! `Rotating` motion. The put-back is the crossing point carried the same way, 0.05 spacing in
//! front of the turned plane.
//!
//! The patch disc is 4/3 spacing (`wall_guard.rs`: 0.75): with 0.75 the three-bucket runner,
//! after the rotation fix, had one fluid particle enter the steel through a corner of a
//! sliver triangle (edges 1.45 / 1.52 / 2.46 mm at dx 1.5 mm, one sample 1.27 mm from its
//! corners; the particle crossed the plane 1.127 mm from the sample). A larger disc reaches
//! further past convex edges, where it may stop a drift that crosses the extended plane
//! outside the steel (a local flow disturbance, no leak).
//!
//! Unlike `wall_guard.rs` the put-back is NOT checked against the other patches: with that
//! check (the particle kept at `from + v_w dt` when the put-back crossed another patch) the
//! rotating Pelton preset had 2 fluid particles a few micrometres inside the cup bottom by
//! 4.5 ms, 0 without it (dev build, 1 thread; before the plane was turned).

use crate::cell_grid::CellGrid;
use crate::wall::WallSet;
use glam::{DMat3, DQuat, DVec3};

/// A drift stopped by a moving wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MovingCrossing {
    /// Where the particle is put back (wet side of the wall at the end of the step), m.
    pub position: DVec3,
    /// Patch normal into the fluid at the end of the step.
    pub normal: DVec3,
    /// Velocity of the wall at the put-back point, m/s.
    pub wall_velocity: DVec3,
}

/// The rotation rate omega (rad/s) of the wall particles of `wall` within `radius` (m) of
/// `point`: the least-squares fit of `v_k - v_0 = omega x (x_k - x_0)` over those particles
/// (x_0, v_0: the first one visited, in the grid's fixed order), i.e. the solution of
/// `sum (|d|^2 I - d d^T) omega = sum d x dv`, exact for a rigid motion. Zero (a pure
/// translation, the linearised test) when fewer than three non-collinear particles are found.
fn local_rotation_rate(wall: &WallSet, grid: &CellGrid, point: DVec3, radius: f64) -> DVec3 {
    let mut reference: Option<(DVec3, DVec3)> = None;
    let mut a = DMat3::ZERO;
    let mut b = DVec3::ZERO;
    grid.for_each_within(&wall.position, point, radius, |w, _, _| {
        let (x, v) = (wall.position[w], wall.velocity[w]);
        match reference {
            None => reference = Some((x, v)),
            Some((x0, v0)) => {
                let d = grid.image(x - x0);
                let dv = v - v0;
                a += DMat3::from_diagonal(DVec3::splat(d.length_squared()))
                    - DMat3::from_cols(d * d.x, d * d.y, d * d.z);
                b += d.cross(dv);
            }
        }
    });
    // Scale-free singularity test: det against the cube of the mean eigenvalue.
    let scale = (a.x_axis.x + a.y_axis.y + a.z_axis.z) / 3.0;
    let det = a.determinant();
    if scale > 0.0 && det > 1e-9 * scale * scale * scale {
        a.inverse() * b
    } else {
        DVec3::ZERO
    }
}

/// If the drift `from -> to` over `dt` (s), taken relative to the moving surface samples of
/// `wall` (each sample's plane carried rigidly over the step: translated by its velocity and
/// turned by the local rotation rate, see the module doc), crosses a surface patch, returns
/// the first crossing. For a wall at rest this is the test of `wall_guard::first_crossing`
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
    // Patch radius covering the sample's sub-triangle: the sampler's sub-triangles have edges
    // up to 2 spacings, so a corner lies up to 2/3 of a median, 4/3 spacing, from the sample
    // (`tests/sliver_triangle_guard.rs`; 0.75 spacing left the corners of slivers uncovered).
    let patch = (4.0 / 3.0) * wall.spacing;
    let step = to - from;
    let mut turn: Option<(DVec3, DQuat)> = None;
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
        let r0 = grid.image(from - a);
        let d0 = r0.dot(n);
        // Translation-only end distance: the rotation changes it by at most
        // |omega| |p - a| dt + |omega| |v_w| dt^2 / 2, far below 0.05 spacing for any step a
        // CFL limit allows (|v_w| dt < 0.25 h), so only drifts that end within 0.05 spacing of
        // the translated plane need the rotation fit (rare: most wall neighbours sit ~0.5 dx out).
        if d0 < 0.0 || d0 + (step - vw * dt).dot(n) >= 0.05 * wall.spacing {
            return;
        }
        // The rotation over the step, fitted once per drift.
        let (omega, q) = *turn.get_or_insert_with(|| {
            let omega = local_rotation_rate(wall, grid, to, radius);
            (omega, DQuat::from_scaled_axis(omega * dt))
        });
        // The sample's plane at the end of the step: the anchor on its circle to second
        // order (centripetal acceleration omega x v_w), the normal turned.
        let a1 = a + vw * dt + omega.cross(vw) * (0.5 * dt * dt);
        let n1 = q * n;
        let d1 = grid.image(to - a1).dot(n1);
        if d0 >= 0.0 && d1 < 0.0 {
            let t = d0 / (d0 - d1);
            let rel = step - vw * dt;
            let c = r0 + rel * t;
            let lateral = c - n * c.dot(n);
            if lateral.length() <= patch && best.is_none_or(|b| t < b.0) {
                // The crossing point, on the sample's plane, carried rigidly to the end of
                // the step and put 0.05 spacing in front of the turned plane.
                let on_plane = a1 + q * lateral;
                let position = on_plane + n1 * (0.05 * wall.spacing);
                best = Some((
                    t,
                    MovingCrossing {
                        position,
                        normal: n1,
                        wall_velocity: vw + omega.cross(vw) * dt + omega.cross(on_plane - a1),
                    },
                ));
            }
        }
    });
    best.map(|(_, c)| c)
}
