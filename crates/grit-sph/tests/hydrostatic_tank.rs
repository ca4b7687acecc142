//! Water at rest in a closed 3-D box tank with Adami walls (issue #5): hydrostatics
//! p = rho g (H - z) and no motion. The test checks the side-wall force against the
//! hydrostatic integral rho g H^2 W / 2 and that the wall particles above the free surface
//! carry no pressure (air); the ignored probe prints the largest speed over sqrt(g H), where it
//! sits and the kinetic energy every 0.1 s.

use glam::DVec3;
use grit_sph::*;

/// Statistics of one tank run.
struct TankRun {
    /// Largest speed over sqrt(g H) over the last quarter of the run.
    vmax_last_quarter: f64,
    /// Particles lost.
    lost: usize,
    /// Mean x force on the -x face over the last quarter over rho g H^2 W / 2.
    side_force_ratio: f64,
    /// Largest |pressure| (Pa) of the wall particles 0.5 to 2.5 dx above the free surface at
    /// the end, over rho g dx.
    dry_pressure: f64,
}

fn run_tank(dx: f64, t_end: f64, print: bool) -> TankRun {
    let (w, h, g) = (0.2, 0.24, 9.81);
    let nxy = (w / dx).round() as usize;
    let nz = (h / dx).round() as usize;
    let c0 = 10.0 * (g * h).sqrt();
    let phase = FluidPhase::tait_water(c0, 1.0e-3, 0.1);
    let top = DVec3::new(w, w, 1.5 * h);
    let domain = Domain {
        min: DVec3::splat(-0.2 * w),
        max: top + 0.2 * w,
        periodic: [false; 3],
    };
    let mut solver = SphSolver::new(SphSettings::new(dx, phase, domain)).unwrap();
    let mut walls = vec![
        WallSet::box_tank(
            DVec3::ZERO,
            top,
            dx,
            3,
            false,
            [false; 3],
            WallModel::Adami { slip: Slip::NoSlip },
        )
        .unwrap(),
    ];
    let mut fluid = Fluid::new();
    fluid.push_block(DVec3::ZERO, [nxy, nxy, nz], dx, 0, DVec3::ZERO, |x| {
        solver.hydrostatic_density(0, h - x.z)
    });
    let n0 = fluid.len();
    let u = (g * h).sqrt();
    let mut vmax = 0.0f64;
    let (mut fx_sum, mut fx_n) = (0.0, 0usize);
    let mut next_print = 0.1;
    while fluid.time < t_end {
        solver
            .step_adaptive(&mut fluid, &mut walls, None, 1.0)
            .unwrap();
        let (mut vm, mut im) = (0.0f64, 0usize);
        for (i, v) in fluid.velocity.iter().enumerate() {
            if v.length() > vm {
                vm = v.length();
                im = i;
            }
        }
        if fluid.time >= 0.75 * t_end {
            vmax = vmax.max(vm);
            // Face 0 is -x (BOX_FACES); the fluid pushes it towards -x.
            fx_sum -= walls[0].triangle_force[0].x;
            fx_n += 1;
        }
        if print && fluid.time >= next_print {
            next_print += 0.1;
            let ke: f64 = (0..fluid.len())
                .map(|i| 0.5 * fluid.mass[i] * fluid.velocity[i].length_squared())
                .sum();
            let x = fluid.position[im] / dx;
            let pmin = walls[0]
                .pressure
                .iter()
                .cloned()
                .fold(f64::INFINITY, f64::min);
            println!(
                "t {:.2} vmax/sqrt(gH) {:.3e} at ({:.2},{:.2},{:.2}) dx v=({:.2e},{:.2e},{:.2e}) KE {:.3e} J wall pmin {:.1}",
                fluid.time,
                vm / u,
                x.x,
                x.y,
                x.z,
                fluid.velocity[im].x,
                fluid.velocity[im].y,
                fluid.velocity[im].z,
                ke,
                pmin
            );
        }
    }
    let hh = nz as f64 * dx;
    let dry_pressure = (0..walls[0].len())
        .filter(|&k| {
            let z = walls[0].position[k].z;
            z > hh && z < hh + 3.0 * dx
        })
        .map(|k| walls[0].pressure[k].abs())
        .fold(0.0, f64::max)
        / (1000.0 * g * dx);
    TankRun {
        vmax_last_quarter: vmax / u,
        lost: n0 - fluid.len(),
        side_force_ratio: fx_sum / fx_n.max(1) as f64 / (0.5 * 1000.0 * g * hh * hh * w),
        dry_pressure,
    }
}

/// Short run (dx = 0.02 m, 0.3 s): the force on a side wall is the hydrostatic integral
/// `rho g H^2 W / 2` (within 3 %), and the wall particles above the free surface carry less
/// than 0.05 rho g dx (Adami's extrapolation alone gives them down to -1.5 rho g dx, which
/// pulled the fluid along the wall; see `adami_boundary.rs`).
#[test]
fn side_wall_force_is_hydrostatic_and_dry_wall_particles_carry_no_pressure() {
    let r = run_tank(0.02, 0.3, false);
    println!(
        "side force ratio {:.4}, dry wall |p| / rho g dx {:.3e}, vmax {:.3e}",
        r.side_force_ratio, r.dry_pressure, r.vmax_last_quarter
    );
    assert_eq!(r.lost, 0);
    assert!(
        (r.side_force_ratio - 1.0).abs() < 0.03,
        "{}",
        r.side_force_ratio
    );
    assert!(r.dry_pressure < 0.05, "{}", r.dry_pressure);
}

/// Probe: dx = 0.02 to 2 s (run with `--ignored --nocapture`).
#[test]
#[ignore = "probe, about a minute"]
fn probe_tank_dx002_2s() {
    let r = run_tank(0.02, 2.0, true);
    println!(
        "vmax last quarter {:.4e} lost {}",
        r.vmax_last_quarter, r.lost
    );
    assert_eq!(r.lost, 0);
}
