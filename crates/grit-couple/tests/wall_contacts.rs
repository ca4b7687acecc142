//! Grain-wall contacts through the world's step: sliding contacts feed Archard's wear in the
//! body's ledger (a grain resting on a plate and dragged along it gives V = k F s / H, Archard
//! 1953), and the wet restitution of Legendre et al. (2006) lowers a grain's rebound from a wall
//! under water to e_wet = e_dry exp(-35 / St) at impact Stokes numbers 10, 100 and 1000.

use std::path::Path;

use glam::DVec3;
use grit_couple::coupling::wet_restitution::{impact_stokes, legendre_2006};
use grit_couple::scene::Scene;
use grit_couple::world::World;
use grit_dem::DemMaterial;
use grit_dem::material::effective_modulus;

fn here() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A block that holds exactly one grain of DIAMETER `d` centred at `c` (grains fill a block on
/// a lattice of pitch 1.1 d starting half a pitch inside its lower corner).
fn one_grain_block(c: DVec3, d: f64, v: DVec3) -> String {
    let pitch = 1.1 * d;
    let min = c - DVec3::splat(0.5 * pitch);
    let max = min + DVec3::splat(1.5 * pitch);
    format!(
        "Block((min: ({:e}, {:e}, {:e}), max: ({:e}, {:e}, {:e}), content: Grains, velocity: ({:e}, {:e}, {:e})))",
        min.x, min.y, min.z, max.x, max.y, max.z, v.x, v.y, v.z
    )
}

/// Archard (1953): a 1 mm quartz grain rests on a steel plate under gravity (placed at its
/// Hertz equilibrium overlap) and slides along it at 0.1 m/s with no friction for 0.1 s. The
/// plate's Archard ledger must hold V = k m g s / H with s = v t, within 1e-6 relative (the
/// normal force averages to m g exactly once the damped contact is at rest: the vertical
/// momentum balance over the run).
#[test]
fn sliding_grain_gives_archard_volume() {
    let (d, rho, v, t_end, k, hardness) = (1.0e-3, 2650.0, 0.1, 0.1, 1.0e-3, 1.8e9);
    let g = 9.81;
    let m = rho * std::f64::consts::PI / 6.0 * d * d * d;
    let quartz = DemMaterial::elastic(rho, 9.4e10, 0.17);
    let steel = DemMaterial::elastic(7850.0, 2.0e11, 0.3);
    // F = 4/3 E* sqrt(R) delta^1.5 (Hertz, sphere on a plane).
    let stiffness = 4.0 / 3.0 * effective_modulus(&quartz, &steel) * (0.5 * d).sqrt();
    let overlap = (m * g / stiffness).powf(2.0 / 3.0);
    let centre = DVec3::new(-0.005, 0.0013, 0.5 * d - overlap);
    let scene_text = format!(
        r#"Scene(
  name: "archard-slide", end_time: {t_end:e}, gravity: (0, 0, -{g:e}),
  domain: (min: (-0.03, -0.01, -0.01), max: (0.03, 0.01, 0.01)),
  materials: {{
    "quartz": Solid(density: {rho:e}, youngs_modulus: 9.4e10, poisson: 0.17),
    "steel": Solid(density: 7850, youngs_modulus: 2.0e11, poisson: 0.3, hardness: {hardness:e}),
  }},
  grains: Some((material: "quartz", diameter: Constant({d:e}), contact: Hertz(restitution: 0.5))),
  bodies: [ (name: "plate", mesh: Box(min: (-0.02, -0.005, -0.002), max: (0.02, 0.005, 0.0)),
             material: "steel", wear: [Archard((k: {k:e}))]) ],
  emitters: [ {} ],
  output: (every: 1.0e-3, file: "slide.h5"),
)"#,
        one_grain_block(centre, d, DVec3::new(v, 0.0, 0.0))
    );
    let scene: Scene = ron::from_str(&scene_text).unwrap();
    let mut world = World::from_scene(&scene, here()).unwrap();
    assert_eq!(world.grains().unwrap().len(), 1);
    let mut sliding = 0usize;
    world
        .run_until(t_end, |_, s| sliding += s.sliding_records)
        .unwrap();
    let grains = world.grains().unwrap();
    let slid = grains.position[0].x - centre.x;
    assert!((slid - v * t_end).abs() < 1e-9, "slid {slid} m");
    assert!(
        grains.velocity[0].z.abs() < 1e-9,
        "the contact must be at rest: v_z = {}",
        grains.velocity[0].z
    );
    let ledger = world.bodies()[0].ledger.as_ref().unwrap();
    let volume = ledger.total_volume(0).unwrap();
    let expected = k * m * g * (v * t_end) / hardness;
    let rel = (volume / expected - 1.0).abs();
    println!(
        "Archard: V = {volume:e} m^3, k F s / H = {expected:e} m^3, rel {rel:e}, {sliding} records"
    );
    assert!(sliding > 0 && world.bodies()[0].sliding_records as usize == sliding);
    assert!(rel < 1e-6, "Archard volume off by {rel:e}");
}

