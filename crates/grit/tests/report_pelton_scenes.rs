//! The Pelton case files (data/cases/pelton*.ron) parse, pass `Scene::validate`, and set up what
//! issue 10 asks for: water at 20 degC (998.2 kg/m^3, 1.002e-3 Pa s; IAPWS values as tabulated
//! in the CRC Handbook), 0.15 % quartz by volume (the Pelton paper), grain DIAMETERS in
//! 0.1-0.5 mm, a bucket sized to the jet, and the jet aimed at the splitter at the file's angle
//! to the bucket's upper edge (0, -20, +20 deg). The rotating presets (pelton_rotating*.ron)
//! put the bucket(s) on a wheel at 0.47 of the jet speed; the runner preset has three adjacent
//! buckets one pitch (2 pi / 20) apart, and runs.

use std::path::{Path, PathBuf};

use glam::DVec3;
use grit_couple::scene::{DiameterDistribution, Material, MeshSpec, Scene};
use grit_couple::world::World;
use grit_mesh::Motion;

fn cases_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/cases")
}

/// (file stem, jet angle [deg], jet speed [m/s]).
const CASES: [(&str, f64, f64); 9] = [
    ("pelton", 0.0, 30.0),
    ("pelton_m20", -20.0, 30.0),
    ("pelton_p20", 20.0, 30.0),
    ("pelton_quick", 0.0, 30.0),
    ("pelton_quick_m20", -20.0, 30.0),
    ("pelton_quick_p20", 20.0, 30.0),
    ("pelton_fine", 0.0, 30.0),
    ("pelton_finer", 0.0, 30.0),
    ("pelton_plant", 0.0, 100.0),
];

