//! When two-way coupling changes the answer: a uniform suspension of grains (volume fraction
//! phi = 11.3 %) settling in a CLOSED tank, unresolved coupling with Stokes drag.
//!
//! One-way, the fluid stays hydrostatic and every grain settles at the single-grain terminal
//! speed u_t = (rho_p - rho_f) g d^2 / (18 mu) (Stokes 1851).
//!
//! Two-way, the expectation follows from grit's own force balance (`coupling/fluid_forces.rs`):
//! the grit drag law has NO voidage (Richardson-Zaki / Di Felice) correction, the fluid receives
//! the reaction -F_d of every grain spread over the kernel, and the SPH fluid is not thinned by
//! the grains' volume. In a closed tank the fluid then has no net return flow (it fills the tank
//! whatever the grains do, so its mean velocity stays zero), and in steady settling it carries
//! the grains' load in its pressure gradient: grad p = rho_f g - n F_d (n grains per volume).
//! The grain's balance m g + F_d - V grad p = 0 then gives
//!   F_d (1 + phi) = (rho_p - rho_f) V g,    phi = n V,
//! so with Stokes drag (linear in the slip) the settling speed is u_t / (1 + phi) = 0.898 u_t.
//! For comparison, a real suspension has a return flow (phi u_p + (1 - phi) u_f = 0) and the
//! mixture's pressure gradient, which gives u_t (1 - phi)^2 = 0.787 u_t without a voidage
//! correction and u_t (1 - phi)^4.65 = 0.574 u_t by Richardson & Zaki (1954, Trans. Inst. Chem.
//! Eng. 32:35) at Re << 1: grit's two-way coupling captures the first-order load of the fluid but
//! not hindered settling (see docs/VALIDATION.md, grit-couple).
//!
//! Set-up: a 10 x 10 mm tank, water-glycerol-like fluid (1000 kg/m^3, 0.05 Pa s, laminar SPH
//! viscosity) 14 mm deep, dx = 1 mm; 0.5 mm quartz grains on a cubic lattice of pitch
//! L = 10/12 mm (phi = (pi/6) d^3 / L^3 = 0.1131) filling the whole cross-section from 3.0 to
//! 12.2 mm height. Re = rho_f u_t d / mu = 0.045, so Stokes drag holds. The grains relax to their
//! terminal speed in tau = (rho_p + rho_f/2) d^2 / (18 mu) = 0.9 ms; they are measured from 8 to
//! 18 ms (they move 0.05 mm in that time, so the suspension stays uniform), away from the walls,
//! free surface and the suspension's edges by at least the coupling kernel's support (2.6 mm).
//! The slip is measured against the fluid interpolated at each grain (`World::fluid_at`): the
//! SPH column at this resolution is not at rest (it sinks at ~5 cm/s in this window, a grit-sph
//! hydrostatics issue), and its mean acceleration enters the expectation as an effective
//! gravity (see the test). This test found that the added-mass term sampled a Du/Dt without the
//! grains' own reaction (grit-sph stores its acceleration without extra forces), which loaded
//! the suspension by a further C_a phi (two-way / one-way 0.86 instead of 0.90); the coupling
//! now adds the drag reactions of the step to the sampled Du/Dt.

use std::path::Path;

use glam::DVec3;
use grit_couple::scene::{BlockContent, BlockSpec, CouplingMode, EmitterSpec, Scene};
use grit_couple::world::World;

