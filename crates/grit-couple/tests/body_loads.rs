//! Grain forces on bodies, and free bodies integrated from them: grains resting on a fixed
//! plate load it with their weight (static equilibrium), and a grain hitting a free box in zero
//! gravity leaves the grain + box momentum unchanged (Newton's third law: the box receives
//! exactly the impulse grit-dem gives the grain).

use std::path::Path;

use glam::DVec3;
use grit_couple::scene::Scene;
use grit_couple::world::World;

fn here() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Nine 1 mm quartz grains set down on a fixed steel plate under gravity: once the damped
/// contacts are at rest the plate carries their weight, sum m g, within 1e-6 relative.
#[test]
fn resting_grains_load_the_plate_with_their_weight() {
    let text = r#"Scene(
  name: "rest", end_time: 0.05, gravity: (0, 0, -9.81),
  domain: (min: (-0.01, -0.01, -0.01), max: (0.01, 0.01, 0.01)),
  materials: {
    "quartz": Solid(density: 2650, youngs_modulus: 9.4e10, poisson: 0.17),
    "steel": Solid(density: 7850, youngs_modulus: 2.0e11, poisson: 0.3),
  },
  grains: Some((material: "quartz", diameter: Constant(1.0e-3), contact: Hertz(restitution: 0.5))),
  bodies: [ (name: "plate", mesh: Box(min: (-0.005, -0.005, -0.002), max: (0.005, 0.005, 0.0)),
             material: "steel") ],
  emitters: [ Block((min: (-0.00165, -0.00165, -0.00005), max: (0.00165, 0.00165, 0.0012), content: Grains)) ],
  output: (every: 1.0e-3, file: "rest.h5"),
)"#;
    let scene: Scene = ron::from_str(text).unwrap();
    let mut world = World::from_scene(&scene, here()).unwrap();
    let g = world.grains().unwrap();
    assert_eq!(g.len(), 9);
    let weight: f64 = g.mass.iter().sum::<f64>() * 9.81;
    let mut last = DVec3::ZERO;
    world
        .run_until(0.05, |_, s| last = s.body_grain_force[0])
        .unwrap();
    println!("plate load {last} N, weight {weight} N");
    assert!(
        (-last.z / weight - 1.0).abs() < 1e-6,
        "load {last} vs weight {weight}"
    );
    assert!(last.truncate().length() < 1e-9 * weight);
    assert_eq!(world.bodies()[0].grain_force, last);
}

/// A 1 mm quartz grain at 1 m/s hits a light free box (density 100 kg/m^3) head on in zero
/// gravity: after the impact the box moves, and m v + M V equals the grain's initial momentum
/// within 1e-9 relative.
#[test]
fn grain_impact_on_a_free_box_conserves_momentum() {
    let text = r#"Scene(
  name: "free-box", end_time: 0.004, gravity: (0, 0, 0),
  domain: (min: (-0.02, -0.02, -0.02), max: (0.02, 0.02, 0.02)),
  materials: {
    "quartz": Solid(density: 2650, youngs_modulus: 9.4e10, poisson: 0.17),
    "steel": Solid(density: 7850, youngs_modulus: 2.0e11, poisson: 0.3),
  },
  grains: Some((material: "quartz", diameter: Constant(1.0e-3), contact: Hertz(restitution: 0.8))),
  bodies: [ (name: "box", mesh: Box(min: (-0.002, -0.002, -0.004), max: (0.002, 0.002, 0.0)),
             material: "steel", motion: Free(density: 100.0)) ],
  emitters: [ Block((min: (-0.00055, -0.00055, 0.0008), max: (0.001, 0.001, 0.002), content: Grains,
                     velocity: (0, 0, -1.0))) ],
  output: (every: 1.0e-3, file: "free.h5"),
)"#;
    let scene: Scene = ron::from_str(text).unwrap();
    let mut world = World::from_scene(&scene, here()).unwrap();
    let m = world.grains().unwrap().mass[0];
    assert_eq!(world.grains().unwrap().len(), 1);
    let big_m = world.bodies()[0].body.mass_properties().unwrap().mass;
    let p0 = m * world.grains().unwrap().velocity[0];
    let mut impacts = 0;
    world.run_until(0.004, |_, s| impacts += s.impacts).unwrap();
    let v = world.grains().unwrap().velocity[0];
    let body_v = world.bodies()[0].body.velocity;
    let p1 = m * v + big_m * body_v;
    println!("grain {v} m/s, box {body_v} m/s, p0 {p0}, p1 {p1}");
    assert_eq!(impacts, 1);
    assert!(body_v.z < -0.1, "the box must be pushed: {body_v}");
    assert!(v.z > 0.0, "the grain must rebound: {v}");
    assert!((p1 - p0).length() < 1e-9 * p0.length(), "p0 {p0} p1 {p1}");
}
