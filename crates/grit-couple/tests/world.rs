//! World assembly and stepping through the real solvers (grit-sph, grit-dem, grit-mesh,
//! grit-wear): a grain-laden water jet on a plate (force about the momentum flux, impacts in the
//! wear ledger, exact mass bookkeeping) and one grain settling in an SPH water tank (terminal
//! velocity of the drag law within 10 %).

use std::path::Path;

use grit_couple::coupling::drag::DragLaw;
use grit_couple::coupling::settling::terminal_velocity;
use grit_couple::scene::Scene;
use grit_couple::world::World;

/// A vertical jet (d = 6 mm, V = 4 m/s, 1 % quartz by volume) onto a steel plate 5 mm below the
/// nozzle, no gravity (the momentum flux is the only load), dx = 1 mm.
const JET_PLATE: &str = r#"
Scene(
  name: "jet-plate-test", end_time: 0.006, gravity: (0, 0, 0),
  domain: (min: (-0.01, -0.01, -0.006), max: (0.01, 0.01, 0.01)),
  materials: {
    "water": Fluid(density: 1000.0, viscosity: 1.0e-3),
    "quartz": Solid(density: 2650, youngs_modulus: 9.4e10, poisson: 0.17),
    "steel": Solid(density: 7850, youngs_modulus: 2.0e11, poisson: 0.3, flow_stress: 4.16e8, hardness: 1.8e9),
  },
  fluid: Some((material: "water", spacing: 1.0e-3, kernel: WendlandC2, h_over_dx: 1.3,
               eos: Tait(gamma: 7.0, sound_speed: Auto(mach: 0.1)), viscosity: Artificial(alpha: 0.05),
               diffusion: DeltaSph(0.1))),
  grains: Some((material: "quartz", diameter: Uniform(min: 2.0e-4, max: 4.0e-4),
                contact: Hertz(restitution: 0.5))),
  coupling: (mode: OneWay),
  bodies: [ (name: "plate", mesh: Box(min: (-0.009, -0.009, -0.004), max: (0.009, 0.009, 0.0)),
             material: "steel", wear: [Finnie((k: 2.0, psi: 2.0))]) ],
  emitters: [ Jet((origin: (0, 0, 0.005), direction: (0, 0, -1), diameter: 0.006, speed: 4.0,
                   grain_volume_fraction: 0.01, parcel_weight: 1.0)) ],
  output: (every: 1.0e-3, file: "jet.h5"),
)
"#;

fn here() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn grain_laden_jet_on_plate() {
    let scene: Scene = ron::from_str(JET_PLATE).unwrap();
    let mut world = World::from_scene(&scene, here()).unwrap();
    let (mut late, mut balanced, mut impacts) = (Vec::new(), true, 0usize);
    world
        .run_until(0.006, |w, s| {
            balanced &= w.mass_balances();
            impacts += s.impacts;
            if s.time > 0.004 {
                late.push(-s.body_fluid_force[0].z);
            }
        })
        .unwrap();
    assert!(
        balanced,
        "emitted = present + removed must hold at every step"
    );
    assert!(world.fluid_ledger().removed_count > 0 && world.grain_ledger().emitted_count > 0);
    // Momentum flux rho A V^2 with the emitter's area, the nozzle's pi (3 mm)^2 (its rings tile it).
    let flux = 1000.0 * std::f64::consts::PI * 9.0e-6 * 16.0;
    let mean = late.iter().sum::<f64>() / late.len() as f64;
    // Coarse (3 particles across the jet radius) and far from steady 1.5 ms after impact (the
    // film on the plate is still building up; measured 0.56 rho A V^2 with free-slip walls): only the direction and
    // the order of magnitude are checked here; the steady force is the regression case
    // couple_jet_plate.
    assert!(
        mean > 0.3 * flux && mean < 1.5 * flux,
        "plate force {mean} N vs rho A V^2 = {flux} N"
    );
    // Grains carried onto the plate produce impacts in the ledger.
    let ledger = world.bodies()[0].ledger.as_ref().unwrap();
    assert_eq!(ledger.total_impacts() as usize, impacts);
    assert!(impacts > 0, "no grain reached the plate");
    assert!(ledger.total_volume(0).unwrap() >= 0.0);
}

/// A 6 x 6 x 14 mm water tank (dx = 1 mm) with one 0.2 mm quartz grain 6 mm under the surface.
const SETTLING: &str = r#"
Scene(
  name: "settling-test", end_time: 0.04, gravity: (0, 0, -9.81),
  domain: (min: (-0.004, -0.004, -0.004), max: (0.01, 0.01, 0.02)),
  materials: {
    "water": Fluid(density: 998.2, viscosity: 1.0e-3),
    "quartz": Solid(density: 2650, youngs_modulus: 9.4e10, poisson: 0.17),
    "steel": Solid(density: 7850, youngs_modulus: 2.0e11, poisson: 0.3),
  },
  fluid: Some((material: "water", spacing: 1.0e-3, kernel: WendlandC2, h_over_dx: 1.3,
               eos: Tait(gamma: 7.0, sound_speed: Auto(mach: 0.1)), viscosity: Laminar,
               diffusion: DeltaSph(0.1))),
  grains: Some((material: "quartz", diameter: Constant(2.0e-4), contact: Hertz(restitution: 0.5))),
  coupling: (mode: OneWay),
  bodies: [ (name: "tank", mesh: Tank(min: (0, 0, 0), max: (0.006, 0.006, 0.018)), material: "steel") ],
  emitters: [
    Block((min: (0, 0, 0), max: (0.006, 0.006, 0.014), content: Fluid)),
    Block((min: (0.0029, 0.0029, 0.0079), max: (0.00314, 0.00314, 0.00814), content: Grains)),
  ],
  output: (every: 1.0e-3, file: "settle.h5"),
)
"#;

#[test]
fn grain_settles_at_the_drag_law_terminal_velocity_through_sph() {
    // The drag law's terminal velocity is the SLIP speed: the weakly compressible column
    // breathes acoustically after release (|u| up to a few cm/s), so the grain's velocity is
    // compared relative to the fluid interpolated at its centre.
    let scene: Scene = ron::from_str(SETTLING).unwrap();
    let mut world = World::from_scene(&scene, here()).unwrap();
    assert_eq!(world.grains().unwrap().len(), 1);
    let mut slip = Vec::new();
    world
        .run_until(0.04, |w, s| {
            if s.time > 0.03 {
                let g = w.grains().unwrap();
                let u = w.fluid_at(&g.position)[0]
                    .expect("the grain is in the water")
                    .velocity;
                slip.push(u.z - g.velocity[0].z);
            }
        })
        .unwrap();
    let v = slip.iter().sum::<f64>() / slip.len() as f64;
    let vt = terminal_velocity(
        &DragLaw::SchillerNaumannNewton,
        2650.0,
        998.2,
        1.0e-3,
        2.0e-4,
        9.81,
    )
    .unwrap();
    assert!(
        (v / vt - 1.0).abs() < 0.10,
        "settling slip {v} m/s vs terminal {vt} m/s"
    );
}
