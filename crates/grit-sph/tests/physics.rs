//! Physics checks of grit-sph against analytic solutions and conservation laws (fast: each
//! runs in a few seconds).

use glam::DVec3;
use grit_sph::*;

fn water(c0: f64, mu: f64, alpha: f64) -> FluidPhase {
    FluidPhase::tait_water(c0, mu, alpha)
}

/// Lattice block of particles at `lo + (i + 1/2) dx`, `n` per axis, density from `rho(x)` and
/// mass rho dx^3 (`Fluid::push_block`).
fn block(fluid: &mut Fluid, lo: DVec3, n: [usize; 3], dx: f64, rho: impl Fn(DVec3) -> f64) {
    fluid.push_block(lo, n, dx, 0, DVec3::ZERO, rho);
}

#[test]
fn momentum_is_conserved_to_round_off_without_walls_or_gravity() {
    // Conservation law: pair terms are antisymmetric, so sum m v stays constant (Monaghan 1992).
    let dx = 0.01;
    let domain = Domain {
        min: DVec3::splat(-1.0),
        max: DVec3::splat(1.0),
        periodic: [false; 3],
    };
    let mut s = SphSettings::new(dx, water(10.0, 1e-3, 0.1), domain);
    s.gravity = DVec3::ZERO;
    s.diffusion = DensityDiffusion::MolteniColagrossi { delta: 0.1 };
    let mut solver = SphSolver::new(s).unwrap();
    let mut fluid = Fluid::new();
    block(&mut fluid, DVec3::ZERO, [7, 7, 7], dx, |_| 1000.0);
    let mut seed = 7u64;
    for v in fluid.velocity.iter_mut() {
        let mut r = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        *v = DVec3::new(r(), r(), r()) * 0.5;
    }
    let p0 = fluid.momentum();
    let scale: f64 = fluid
        .mass
        .iter()
        .zip(&fluid.velocity)
        .map(|(m, v)| m * v.length())
        .sum();
    for _ in 0..100 {
        let (dt, _) = solver.stable_dt(&fluid);
        solver.step(&mut fluid, &mut [], None, dt).unwrap();
    }
    let drift = (fluid.momentum() - p0).length() / scale;
    assert!(drift < 1e-13, "relative momentum drift {drift:e}");
}

#[test]
fn hydrostatic_tank_bottom_pressure_within_two_percent() {
    // Periodic in x and y, Adami floor, H = 12 dx = 0.24 m, hydrostatic start. Target: the
    // mean pressure of the bottom fluid layer, averaged over t in [0.3, 0.6] s (after the
    // start-up transient), within 2 % of the weight above it per unit area (rho g (H - z));
    // the floor carries the weight.
    let dx = 0.02;
    let nz = 12;
    let h_col = nz as f64 * dx;
    let (lx, ly) = (10.0 * dx, 10.0 * dx);
    let domain = Domain {
        min: DVec3::new(0.0, 0.0, -0.1),
        max: DVec3::new(lx, ly, 0.5),
        periodic: [true, true, false],
    };
    let c0 = 10.0 * (9.81 * h_col).sqrt();
    let mut solver = SphSolver::new(SphSettings::new(dx, water(c0, 1e-3, 0.1), domain)).unwrap();
    let mut walls = vec![
        WallSet::box_tank(
            DVec3::ZERO,
            DVec3::new(lx, ly, h_col),
            dx,
            3,
            true,
            [true, true, false],
            WallModel::Adami { slip: Slip::NoSlip },
        )
        .unwrap(),
    ];
    let mut fluid = Fluid::new();
    let rho = |p: DVec3| solver.hydrostatic_density(0, h_col - p.z);
    block(&mut fluid, DVec3::ZERO, [10, 10, nz], dx, rho);
    let n0 = fluid.len();
    let weight = fluid.mass.iter().sum::<f64>() * 9.81;
    let (mut ratio_sum, mut force_sum, mut samples) = (0.0, 0.0, 0);
    let mut vmax: f64 = 0.0;
    while fluid.time < 0.6 {
        solver
            .step_adaptive(&mut fluid, &mut walls, None, 1.0)
            .unwrap();
        if fluid.time >= 0.3 {
            let (mut sum, mut cnt, mut zsum) = (0.0, 0, 0.0);
            for i in 0..fluid.len() {
                if fluid.position[i].z < dx {
                    sum += fluid.pressure[i];
                    zsum += fluid.position[i].z;
                    cnt += 1;
                }
            }
            // Expected: the weight above the layer centre per unit area (mass-based, exact for
            // any density profile).
            let z = zsum / cnt as f64;
            let above: f64 = (0..fluid.len())
                .map(|i| {
                    if fluid.position[i].z > z + 0.5 * dx {
                        fluid.mass[i]
                    } else if fluid.position[i].z > z - 0.5 * dx {
                        0.5 * fluid.mass[i]
                    } else {
                        0.0
                    }
                })
                .sum();
            ratio_sum += sum / cnt as f64 / (above * 9.81 / (lx * ly));
            force_sum += -walls[0].total_force().z / weight;
            samples += 1;
            vmax = vmax.max(
                fluid
                    .velocity
                    .iter()
                    .map(|v| v.length())
                    .fold(0.0, f64::max),
            );
        }
    }
    assert_eq!(fluid.len(), n0);
    let ratio = ratio_sum / samples as f64;
    let force = force_sum / samples as f64;
    println!(
        "bottom p / rho g (H - z) = {ratio:.4}, floor force / weight = {force:.4}, max speed {vmax:.2e} m/s"
    );
    assert!((ratio - 1.0).abs() < 0.02, "bottom pressure ratio {ratio}");
    assert!((force - 1.0).abs() < 0.02, "floor force ratio {force}");
}

