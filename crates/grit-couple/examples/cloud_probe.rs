//! Probe of a dense grain cloud settling in a water tank, one-way versus two-way coupling:
//! prints every 2.5 ms the mean grain velocity, the mean fluid velocity at the grains and the
//! mean slip (see tests/two_way.rs for the prediction).
//!
//! `cargo run -p grit-couple --example cloud_probe -- [diameter_m] [end_s]`

use std::path::Path;

use grit_couple::scene::{CouplingMode, Scene};
use grit_couple::world::World;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let d: f64 = args.get(1).map_or(Ok(5e-4), |a| a.parse())?;
    let end: f64 = args.get(2).map_or(Ok(0.02), |a| a.parse())?;
    let text = format!(
        r#"Scene(
  name: "cloud", end_time: {end:e}, gravity: (0, 0, -9.81),
  domain: (min: (-0.004, -0.004, -0.004), max: (0.01, 0.01, 0.02)),
  materials: {{
    "water": Fluid(density: 998.2, viscosity: 1.0e-3),
    "quartz": Solid(density: 2650, youngs_modulus: 9.4e10, poisson: 0.17),
    "steel": Solid(density: 7850, youngs_modulus: 2.0e11, poisson: 0.3),
  }},
  fluid: Some((material: "water", spacing: 1.0e-3, kernel: WendlandC2, h_over_dx: 1.3,
               eos: Tait(gamma: 7.0, sound_speed: Auto(mach: 0.1)), viscosity: Laminar,
               diffusion: DeltaSph(0.1))),
  grains: Some((material: "quartz", diameter: Constant({d:e}), contact: Hertz(restitution: 0.5))),
  bodies: [ (name: "tank", mesh: Tank(min: (0, 0, 0), max: (0.006, 0.006, 0.018)), material: "steel") ],
  emitters: [
    Block((min: (0, 0, 0), max: (0.006, 0.006, 0.010), content: Fluid)),
    Block((min: (0.00003, 0.00003, 0.0060), max: (0.00597, 0.00597, {:e}), content: Grains)),
  ],
  output: (every: 1.0e-3, file: "cloud.h5"),
)"#,
        0.006 + 2.2 * 1.1 * d
    );
    for mode in [CouplingMode::OneWay, CouplingMode::TwoWay] {
        let mut scene: Scene = ron::from_str(&text)?;
        scene.coupling.mode = mode;
        let mut world = World::from_scene(&scene, Path::new("."))?;
        println!("{mode:?}: {} grains", world.grains().map_or(0, |g| g.len()));
        let mut next = 2.5e-3;
        world.run_until(end, |w, s| {
            if s.time >= next * (1.0 - 1e-9) {
                next += 2.5e-3;
                let g = w.grains().unwrap();
                let n = g.len() as f64;
                let (mut vg, mut uf, mut k) = (0.0, 0.0, 0.0f64);
                for (i, u) in w.fluid_at(&g.position).iter().enumerate() {
                    vg += g.velocity[i].z;
                    if let Some(u) = u {
                        uf += u.velocity.z;
                        k += 1.0;
                    }
                }
                println!(
                    "  t {:.1} ms: grain v_z {:.4} m/s, fluid at grains {:.4} m/s ({k} wet), dt {:.2e} ({})",
                    s.time * 1e3,
                    vg / n,
                    uf / k.max(1.0),
                    s.dt,
                    s.limit
                );
            }
        })?;
    }
    Ok(())
}
