//! Resolved fluid-grain coupling through the real solvers (penalty contact after Potapov, Hunt &
//! Campbell 2001, `coupling/resolved.rs`), for grains of 6-8 fluid spacings:
//! - a neutrally buoyant grain (d = 8 dx) held up by the water feels the buoyancy rho_f g V
//!   (Archimedes) within 10 % (time mean over 8-20 ms), and stays within one spacing of its
//!   start (grit-dem has no fixed grains, so "fixed" is "neutrally buoyant" here);
//! - with no gravity and no walls, a grain pushed into a block of water exchanges momentum with
//!   it exactly (total momentum conserved to round-off: the contact is equal and opposite);
//! - a quartz grain dropped into a water tank does not let fluid through its surface.

use std::path::Path;

use glam::DVec3;
use grit_couple::scene::Scene;
use grit_couple::world::World;

fn here() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A `W` x `W` mm tank, water `H` mm deep (dx = 1 mm), one grain of diameter `D` centred on the
/// tank's axis at height `Z`, made of `MATERIAL`, with initial velocity `VZ`.
const TANK: &str = r#"
Scene(
  name: "resolved-tank", end_time: 0.03, gravity: (0, 0, -9.81),
  domain: (min: (-0.004, -0.004, -0.004), max: (0.018, 0.018, 0.03)),
  materials: {
    "water": Fluid(density: 998.2, viscosity: 1.0e-3),
    "neutral": Solid(density: 998.2, youngs_modulus: 1.0e9, poisson: 0.3),
    "quartz": Solid(density: 2650, youngs_modulus: 9.4e10, poisson: 0.17),
    "steel": Solid(density: 7850, youngs_modulus: 2.0e11, poisson: 0.3),
  },
  fluid: Some((material: "water", spacing: 1.0e-3, kernel: WendlandC2, h_over_dx: 1.3,
               eos: Tait(gamma: 7.0, sound_speed: Auto(mach: 0.1)), viscosity: Artificial(alpha: 0.05),
               diffusion: DeltaSph(0.1))),
  grains: Some((material: "MATERIAL", diameter: Constant(D), contact: Hertz(restitution: 0.5))),
  coupling: (regime: Auto),
  bodies: [ (name: "tank", mesh: Tank(min: (0, 0, 0), max: (W, W, 0.026)), material: "steel") ],
  emitters: [
    Block((min: (0, 0, 0), max: (W, W, H), content: Fluid)),
    Block((min: (X0, X0, Z0), max: (X1, X1, Z1), content: Grains, velocity: (0, 0, VZ))),
  ],
  output: (every: 1.0e-3, file: "resolved.h5"),
)
"#;

/// The tank scene, `w` [m] wide with water `depth` [m] deep, with a grain of diameter `d` [m]
/// centred at (w/2, w/2, `z`) moving at `vz` [m/s] (a grain block is one lattice pitch, 1.1 d,
/// around the centre, plus a margin).
fn tank(material: &str, w: f64, depth: f64, d: f64, z: f64, vz: f64) -> Scene {
    let half = 0.55 * d;
    let text = TANK
        .replace("MATERIAL", material)
        .replace("(W, W, 0.026)", &format!("({w}, {w}, 0.026)"))
        .replace("(W, W, H)", &format!("({w}, {w}, {depth})"))
        .replace("Constant(D)", &format!("Constant({d})"))
        .replace("X0", &format!("{}", 0.5 * w - half))
        .replace("X1", &format!("{}", 0.5 * w + half * 1.05))
        .replace("Z0", &format!("{}", z - half))
        .replace("Z1", &format!("{}", z + half * 1.05))
        .replace("VZ", &format!("{vz}"));
    ron::from_str(&text).expect("the scene parses")
}

#[test]
fn fixed_large_grain_feels_buoyancy() {
    // 14 x 14 mm, water 16 mm deep, the grain's centre 8 mm above the floor.
    let scene = tank("neutral", 0.014, 0.016, 8.0e-3, 0.008, 0.0);
    let mut world = World::from_scene(&scene, here()).unwrap();
    assert_eq!(world.grains().unwrap().len(), 1);
    assert_eq!(world.resolved_grains(), vec![true]);
    let start = world.grains().unwrap().position[0];
    let (mut sum, mut n) = (0.0, 0usize);
    let mut balanced = true;
    world
        .run_until(0.02, |w, s| {
            balanced &= w.mass_balances();
            if s.time > 0.008 {
                sum += w.last_grain_fluid_forces()[0].z * s.dt;
                n += 1;
            }
        })
        .unwrap();
    assert!(balanced && n > 0);
    // Archimedes: rho_f g V, V = pi d^3 / 6.
    let buoyancy = 998.2 * 9.81 * std::f64::consts::PI / 6.0 * 8.0e-3f64.powi(3);
    let mean = sum / 0.012;
    let drift = (world.grains().unwrap().position[0] - start).length();
    println!("mean fluid force {mean} N vs rho g V {buoyancy} N; grain drift {drift} m");
    assert!(
        (mean / buoyancy - 1.0).abs() < 0.10,
        "mean fluid force {mean} N vs rho_f g V = {buoyancy} N"
    );
    // Neutrally buoyant, so it stays where it is, within one spacing. It is not held: while the
    // water settles around the carved grain (the first acoustic period, ~10 ms) the contact
    // unloads for a few ms and the grain sinks by ~0.65 dx (measured), then drifts at ~4 cm/s.
    assert!(drift < 1.0e-3, "neutral grain drifted {drift} m");
}

