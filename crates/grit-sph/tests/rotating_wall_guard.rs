//! Fluid resting on a ROTATING wall must stay on its wet side (issue 10: the rotating Pelton
//! runner had a fluid particle creeping micrometres into a cup bottom while moving with the
//! bucket). A rigid rotation turns a wall sample's plane as well as carrying it: over a step
//! `dt` the plane of a sample at anchor `a` moves, at a point `p` of that plane, by
//! `n . (v_a + omega x (p - a)) dt` along its normal, not by the sample's own `n . v_a dt`.
//!
//! Set-up (kinematics only, exact check): a flat plate at radius `R` from the z axis, its
//! wet side towards the axis, turning about +z at `omega`. A lone particle (no neighbours, zero
//! pressure, no viscosity, a negligible Monaghan-Kajtar wall strength: the guard is the only
//! wall force) starts just inside the plate's leading edge, co-moving with it. With no force
//! it moves on a straight line, which relative to the plate runs outwards (the centrifugal
//! drift `omega^2 R` of the rotating frame), so it is pressed into the plate every few steps
//! and only the guard keeps it out. Check (kinematic wall condition, exact): after every step
//! the particle lies on the wet side of the plate at its pose at that time; expected count of
//! steps with the particle behind the plate: zero.

use glam::{DQuat, DVec3};
use grit_sph::*;

/// Runs the plate for `steps` steps; returns (steps with the particle behind the plate
/// surface, the smallest signed distance in front of the plate over the run [m], guard stops).
fn particle_on_rotating_plate(
    omega: f64,
    radius: f64,
    y_start: f64,
    steps: usize,
) -> (usize, f64, usize) {
    let dx = 1.5e-3;
    let phase = FluidPhase::tait_water(100.0, 0.0, 0.0);
    let domain = Domain {
        min: DVec3::splat(-0.2),
        max: DVec3::splat(0.2),
        periodic: [false; 3],
    };
    let mut settings = SphSettings::new(dx, phase, domain);
    settings.gravity = DVec3::ZERO;
    let mut solver = SphSolver::new(settings).unwrap();
    // The plate x = R, y in [-6 dx, 0] (leading edge y = 0: it moves along +y), z in
    // [-3 dx, 3 dx]; wound clockwise seen from +x so its normal is -x (towards the axis).
    let (y0, y1, h) = (-6.0 * dx, 0.0, 3.0 * dx);
    let v = [
        DVec3::new(radius, y0, -h),
        DVec3::new(radius, y0, h),
        DVec3::new(radius, y1, h),
        DVec3::new(radius, y1, -h),
    ];
    let model = WallModel::MonaghanKajtar { strength: 1e-30 };
    let mut walls =
        vec![WallSet::from_triangles(&v, &[[0, 1, 2], [0, 2, 3]], dx, 1, model).unwrap()];
    assert!(walls[0].normal[0].x < -0.999, "wet side towards the axis");
    let w = DVec3::new(0.0, 0.0, omega);
    walls[0].set_rigid_motion(DQuat::IDENTITY, DVec3::ZERO, DVec3::ZERO, w);
    let mut fluid = Fluid::new();
    let p0 = DVec3::new(radius - 0.02 * dx, y_start, 0.1 * dx);
    let m = solver.particle_mass(0);
    fluid.push(p0, w.cross(p0), 1000.0, m, 0);
    let (mut behind, mut closest, mut guarded) = (0usize, f64::INFINITY, 0usize);
    for _ in 0..steps {
        let (dt, _) = solver.stable_dt(&fluid);
        let report = solver.step(&mut fluid, &mut walls, None, dt).unwrap();
        guarded += report.guarded;
        // The plate moves as grit-couple moves a body: after the fluid step.
        let rot = DQuat::from_rotation_z(omega * fluid.time);
        walls[0].set_rigid_motion(rot, DVec3::ZERO, DVec3::ZERO, w);
        // Body-frame position: in front of the plate means x < R.
        let q = rot.inverse() * fluid.position[0];
        let gap = radius - q.x;
        let over = q.y >= y0 && q.y <= y1 && q.z.abs() <= h;
        if over {
            closest = closest.min(gap);
        }
        if over && gap < 0.0 {
            if behind == 0 {
                println!(
                    "behind at t = {:.4e} s: body-frame q = {q:?}, gap {gap:.3e} m",
                    fluid.time
                );
            }
            behind += 1;
        }
    }
    (behind, closest, guarded)
}

#[test]
fn particle_pressed_on_a_rotating_plate_stays_in_front_of_it() {
    let dx = 1.5e-3;
    for (omega, radius) in [(141.0, 0.1), (1000.0, 0.05)] {
        for k in 0..5 {
            let y = -(0.05 + 0.1 * k as f64) * dx;
            let (behind, closest, guarded) = particle_on_rotating_plate(omega, radius, y, 400);
            println!(
                "omega {omega} rad/s, R {radius} m, start y {:.2} dx: {guarded} guard stops, closest {:.3e} m, steps behind {behind}",
                y / dx,
                closest
            );
            assert!(guarded > 0, "the particle must be pressed onto the plate");
            assert_eq!(
                behind, 0,
                "omega {omega}, start y {y}: particle behind the plate"
            );
        }
    }
}