#[test]
fn poiseuille_profile_within_two_percent() {
    // Morris et al. (1997) plane Poiseuille flow: plates y = 0 and y = L (no-slip, Adami),
    // periodic x and z, body force F along x, from rest. Compared with the transient series
    // u(y,t) = F/(2 nu) y (L - y) - sum_n 4 F L^2/(nu pi^3 (2n+1)^3) sin((2n+1) pi y/L)
    // exp(-(2n+1)^2 pi^2 nu t / L^2) at t = L^2/(2 nu). Target: L2 error < 2 % at 20 particles across.
    let ny = 20;
    let l = 1.0e-3;
    let dx = l / ny as f64;
    let nu = 1.0e-6;
    let vmax = 1.0e-3; // Re = vmax L / nu = 1
    let f = 8.0 * nu * vmax / (l * l);
    let per = 10.0 * dx;
    let domain = Domain {
        min: DVec3::new(0.0, -0.5 * l, 0.0),
        max: DVec3::new(per, 1.5 * l, per),
        periodic: [true, false, true],
    };
    let mut s = SphSettings::new(dx, water(10.0 * vmax, 1000.0 * nu, 0.0), domain);
    s.gravity = DVec3::new(f, 0.0, 0.0);
    let mut solver = SphSolver::new(s).unwrap();
    let mut walls = vec![
        WallSet::box_tank(
            DVec3::ZERO,
            DVec3::new(per, l, per),
            dx,
            3,
            false,
            [true, false, true],
            WallModel::Adami { slip: Slip::NoSlip },
        )
        .unwrap(),
    ];
    let mut fluid = Fluid::new();
    block(&mut fluid, DVec3::ZERO, [10, ny, 10], dx, |_| 1000.0);
    let t_end = 0.5 * l * l / nu;
    while fluid.time < t_end - 1e-12 {
        let dt = solver.stable_dt(&fluid).0.min(t_end - fluid.time);
        solver.step(&mut fluid, &mut walls, None, dt).unwrap();
    }
    let t = fluid.time;
    let exact = |y: f64| {
        let mut u = f / (2.0 * nu) * y * (l - y);
        for n in 0..50 {
            let k = (2 * n + 1) as f64;
            u -= 4.0 * f * l * l / (nu * std::f64::consts::PI.powi(3) * k.powi(3))
                * (k * std::f64::consts::PI * y / l).sin()
                * (-k * k * std::f64::consts::PI.powi(2) * nu * t / (l * l)).exp();
        }
        u
    };
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..fluid.len() {
        let ue = exact(fluid.position[i].y);
        num += (fluid.velocity[i].x - ue).powi(2);
        den += ue * ue;
    }
    let err = (num / den).sqrt();
    println!("Poiseuille L2 error {:.3} % at t = {t} s", 100.0 * err);
    assert!(err < 0.02, "L2 error {err}");
}

