//! Scene: RON round trip, and one test per validation rule (each broken scene must name the
//! offending field's path).

use std::path::Path;

use glam::DVec3;
use grit_couple::scene::*;

const PLATE: &str = r#"
Scene(
  name: "jet-on-plate", end_time: 0.02, gravity: (0, 0, -9.81),
  domain: (min: (-0.05, -0.05, -0.02), max: (0.05, 0.05, 0.06)),
  materials: {
    "water": Fluid(density: 998.2, viscosity: 1.0e-3),
    "quartz": Solid(density: 2650, youngs_modulus: 9.4e10, poisson: 0.17),
    "steel": Solid(density: 7850, youngs_modulus: 2.0e11, poisson: 0.3, flow_stress: 4.16e8, hardness: 1.8e9),
  },
  fluid: Some((material: "water", spacing: 1.0e-3, kernel: WendlandC2, h_over_dx: 1.3,
               eos: Tait(gamma: 7.0, sound_speed: Auto(mach: 0.1)), viscosity: Artificial(alpha: 0.02),
               diffusion: DeltaSph(0.1))),
  grains: Some((material: "quartz", diameter: Uniform(min: 1.0e-4, max: 5.0e-4),
                contact: Hertz(restitution: 0.5, friction: 0.3))),
  coupling: (mode: OneWay, drag: SchillerNaumannNewton, wet_restitution: Dry),
  bodies: [ (name: "plate", mesh: Box(min: (-0.04, -0.04, -0.01), max: (0.04, 0.04, 0.0)),
             material: "steel", wear: [Finnie((k: 2.0, psi: 2.0)), Dnv((k: 2.0e-9, n: 2.6))]) ],
  emitters: [ Jet((origin: (0, 0, 0.03), direction: (0, 0, -1), diameter: 0.01, speed: 10.0,
                   grain_volume_fraction: 0.0015, parcel_weight: 10.0)) ],
  time_step: Adaptive(cfl: 0.25),
  output: (every: 1.0e-3, file: "plate.h5"),
)
"#;

fn plate() -> Scene {
    ron::from_str(PLATE).expect("the fixture parses")
}

fn here() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Paths of the problems of a scene (empty when it validates).
fn problem_paths(scene: &Scene) -> Vec<String> {
    match scene.validate(here()) {
        Ok(()) => Vec::new(),
        Err(ps) => ps.into_iter().map(|p| p.path).collect(),
    }
}

fn assert_flags(scene: &Scene, path: &str) {
    let paths = problem_paths(scene);
    assert!(
        paths.iter().any(|p| p == path),
        "expected {path} in {paths:?}"
    );
}

#[test]
fn ron_round_trip_is_identical() {
    let scene = plate();
    let text = ron::ser::to_string_pretty(&scene, ron::ser::PrettyConfig::default()).unwrap();
    let back: Scene = ron::from_str(&text).unwrap();
    assert_eq!(scene, back);
    // Optional material strengths are plain numbers in the file.
    assert!(text.contains("flow_stress: 416000000.0"), "{text}");
}

#[test]
fn unknown_fields_are_rejected() {
    let bad = PLATE.replace("end_time: 0.02", "end_time: 0.02, endtime: 1.0");
    assert!(ron::from_str::<Scene>(&bad).is_err());
    let bad = PLATE.replace("h_over_dx: 1.3", "h_over_dx: 1.3, smoothing: 2.0");
    assert!(ron::from_str::<Scene>(&bad).is_err());
}

#[test]
fn the_fixture_is_valid() {
    assert_eq!(problem_paths(&plate()), Vec::<String>::new());
}

#[test]
fn every_problem_is_reported_at_once() {
    let mut s = plate();
    s.end_time = -1.0;
    s.fluid.as_mut().unwrap().material = "oil".into();
    s.grains.as_mut().unwrap().diameter = DiameterDistribution::Uniform {
        min: 0.0,
        max: 1e-4,
    };
    s.bodies[0].material = "water".into();
    let paths = problem_paths(&s);
    for want in [
        "end_time",
        "fluid.material",
        "grains.diameter.min",
        "bodies[0].material",
    ] {
        assert!(
            paths.iter().any(|p| p == want),
            "{want} missing from {paths:?}"
        );
    }
    let msg = s.validate(here()).unwrap_err();
    assert!(
        msg.iter()
            .any(|p| p.message.contains("\"oil\"") && p.hint.contains("water"))
    );
}

