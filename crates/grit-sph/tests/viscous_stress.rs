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