const TANK: &str = r#"
Scene(
  name: "hindered-settling", end_time: 0.025, gravity: (0, 0, -9.81),
  domain: (min: (-0.003, -0.003, -0.003), max: (0.013, 0.013, 0.02)),
  materials: {
    "syrup": Fluid(density: 1000.0, viscosity: 0.05),
    "quartz": Solid(density: 2650, youngs_modulus: 9.4e10, poisson: 0.17),
    "steel": Solid(density: 7850, youngs_modulus: 2.0e11, poisson: 0.3),
  },
  fluid: Some((material: "syrup", spacing: 1.0e-3, kernel: WendlandC2, h_over_dx: 1.3,
               eos: Tait(gamma: 7.0, sound_speed: Auto(mach: 0.1)), viscosity: Laminar,
               diffusion: DeltaSph(0.1))),
  grains: Some((material: "quartz", diameter: Constant(5.0e-4), contact: Hertz(restitution: 0.5))),
  coupling: (mode: TwoWay, regime: Unresolved, drag: Stokes),
  bodies: [ (name: "tank", mesh: Tank(min: (0, 0, 0), max: (0.01, 0.01, 0.018)), material: "steel") ],
  emitters: [ Block((min: (0, 0, 0), max: (0.01, 0.01, 0.014), content: Fluid)) ],
  output: (every: 1.0e-3, file: "hindered.h5"),
)
"#;

const D: f64 = 5.0e-4;
const RHO_P: f64 = 2650.0;
const RHO_F: f64 = 1000.0;
const MU: f64 = 0.05;
const G: f64 = 9.81;
/// Lattice pitch of the suspension [m] (12 grains across the 10 mm tank).
const PITCH: f64 = 0.01 / 12.0;
/// Grain layers (1.5 mm to 12.3 mm).
const LAYERS: usize = 11;
const Z_FIRST: f64 = 3.0e-3 + 0.5 * PITCH;

/// Grain volume fraction of the lattice [-].
fn phi() -> f64 {
    std::f64::consts::PI / 6.0 * D.powi(3) / PITCH.powi(3)
}

/// Stokes terminal speed of one grain [m/s].
fn stokes_terminal() -> f64 {
    (RHO_P - RHO_F) * G * D * D / (18.0 * MU)
}

/// The tank with one single-grain block per lattice site.
fn scene(mode: CouplingMode) -> Scene {
    let mut scene: Scene = ron::from_str(TANK).expect("the scene parses");
    scene.coupling.mode = mode;
    // A block one grain-block pitch (1.1 d) wide around a site holds exactly that grain.
    let half = 0.55 * D;
    for k in 0..LAYERS {
        for j in 0..12 {
            for i in 0..12 {
                let c = DVec3::new(
                    (i as f64 + 0.5) * PITCH,
                    (j as f64 + 0.5) * PITCH,
                    Z_FIRST + k as f64 * PITCH,
                );
                scene.emitters.push(EmitterSpec::Block(BlockSpec {
                    min: c - DVec3::splat(half),
                    max: c + DVec3::splat(half * 1.05),
                    content: BlockContent::Grains,
                    velocity: DVec3::ZERO,
                }));
            }
        }
    }
    scene
}

