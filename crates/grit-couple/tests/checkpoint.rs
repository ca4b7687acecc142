//! World checkpoints: a run split at T/2 (checkpoint, serialised to text, restored into a fresh
//! World from the scene) ends bit for bit where the straight run ends — every array compared
//! with `to_bits`, ledgers equal. Two cases: a grain-laden jet whose emitter is active across the
//! split (the emitter's layer and random-number counters must carry over), and grains settling on
//! a plate without fluid (grain-grain and grain-wall contact histories must carry over).
//! The reference is the straight run itself (restart = continuation, a conservation of state).

use std::path::Path;

use grit_couple::scene::Scene;
use grit_couple::world::{RestoreError, World, WorldCheckpoint, WorldError};
use grit_dem::solver::ColumnData;

/// A vertical jet (d = 6 mm, V = 4 m/s, 1 % quartz, two-way coupling, wet restitution) onto a
/// steel plate, emitting all run long.
const JET: &str = r#"
Scene(
  name: "checkpoint-jet", end_time: 0.004, gravity: (0, 0, -9.81),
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
  coupling: (mode: TwoWay, wet_restitution: Legendre2006),
  bodies: [ (name: "plate", mesh: Box(min: (-0.009, -0.009, -0.004), max: (0.009, 0.009, 0.0)),
             material: "steel", wear: [Finnie((k: 2.0, psi: 2.0))]) ],
  emitters: [ Jet((origin: (0, 0, 0.003), direction: (0, 0, -1), diameter: 0.006, speed: 4.0,
                   grain_volume_fraction: 0.01, parcel_weight: 1.0)) ],
  output: (every: 1.0e-3, file: "jet.h5"),
)
"#;

/// A 3 x 3 x 3 block of 2-3 mm quartz grains dropped onto a steel plate under a slightly tilted
/// gravity (so contacts also slide and load their tangential springs, friction 0.5), no
/// fluid.
const SETTLE: &str = r#"
Scene(
  name: "checkpoint-settle", end_time: 0.04, gravity: (0.5, 0, -9.8),
  domain: (min: (-0.02, -0.02, -0.005), max: (0.02, 0.02, 0.03)),
  materials: {
    "quartz": Solid(density: 2650, youngs_modulus: 9.4e10, poisson: 0.17),
    "steel": Solid(density: 7850, youngs_modulus: 2.0e11, poisson: 0.3),
  },
  grains: Some((material: "quartz", diameter: Uniform(min: 2.0e-3, max: 3.0e-3),
                contact: Hertz(restitution: 0.5, friction: 0.5))),
  bodies: [ (name: "plate", mesh: Box(min: (-0.015, -0.015, -0.004), max: (0.015, 0.015, 0.0)),
             material: "steel") ],
  emitters: [ Block((min: (-0.005, -0.005, 0.0), max: (0.005, 0.005, 0.009), content: Grains)) ],
  output: (every: 5.0e-3, file: "settle.h5"),
)
"#;

fn here() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Runs `scene` to `t_half` then `t_end` straight, and split at `t_half` through a text
/// round-trip of the checkpoint; returns (checkpoint at t_half, straight end, split end).
fn straight_and_split(
    scene: &Scene,
    t_half: f64,
    t_end: f64,
) -> (WorldCheckpoint, WorldCheckpoint, WorldCheckpoint) {
    let mut straight = World::from_scene(scene, here()).unwrap();
    straight.run_until(t_half, |_, _| {}).unwrap();
    let mid = straight.checkpoint();
    straight.run_until(t_end, |_, _| {}).unwrap();

    let mut first = World::from_scene(scene, here()).unwrap();
    first.run_until(t_half, |_, _| {}).unwrap();
    let text = ron::to_string(&first.checkpoint()).unwrap();
    drop(first);
    let back: WorldCheckpoint = ron::from_str(&text).unwrap();
    assert!(back.bit_equal(&mid), "text round-trip changed bits");
    let mut resumed = World::restore(scene, here(), &back).unwrap();
    let again = resumed.checkpoint();
    assert!(
        again.bit_equal(&mid),
        "restore + checkpoint differs at {:?}",
        again.columns.first_difference(&mid.columns)
    );
    resumed.run_until(t_end, |_, _| {}).unwrap();
    assert_eq!(resumed.time().to_bits(), straight.time().to_bits());
    assert_eq!(resumed.steps(), straight.steps());
    assert_eq!(resumed.fluid_ledger(), straight.fluid_ledger());
    assert_eq!(resumed.grain_ledger(), straight.grain_ledger());
    // Arrays through the public API, bit for bit.
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
    if let (Some(a), Some(b)) = (straight.fluid(), resumed.fluid()) {
        assert_eq!(a.id, b.id);
        let flat = |v: &[glam::DVec3]| v.iter().flat_map(|p| p.to_array()).collect::<Vec<f64>>();
        assert_eq!(bits(&flat(&a.position)), bits(&flat(&b.position)));
        assert_eq!(bits(&flat(&a.velocity)), bits(&flat(&b.velocity)));
        assert_eq!(bits(&a.density), bits(&b.density));
    }
    if let (Some(a), Some(b)) = (straight.grains(), resumed.grains()) {
        assert_eq!(a.id, b.id);
        let flat = |v: &[glam::DVec3]| v.iter().flat_map(|p| p.to_array()).collect::<Vec<f64>>();
        assert_eq!(bits(&flat(&a.position)), bits(&flat(&b.position)));
        assert_eq!(bits(&flat(&a.velocity)), bits(&flat(&b.velocity)));
    }
    for (a, b) in straight.bodies().iter().zip(resumed.bodies()) {
        assert_eq!(a.impacts, b.impacts);
        assert_eq!(a.ledger, b.ledger);
    }
    (mid, straight.checkpoint(), resumed.checkpoint())
}