#[test]
fn fixed_step_above_a_limit_is_rejected_naming_it() {
    let dx = 0.01;
    let domain = Domain {
        min: DVec3::splat(-0.5),
        max: DVec3::splat(0.5),
        periodic: [false; 3],
    };
    let mut solver = SphSolver::new(SphSettings::new(dx, water(20.0, 1e-3, 0.0), domain)).unwrap();
    let mut fluid = Fluid::new();
    block(&mut fluid, DVec3::ZERO, [4, 4, 4], dx, |_| 1000.0);
    let (dt, limit) = solver.stable_dt(&fluid);
    assert_eq!(limit, Limit::Cfl);
    // CFL: 0.25 h / c0 = 0.25 * 0.015 / 20.
    assert!((dt - 0.25 * 0.015 / 20.0).abs() < 1e-12);
    let before = fluid.clone();
    match solver.step(&mut fluid, &mut [], None, 2.0 * dt) {
        Err(SphError::TimeStepTooLarge {
            limit: Limit::Cfl,
            max_dt,
            ..
        }) => assert!((max_dt - dt).abs() < 1e-15),
        other => panic!("expected a CFL rejection, got {other:?}"),
    }
    assert_eq!(fluid.position, before.position);
    // A very viscous phase makes the viscous limit the binding one.
    let mut solver =
        SphSolver::new(SphSettings::new(dx, water(20.0, 1000.0, 0.0), domain)).unwrap();
    let (dtv, limit) = solver.stable_dt(&fluid);
    assert_eq!(limit, Limit::Viscous);
    assert!(matches!(
        solver.check_fixed_dt(&fluid, 1.5 * dtv, None),
        Err(SphError::TimeStepTooLarge {
            limit: Limit::Viscous,
            ..
        })
    ));
    assert!(matches!(
        solver.step(&mut fluid, &mut [], None, -1.0),
        Err(SphError::BadTimeStep { .. })
    ));
}

#[test]
fn instability_stops_with_particle_time_and_cause_and_keeps_last_good_state() {
    let dx = 0.01;
    let domain = Domain {
        min: DVec3::splat(-2.0),
        max: DVec3::splat(2.0),
        periodic: [false; 3],
    };
    let mut s = SphSettings::new(dx, water(20.0, 1e-3, 0.0), domain);
    s.speed_bound = Some(0.5);
    let mut solver = SphSolver::new(s).unwrap();
    let mut fluid = Fluid::new();
    block(&mut fluid, DVec3::ZERO, [3, 3, 3], dx, |_| 1000.0);
    // Free fall passes 0.5 m/s after about 0.051 s.
    let mut last_good = fluid.clone();
    let err = loop {
        let (dt, _) = solver.stable_dt(&fluid);
        match solver.step(&mut fluid, &mut [], None, dt) {
            Ok(_) => last_good = fluid.clone(),
            Err(e) => break e,
        }
    };
    match err {
        SphError::Unstable {
            time,
            cause: InstabilityCause::SpeedBound { speed, bound },
            ..
        } => {
            assert!(
                speed > bound && (time - 0.5 / 9.81).abs() < 0.01,
                "t = {time}"
            );
        }
        e => panic!("{e:?}"),
    }
    assert_eq!(fluid, last_good);
    // A NaN force on one particle: stops naming that particle.
    let mut extra = vec![DVec3::ZERO; fluid.len()];
    extra[5] = DVec3::new(f64::NAN, 0.0, 0.0);
    let id5 = fluid.id[5];
    let before = fluid.clone();
    match solver.step(&mut fluid, &mut [], Some(&extra), 1e-5) {
        Err(SphError::Unstable {
            id,
            cause: InstabilityCause::NotFinite,
            ..
        }) => assert_eq!(id, id5),
        e => panic!("{e:?}"),
    }
    assert_eq!(fluid, before);
}

/// A thin plate (thickness 0.2 dx) as a closed-in-x-and-z mesh spanning the periodic y axis:
/// faces at x = x0 (normal -x) and x = x0 + t (normal +x) and a top strip (normal +z).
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
    // Counter-clockwise seen from outside (the wet side of each face).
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

#[test]
fn thin_wall_holds_water_on_one_side_with_zero_leakage() {
    // A water column collapses onto a plate 0.2 dx thick; nothing may pass it, and the dry
    // side must feel no pressure through the kernel.
    let dx = 0.02;
    let (lx, ly, lz) = (14.0 * dx, 10.0 * dx, 14.0 * dx);
    let domain = Domain {
        min: DVec3::new(0.0, 0.0, -0.1),
        max: DVec3::new(lx, ly, 0.5),
        periodic: [false, true, false],
    };
    let c0 = 10.0 * (2.0 * 9.81 * 0.2f64).sqrt();
    let mut solver = SphSolver::new(SphSettings::new(dx, water(c0, 1e-3, 0.05), domain)).unwrap();
    let adami = WallModel::Adami {
        slip: Slip::FreeSlip,
    };
    let x_plate = 7.0 * dx;
    let (v, t) = thin_plate(x_plate, 0.2 * dx, ly, 0.0, lz);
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
    block(&mut fluid, DVec3::ZERO, [6, 10, 10], dx, |p| {
        solver.hydrostatic_density(0, 0.2 - p.z)
    });
    let mut max_dry_force: f64 = 0.0;
    let mut max_wet_force: f64 = 0.0;
    while fluid.time < 0.35 {
        let r = solver
            .step_adaptive(&mut fluid, &mut walls, None, 1.0)
            .unwrap();
        let crossed = fluid.position.iter().filter(|p| p.x > x_plate).count();
        assert_eq!(crossed, 0, "leak at t = {}", fluid.time);
        assert_eq!(r.removed, 0);
        max_wet_force = max_wet_force
            .max(walls[1].triangle_force[0].length() + walls[1].triangle_force[1].length());
        max_dry_force = max_dry_force
            .max(walls[1].triangle_force[2].length() + walls[1].triangle_force[3].length());
    }
    println!("plate force: wet side max {max_wet_force:.3} N, dry side max {max_dry_force:.3e} N");
    assert!(max_wet_force > 1.0);
    assert_eq!(max_dry_force, 0.0);
}