/// Legendre, Zenit, Daniel & Guiraud (2006, Chem. Eng. Sci. 61:3543): a 1 mm quartz grain
/// moving towards a steel plate through still water (dry e = 0.8) rebounds with
/// e_wet = e_dry exp(-35 / St), St = rho_p d V / (9 mu). The measured e is the normal speed just
/// after the contact over the one just before it (the grain's own velocity, read each step);
/// St is computed from the measured approach speed. Within 5 % at St = 10, 100, 1000.
#[test]
fn wet_rebound_follows_legendre_fit() {
    let (d, rho, mu, e_dry) = (1.0e-3, 2650.0, 1.0e-3, 0.8);
    for st in [10.0, 100.0, 1000.0] {
        let speed = st * 9.0 * mu / (rho * d);
        let centre = DVec3::new(0.0, 0.0, 0.5 * d + 0.25e-3);
        let scene_text = format!(
            r#"Scene(
  name: "wet-rebound", end_time: 0.05, gravity: (0, 0, 0),
  domain: (min: (-0.012, -0.012, -0.004), max: (0.012, 0.012, 0.012)),
  materials: {{
    "water": Fluid(density: 1000.0, viscosity: {mu:e}),
    "quartz": Solid(density: {rho:e}, youngs_modulus: 9.4e10, poisson: 0.17),
    "steel": Solid(density: 7850, youngs_modulus: 2.0e11, poisson: 0.3),
  }},
  fluid: Some((material: "water", spacing: 1.0e-3, kernel: WendlandC2, h_over_dx: 1.3,
               eos: Tait(gamma: 7.0, sound_speed: Value(20.0)), viscosity: Artificial(alpha: 0.02))),
  grains: Some((material: "quartz", diameter: Constant({d:e}), contact: Hertz(restitution: {e_dry}))),
  coupling: (mode: OneWay, wet_restitution: Legendre2006),
  bodies: [ (name: "plate", mesh: Box(min: (-0.01, -0.01, -0.003), max: (0.01, 0.01, 0.0)),
             material: "steel") ],
  emitters: [ Block((min: (-0.006, -0.006, 0.0), max: (0.006, 0.006, 0.007), content: Fluid)), {} ],
  output: (every: 1.0e-3, file: "wet.h5"),
)"#,
            one_grain_block(centre, d, DVec3::new(0.0, 0.0, -speed))
        );
        let scene: Scene = ron::from_str(&scene_text).unwrap();
        let mut world = World::from_scene(&scene, here()).unwrap();
        let (mut before, mut after, mut touched, mut factor) = (f64::NAN, f64::NAN, false, None);
        // Step until the rebound (at most 0.05 s of simulated time).
        while after.is_nan() && world.time() < 0.05 {
            let s = world.step().unwrap();
            let vz = world.grains().unwrap().velocity[0].z;
            if let Some(r) = world.last_wet_rebounds().first() {
                factor = Some(r.factor);
                after = vz;
            } else if s.grain_wall_contacts == 0 && !touched {
                before = -vz;
            } else {
                touched = true;
            }
        }
        assert!(factor.is_some(), "St {st}: no rebound recorded");
        let st_measured = impact_stokes(rho, d, before, mu);
        let expected = legendre_2006(e_dry, st_measured);
        let e = after / before;
        println!(
            "St {st} (measured {st_measured:.1}): e = {e:.5}, fit {expected:.5}, rel {:.2e}",
            e / expected - 1.0
        );
        assert!(
            (e / expected - 1.0).abs() < 0.05,
            "St {st}: e {e} vs the fit's {expected}"
        );
    }
}
