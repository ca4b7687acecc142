//! The full viscous stress (`SphSettings::full_stress_phases`, `viscous_stress.rs`) at no-slip
//! Adami walls: steady plane Poiseuille and plane Couette flow between plates y = 0 and y = L
//! (periodic x and z, 20 particles across, the set-up of the Morris Poiseuille test in
//! `physics.rs`), and the agreement of the full stress with the Morris et al. (1997) term for
//! an incompressible flow.
//!
//! Analytic steady solutions (e.g. Batchelor 1967, An Introduction to Fluid Dynamics, §4.2;
//! Morris, Fox & Zhu 1997, J. Comput. Phys. 136:214, §4.1): Poiseuille flow driven by a body
//! force F (m/s^2) along x, `u(y) = F/(2 nu) y (L - y)`, wall shear stress `rho F L / 2` (the
//! body force on the half-channel carried by its wall); Couette flow under a plate moving at U,
//! `u(y) = U y / L`, shear stress `mu U / L`. Each run starts from the analytic profile
//! plus 2 % of its scale in the slowest diffusive mode `sin(pi y / L)` and runs three of that
//! mode's decay times `L^2 / (pi^2 nu)`, so the perturbation is down to 0.1 %: what is left
//! is the discrete steady state.

use glam::DVec3;
use grit_sph::*;
use std::f64::consts::PI;

/// Particles across the channel.
const NY: usize = 20;
/// Channel width L, m.
const L: f64 = 1.0e-3;
/// Kinematic viscosity nu, m^2/s (dynamic 1e-3 Pa s at 1000 kg/m^3).
const NU: f64 = 1.0e-6;
/// Velocity scale (centre-line speed of the Poiseuille flow, plate speed of the Couette flow),
/// m/s; Re = U L / nu = 1.
const U: f64 = 1.0e-3;

/// Run length in decay times `L^2 / (pi^2 nu)` of the slowest mode.
const DECAY_TIMES: f64 = 3.0;

/// The driven flow.
#[derive(Clone, Copy, PartialEq)]
enum Flow {
    /// Body force `8 nu U / L^2` along x, both plates at rest.
    Poiseuille,
    /// Plate y = L moving at U along x, no body force.
    Couette,
}

impl Flow {
    /// Body force along x, m/s^2.
    fn force(self) -> f64 {
        match self {
            Flow::Poiseuille => 8.0 * NU * U / (L * L),
            Flow::Couette => 0.0,
        }
    }
    /// Analytic steady velocity u(y), m/s.
    fn exact(self, y: f64) -> f64 {
        match self {
            Flow::Poiseuille => self.force() / (2.0 * NU) * y * (L - y),
            Flow::Couette => U * y / L,
        }
    }
}

/// The channel: solver (full stress or Morris), the two plates and the fluid at rest.
fn setup(flow: Flow, full: bool) -> (SphSolver, Vec<WallSet>, Fluid) {
    let dx = L / NY as f64;
    let per = 10.0 * dx;
    let domain = Domain {
        min: DVec3::new(0.0, -0.5 * L, 0.0),
        max: DVec3::new(per, 1.5 * L, per),
        periodic: [true, false, true],
    };
    let mut s = SphSettings::new(
        dx,
        FluidPhase::tait_water(10.0 * U, 1000.0 * NU, 0.0),
        domain,
    );
    s.gravity = DVec3::new(flow.force(), 0.0, 0.0);
    if full {
        s.full_stress_phases = vec![0];
    }
    let solver = SphSolver::new(s).unwrap();
    let mut walls = vec![
        WallSet::box_tank(
            DVec3::ZERO,
            DVec3::new(per, L, per),
            dx,
            3,
            false,
            [true, false, true],
            WallModel::Adami { slip: Slip::NoSlip },
        )
        .unwrap(),
    ];
    if flow == Flow::Couette {
        // Face 3 is +y (`BOX_FACES`): the moving plate. It slides in its own plane along the
        // periodic x axis, so its particles need not move.
        for k in 0..walls[0].len() {
            if BOX_FACES[walls[0].triangle[k] as usize] == "+y" {
                walls[0].velocity[k] = DVec3::new(U, 0.0, 0.0);
            }
        }
    }
    let mut fluid = Fluid::new();
    fluid.push_block(DVec3::ZERO, [10, NY, 10], dx, 0, DVec3::ZERO, |_| 1000.0);
    (solver, walls, fluid)
}

/// Steady channel profile: the (y, u_x) of every fluid particle, in particle-id order, after
/// `DECAY_TIMES` decay times of the slowest mode, with the full stress (`full`) or the Morris term.
fn channel(flow: Flow, full: bool) -> Vec<(f64, f64)> {
    let (mut solver, mut walls, mut fluid) = setup(flow, full);
    for i in 0..fluid.len() {
        let y = fluid.position[i].y;
        fluid.velocity[i].x = flow.exact(y) + 0.02 * U * (PI * y / L).sin();
    }
    let t_end = DECAY_TIMES * L * L / (PI * PI * NU);
    while fluid.time < t_end - 1e-12 {
        let dt = solver.stable_dt(&fluid).0.min(t_end - fluid.time);
        solver.step(&mut fluid, &mut walls, None, dt).unwrap();
    }
    let mut order: Vec<usize> = (0..fluid.len()).collect();
    order.sort_by_key(|&i| fluid.id[i]);
    order
        .into_iter()
        .map(|i| (fluid.position[i].y, fluid.velocity[i].x))
        .collect()
}

