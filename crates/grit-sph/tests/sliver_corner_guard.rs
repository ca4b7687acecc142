//! A wall at rest must stop fluid anywhere on a triangle, including the far corners of a sliver
//! that gets a single surface sample (issue 10). The guard's patch was a disc of 0.75 dx around
//! each sample: on the stationary Pelton presets the corners of such triangles lay 0.73-0.81 mm
//! from their sample against a 0.75 mm (plant, dx = 1 mm) or 0.56 mm (fine, dx = 0.75 mm) disc,
//! and fluid entered the bucket there (plant: triangle 2295 at 1.50 ms; fine: six particles
//! 0-3 um inside from 5.07 ms). The patch is now the sample's own sub-triangle
//! (`wall_guard.rs`), which tiles the mesh.
//!
//! Set-up (kinematics only, exact check): triangle 2671 of the Pelton runner's bucket (edges
//! 1.45 / 1.52 / 2.46 mm) at dx = 1.5 mm: one sample at the centroid, corners 0 and 2 at 1.25
//! and 1.27 mm from it, beyond the 1.125 mm disc (corner 1 at 0.56 mm, inside it). A lone particle (no neighbours, zero pressure, a negligible
//! Monaghan-Kajtar strength: the guard is the only wall force) starts 0.01 dx in front of the
//! plane near each corner and at the centroid, moving into the wall at 50 m/s, so its first
//! drift (about 0.08 dx) crosses the plane. Check: after every step it lies on the wet side of
//! the plane; expected count of steps behind it: zero. With the disc patch corners 0 and 2
//! failed (20 of 20 steps behind), corner 1 and the centroid passed.

mod common;

use grit_sph::*;

/// Steps (of `steps`) after which the particle, started at barycentric coordinates `bary`
/// 0.01 dx in front of the triangle and moving into it at 50 m/s, lies behind its plane.
fn steps_behind(bary: [f64; 3], steps: usize) -> usize {
    let dx = 1.5e-3;
    let mut solver = common::lone_particle_solver(dx, 150.0, 0.05);
    let (mut walls, v, n) = common::sliver_wall(dx);
    let p0 = v[0] * bary[0] + v[1] * bary[1] + v[2] * bary[2] + n * (0.01 * dx);
    let mut fluid = Fluid::new();
    let m = solver.particle_mass(0);
    fluid.push(p0, -n * 50.0, 1000.0, m, 0);
    let mut behind = 0;
    for _ in 0..steps {
        let (dt, _) = solver.stable_dt(&fluid);
        solver.step(&mut fluid, &mut walls, None, dt).unwrap();
        if fluid.position[0].dot(n) < 0.0 {
            behind += 1;
        }
    }
    behind
}

#[test]
fn a_wall_at_rest_stops_particles_at_the_corners_of_a_sliver() {
    // Near each corner (1.19 / 0.53 / 1.22 mm from the centroid) and at the centroid.
    for (label, bary) in common::centroid_and_corners() {
        let behind = steps_behind(bary, 20);
        println!("{label}: steps behind the triangle {behind} of 20");
        assert_eq!(behind, 0, "{label}: the particle went through the triangle");
    }
}

/// Just outside a triangle's edge the plane extends no patch: a particle that passes the
/// plane there, beside the triangle (no steel behind it), is left alone, where the old disc
/// (0.75 dx around the centroid) stopped it. Same triangle; the particle starts 0.2 dx beyond
/// the midpoint of the long edge (in the plane), 0.01 dx in front of it, moving into it.
#[test]
fn beside_a_triangle_the_guard_does_not_act() {
    let dx = 1.5e-3;
    let mut solver = common::lone_particle_solver(dx, 150.0, 0.05);
    let (mut walls, v, n) = common::sliver_wall(dx);
    // Long edge v[0] -> v[2]; outward in-plane direction away from v[1].
    let mid = 0.5 * (v[0] + v[2]);
    let along = (v[2] - v[0]).normalize();
    let mut out = mid - v[1];
    out = (out - along * out.dot(along)).normalize();
    assert!(mid.length() < 0.75 * dx - 0.2 * dx, "inside the old disc");
    let p0 = mid + out * (0.2 * dx) + n * (0.01 * dx);
    let mut fluid = Fluid::new();
    let m = solver.particle_mass(0);
    fluid.push(p0, -n * 50.0, 1000.0, m, 0);
    let (dt, _) = solver.stable_dt(&fluid);
    let report = solver.step(&mut fluid, &mut walls, None, dt).unwrap();
    assert_eq!(report.guarded, 0, "no steel behind the plane there");
    assert!(
        fluid.position[0].dot(n) < 0.0,
        "the particle passed the plane beside the triangle"
    );
}
