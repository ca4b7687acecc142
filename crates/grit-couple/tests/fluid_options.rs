//! The fluid section's grit-sph options (thin-wall occlusion, particle shifting, full viscous
//! stress): RON defaults, validation with paths, and a short run with Fickian shifting on.

use std::path::Path;

use grit_couple::scene::{Scene, ShiftingChoice};
use grit_couple::world::World;

/// A 6 x 6 x 10 mm water column (dx = 1 mm) in a tank, Fickian shifting on.
const COLUMN: &str = r#"
Scene(
  name: "shifting-test", end_time: 0.01, gravity: (0, 0, -9.81),
  domain: (min: (-0.004, -0.004, -0.004), max: (0.01, 0.01, 0.02)),
  materials: {
    "water": Fluid(density: 998.2, viscosity: 1.0e-3),
    "steel": Solid(density: 7850, youngs_modulus: 2.0e11, poisson: 0.3),
  },
  fluid: Some((material: "water", spacing: 1.0e-3, kernel: WendlandC2, h_over_dx: 1.3,
               eos: Tait(gamma: 7.0, sound_speed: Auto(mach: 0.1)), viscosity: Laminar,
               diffusion: DeltaSph(0.1), thin_wall_occlusion: false,
               shifting: Fickian(strength: 4.0, surface_threshold: 2.75, max_shift: 0.1),
               full_stress_phases: [0])),
  bodies: [ (name: "tank", mesh: Tank(min: (0, 0, 0), max: (0.006, 0.006, 0.014)), material: "steel") ],
  emitters: [ Block((min: (0, 0, 0), max: (0.006, 0.006, 0.01), content: Fluid)) ],
  output: (every: 1.0e-3, file: "column.h5"),
)
"#;

fn here() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn problem_paths(scene: &Scene) -> Vec<String> {
    match scene.validate(here()) {
        Ok(()) => Vec::new(),
        Err(ps) => ps.into_iter().map(|p| p.path).collect(),
    }
}

fn run_steps(scene: &Scene, n: usize) -> Vec<glam::DVec3> {
    let mut world = World::from_scene(scene, here()).expect("the scene builds");
    for _ in 0..n {
        world.step().expect("the step succeeds");
    }
    assert!(world.mass_balances());
    world.fluid().unwrap().position.clone()
}

#[test]
fn options_load_validate_and_run() {
    let scene: Scene = ron::from_str(COLUMN).expect("the scene parses");
    let f = scene.fluid.as_ref().unwrap();
    assert_eq!(f.shifting, ShiftingChoice::fickian());
    assert!(!f.thin_wall_occlusion);
    assert_eq!(f.full_stress_phases, vec![0]);
    assert_eq!(problem_paths(&scene), Vec::<String>::new());
    let steps = 8;
    let shifted = run_steps(&scene, steps);
    assert!(shifted.iter().all(|p| p.is_finite()));
    // The option reaches grit-sph: without shifting the particles end elsewhere, but shifting
    // moves a particle by at most max_shift dx = 0.1 mm per step (plus round-off).
    let mut plain = scene.clone();
    plain.fluid.as_mut().unwrap().shifting = ShiftingChoice::Off;
    let unshifted = run_steps(&plain, steps);
    assert_eq!(shifted.len(), unshifted.len());
    let max_diff = shifted
        .iter()
        .zip(&unshifted)
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0f64, f64::max);
    assert!(max_diff > 0.0, "shifting changed nothing");
    // The two runs also differ through their (slightly different) step sizes, so the bound is
    // loose: the accumulated shift, not a per-step shift.
    assert!(
        max_diff < steps as f64 * 0.1e-3 * 1.5,
        "particles moved {max_diff} m apart"
    );
}

#[test]
fn defaults_keep_old_scenes_unchanged() {
    let old = COLUMN
        .replace(", thin_wall_occlusion: false", "")
        .replace(
            "\n               shifting: Fickian(strength: 4.0, surface_threshold: 2.75, max_shift: 0.1),\n               full_stress_phases: [0]",
            "",
        );
    let scene: Scene = ron::from_str(&old).expect("a scene without the new fields parses");
    let f = scene.fluid.as_ref().unwrap();
    assert!(f.thin_wall_occlusion);
    assert_eq!(f.shifting, ShiftingChoice::Off);
    assert!(f.full_stress_phases.is_empty());
    assert_eq!(f.pressure_floor, None);
    // deny_unknown_fields still applies inside the shifting variant.
    let bad = COLUMN.replace("max_shift: 0.1)", "max_shift: 0.1, cap: 1.0)");
    assert!(ron::from_str::<Scene>(&bad).is_err());
}

#[test]
fn bad_values_are_flagged_with_their_paths() {
    let bad = COLUMN
        .replace("strength: 4.0", "strength: -1.0")
        .replace("surface_threshold: 2.75", "surface_threshold: 4.0")
        .replace("max_shift: 0.1", "max_shift: 0.0")
        .replace(
            "full_stress_phases: [0]",
            "full_stress_phases: [0, 2], pressure_floor: Some(500.0)",
        );
    let scene: Scene = ron::from_str(&bad).unwrap();
    let paths = problem_paths(&scene);
    for want in [
        "fluid.shifting.strength",
        "fluid.shifting.surface_threshold",
        "fluid.shifting.max_shift",
        "fluid.full_stress_phases[1]",
        "fluid.pressure_floor",
    ] {
        assert!(paths.iter().any(|p| p == want), "{want} not in {paths:?}");
    }
    assert!(World::from_scene(&scene, here()).is_err());
    // The full viscous stress needs the material's viscosity.
    let inviscid = COLUMN.replace("viscosity: Laminar", "viscosity: Artificial(alpha: 0.05)");
    let scene: Scene = ron::from_str(&inviscid).unwrap();
    assert!(problem_paths(&scene).contains(&"fluid.full_stress_phases".to_string()));
}
