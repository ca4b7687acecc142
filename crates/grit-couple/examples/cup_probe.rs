//! Probe of the jet-into-a-cup momentum balance (regression case `couple_cup`): prints, per
//! millisecond, the cup force along the jet over rho Q V (1 - cos beta), the fluid particles
//! present and how many grit-sph's no-penetration guard pushed back.
//!
//! `cargo run -p grit-couple --example cup_probe -- [quick|full] [end_time_s]`

use std::path::Path;

use grit_couple::cone_cup::measured_turning_angle;
use grit_couple::emit::disc_packing::disc_offsets;
use grit_couple::scene::{EmitterSpec, MeshSpec, Scene};
use grit_couple::world::World;

#[derive(serde::Deserialize)]
struct Run {
    scene: Scene,
    #[allow(dead_code)]
    average_from: f64,
}

#[derive(serde::Deserialize)]
struct Params {
    full: Run,
    quick: Run,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/cases/couple_cup.ron"
    ))?;
    let p: Params = ron::from_str(&text)?;
    let mut scene = if args.get(1).map(String::as_str) == Some("full") {
        p.full.scene
    } else {
        p.quick.scene
    };
    if let Some(t) = args.get(2) {
        scene.end_time = t.parse()?;
    }
    let (Some(EmitterSpec::Jet(jet)), Some(MeshSpec::Cup(cup))) = (
        scene.emitters.first().cloned(),
        scene.bodies.first().map(|b| b.mesh.clone()),
    ) else {
        return Err("emitters[0] must be a jet and bodies[0] a cup".into());
    };
    let axis = jet.direction.normalize();
    let beta = measured_turning_angle(&cup.triangles(), cup.centre, axis).ok_or("no rim")?;
    let dx = scene.fluid.as_ref().ok_or("no fluid")?.spacing;
    let q = disc_offsets(jet.diameter, dx).len() as f64 * dx * dx * jet.speed;
    let (rho, _) = scene.fluid_material().ok_or("no fluid")?;
    let expected = rho * q * jet.speed * (1.0 - beta.to_radians().cos());
    println!("beta {beta:.2} deg, expected force {expected:.5} N");
    let mut world = World::from_scene(&scene, Path::new("."))?;
    let (mut impulse, mut window, mut guarded, mut next) = (0.0, 0.0, 0usize, 1e-3);
    world.run_until(scene.end_time, |_, s| {
        impulse += s.body_fluid_force[0].dot(axis) * s.dt;
        window += s.dt;
        guarded += s.fluid_guarded;
        if s.time >= next * (1.0 - 1e-9) {
            println!(
                "t {:.1} ms  F/expected {:.3}  fluid {}  removed {}  guarded {guarded}",
                s.time * 1e3,
                impulse / window / expected,
                s.fluid_count,
                s.fluid_removed,
            );
            impulse = 0.0;
            window = 0.0;
            guarded = 0;
            next += 1e-3;
        }
    })?;
    // Where the fluid is at the end: per 2 mm radial bin, the count, mean height and mean speed.
    if let Some(f) = world.fluid() {
        let mut bins = [(0usize, 0.0f64, 0.0f64); 16];
        for (p, v) in f.position.iter().zip(&f.velocity) {
            let k = ((p.truncate().length() / 2e-3) as usize).min(15);
            bins[k].0 += 1;
            bins[k].1 += p.z;
            bins[k].2 += v.length();
        }
        for (k, (n, z, v)) in bins.iter().enumerate() {
            if *n > 0 {
                let m = *n as f64;
                println!(
                    "r {:>2}-{:>2} mm: {n:>5} particles, mean z {:.2} mm, mean speed {:.2} m/s",
                    2 * k,
                    2 * k + 2,
                    z / m * 1e3,
                    v / m
                );
            }
        }
    }
    Ok(())
}