fn load(stem: &str) -> Scene {
    let path = cases_dir().join(format!("{stem}.ron"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    ron::from_str(&text).unwrap_or_else(|e| panic!("{stem}.ron: {e}"))
}

#[test]
fn every_pelton_case_parses_and_validates() {
    for (stem, _, _) in CASES {
        let scene = load(stem);
        if let Err(problems) = scene.validate(&cases_dir()) {
            panic!("{stem}.ron: {problems:#?}");
        }
        let d = scene.derived();
        println!(
            "{stem}: peak particles {}, fluid emitted {}, grains emitted {}, fluid dt {:?} s, grain substeps {}, memory {:.1} MiB",
            d.peak_particles,
            d.fluid_emitted,
            d.grains_emitted,
            d.fluid_dt,
            d.grain_substeps,
            d.memory_bytes as f64 / (1u64 << 20) as f64
        );
    }
}

#[test]
fn pelton_cases_set_up_the_papers_conditions() {
    for (stem, angle, speed) in CASES {
        let scene = load(stem);
        // Water at 20 degC.
        assert_eq!(scene.fluid_material(), Some((998.2, 1.002e-3)), "{stem}");
        // Quartz grains, diameters 0.1 .. 0.5 mm.
        let g = scene.grains.as_ref().expect("grains");
        assert_eq!(
            g.diameter,
            DiameterDistribution::Uniform {
                min: 1.0e-4,
                max: 5.0e-4
            },
            "{stem}"
        );
        assert!(
            matches!(scene.materials.get(&g.material), Some(Material::Solid { density, .. }) if *density == 2650.0)
        );
        let jets: Vec<_> = scene.jets().collect();
        assert_eq!(jets.len(), 1, "{stem}");
        let jet = jets[0].1;
        assert_eq!(jet.grain_volume_fraction, 0.0015, "{stem}");
        assert_eq!(jet.speed, speed, "{stem}");
        // Angle in the splitter plane (x-y), measured from +x towards the tip (+y).
        let dir = jet.direction.normalize();
        assert!(dir.z.abs() < 1e-12, "{stem}: jet leaves the splitter plane");
        let measured = dir.y.atan2(dir.x).to_degrees();
        assert!((measured - angle).abs() < 1e-6, "{stem}: {measured} deg");
        // The jet axis passes through the aim point on the splitter, (0, 0, 0).
        let miss = jet.origin - jet.origin.dot(dir) * dir;
        assert!(
            miss.length() < 1e-9,
            "{stem}: jet misses the splitter by {miss}"
        );
        // The bucket is sized to this jet and carries the three models of the paper.
        let bucket = &scene.bodies[0];
        let MeshSpec::Bucket { params, offset } = &bucket.mesh else {
            panic!("{stem}: the body is not the procedural bucket");
        };
        assert_eq!(params.jet_diameter, jet.diameter, "{stem}");
        assert_eq!(*offset, DVec3::ZERO);
        let names: Vec<&str> = bucket.wear.iter().map(|m| m.name()).collect();
        for want in ["finnie", "bitter", "tabakoff"] {
            assert!(names.contains(&want), "{stem}: no {want} in {names:?}");
        }
    }
}

/// (axis point, axis, angular velocity, initial angle) of a body's `Rotating` motion.
fn wheel(scene: &Scene, body: usize) -> (DVec3, DVec3, f64, f64) {
    match scene.bodies[body].motion {
        Motion::Rotating {
            axis_point,
            axis,
            angular_velocity,
            initial_angle,
        } => (axis_point, axis, angular_velocity, initial_angle),
        ref m => panic!("body {body} is not on a wheel: {m:?}"),
    }
}

#[test]
fn rotating_presets_turn_at_047_of_the_jet_speed_with_buckets_one_pitch_apart() {
    for stem in ["pelton_rotating", "pelton_rotating_runner"] {
        let scene = load(stem);
        if let Err(problems) = scene.validate(&cases_dir()) {
            panic!("{stem}.ron: {problems:#?}");
        }
        let jet = scene.jets().next().expect("a jet").1;
        for b in 0..scene.bodies.len() {
            let (c, axis, omega, _) = wheel(&scene, b);
            // Pitch radius: the bucket's reference point (the splitter aim point, body origin)
            // sits R above the axis; the speed ratio omega R / V = 0.47 (best efficiency,
            // about 0.45-0.48: Zhang, Pelton Turbines, Springer 2016), to the file's 3 digits.
            let r = c.length();
            let ratio = omega * r / jet.speed;
            assert!((ratio - 0.47).abs() < 1e-3, "{stem}: speed ratio {ratio}");
            assert_eq!(axis, DVec3::NEG_Z, "{stem}");
            // The jet is tangent to the pitch circle: its axis passes R from the wheel axis.
            let d = jet.direction.normalize();
            let rel = c - jet.origin;
            let miss = (rel - rel.dot(d) * d).length();
            assert!(
                (miss - r).abs() < 1e-6 * r,
                "{stem}: jet {miss} m from the axis"
            );
        }
    }
    // The runner: three buckets on ONE wheel, adjacent buckets of a 20-bucket runner.
    let scene = load("pelton_rotating_runner");
    let names: Vec<&str> = scene.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["bucket_lead", "bucket", "bucket_trail"]);
    let pitch = 2.0 * std::f64::consts::PI / 20.0;
    let w: Vec<_> = (0..3).map(|b| wheel(&scene, b)).collect();
    for (b, want) in [(0, pitch), (1, 0.0), (2, -pitch)] {
        assert_eq!(
            (w[b].0, w[b].1, w[b].2),
            (w[1].0, w[1].1, w[1].2),
            "one wheel"
        );
        assert!((w[b].3 - want).abs() < 1e-9, "{}: {}", names[b], w[b].3);
    }
}

#[test]
fn rotating_runner_preset_runs_a_few_steps() {
    let scene = load("pelton_rotating_runner");
    let mut world = World::from_scene(&scene, &cases_dir()).unwrap();
    // At t = 0 each bucket sits where its initial angle puts it: the reference point (body
    // origin) at C + R (sin phi, cos phi, 0), clockwise about -z.
    for b in world.bodies() {
        let phi = match b.body.motion {
            Motion::Rotating { initial_angle, .. } => initial_angle,
            _ => unreachable!(),
        };
        let want = DVec3::new(0.1 * phi.sin(), -0.1 + 0.1 * phi.cos(), 0.0);
        let o = b.body.to_world(DVec3::ZERO);
        assert!((o - want).length() < 1e-12, "{}: {o} vs {want}", b.name);
    }
    let mut steps = 0;
    while steps < 40 {
        let Some(s) = world.step_to(1.0e-3).unwrap() else {
            break;
        };
        steps += 1;
        assert!(s.dt > 0.0 && s.dt.is_finite());
    }
    assert_eq!(steps, 40);
    assert!(world.mass_balances(), "mass bookkeeping broken");
    let f = world.fluid().unwrap();
    assert!(!f.position.is_empty(), "the jet emitted nothing");
    assert!(f.position.iter().chain(&f.velocity).all(|v| v.is_finite()));
    println!(
        "pelton_rotating_runner after {steps} steps (t = {:.3e} s): fluid {}, grains {}",
        world.time(),
        f.position.len(),
        world.grains().map_or(0, |g| g.position.len())
    );
}