/// Relative L2 error of a profile against the analytic one.
fn l2_error(flow: Flow, profile: &[(f64, f64)]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for &(y, u) in profile {
        let ue = flow.exact(y);
        num += (u - ue).powi(2);
        den += ue * ue;
    }
    (num / den).sqrt()
}

/// Slope du/dy (1/s) at the wall `y_wall` of the least-squares quadratic through the samples
/// with `|y - y_wall| < L / 2` (the half-channel next to that wall).
fn wall_slope(profile: &[(f64, f64)], y_wall: f64) -> f64 {
    // Normal equations of u = c0 + c1 s + c2 s^2, s = y - y_wall.
    let mut a = [[0.0f64; 3]; 3];
    let mut b = [0.0f64; 3];
    for &(y, u) in profile.iter().filter(|(y, _)| (y - y_wall).abs() < 0.5 * L) {
        let s = y - y_wall;
        let p = [1.0, s, s * s];
        for r in 0..3 {
            for c in 0..3 {
                a[r][c] += p[r] * p[c];
            }
            b[r] += p[r] * u;
        }
    }
    // Cramer's rule for c1.
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let mut m1 = a;
    for r in 0..3 {
        m1[r][1] = b[r];
    }
    det(m1) / det(a)
}

/// Relative L2 difference of two profiles of the same particles (id order).
fn l2_difference(a: &[(f64, f64)], b: &[(f64, f64)]) -> f64 {
    assert_eq!(a.len(), b.len());
    let (mut num, mut den) = (0.0, 0.0);
    for (p, q) in a.iter().zip(b) {
        // Same particle; it stays in its layer (|delta y| << dx).
        assert!(
            (p.0 - q.0).abs() < 0.1 * L / NY as f64,
            "{} vs {}",
            p.0,
            q.0
        );
        num += (p.1 - q.1).powi(2);
        den += q.1 * q.1;
    }
    (num / den).sqrt()
}

#[test]
fn poiseuille_with_the_full_stress_at_no_slip_walls_and_against_morris() {
    // Targets: steady profile L2 error < 2 %; wall shear stress mu |du/dy| at each plate (from
    // the quadratic fit of its half-channel) within 2 % of rho F L / 2. And, since div v = 0,
    // the full stress mu (grad v + grad v^T) has divergence mu lap v, the continuum limit of
    // the Morris term: the two steady profiles agree within 1 % (relative L2). (Morris' own
    // steady error here is 1.76 %, mostly its lattice Laplacian moment 0.991 at h = 1.5 dx,
    // see `SphSettings::h_over_dx`, so this margin is small: 0.99 % measured.)
    let full = channel(Flow::Poiseuille, true);
    let err = l2_error(Flow::Poiseuille, &full);
    let tau_exact = 1000.0 * Flow::Poiseuille.force() * L / 2.0;
    let mu = 1000.0 * NU;
    let tau_lo = mu * wall_slope(&full, 0.0);
    let tau_hi = -mu * wall_slope(&full, L);
    let morris = channel(Flow::Poiseuille, false);
    let diff = l2_difference(&full, &morris);
    println!(
        "full-stress Poiseuille: L2 error {:.3} %, wall shear stress {tau_lo:.4e} / {tau_hi:.4e} Pa (exact {tau_exact:.4e} Pa); vs Morris {:.3} % (Morris vs analytic {:.3} %)",
        100.0 * err,
        100.0 * diff,
        100.0 * l2_error(Flow::Poiseuille, &morris)
    );
    assert!(err < 0.02, "L2 error {err}");
    for tau in [tau_lo, tau_hi] {
        assert!((tau / tau_exact - 1.0).abs() < 0.02, "{tau} vs {tau_exact}");
    }
    assert!(diff < 0.01, "full vs Morris {diff}");
}

#[test]
fn couette_with_the_full_stress_and_a_moving_plate() {
    // Targets: steady linear profile, L2 error < 2 %; shear stress mu du/dy (quadratic fit of
    // each half-channel, at its wall) within 2 % of mu U / L.
    let profile = channel(Flow::Couette, true);
    let err = l2_error(Flow::Couette, &profile);
    let mu = 1000.0 * NU;
    let tau_exact = mu * U / L;
    let tau_lo = mu * wall_slope(&profile, 0.0);
    let tau_hi = mu * wall_slope(&profile, L);
    println!(
        "full-stress Couette: L2 error {:.3} %, shear stress {tau_lo:.4e} / {tau_hi:.4e} Pa (exact {tau_exact:.4e} Pa)",
        100.0 * err
    );
    assert!(err < 0.02, "L2 error {err}");
    for tau in [tau_lo, tau_hi] {
        assert!((tau / tau_exact - 1.0).abs() < 0.02, "{tau} vs {tau_exact}");
    }
}
