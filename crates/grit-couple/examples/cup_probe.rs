//! Probe of the jet-into-a-cup momentum balance (regression case `couple_cup`): prints, per
//! millisecond, the cup force along the jet over rho Q V (1 - cos beta), the fluid particles
//! present and how many grit-sph's no-penetration guard pushed back.
//!
//! `cargo run -p grit-couple --example cup_probe -- [quick|full] [end_time_s] [variant...]`

use std::path::Path;

use grit_couple::cone_cup::measured_turning_angle;
use grit_couple::emit::disc_packing::packed_area;
use grit_couple::scene::{
    EmitterSpec, EosChoice, MeshSpec, Scene, SoundSpeed, ViscosityChoice, WallSlip,
};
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
    // Variants for the energy-budget runs: `alpha=0.01`, `laminar`, `inviscid`, `freeslip`,
    // `h=1.5` (h/dx), `mach=0.05`.
    for a in args.iter().skip(3) {
        let f = scene.fluid.as_mut().ok_or("no fluid")?;
        match a.split_once('=') {
            Some(("alpha", x)) => f.viscosity = ViscosityChoice::Artificial { alpha: x.parse()? },
            Some(("h", x)) => f.h_over_dx = x.parse()?,
            Some(("mach", x)) => {
                if let EosChoice::Tait { gamma, .. } = f.eos {
                    f.eos = EosChoice::Tait {
                        gamma,
                        sound_speed: SoundSpeed::Auto { mach: x.parse()? },
                    };
                }
            }
            None if a == "laminar" => f.viscosity = ViscosityChoice::Laminar,
            None if a == "inviscid" => f.viscosity = ViscosityChoice::None,
            None if a == "freeslip" => f.wall_slip = WallSlip::FreeSlip,
            _ => return Err(format!("unknown variant {a}").into()),
        }
        println!("variant {a}");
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
    let q = packed_area(jet.diameter, dx) * jet.speed;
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
    // Where the fluid is at the end: per 1 mm radial bin, the count, the film thickness (volume
    // over the annulus' surface area: floor flat, wall at `wall_angle`), the mean height, speed,
    // radial speed, density ratio rho/rho_0 and pressure.
    if let Some(f) = world.fluid() {
        const BIN: f64 = 1e-3;
        let nb = 24;
        let mut bins = vec![[0.0f64; 6]; nb];
        for i in 0..f.len() {
            let (p, v) = (f.position[i], f.velocity[i]);
            let r = p.truncate().length();
            let k = ((r / BIN) as usize).min(nb - 1);
            let radial = if r > 0.0 {
                v.truncate().dot(p.truncate()) / r
            } else {
                0.0
            };
            let b = &mut bins[k];
            b[0] += 1.0;
            b[1] += p.z;
            b[2] += v.length();
            b[3] += radial;
            b[4] += f.density[i] / rho;
            b[5] += f.pressure[i];
        }
        let slope = 1.0 / cup.wall_angle.to_radians().cos();
        for (k, b) in bins.iter().enumerate() {
            if b[0] > 0.0 {
                let m = b[0];
                let (r0, r1) = (k as f64 * BIN, (k + 1) as f64 * BIN);
                let area = std::f64::consts::PI
                    * (r1 * r1 - r0 * r0)
                    * if r0 >= cup.floor_radius { slope } else { 1.0 };
                println!(
                    "r {:>2}-{:>2} mm: {m:>5} particles, film {:.2} dx, mean z {:.2} mm, speed {:.2} m/s, radial {:.2} m/s, rho/rho0 {:.4}, p {:.0} Pa",
                    k,
                    k + 1,
                    m * dx * dx * dx / area / dx,
                    b[1] / m * 1e3,
                    b[2] / m,
                    b[3] / m,
                    b[4] / m,
                    b[5] / m
                );
            }
        }
    }
    Ok(())
}
