//! When one-way coupling is enough: a grain-laden water jet on a plate at 1 % grains by volume
//! (seven times the Pelton seed's 0.15 %, so the check is conservative). Two-way coupling adds
//! the grains' reaction to the fluid, of relative size ~ phi (rho_p / rho_f) = 2.7 % of the
//! fluid's momentum flux here (0.4 % at 0.15 %); the grains' impacts on the plate (count and mean
//! normal impact speed) must agree between one-way and two-way within their statistical error
//! (3 standard errors: Poisson for the count, the spread of the speeds for the mean). The grain
//! emission is the same counter-based sequence in both runs.

use std::path::Path;

use grit_couple::scene::{CouplingMode, Scene};
use grit_couple::world::World;

const JET_PLATE: &str = r#"
Scene(
  name: "jet-plate-one-way", end_time: 0.006, gravity: (0, 0, 0),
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

/// Normal impact speeds [m/s] of every impact on the plate.
fn impact_speeds(mode: CouplingMode) -> Vec<f64> {
    let mut scene: Scene = ron::from_str(JET_PLATE).unwrap();
    scene.coupling.mode = mode;
    let mut world = World::from_scene(&scene, Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
    let mut speeds = Vec::new();
    world
        .run_until(0.006, |w, _| {
            for (_, imp) in w.last_impacts() {
                speeds.push(-imp.velocity.dot(imp.normal));
            }
        })
        .unwrap();
    speeds
}

fn mean_and_error(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (m, (var / n).sqrt())
}

#[test]
fn one_way_and_two_way_give_the_same_impacts_at_dilute_loading() {
    let one = impact_speeds(CouplingMode::OneWay);
    let two = impact_speeds(CouplingMode::TwoWay);
    let (m1, e1) = mean_and_error(&one);
    let (m2, e2) = mean_and_error(&two);
    println!(
        "impacts one-way {} (mean normal speed {m1:.4} +- {e1:.4} m/s), two-way {} ({m2:.4} +- {e2:.4} m/s)",
        one.len(),
        two.len()
    );
    assert!(one.len() >= 20, "too few impacts for the comparison");
    let count_err = 3.0 * (one.len() as f64).sqrt();
    assert!(
        (one.len() as f64 - two.len() as f64).abs() <= count_err,
        "impact counts {} vs {}",
        one.len(),
        two.len()
    );
    assert!(
        (m1 - m2).abs() <= 3.0 * (e1 * e1 + e2 * e2).sqrt(),
        "mean normal impact speed {m1} vs {m2}"
    );
}