/// Mean vertical slip (grain minus interpolated fluid velocity) [m/s] of the interior grains and
/// the mean vertical fluid velocity [m/s] at them, time-averaged over 8-18 ms, and the fluid's
/// mean acceleration there over that window, (u_f(end) - u_f(start)) / window [m/s^2].
fn settling_slip(mode: CouplingMode) -> (f64, f64, f64) {
    let scene = scene(mode);
    let mut world = World::from_scene(&scene, Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
    let n = world.grains().unwrap().len();
    assert_eq!(n, 12 * 12 * LAYERS, "one grain per lattice site");
    // Interior: 2.6 mm (the coupling kernel's support, 2 h) from the side walls and from the
    // suspension's top and bottom layers.
    let margin = 2.6e-3;
    let (z_lo, z_hi) = (
        Z_FIRST + margin,
        Z_FIRST + (LAYERS - 1) as f64 * PITCH - margin,
    );
    let interior: Vec<bool> = world
        .grains()
        .unwrap()
        .position
        .iter()
        .map(|p| {
            p.x > margin
                && p.x < 0.01 - margin
                && p.y > margin
                && p.y < 0.01 - margin
                && p.z > z_lo
                && p.z < z_hi
        })
        .collect();
    let count = interior.iter().filter(|b| **b).count();
    assert!(count >= 100, "{count} interior grains");
    let (mut slip, mut fluid, mut time) = (0.0, 0.0, 0.0);
    let (mut first, mut last) = (None, (0.0, 0.0));
    let mut balanced = true;
    world
        .run_until(0.018, |w, s| {
            balanced &= w.mass_balances();
            if s.time > 0.008 {
                let g = w.grains().unwrap();
                assert_eq!(g.len(), n, "no grain left the tank");
                let at: Vec<DVec3> = (0..n)
                    .filter(|i| interior[*i])
                    .map(|i| g.position[i])
                    .collect();
                let samples = w.fluid_at(&at);
                let (mut s_sum, mut f_sum) = (0.0, 0.0);
                for (k, i) in (0..n).filter(|i| interior[*i]).enumerate() {
                    let uf = samples[k]
                        .expect("interior grains are in the fluid")
                        .velocity
                        .z;
                    s_sum += g.velocity[i].z - uf;
                    f_sum += uf;
                }
                slip += s_sum / count as f64 * s.dt;
                fluid += f_sum / count as f64 * s.dt;
                let uf = f_sum / count as f64;
                first.get_or_insert((s.time, uf));
                last = (s.time, uf);
                time += s.dt;
            }
        })
        .unwrap();
    assert!(balanced, "fluid and grain mass balance");
    let (t0, u0) = first.expect("steps in the window");
    (slip / time, fluid / time, (last.1 - u0) / (last.0 - t0))
}

#[test]
fn two_way_coupling_slows_a_settling_suspension_by_its_load() {
    let ut = stokes_terminal();
    let phi = phi();
    assert!((phi - 0.1131).abs() < 1e-4);
    let re = RHO_F * ut * D / MU;
    assert!(re < 0.1, "Stokes regime, Re = {re}");
    let (one, fluid_one, acc_one) = settling_slip(CouplingMode::OneWay);
    let (two, fluid_two, acc_two) = settling_slip(CouplingMode::TwoWay);
    // The SPH column is not at rest (it sinks by up to ~0.5 dx in the first 25 ms at this
    // resolution and breathes acoustically; grit-sph's issue): in the frame of the fluid moving
    // with material acceleration a_f the grains feel the effective gravity g - a_f, and with
    // Stokes drag (linear) the time-mean slip is u_t (g + a_f,z)/g / (1 + phi) exactly
    // (phi = 0 one-way), whatever the fluid's motion, up to the end effects of the grains'
    // 0.9 ms relaxation.
    let expect_one = -ut * (G + acc_one) / G;
    let expect_two = -ut * (G + acc_two) / G / (1.0 + phi);
    println!(
        "phi {phi:.4}, u_t {ut:.5} m/s, Re {re:.3}; one-way slip {one:.5} m/s ({:.4} u_t, {:.4} of \
         expected), two-way {two:.5} m/s ({:.4} u_t, {:.4} of expected); two/one {:.4}, \
         1/(1+phi) {:.4}, (1-phi)^2 {:.4}, Richardson-Zaki (1-phi)^4.65 {:.4}; fluid at the \
         grains: velocity {fluid_one:.5} / {fluid_two:.5} m/s, acceleration {acc_one:.4} / \
         {acc_two:.4} m/s^2",
        -one / ut,
        one / expect_one,
        -two / ut,
        two / expect_two,
        two / one,
        1.0 / (1.0 + phi),
        (1.0 - phi).powi(2),
        (1.0 - phi).powf(4.65)
    );
    // One-way: the single-grain Stokes slip within 4 % (the column sinks at 12 times the slip,
    // which limits what the time mean can resolve; measured 0.05 % off).
    assert!(
        (one / expect_one - 1.0).abs() < 0.04,
        "one-way slip {one} vs {expect_one}"
    );
    // Two-way: the slip of grit's force balance, u_t / (1 + phi), within 4 % (measured 2.4 %
    // low); it differs from the one-way answer by 10 %.
    assert!(
        (two / expect_two - 1.0).abs() < 0.04,
        "two-way slip {two} vs {expect_two}"
    );
    assert!(
        (two / one) < 1.0 - 0.5 * phi,
        "two-way must settle slower: {two} vs {one}"
    );
}
