//! The full compressible viscous stress option (`SphSettings::full_stress_phases`): Taylor-Green
//! vortex decay against the analytic solution (Taylor & Green 1937: u = U e^{-2 nu k^2 t}
//! sin kx cos ky, v = -U e^{-2 nu k^2 t} cos kx sin ky, so the kinetic energy decays as
//! e^{-4 nu k^2 t}) and momentum conservation (antisymmetric pair terms).

use glam::DVec3;
use grit_sph::*;

fn fluid_phase(c0: f64, mu: f64) -> FluidPhase {
    FluidPhase {
        rest_density: 1.0,
        eos: Eos::Tait {
            gamma: 7.0,
            sound_speed: SoundSpeed::Given(c0),
        },
        viscosity: Viscosity {
            dynamic: mu,
            artificial_alpha: 0.0,
        },
        pressure_floor: None,
    }
}

/// Measured kinetic-energy decay rate (1/s, least-squares slope of ln KE over the run) of a
/// periodic Taylor-Green vortex, L = 1 m, U = 1 m/s, Re = 10, `n` particles per wavelength;
/// returns it with the analytic rate 4 nu k^2.
fn taylor_green_decay_rate(full_stress: bool, n: usize) -> (f64, f64) {
    let nz = 10usize;
    let l = 1.0;
    let dx = l / n as f64;
    let k = 2.0 * std::f64::consts::PI / l;
    let nu = 0.1;
    let domain = Domain {
        min: DVec3::ZERO,
        max: DVec3::new(l, l, nz as f64 * dx),
        periodic: [true; 3],
    };
    let mut settings = SphSettings::new(dx, fluid_phase(10.0, nu), domain);
    settings.gravity = DVec3::ZERO;
    settings.diffusion = DensityDiffusion::MolteniColagrossi { delta: 0.1 };
    if full_stress {
        settings.full_stress_phases = vec![0];
    }
    let mut solver = SphSolver::new(settings).unwrap();
    let mut fluid = Fluid::new();
    fluid.push_block(DVec3::ZERO, [n, n, nz], dx, 0, DVec3::ZERO, |_| 1.0);
    for i in 0..fluid.len() {
        let p = fluid.position[i];
        fluid.velocity[i] = DVec3::new(
            (k * p.x).sin() * (k * p.y).cos(),
            -(k * p.x).cos() * (k * p.y).sin(),
            0.0,
        );
    }
    let (mut st, mut sl, mut stt, mut stl, mut m) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let ke0 = fluid.kinetic_energy();
    while fluid.time < 0.1 {
        solver
            .step_adaptive(&mut fluid, &mut [], None, 1.0)
            .unwrap();
        let (t, lk) = (fluid.time, (fluid.kinetic_energy() / ke0).ln());
        st += t;
        sl += lk;
        stt += t * t;
        stl += t * lk;
        m += 1.0;
    }
    let slope = (m * stl - st * sl) / (m * stt - st * st);
    (-slope, 4.0 * nu * k * k)
}

#[test]
fn taylor_green_vortex_decays_at_the_analytic_rate_with_the_full_stress() {
    // 20 particles per wavelength (k h = 0.47). The stress divergence nests two SPH gradients,
    // each of which attenuates a mode by the kernel's Fourier factor (about 0.94 here), so the
    // decay rate comes out about 12 % low at this resolution (Morris' direct second derivative:
    // 4 %), converging with resolution (see the ignored convergence test and
    // docs/VALIDATION.md). Tolerance: 15 %.
    let (rate, exact) = taylor_green_decay_rate(true, 20);
    let (morris, _) = taylor_green_decay_rate(false, 20);
    println!(
        "Taylor-Green KE decay rate: full stress {rate:.3} 1/s, Morris {morris:.3} 1/s, analytic {exact:.3} 1/s"
    );
    assert!((rate / exact - 1.0).abs() < 0.15, "{rate} vs {exact}");
}

