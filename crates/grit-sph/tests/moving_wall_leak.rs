//! Moving walls must not let fluid through (issue 5 hard case "zero particles through the
//! wall", issue 10's rotating Pelton bucket whose walls move at about 14 m/s). A wall that is
//! moved between steps (`WallSet::set_rigid_motion`, as grit-couple's world does for moving
//! bodies) sweeps over the fluid during the step; the no-penetration guard must test the drift
//! relative to the wall, not against a wall frozen at its start-of-step pose.
//!
//! Check: conservation of the wet region (a particle is never behind the moving wall's
//! surface); expected count zero, exactly.

use glam::{DQuat, DVec3};
use grit_sph::*;

fn water(c0: f64) -> FluidPhase {
    FluidPhase::tait_water(c0, 1e-3, 0.1)
}

/// A piston: the plane x = x_p across a channel periodic in y and z (side `l`), normal +x,
/// moving at `speed` (m/s) along +x into still water filling x in [0, `n_x` dx]. Returns the
/// largest number of particles found behind the piston face (x < x_p) after any step and the
/// number of steps run until the piston has moved `travel` (m).
fn piston(speed: f64, travel: f64, stride: usize) -> (usize, usize) {
    let dx = 1.5e-3;
    let (n_side, n_x) = (10usize, 20usize);
    let l = n_side as f64 * dx;
    let domain = Domain {
        min: DVec3::new(-0.02, 0.0, 0.0),
        max: DVec3::new(0.1, l, l),
        periodic: [false, true, true],
    };
    // Sound speed above 10 x the piston speed (water hammer rho c v: density +7 % at 14 m/s).
    let c0 = 15.0 * speed;
    let mut settings = SphSettings::new(dx, water(c0), domain);
    settings.gravity = DVec3::ZERO;
    let mut solver = SphSolver::new(settings).unwrap();
    let adami = WallModel::Adami { slip: Slip::NoSlip };
    let v = [
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(0.0, l, 0.0),
        DVec3::new(0.0, l, l),
        DVec3::new(0.0, 0.0, l),
    ];
    // Counter-clockwise seen from +x: normal +x.
    let tri = [[0, 1, 2], [0, 2, 3]];
    let mut walls = vec![WallSet::from_triangles(&v, &tri, dx, 3, adami).unwrap()];
    let vel = DVec3::new(speed, 0.0, 0.0);
    walls[0].set_rigid_motion(DQuat::IDENTITY, DVec3::ZERO, vel, DVec3::ZERO);
    let mut fluid = Fluid::new();
    // `stride` > 1: a sparse spray, one particle per `stride`^3 lattice cells (spray
    // particles have about zero pressure, so only the guard and viscosity hold them).
    let s = stride as f64 * dx;
    let n = [n_x / stride, n_side / stride, n_side / stride];
    fluid.push_block(DVec3::splat(0.25 * s), n, s, 0, DVec3::ZERO, |_| 1000.0);
    let n0 = fluid.len();
    let (mut worst, mut steps) = (0usize, 0usize);
    while speed * fluid.time < travel {
        solver
            .step_adaptive(&mut fluid, &mut walls, None, 1.0)
            .unwrap();
        steps += 1;
        // The wall moves as grit-couple's world moves a body: after the fluid step.
        let x_p = speed * fluid.time;
        walls[0].set_rigid_motion(DQuat::IDENTITY, DVec3::new(x_p, 0.0, 0.0), vel, DVec3::ZERO);
        assert_eq!(fluid.len(), n0);
        let behind = fluid.position.iter().filter(|p| p.x < x_p).count();
        worst = worst.max(behind);
    }
    (worst, steps)
}

#[test]
fn piston_at_14_m_per_s_into_still_water_lets_nothing_through() {
    let (behind, steps) = piston(14.0, 4.5e-3, 1);
    println!("piston 14 m/s, 3 dx travel: {steps} steps, most particles behind the face {behind}");
    assert_eq!(behind, 0);
}

#[test]
fn piston_at_14_m_per_s_into_spray_lets_nothing_through() {
    let (behind, steps) = piston(14.0, 4.5e-3, 3);
    println!(
        "piston 14 m/s into spray, 3 dx travel: {steps} steps, most particles behind the face {behind}"
    );
    assert_eq!(behind, 0);
}

/// A lone spray droplet (one particle, at rest, zero pressure) a small gap `gap` (m) in front
/// of a free-slip wall that advances on it at `speed` (m/s) with no artificial viscosity: no
/// wall force can hold it in time, so only the guard keeps it out. Kinematic wall condition:
/// the droplet must stay on the wet side after every step.
/// Returns the smallest distance (m) of the droplet in front of the wall surface after any
/// step (negative: swallowed) and the droplet's x velocity at the end (m/s).
fn droplet_before_advancing_wall(speed: f64, gap: f64, steps: usize) -> (f64, f64) {
    let dx = 1.5e-3;
    let l = 10.0 * dx;
    let domain = Domain {
        min: DVec3::new(-0.02, 0.0, 0.0),
        max: DVec3::new(0.1, l, l),
        periodic: [false, true, true],
    };
    let mut phase = water(15.0 * speed);
    phase.viscosity.artificial_alpha = 0.0;
    phase.viscosity.dynamic = 0.0;
    let mut settings = SphSettings::new(dx, phase, domain);
    settings.gravity = DVec3::ZERO;
    let mut solver = SphSolver::new(settings).unwrap();
    let free = WallModel::Adami {
        slip: Slip::FreeSlip,
    };
    let v = [
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(0.0, l, 0.0),
        DVec3::new(0.0, l, l),
        DVec3::new(0.0, 0.0, l),
    ];
    let mut walls =
        vec![WallSet::from_triangles(&v, &[[0, 1, 2], [0, 2, 3]], dx, 3, free).unwrap()];
    let vel = DVec3::new(speed, 0.0, 0.0);
    walls[0].set_rigid_motion(DQuat::IDENTITY, DVec3::ZERO, vel, DVec3::ZERO);
    let mut fluid = Fluid::new();
    fluid.push_block(
        DVec3::new(gap, 0.5 * l, 0.5 * l),
        [1, 1, 1],
        dx,
        0,
        DVec3::ZERO,
        |_| 1000.0,
    );
    let mut min_gap = f64::INFINITY;
    for _ in 0..steps {
        solver
            .step_adaptive(&mut fluid, &mut walls, None, 1.0)
            .unwrap();
        let x_p = speed * fluid.time;
        walls[0].set_rigid_motion(DQuat::IDENTITY, DVec3::new(x_p, 0.0, 0.0), vel, DVec3::ZERO);
        min_gap = min_gap.min(fluid.position[0].x - x_p);
    }
    (min_gap, fluid.velocity[0].x)
}

#[test]
fn advancing_wall_carries_a_lone_droplet_instead_of_swallowing_it() {
    // 14 m/s (the rotating Pelton bucket), gap 0.05 dx (where the guard puts a stopped
    // particle back), 100 steps: the wall advances 100 * 14 dt, about 1.4 dx.
    let dx = 1.5e-3;
    let (gap, vx) = droplet_before_advancing_wall(14.0, 0.05 * dx, 100);
    println!(
        "droplet: smallest gap {:.4} dx, end velocity {vx:.3} m/s",
        gap / dx
    );
    assert!(
        gap >= 0.0,
        "droplet behind the wall surface by {} dx",
        -gap / dx
    );
}
