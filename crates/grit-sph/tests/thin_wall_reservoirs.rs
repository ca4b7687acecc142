//! Thin wall between two reservoirs at different levels (issue 5's hard case): a plate 0.2 dx
//! thick, far thinner than the kernel support (3 dx), separates water 0.3 m deep from water
//! 0.15 m deep. Hydrostatics (Pascal): each side's bottom pressure is rho g H of its own side,
//! whatever stands behind the plate, and no particle may pass it.

use glam::DVec3;
use grit_sph::*;

fn water(c0: f64) -> FluidPhase {
    FluidPhase::tait_water(c0, 1e-3, 0.1)
}

/// A plate `[x0, x0 + t]` spanning the periodic y axis from z0 to z1: faces at x0 (normal -x),
/// x0 + t (normal +x) and the top strip (normal +z), counter-clockwise seen from outside.
fn thin_plate(x0: f64, t: f64, y1: f64, z0: f64, z1: f64) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let v = vec![
        DVec3::new(x0, 0.0, z0),
        DVec3::new(x0, y1, z0),
        DVec3::new(x0, y1, z1),
        DVec3::new(x0, 0.0, z1),
        DVec3::new(x0 + t, 0.0, z0),
        DVec3::new(x0 + t, y1, z0),
        DVec3::new(x0 + t, y1, z1),
        DVec3::new(x0 + t, 0.0, z1),
    ];
    let tri = vec![
        [0, 2, 1],
        [0, 3, 2],
        [4, 5, 6],
        [4, 6, 7],
        [3, 7, 6],
        [3, 6, 2],
    ];
    (v, tri)
}

/// Runs the two-reservoir tank to `t_end` (s); returns the bottom-layer pressure over the
/// weight above it per unit area, time-averaged over the last 0.1 s, for the deep and the
/// shallow side, and the number of particles found on the wrong side at any step.
fn two_reservoirs(occlusion: bool, t_end: f64) -> (f64, f64, usize) {
    let dx = 0.03;
    let g: f64 = 9.81;
    let (h_deep, h_shallow): (f64, f64) = (0.3, 0.15);
    let (nx, ny) = (5usize, 10usize);
    let t_plate = 0.2 * dx;
    let x_plate = nx as f64 * dx;
    let lx = 2.0 * nx as f64 * dx + t_plate;
    let ly = ny as f64 * dx;
    let lz = 0.4;
    let domain = Domain {
        min: DVec3::new(-0.1, 0.0, -0.1),
        max: DVec3::new(lx + 0.1, ly, 0.6),
        periodic: [false, true, false],
    };
    let c0 = 10.0 * (g * h_deep).sqrt();
    let mut settings = SphSettings::new(dx, water(c0), domain);
    settings.thin_wall_occlusion = occlusion;
    let mut solver = SphSolver::new(settings).unwrap();
    let adami = WallModel::Adami { slip: Slip::NoSlip };
    let (v, t) = thin_plate(x_plate, t_plate, ly, 0.0, lz);
    let mut walls = vec![
        WallSet::box_tank(
            DVec3::ZERO,
            DVec3::new(lx, ly, lz),
            dx,
            3,
            true,
            [false, true, false],
            adami,
        )
        .unwrap(),
        WallSet::from_triangles(&v, &t, dx, 3, adami).unwrap(),
    ];
    let mut fluid = Fluid::new();
    let nz_deep = (h_deep / dx).round() as usize;
    let nz_shallow = (h_shallow / dx).round() as usize;
    fluid.push_block(DVec3::ZERO, [nx, ny, nz_deep], dx, 0, DVec3::ZERO, |p| {
        solver.hydrostatic_density(0, h_deep - p.z)
    });
    let n_deep = fluid.len();
    let lo_shallow = DVec3::new(x_plate + t_plate, 0.0, 0.0);
    fluid.push_block(lo_shallow, [nx, ny, nz_shallow], dx, 0, DVec3::ZERO, |p| {
        solver.hydrostatic_density(0, h_shallow - p.z)
    });
    let n0 = fluid.len();
    let area = nx as f64 * dx * ly;
    let (mut deep_sum, mut shallow_sum, mut samples) = (0.0, 0.0, 0usize);
    let mut wrong_side = 0usize;
    while fluid.time < t_end {
        solver
            .step_adaptive(&mut fluid, &mut walls, None, 1.0)
            .unwrap();
        assert_eq!(fluid.len(), n0);
        wrong_side += (0..fluid.len())
            .filter(|&i| {
                let deep = (fluid.id[i] as usize) < n_deep;
                let x = fluid.position[i].x;
                if deep {
                    x > x_plate
                } else {
                    x < x_plate + t_plate
                }
            })
            .count();
        if fluid.time >= t_end - 0.1 {
            // Bottom layer of each side: mean pressure against the weight above its centre
            // per unit area (mass-based, exact for any density profile).
            let side = |deep: bool| {
                let on = |i: usize| ((fluid.id[i] as usize) < n_deep) == deep;
                let (mut p, mut z, mut c) = (0.0, 0.0, 0usize);
                for i in (0..fluid.len()).filter(|&i| on(i) && fluid.position[i].z < dx) {
                    p += fluid.pressure[i];
                    z += fluid.position[i].z;
                    c += 1;
                }
                let z = z / c as f64;
                let above: f64 = (0..fluid.len())
                    .filter(|&i| on(i))
                    .map(|i| {
                        let zi = fluid.position[i].z;
                        if zi > z + 0.5 * dx {
                            fluid.mass[i]
                        } else if zi > z - 0.5 * dx {
                            0.5 * fluid.mass[i]
                        } else {
                            0.0
                        }
                    })
                    .sum();
                p / c as f64 / (above * g / area)
            };
            deep_sum += side(true);
            shallow_sum += side(false);
            samples += 1;
        }
    }
    (
        deep_sum / samples as f64,
        shallow_sum / samples as f64,
        wrong_side,
    )
}

#[test]
fn two_reservoirs_across_a_thin_wall_keep_their_own_hydrostatic_pressure() {
    // Target (issue 5): after 0.5 s each side's bottom pressure within 3 % of rho g H of its
    // own side, and zero particles crossed.
    let (deep, shallow, crossed) = two_reservoirs(true, 0.5);
    println!(
        "bottom p / rho g (H - z): deep side {deep:.4}, shallow side {shallow:.4}; crossed {crossed}"
    );
    assert_eq!(crossed, 0);
    assert!((deep - 1.0).abs() < 0.03, "deep side {deep}");
    assert!((shallow - 1.0).abs() < 0.03, "shallow side {shallow}");
}

#[test]
#[ignore = "demonstration of the failure mode without occlusion (about 5 s)"]
fn without_occlusion_the_shallow_side_feels_the_deep_one() {
    let (deep, shallow, crossed) = two_reservoirs(false, 0.5);
    println!("no occlusion: deep side {deep:.4}, shallow side {shallow:.4}; crossed {crossed}");
    assert!((shallow - 1.0).abs() > 0.03 || (deep - 1.0).abs() > 0.03);
}