#[test]
fn antuono_diffusion_vanishes_for_a_linear_density_field_even_at_a_free_surface() {
    // Antuono et al. (2010): psi_ij . grad W = 0 pair by pair when rho is linear and the
    // renormalised gradient is exact, so d rho/dt = 0 everywhere for a block at rest, also at
    // its faces; the Molteni-Colagrossi term drains the faces. No gravity, no walls.
    let dx = 0.01;
    let domain = Domain {
        min: DVec3::splat(-1.0),
        max: DVec3::splat(1.0),
        periodic: [false; 3],
    };
    let slope = DVec3::new(30.0, -20.0, 50.0); // kg/m^4
    let run = |diffusion| {
        let mut s = SphSettings::new(dx, water(20.0, 0.0, 0.0), domain);
        s.gravity = DVec3::ZERO;
        s.diffusion = diffusion;
        let mut solver = SphSolver::new(s).unwrap();
        let mut fluid = Fluid::new();
        fluid.push_block(DVec3::ZERO, [8, 8, 8], dx, 0, DVec3::ZERO, |x| {
            1000.0 + slope.dot(x)
        });
        // Equal masses, so the velocity divergence term is zero at rest; only diffusion acts.
        solver.evaluate(&mut fluid, &mut []).unwrap();
        fluid
            .density_rate
            .iter()
            .fold(0.0f64, |m, r| m.max(r.abs()))
    };
    let antuono = run(DensityDiffusion::Antuono { delta: 0.1 });
    let molteni = run(DensityDiffusion::MolteniColagrossi { delta: 0.1 });
    println!("max |d rho/dt|: Antuono {antuono:.3e}, Molteni-Colagrossi {molteni:.3e} kg/(m^3 s)");
    assert!(antuono < 1e-9 * molteni.max(1.0), "{antuono} vs {molteni}");
    assert!(molteni > 1.0);
}

#[test]
fn interpolation_recovers_uniform_velocity_and_linear_pressure_gradient() {
    // Kernel interpolation inside a lattice block: Shepard-normalised fields are exact for
    // constant fields; the pressure gradient of a linear field is exact up to the lattice
    // gradient moment (1.0006 at h/dx = 1.5): tolerance 1 %. The fraction (kernel sum) is
    // about 1 inside (lattice sum 1.003) and 0 far outside.
    let dx = 0.01;
    let domain = Domain {
        min: DVec3::splat(-1.0),
        max: DVec3::splat(1.0),
        periodic: [false; 3],
    };
    let mut solver = SphSolver::new(SphSettings::new(dx, water(20.0, 0.0, 0.0), domain)).unwrap();
    let mut fluid = Fluid::new();
    let u = DVec3::new(0.3, -0.1, 0.2);
    fluid.push_block(DVec3::ZERO, [12, 12, 12], dx, 0, u, |x| 1000.0 + 1.0 * x.z);
    solver.update_pressure(&mut fluid);
    let q = [DVec3::splat(0.0613), DVec3::splat(5.0)];
    let s = solver.interpolate(&fluid, &q);
    assert!((s[0].velocity - u).length() < 1e-12 * u.length());
    assert!(
        (s[0].fraction - 1.0).abs() < 0.01,
        "fraction {}",
        s[0].fraction
    );
    // dp/dz = c(rho)^2 drho/dz = 400 Pa/m (c0 = 20 m/s, slope 1 kg/m^4).
    let g = s[0].pressure_gradient;
    assert!(
        (g.z / 400.0 - 1.0).abs() < 0.01 && g.x.abs() < 1.0 && g.y.abs() < 1.0,
        "{g}"
    );
    assert!((s[0].density - (1000.0 + 0.0613)).abs() < 1e-3);
    assert_eq!(s[1].fraction, 0.0);
}