#[test]
fn impossible_values_are_flagged() {
    let mut s = plate();
    s.materials.insert(
        "rubber".into(),
        Material::Solid {
            density: 1100.0,
            youngs_modulus: 1e7,
            poisson: 0.5,
            flow_stress: None,
            yield_stress: None,
            hardness: None,
        },
    );
    assert_flags(&s, "materials[\"rubber\"].poisson");
    let mut s = plate();
    s.fluid.as_mut().unwrap().h_over_dx = 5.0;
    assert_flags(&s, "fluid.h_over_dx");
    let mut s = plate();
    s.grains.as_mut().unwrap().contact = ContactChoice::Hertz {
        restitution: 1.5,
        friction: 0.3,
    };
    assert_flags(&s, "grains.contact.restitution");
    let mut s = plate();
    s.domain.max.x = -1.0;
    assert_flags(&s, "domain.max");
    let mut s = plate();
    s.grains.as_mut().unwrap().diameter = DiameterDistribution::Sieve {
        table: vec![(1e-4, 0.0), (5e-5, 1.0)],
    };
    assert_flags(&s, "grains.diameter.table[1]");
    let mut s = plate();
    if let EmitterSpec::Jet(j) = &mut s.emitters[0] {
        j.direction = DVec3::ZERO;
        j.parcel_weight = 0.5;
    }
    assert_flags(&s, "emitters[0].direction");
    assert_flags(&s, "emitters[0].parcel_weight");
    let mut s = plate();
    s.bodies[0].wear[0] =
        grit_wear::WearModel::Finnie(grit_wear::FinnieParams { k: -2.0, psi: 2.0 });
    assert_flags(&s, "bodies[0].wear[0]");
}

#[test]
fn missing_wall_strength_is_flagged() {
    let mut s = plate();
    s.materials.insert(
        "steel".into(),
        Material::Solid {
            density: 7850.0,
            youngs_modulus: 2e11,
            poisson: 0.3,
            flow_stress: None,
            yield_stress: None,
            hardness: None,
        },
    );
    s.bodies[0]
        .wear
        .push(grit_wear::WearModel::Archard(grit_wear::ArchardParams {
            k: 1e-4,
        }));
    assert_flags(&s, "materials[\"steel\"].flow_stress");
    assert_flags(&s, "materials[\"steel\"].hardness");
}

#[test]
fn unavailable_model_choices_are_flagged() {
    let mut s = plate();
    s.fluid.as_mut().unwrap().kernel = KernelChoice::CubicSpline;
    s.coupling.regime = RegimeChoice::Resolved;
    assert_flags(&s, "fluid.kernel");
    // Resolved coupling exists, but not for grains (0.1-0.5 mm) below the spacing (1 mm).
    assert_flags(&s, "coupling.regime");
    s.grains.as_mut().unwrap().diameter = DiameterDistribution::Constant(4.0e-3);
    assert!(problem_paths(&s).iter().all(|p| p != "coupling.regime"));
    // The wet restitution is applied by the world loop (tests/wall_contacts.rs): accepted.
    s.coupling.wet_restitution = WetRestitutionChoice::Legendre2006;
    assert!(
        s.validate(Path::new("."))
            .err()
            .is_none_or(|e| e.iter().all(|p| p.path != "coupling.wet_restitution"))
    );
}

#[test]
fn missing_stl_file_is_flagged() {
    let mut s = plate();
    s.bodies[0].mesh = MeshSpec::Stl {
        file: "no/such/bucket.stl".into(),
        scale: 1e-3,
    };
    assert_flags(&s, "bodies[0].mesh.file");
}

#[test]
fn spacing_larger_than_body_is_flagged() {
    let mut s = plate();
    s.bodies[0].mesh = MeshSpec::Box {
        min: DVec3::new(0.0, 0.0, -0.003),
        max: DVec3::new(0.002, 0.002, 0.0),
    };
    assert_flags(&s, "bodies[0].mesh");
}

