//! A moving wall's guard must cover the whole of every triangle, including the corners of a
//! sliver (issue 10: with the rotation fix of `moving_wall_guard.rs`, the three-bucket Pelton
//! runner had one fluid particle enter the steel at 4.48 ms through triangle 2671 of its middle
//! bucket, edges 1.45 / 1.52 / 2.46 mm at dx = 1.5 mm: one wall sample at the centroid, its
//! corners 1.27 mm from it, beyond the 0.75 dx = 1.125 mm patch disc; the particle crossed the
//! triangle's plane 1.127 mm from the sample, 0.15 mm from a corner). A sub-triangle of the
//! sampler has edges up to 2 dx, so a corner lies up to 2/3 of a median, 4/3 dx, from its
//! centroid.
//!
//! Set-up (kinematics only, exact check): that triangle (vertices copied from the bucket, in
//! mm) advances along its wet normal at 14 m/s (the runner's bucket speed) onto a lone
//! particle at rest just in front of its plane near each corner (no neighbours, zero pressure,
//! a negligible Monaghan-Kajtar strength: the guard is the only wall force). Check: after every
//! step the particle lies on the wet side of the triangle's plane; expected count of steps
//! behind it: zero.

mod common;

use glam::{DQuat, DVec3};
use grit_sph::*;

/// Steps (of `steps`) after which the particle, started at barycentric coordinates `bary`
/// (inside the triangle) 0.01 dx in front of it, lies behind the triangle's plane.
fn particle_at_sliver_corner(bary: [f64; 3], steps: usize) -> usize {
    let dx = 1.5e-3;
    let mut solver = common::lone_particle_solver(dx, 150.0, 0.05);
    let (mut walls, v, n) = common::sliver_wall(dx);
    let speed = 14.0;
    let vel = n * speed;
    walls[0].set_rigid_motion(DQuat::IDENTITY, DVec3::ZERO, vel, DVec3::ZERO);
    let p0 = v[0] * bary[0] + v[1] * bary[1] + v[2] * bary[2] + n * (0.01 * dx);
    let mut fluid = Fluid::new();
    let m = solver.particle_mass(0);
    fluid.push(p0, DVec3::ZERO, 1000.0, m, 0);
    let mut behind = 0;
    for _ in 0..steps {
        let (dt, _) = solver.stable_dt(&fluid);
        solver.step(&mut fluid, &mut walls, None, dt).unwrap();
        let shift = vel * fluid.time;
        walls[0].set_rigid_motion(DQuat::IDENTITY, shift, vel, DVec3::ZERO);
        if (fluid.position[0] - shift).dot(n) < 0.0 {
            behind += 1;
        }
    }
    behind
}

#[test]
fn an_advancing_sliver_triangle_pushes_particles_at_its_corners() {
    // Near each corner (1.19 / 0.53 / 1.22 mm from the centroid) and at the
    // centroid.
    for (label, bary) in common::centroid_and_corners() {
        let behind = particle_at_sliver_corner(bary, 60);
        println!("{label}: steps behind the triangle {behind} of 60");
        assert_eq!(behind, 0, "{label}: the particle went through the triangle");
    }
}