#[test]
#[ignore = "convergence study for docs/VALIDATION.md (about a minute)"]
fn taylor_green_full_stress_converges() {
    let mut last = f64::INFINITY;
    for n in [20, 30, 40] {
        let (rate, exact) = taylor_green_decay_rate(true, n);
        let err = (rate / exact - 1.0).abs();
        println!(
            "n = {n}: full-stress decay rate / analytic = {:.4}",
            rate / exact
        );
        assert!(err < last, "error must fall with resolution");
        last = err;
    }
}

#[test]
fn momentum_is_conserved_with_the_full_stress() {
    // Random velocities in a free block (no walls, no gravity): sum m v constant to round-off.
    let dx = 0.01;
    let domain = Domain {
        min: DVec3::splat(-1.0),
        max: DVec3::splat(1.0),
        periodic: [false; 3],
    };
    let mut settings = SphSettings::new(dx, fluid_phase(10.0, 0.05), domain);
    settings.gravity = DVec3::ZERO;
    settings.full_stress_phases = vec![0];
    let mut solver = SphSolver::new(settings).unwrap();
    let mut fluid = Fluid::new();
    fluid.push_block(DVec3::ZERO, [7, 7, 7], dx, 0, DVec3::ZERO, |_| 1.0);
    let mut s = 99u64;
    for v in fluid.velocity.iter_mut() {
        let mut r = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        *v = DVec3::new(r(), r(), r());
    }
    let p0 = fluid.momentum();
    let scale: f64 = fluid.mass.iter().sum::<f64>() * 0.5;
    for _ in 0..50 {
        let (dt, _) = solver.stable_dt(&fluid);
        solver.step(&mut fluid, &mut [], None, dt).unwrap();
    }
    let drift = (fluid.momentum() - p0).length() / scale;
    println!("full stress: relative momentum drift {drift:.2e}");
    assert!(drift < 1e-13, "relative momentum drift {drift:e}");
    // An out-of-range phase in the list is rejected, naming it.
    let mut bad = SphSettings::new(dx, fluid_phase(10.0, 0.05), domain);
    bad.full_stress_phases = vec![3];
    assert!(matches!(
        SphSolver::new(bad),
        Err(ConfigError::UnknownPhase { phase: 3, .. })
    ));
}