#[test]
fn jet_inside_wall_or_outside_domain_is_flagged() {
    let mut s = plate();
    if let EmitterSpec::Jet(j) = &mut s.emitters[0] {
        j.origin = DVec3::new(0.0, 0.0, -0.005);
    }
    let ps = s.validate(here()).unwrap_err();
    assert!(
        ps.iter()
            .any(|p| p.path == "emitters[0].origin" && p.message.contains("\"plate\"")),
        "{ps:?}"
    );
    let mut s = plate();
    if let EmitterSpec::Jet(j) = &mut s.emitters[0] {
        j.origin = DVec3::new(0.0, 0.0, 1.0);
    }
    assert_flags(&s, "emitters[0].origin");
}

#[test]
fn jet_without_fluid_or_grains_is_flagged() {
    let mut s = plate();
    s.grains = None;
    assert_flags(&s, "emitters[0].grain_volume_fraction");
    assert_flags(&s, "bodies[0].wear");
    s.fluid = None;
    assert_flags(&s, "emitters[0]");
}

#[test]
fn fixed_step_above_a_limit_is_flagged() {
    let mut s = plate();
    let d = s.derived();
    let limit = d.smallest_limit().unwrap();
    s.time_step = TimeStepSpec::Fixed(limit.dt * 0.9);
    assert_eq!(problem_paths(&s), Vec::<String>::new());
    s.time_step = TimeStepSpec::Fixed(limit.dt * 1.1);
    let ps = s.validate(here()).unwrap_err();
    assert_eq!(ps.len(), 1, "{ps:?}");
    assert_eq!(ps[0].path, "time_step");
    // With 0.1-0.5 mm quartz grains at 10 m/s, the Hertz contact time binds.
    assert_eq!(limit.kind, grit_couple::derived::DtLimitKind::Contact);
}

#[test]
fn particle_and_memory_limits_are_flagged() {
    let mut s = plate();
    let d = s.derived();
    s.limits.max_particles = d.peak_particles - 1;
    s.limits.max_memory_bytes = d.memory_bytes - 1;
    assert_flags(&s, "limits.max_particles");
    assert_flags(&s, "limits.max_memory_bytes");
}

#[test]
fn derived_numbers_follow_from_the_inputs() {
    let s = plate();
    let d = s.derived();
    // Sound speed = jet speed / Mach = 100 m/s; particle mass rho dx^3.
    assert!((d.sound_speed.unwrap() - 100.0).abs() < 1e-9);
    assert!((d.mach.unwrap() - 0.1).abs() < 1e-12);
    assert!((d.fluid_particle_mass.unwrap() - 998.2e-9).abs() < 1e-18);
    // CFL: 0.25 h / (c + v) with h = 1.3 mm.
    let cfl = d
        .dt_limits
        .iter()
        .find(|l| l.kind == grit_couple::derived::DtLimitKind::Cfl)
        .unwrap();
    assert!((cfl.dt - 0.25 * 1.3e-3 / 110.0).abs() < 1e-15);
    assert_eq!(d.binding, Some(grit_couple::derived::DtLimitKind::Cfl));
    assert!(d.grain_substeps > 1);
    // Emitted fluid: disc particles x layers (0.02 s x 10 m/s / 1 mm = 200 layers).
    let n_disc = grit_couple::emit::disc_packing::disc_particles(0.01, 1e-3).len() as u64;
    assert_eq!(d.fluid_emitted, 200 * n_disc);
    // The 10 mm jet at 1 mm holds five rings of 3 + 9 + 16 + 22 + 28 particles per layer,
    // whose area shares tile the nozzle: the jet carries its nominal flow.
    assert_eq!(n_disc, 78);
    assert_eq!(d.jet_flow.len(), 1);
    assert!((d.jet_flow[0] - 1.0).abs() < 1e-12);
    // Grains: phi A V t / (w <V_g>), <d^3> of U(0.1, 0.5) mm = 1.56e-11 m^3.
    let area = std::f64::consts::PI * 0.25e-4;
    let v_g = std::f64::consts::PI / 6.0 * (5e-4f64.powi(4) - 1e-4f64.powi(4)) / (4.0 * 4e-4);
    let expect = 0.0015 * area * 10.0 * 0.02 / (10.0 * v_g);
    assert!(
        (d.grains_emitted as f64 - expect).abs() <= 1.0,
        "{} vs {expect}",
        d.grains_emitted
    );
}