/// A 10 x 10 x 10 mm block of still water (dx = 1 mm) in free space and a d = 6 mm grain moving
/// into it at 1 m/s; no gravity, no walls.
const FREE: &str = r#"
Scene(
  name: "resolved-momentum", end_time: 0.004, gravity: (0, 0, 0),
  domain: (min: (-0.05, -0.05, -0.05), max: (0.05, 0.05, 0.05)),
  materials: {
    "water": Fluid(density: 998.2, viscosity: 1.0e-3),
    "quartz": Solid(density: 2650, youngs_modulus: 9.4e10, poisson: 0.17),
  },
  fluid: Some((material: "water", spacing: 1.0e-3, kernel: WendlandC2, h_over_dx: 1.3,
               eos: Tait(gamma: 7.0, sound_speed: Value(15.0)), viscosity: Artificial(alpha: 0.05),
               diffusion: DeltaSph(0.1))),
  grains: Some((material: "quartz", diameter: Constant(6.0e-3), contact: Hertz(restitution: 0.5))),
  coupling: (regime: Resolved),
  emitters: [
    Block((min: (0, 0, 0), max: (0.01, 0.01, 0.01), content: Fluid)),
    Block((min: (0.0017, 0.0017, 0.0117), max: (0.0084, 0.0084, 0.0184), content: Grains, velocity: (0, 0, -1.0))),
  ],
  output: (every: 1.0e-3, file: "momentum.h5"),
)
"#;

fn momentum(w: &World) -> DVec3 {
    let f = w.fluid().unwrap();
    let g = w.grains().unwrap();
    let fluid = (0..f.len()).fold(DVec3::ZERO, |a, j| a + f.velocity[j] * f.mass[j]);
    (0..g.len()).fold(fluid, |a, i| a + g.velocity[i] * g.mass[i])
}

#[test]
fn momentum_of_fluid_and_grain_is_conserved() {
    let scene: Scene = ron::from_str(FREE).unwrap();
    let mut world = World::from_scene(&scene, here()).unwrap();
    assert_eq!(world.grains().unwrap().len(), 1);
    let p0 = momentum(&world);
    let grain_p0 = world.grains().unwrap().velocity[0] * world.grains().unwrap().mass[0];
    let mut worst = 0.0f64;
    world
        .run_until(0.004, |w, _| {
            worst = worst.max((momentum(w) - p0).length());
        })
        .unwrap();
    let g = world.grains().unwrap();
    let exchanged = (g.velocity[0] * g.mass[0] - grain_p0).length();
    println!(
        "|P0| {} exchanged {exchanged} worst drift {worst}",
        p0.length()
    );
    // The contact acted: the grain gave a sizeable share of its momentum to the water.
    assert!(
        exchanged > 0.05 * grain_p0.length(),
        "exchanged {exchanged} of {}",
        grain_p0.length()
    );
    // Round-off: 1e-12 of the momentum in play (about 1e-4 kg m/s) summed over ~1000 particles
    // and ~100 steps.
    assert!(
        worst < 1e-10 * p0.length(),
        "momentum drift {worst} kg m/s of {}",
        p0.length()
    );
}

#[test]
fn dropped_grain_keeps_the_fluid_out() {
    // Quartz grain of d = 6 dx in a 10 x 10 mm tank, water 12 mm deep, the grain's bottom 1 mm
    // above the water, falling at 0.7 m/s.
    let scene = tank("quartz", 0.01, 0.012, 6.0e-3, 0.016, -0.7);
    let mut world = World::from_scene(&scene, here()).unwrap();
    assert_eq!(world.resolved_grains(), vec![true]);
    let z0 = world.grains().unwrap().position[0].z;
    let mut deepest = f64::INFINITY;
    world
        .run_until(0.012, |w, _| {
            let g = w.grains().unwrap();
            let (c, r) = (g.position[0], g.radius[0]);
            let f = w.fluid().unwrap();
            for p in &f.position {
                deepest = deepest.min(p.distance(c) - r);
            }
        })
        .unwrap();
    let fall = z0 - world.grains().unwrap().position[0].z;
    println!("fell {fall} m, deepest fluid particle {deepest} m from the surface");
    // The grain went through the surface (its centre below the initial surface at 12 mm) ...
    assert!(fall > 5.0e-3, "the grain fell only {fall} m");
    // ... and no fluid particle centre got more than 0.1 dx inside its surface.
    assert!(
        deepest > -0.1e-3,
        "a fluid particle reached {deepest} m inside the grain"
    );
}