/// Measured and analytic damping of a standing sound wave in a periodic box (1 m along x,
/// `n` particles per wavelength, 10 across on the periodic y and z axes): returns the
/// least-squares slopes of ln E(t), E = a^2 + (c0 b / rho0)^2 from the modes
/// `u_x = a(t) sin kx` and `rho - rho0 = b(t) cos kx`, of the SPH run and of the linear
/// solution sampled at the same times, over two periods.
///
/// Linear acoustics with a Newtonian viscous stress (Stokes 1845; Landau & Lifshitz, Fluid
/// Mechanics, 2nd ed., §79, eq. 79.6 without heat conduction): the momentum equation
/// `u_t = -c^2/rho0 rho'_x + (4/3 mu + zeta)/rho0 u_xx` with the bulk viscosity zeta = 0
/// (Stokes' hypothesis lambda = -2/3 mu) gives amplitudes `e^{-gamma t}` with
/// `gamma = (2/3) nu k^2`; a Laplacian viscous term `nu lap v` (Morris et al. 1997) gives
/// `nu k^2 / 2`, and the stress without the `-2/3 div v` term `nu k^2`. Starting from
/// `a(0) = U`, `b(0) = 0`: `a = U e^{-gamma t} (cos W t - gamma/W sin W t)`,
/// `c0 b / rho0 = -U (omega/W) e^{-gamma t} sin W t`, `omega = c0 k`,
/// `W = sqrt(omega^2 - gamma^2)`, `gamma = k^2 nu_l / 2` with `nu_l` the longitudinal
/// kinematic viscosity (4/3 nu for the full stress, nu for Morris).
fn sound_wave_damping(full_stress: bool, n: usize) -> (f64, f64) {
    let (lx, ny) = (1.0, 10usize);
    let dx = lx / n as f64;
    let (c0, nu, amp) = (10.0, 0.08, 0.01);
    let k = 2.0 * std::f64::consts::PI / lx;
    let domain = Domain {
        min: DVec3::ZERO,
        max: DVec3::new(lx, ny as f64 * dx, ny as f64 * dx),
        periodic: [true; 3],
    };
    let mut settings = SphSettings::new(dx, fluid_phase(c0, nu), domain);
    settings.gravity = DVec3::ZERO;
    // Density diffusion would damp the wave too.
    settings.diffusion = DensityDiffusion::None;
    if full_stress {
        settings.full_stress_phases = vec![0];
    }
    let mut solver = SphSolver::new(settings).unwrap();
    let mut fluid = Fluid::new();
    fluid.push_block(DVec3::ZERO, [n, ny, ny], dx, 0, DVec3::ZERO, |_| 1.0);
    for i in 0..fluid.len() {
        fluid.velocity[i].x = amp * (k * fluid.position[i].x).sin();
    }
    let nu_l = if full_stress { 4.0 / 3.0 * nu } else { nu };
    let gamma = 0.5 * nu_l * k * k;
    let omega = c0 * k;
    let w = (omega * omega - gamma * gamma).sqrt();
    let exact_energy = |t: f64| {
        let e = (-gamma * t).exp();
        let a = amp * e * ((w * t).cos() - gamma / w * (w * t).sin());
        let b = amp * omega / w * e * (w * t).sin();
        a * a + b * b
    };
    let energy = |f: &Fluid| {
        let (mut a, mut b) = (0.0, 0.0);
        for i in 0..f.len() {
            let kx = k * f.position[i].x;
            a += f.velocity[i].x * kx.sin();
            b += (f.density[i] - 1.0) * kx.cos();
        }
        let s = 2.0 / f.len() as f64;
        (s * a).powi(2) + (c0 * s * b).powi(2)
    };
    let t_end = 2.0 * 2.0 * std::f64::consts::PI / w;
    let (mut sims, mut exact) = (Vec::new(), Vec::new());
    while fluid.time < t_end {
        solver
            .step_adaptive(&mut fluid, &mut [], None, 1.0)
            .unwrap();
        sims.push((fluid.time, energy(&fluid).ln()));
        exact.push((fluid.time, exact_energy(fluid.time).ln()));
    }
    (slope(&sims), slope(&exact))
}

/// Least-squares slope of y over t.
fn slope(s: &[(f64, f64)]) -> f64 {
    let m = s.len() as f64;
    let (st, sy) = s.iter().fold((0.0, 0.0), |(a, b), &(t, y)| (a + t, b + y));
    let (stt, sty) = s
        .iter()
        .fold((0.0, 0.0), |(a, b), &(t, y)| (a + t * t, b + t * y));
    (m * sty - st * sy) / (m * stt - st * st)
}

#[test]
fn sound_wave_damping_shows_the_bulk_term_of_the_full_stress() {
    // A compression wave has div v != 0, so it sees the -2/3 mu div v term that the
    // Taylor-Green vortex (div v = 0) never does. 30 particles per wavelength, nu k / c0 =
    // 0.05 (gamma / omega = 0.034), two periods. Targets: each rate within 5 % of its linear
    // theory, and the full-stress rate 4/3 of the Morris rate within 3 % (without the
    // -2/3 mu div v term it would be 2, with a bulk viscosity zeta = mu 7/3).
    let (full, full_exact) = sound_wave_damping(true, 30);
    let (morris, morris_exact) = sound_wave_damping(false, 30);
    println!(
        "sound-wave ln E slopes: full stress {full:.4} 1/s (linear theory {full_exact:.4}), Morris {morris:.4} 1/s (linear theory {morris_exact:.4})"
    );
    assert!(
        (full / full_exact - 1.0).abs() < 0.05,
        "{full} vs {full_exact}"
    );
    assert!(
        (morris / morris_exact - 1.0).abs() < 0.05,
        "{morris} vs {morris_exact}"
    );
    let ratio = full / morris;
    assert!(
        (ratio / (4.0 / 3.0) - 1.0).abs() < 0.03,
        "full / Morris {ratio}"
    );
}