fn u64_col(cp: &WorldCheckpoint, name: &str) -> Vec<u64> {
    cp.columns.u64(name, None).unwrap()
}

#[test]
fn jet_with_active_emitter_resumes_bit_for_bit() {
    let scene: Scene = ron::from_str(JET).unwrap();
    let (mid, straight, split) = straight_and_split(&scene, 0.002, 0.004);
    // The split falls while the jet emits fluid and grains, with grains in flight.
    let counters = u64_col(&mid, "jets/0/counters");
    assert!(
        counters[0] > 0 && counters[1] > 0,
        "jet counters {counters:?}"
    );
    assert!(!u64_col(&mid, "dem/grains/id").is_empty());
    assert!(u64_col(&straight, "jets/0/counters")[0] > counters[0]);
    assert!(
        split.bit_equal(&straight),
        "first difference: {:?}",
        split.columns.first_difference(&straight.columns)
    );
}

#[test]
fn settling_grains_resume_with_their_contact_histories() {
    let scene: Scene = ron::from_str(SETTLE).unwrap();
    let (mid, straight, split) = straight_and_split(&scene, 0.02, 0.04);
    // Contact histories are live at the split: touching grain pairs and grain-wall contacts.
    let active = u64_col(&mid, "dem/pairs/active");
    assert!(active.contains(&1), "no grain-grain contact");
    let walls = u64_col(&mid, "dem/walls/start");
    assert!(walls.last().copied().unwrap_or(0) > 0, "no wall contact");
    let xi = mid.columns.f64("dem/pairs/state/xi", None).unwrap();
    let wall_xi = mid.columns.f64("dem/walls/state/xi", None).unwrap();
    assert!(
        xi.iter().chain(&wall_xi).any(|x| *x != 0.0),
        "no tangential spring history"
    );
    assert!(
        split.bit_equal(&straight),
        "first difference: {:?}",
        split.columns.first_difference(&straight.columns)
    );
}

#[test]
fn changed_scene_and_other_version_are_refused_a_later_end_time_is_not() {
    let scene: Scene = ron::from_str(SETTLE).unwrap();
    let mut w = World::from_scene(&scene, here()).unwrap();
    w.run_until(0.001, |_, _| {}).unwrap();
    let cp = w.checkpoint();
    // Declared safe: a later end time, another output file, a checkpoint interval.
    let mut later = scene.clone();
    later.end_time = 0.05;
    later.output.file = "other.h5".into();
    later.output.checkpoint_every = Some(0.01);
    let r = World::restore(&later, here(), &cp).unwrap();
    assert_eq!(r.time().to_bits(), w.time().to_bits());
    // A changed physical parameter is refused, naming the line.
    let mut changed = scene.clone();
    changed.gravity.z = -9.81;
    match World::restore(&changed, here(), &cp) {
        Err(WorldError::Restore(RestoreError::SceneChanged { was, now, .. })) => {
            assert!(
                was.trim() == "-9.8," && now.trim() == "-9.81,",
                "{was} / {now}"
            );
        }
        other => panic!("expected SceneChanged, got {:?}", other.map(|_| ())),
    }
    let mut other = cp.clone();
    other.version = "0.0.0-other".into();
    assert!(matches!(
        World::restore(&scene, here(), &other),
        Err(WorldError::Restore(RestoreError::Version { .. }))
    ));
    // A truncated checkpoint names the column.
    let mut cut = cp.clone();
    cut.columns.columns.retain(|c| c.name != "dem/pairs/skin");
    let e = World::restore(&scene, here(), &cut).err().unwrap();
    assert!(e.to_string().contains("dem/pairs/skin"), "{e}");
    // f64 columns are stored as bit patterns in the serialised form.
    let text = ron::to_string(&cp).unwrap();
    let back: WorldCheckpoint = ron::from_str(&text).unwrap();
    assert!(back.bit_equal(&cp));
    assert!(matches!(
        back.columns.columns[0].data,
        ColumnData::F64(ref v) if v[0].to_bits() == w.time().to_bits()
    ));
}
