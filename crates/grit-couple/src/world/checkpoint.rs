//! Checkpoint and restore of a [`World`]: [`World::checkpoint`] captures everything the next step
//! depends on and [`World::restore`] rebuilds a world from its scene and puts that state back,
//! so that stepping on gives bit-identical arrays to the run that wrote the checkpoint.
//!
//! What is saved (as [`StateColumns`], f64 kept as bit patterns): time and step count; the fluid
//! arrays in their in-memory order with ids, `next_id`, the rates of the last evaluation and
//! whether they are valid; each wall set's moving and evaluated arrays (positions, normals,
//! velocities, accelerations, ghost pressure/density/velocity, forces); the grains in memory
//! order with parcel weights, id counter and layout version; the DEM solver's Verlet list with
//! contact histories, wall contact histories and step count ([`grit_dem::DemSolver::save_state`]);
//! each body's pose, velocities, angular momentum, fluid and grain loads, impact and sliding
//! counts; the grain-wall contacts in progress of the wet restitution; each jet's
//! layer and grain counters (its random numbers are counter-based, so the counters are the
//! generator's whole state); the fluid and grain mass ledgers; and each body's wear ledger
//! (typed, in [`WorldCheckpoint::wear`]).
//!
//! Not saved, because every step rebuilds it before use: the SPH cell grids and scratch arrays,
//! the coupling kernel's grid, and the DEM pair-pass scratch. The World never reorders particles
//! in memory, so there is no reorder phase to carry. The impacts of the last step (an output of
//! that step) and the wet rebounds of the last step start empty after a restore.
//!
//! Safety of a resume: the checkpoint holds the crate version and the scene in a normalised text
//! form (its `Debug` text with `end_time`, `output.file` and `output.checkpoint_every` blanked:
//! those may change between the run and its resume); any other difference is refused, naming the
//! first differing line.

use std::path::Path;

use glam::{DQuat, DVec3};
use grit_dem::solver::{StateColumns, StateError};
use grit_mesh::Motion;
use grit_sph::Fluid;
use grit_wear::WearLedger;
use serde::{Deserialize, Serialize};

use super::{World, WorldError};
use crate::emit::jet::JetState;
use crate::emit::mass_ledger::MassLedger;
use crate::scene::Scene;

/// Version of the checkpoint layout; bumped whenever a column is added, renamed or re-encoded.
pub const CHECKPOINT_FORMAT: u64 = 1;

/// The version of grit a checkpoint is written by (the workspace version).
pub const GRIT_VERSION: &str = env!("CARGO_PKG_VERSION");

/// Everything a [`World`] needs to continue bit for bit (see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorldCheckpoint {
    /// [`CHECKPOINT_FORMAT`] of the writer.
    pub format: u64,
    /// [`GRIT_VERSION`] of the writer.
    pub version: String,
    /// The scene in normalised text form (see [`scene_fingerprint`]).
    pub scene: String,
    /// The state arrays.
    pub columns: StateColumns,
    /// Each body's wear ledger (`None` for bodies without wear models), in scene order.
    pub wear: Vec<Option<WearLedger>>,
}

impl WorldCheckpoint {
    /// Simulated time of the checkpoint [s].
    pub fn time(&self) -> Result<f64, StateError> {
        self.columns.scalar_f64("time")
    }

    /// Steps taken when the checkpoint was written.
    pub fn steps(&self) -> Result<u64, StateError> {
        self.columns.scalar_u64("steps")
    }

    /// Whether both checkpoints hold the same bits (columns bitwise, ledgers equal).
    pub fn bit_equal(&self, other: &WorldCheckpoint) -> bool {
        self.format == other.format
            && self.version == other.version
            && self.scene == other.scene
            && self.columns.bit_equal(&other.columns)
            && self.wear == other.wear
    }
}

/// Why a checkpoint cannot be restored.
#[derive(Debug, Clone, PartialEq)]
pub enum RestoreError {
    /// The checkpoint layout is `found`, this grit reads `expected`: resume with the grit version
    /// that wrote it (see `version`), or start the run again.
    Format {
        /// Format of the checkpoint.
        found: u64,
        /// Format this build reads.
        expected: u64,
        /// grit version that wrote it.
        version: String,
    },
    /// Written by grit `found`, this is grit `expected`: resume with grit `found` (results are
    /// bit-identical only within one version), or start the run again.
    Version {
        /// Writer's version.
        found: String,
        /// This version.
        expected: String,
    },
    /// The scene differs from the one the run was started with, first at `line` of the
    /// normalised scene text: undo the change, or start a new run with the changed scene. Only
    /// `end_time`, `output.file` and `output.checkpoint_every` may change on resume.
    SceneChanged {
        /// 1-based line of the normalised scene text.
        line: usize,
        /// That line in the checkpoint's scene.
        was: String,
        /// That line in the scene given now.
        now: String,
    },
    /// An array of the checkpoint does not fit the world the scene builds (`what`): the
    /// checkpoint is corrupt or from another scene; start the run again.
    Shape {
        /// The array and the mismatch.
        what: String,
    },
    /// A column is missing, mistyped or out of range.
    Column(StateError),
    /// A wear ledger does not fit its body: the checkpoint is corrupt.
    Wear {
        /// Body name.
        body: String,
        /// What is wrong.
        message: String,
    },
}

impl std::fmt::Display for RestoreError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RestoreError::Format {
                found,
                expected,
                version,
            } => write!(
                f,
                "checkpoint format {found} (grit {version}) cannot be read by this grit \
                 (format {expected}): resume with grit {version}, or start the run again"
            ),
            RestoreError::Version { found, expected } => write!(
                f,
                "checkpoint written by grit {found}, this is grit {expected}: resume with grit \
                 {found} (bit-identical results need the same version), or start the run again"
            ),
            RestoreError::SceneChanged { line, was, now } => write!(
                f,
                "the scene changed since the checkpoint (normalised scene line {line}: was \
                 `{}`, now `{}`); only end_time, output.file and output.checkpoint_every may \
                 change on resume: undo the change, or start a new run",
                was.trim(),
                now.trim()
            ),
            RestoreError::Shape { what } => write!(
                f,
                "checkpoint does not fit the scene's world ({what}): start the run again"
            ),
            RestoreError::Column(e) => write!(f, "{e}"),
            RestoreError::Wear { body, message } => {
                write!(f, "checkpoint wear ledger of body \"{body}\": {message}")
            }
        }
    }
}

impl std::error::Error for RestoreError {}

impl From<StateError> for RestoreError {
    fn from(e: StateError) -> Self {
        RestoreError::Column(e)
    }
}

/// The scene's normalised text: its pretty `Debug` form with the fields that may change on
/// resume (`end_time`, `output.file`, `output.checkpoint_every`) blanked.
pub fn scene_fingerprint(scene: &Scene) -> String {
    let mut s = scene.clone();
    s.end_time = 0.0;
    s.output.file = String::new();
    s.output.checkpoint_every = None;
    format!("{s:#?}")
}

/// An i128 as two u64 words (low, high).
fn i128_words(v: i128) -> [u64; 2] {
    let u = v as u128;
    [u as u64, (u >> 64) as u64]
}

fn words_i128(w: &[u64]) -> i128 {
    ((u128::from(w[1]) << 64) | u128::from(w[0])) as i128
}

fn put_ledger(c: &mut StateColumns, name: &str, l: &MassLedger) {
    let [el, eh] = i128_words(l.emitted_quanta);
    let [rl, rh] = i128_words(l.removed_quanta);
    c.put_u64(name, vec![l.emitted_count, el, eh, l.removed_count, rl, rh]);
}

fn take_ledger(c: &StateColumns, name: &str) -> Result<MassLedger, StateError> {
    let v = c.u64(name, Some(6))?;
    Ok(MassLedger {
        emitted_count: v[0],
        emitted_quanta: words_i128(&v[1..3]),
        removed_count: v[3],
        removed_quanta: words_i128(&v[4..6]),
    })
}

fn shape(what: String) -> WorldError {
    WorldError::Restore(RestoreError::Shape { what })
}

fn col(e: StateError) -> WorldError {
    WorldError::Restore(RestoreError::Column(e))
}

impl World {
    /// The state after the last step (see the module docs), to be restored with
    /// [`World::restore`].
    pub fn checkpoint(&self) -> WorldCheckpoint {
        let mut c = StateColumns::new();
        c.put_f64("time", vec![self.time]);
        c.put_u64("steps", vec![self.steps]);
        if let Some(s) = &self.sph {
            let f = &s.fluid;
            c.put_u64("fluid/id", f.id.clone());
            c.put_vec3("fluid/position", &f.position);
            c.put_vec3("fluid/velocity", &f.velocity);
            c.put_f64("fluid/density", f.density.clone());
            c.put_f64("fluid/mass", f.mass.clone());
            c.put_f64("fluid/pressure", f.pressure.clone());
            c.put_f64("fluid/energy", f.energy.clone());
            c.put_u64(
                "fluid/phase",
                f.phase.iter().map(|p| u64::from(*p)).collect(),
            );
            c.put_vec3("fluid/acceleration", &f.acceleration);
            c.put_f64("fluid/density_rate", f.density_rate.clone());
            c.put_f64("fluid/energy_rate", f.energy_rate.clone());
            c.put_bool("fluid/rates_valid", &[f.rates_valid]);
            c.put_f64("fluid/time", vec![f.time]);
            c.put_u64("fluid/next_id", vec![f.next_id]);
            for (k, w) in s.walls.iter().enumerate() {
                let p = format!("walls/{k}");
                c.put_vec3(format!("{p}/position"), &w.position);
                c.put_vec3(format!("{p}/normal"), &w.normal);
                c.put_vec3(format!("{p}/velocity"), &w.velocity);
                c.put_vec3(format!("{p}/acceleration"), &w.acceleration);
                c.put_f64(format!("{p}/pressure"), w.pressure.clone());
                c.put_f64(format!("{p}/density"), w.density.clone());
                c.put_vec3(format!("{p}/ghost_velocity"), &w.ghost_velocity);
                c.put_u64(
                    format!("{p}/ghost_phase"),
                    w.ghost_phase.iter().map(|v| u64::from(*v)).collect(),
                );
                c.put_vec3(format!("{p}/particle_force"), &w.particle_force);
                c.put_vec3(format!("{p}/triangle_force"), &w.triangle_force);
            }
        }
        if let Some(d) = &self.dem {
            c.put_all("dem", d.solver.save_state(&d.grains));
            c.put_f64("dem/weight", d.weight.clone());
        }
        for (k, b) in self.bodies.iter().enumerate() {
            let p = format!("bodies/{k}");
            let q = b.body.pose.rotation;
            c.put_vec3(format!("{p}/position"), &[b.body.pose.position]);
            c.put_f64(format!("{p}/rotation"), vec![q.x, q.y, q.z, q.w]);
            c.put_vec3(format!("{p}/velocity"), &[b.body.velocity]);
            c.put_vec3(format!("{p}/angular_velocity"), &[b.body.angular_velocity]);
            c.put_vec3(
                format!("{p}/angular_momentum"),
                &[b.body.angular_momentum()],
            );
            c.put_vec3(format!("{p}/fluid_force"), &[b.fluid_force]);
            c.put_vec3(format!("{p}/triangle_fluid_force"), &b.triangle_fluid_force);
            c.put_vec3(format!("{p}/grain_force"), &[b.grain_force]);
            c.put_vec3(format!("{p}/grain_torque"), &[b.grain_torque]);
            c.put_u64(format!("{p}/impacts"), vec![b.impacts]);
            c.put_u64(format!("{p}/sliding_records"), vec![b.sliding_records]);
        }
        for (k, j) in self.jets.iter().enumerate() {
            let st = j.state();
            let p = format!("jets/{k}");
            c.put_u64(format!("{p}/counters"), vec![st.layers, st.grains]);
            c.put_f64(format!("{p}/grain_volume"), vec![st.grain_volume]);
            let pts: Vec<DVec3> = st.recent.iter().map(|r| r.0).collect();
            c.put_vec3(format!("{p}/recent_position"), &pts);
            c.put_f64(
                format!("{p}/recent_radius"),
                st.recent.iter().map(|r| r.1).collect(),
            );
        }
        // Grain-wall contacts in progress (wet restitution), in key order.
        c.put_u64(
            "wet_onsets/grain",
            self.wet_onsets.keys().map(|k| k.0).collect(),
        );
        c.put_u64(
            "wet_onsets/body",
            self.wet_onsets.keys().map(|k| k.1 as u64).collect(),
        );
        c.put_f64(
            "wet_onsets/approach_speed",
            self.wet_onsets.values().map(|o| o.approach_speed).collect(),
        );
        c.put_bool(
            "wet_onsets/wet",
            &self.wet_onsets.values().map(|o| o.wet).collect::<Vec<_>>(),
        );
        put_ledger(&mut c, "ledger/fluid", &self.fluid_ledger);
        put_ledger(&mut c, "ledger/grains", &self.grain_ledger);
        WorldCheckpoint {
            format: CHECKPOINT_FORMAT,
            version: GRIT_VERSION.to_string(),
            scene: scene_fingerprint(&self.scene),
            columns: c,
            wear: self.bodies.iter().map(|b| b.ledger.clone()).collect(),
        }
    }

    /// Builds the world of `scene` (paths relative to `base_dir`) and puts the state of
    /// `checkpoint` into it. Refuses a checkpoint of another format or grit version, or of a
    /// scene that differs other than in its end time, output file or checkpoint interval
    /// ([`WorldError::Restore`]).
    pub fn restore(
        scene: &Scene,
        base_dir: &Path,
        checkpoint: &WorldCheckpoint,
    ) -> Result<World, WorldError> {
        if checkpoint.format != CHECKPOINT_FORMAT {
            return Err(WorldError::Restore(RestoreError::Format {
                found: checkpoint.format,
                expected: CHECKPOINT_FORMAT,
                version: checkpoint.version.clone(),
            }));
        }
        if checkpoint.version != GRIT_VERSION {
            return Err(WorldError::Restore(RestoreError::Version {
                found: checkpoint.version.clone(),
                expected: GRIT_VERSION.to_string(),
            }));
        }
        let now = scene_fingerprint(scene);
        if now != checkpoint.scene {
            let mut was_lines = checkpoint.scene.lines();
            let mut now_lines = now.lines();
            let mut line = 0;
            let (was, now) = loop {
                line += 1;
                match (was_lines.next(), now_lines.next()) {
                    (Some(a), Some(b)) if a == b => continue,
                    (a, b) => {
                        break (
                            a.unwrap_or("(end)").to_string(),
                            b.unwrap_or("(end)").to_string(),
                        );
                    }
                }
            };
            return Err(WorldError::Restore(RestoreError::SceneChanged {
                line,
                was,
                now,
            }));
        }
        let mut world = World::from_scene(scene, base_dir)?;
        world.put_state(checkpoint)?;
        Ok(world)
    }

    /// One step towards `time` [s] (capped there and at the scene's end time), or `None` when
    /// the world is already there (within the relative 1e-12 of [`World::run_until`]).
    /// Repeated calls take exactly the steps `run_until(time)` takes, so a runner can stop
    /// between any two of them (on an interrupt) and write a checkpoint from which the resumed
    /// run continues bit for bit.
    pub fn step_to(&mut self, time: f64) -> Result<Option<super::StepStats>, WorldError> {
        let stop = time.min(self.scene.end_time);
        if self.time < stop * (1.0 - 1e-12) {
            let remaining = stop - self.time;
            self.step_capped(remaining).map(Some)
        } else {
            Ok(None)
        }
    }

    /// Overwrites this freshly built world's state with the checkpoint's.
    fn put_state(&mut self, cp: &WorldCheckpoint) -> Result<(), WorldError> {
        let c = &cp.columns;
        let time = c.scalar_f64("time").map_err(col)?;
        let steps = c.scalar_u64("steps").map_err(col)?;
        if let Some(s) = &mut self.sph {
            let id = c.u64("fluid/id", None).map_err(col)?;
            let n = Some(id.len());
            let fluid = Fluid {
                position: c.vec3("fluid/position", n).map_err(col)?,
                velocity: c.vec3("fluid/velocity", n).map_err(col)?,
                density: c.f64("fluid/density", n).map_err(col)?,
                mass: c.f64("fluid/mass", n).map_err(col)?,
                pressure: c.f64("fluid/pressure", n).map_err(col)?,
                energy: c.f64("fluid/energy", n).map_err(col)?,
                phase: c.narrow::<u8>("fluid/phase", n).map_err(col)?,
                acceleration: c.vec3("fluid/acceleration", n).map_err(col)?,
                density_rate: c.f64("fluid/density_rate", n).map_err(col)?,
                energy_rate: c.f64("fluid/energy_rate", n).map_err(col)?,
                rates_valid: c.bools("fluid/rates_valid", Some(1)).map_err(col)?[0],
                time: c.scalar_f64("fluid/time").map_err(col)?,
                next_id: c.scalar_u64("fluid/next_id").map_err(col)?,
                id,
            };
            fluid.validate().map_err(|e| shape(format!("fluid: {e}")))?;
            s.fluid = fluid;
            for (k, w) in s.walls.iter_mut().enumerate() {
                let p = format!("walls/{k}");
                let n = Some(w.len());
                let nt = Some(w.triangle_force.len());
                w.position = c.vec3(&format!("{p}/position"), n).map_err(col)?;
                w.normal = c.vec3(&format!("{p}/normal"), n).map_err(col)?;
                w.velocity = c.vec3(&format!("{p}/velocity"), n).map_err(col)?;
                w.acceleration = c.vec3(&format!("{p}/acceleration"), n).map_err(col)?;
                w.pressure = c
                    .f64(&format!("{p}/pressure"), Some(w.pressure.len()))
                    .map_err(col)?;
                w.density = c
                    .f64(&format!("{p}/density"), Some(w.density.len()))
                    .map_err(col)?;
                w.ghost_velocity = c
                    .vec3(&format!("{p}/ghost_velocity"), Some(w.ghost_velocity.len()))
                    .map_err(col)?;
                w.ghost_phase = c
                    .narrow::<u8>(&format!("{p}/ghost_phase"), Some(w.ghost_phase.len()))
                    .map_err(col)?;
                w.particle_force = c
                    .vec3(&format!("{p}/particle_force"), Some(w.particle_force.len()))
                    .map_err(col)?;
                w.triangle_force = c.vec3(&format!("{p}/triangle_force"), nt).map_err(col)?;
            }
            if c.has(&format!("walls/{}/position", s.walls.len())) {
                return Err(shape(format!(
                    "more wall sets in the checkpoint than the scene's {}",
                    s.walls.len()
                )));
            }
        } else if c.has("fluid/id") {
            return Err(shape("fluid in the checkpoint, none in the scene".into()));
        }
        if let Some(d) = &mut self.dem {
            let dem = c.under("dem");
            d.solver
                .restore_state(&mut d.grains, &dem)
                .map_err(|e| col(prefixed("dem", e)))?;
            d.weight = c.f64("dem/weight", Some(d.grains.len())).map_err(col)?;
        } else if c.has("dem/grains/id") {
            return Err(shape("grains in the checkpoint, none in the scene".into()));
        }
        if cp.wear.len() != self.bodies.len() {
            return Err(shape(format!(
                "{} wear ledgers for {} bodies",
                cp.wear.len(),
                self.bodies.len()
            )));
        }
        for (k, b) in self.bodies.iter_mut().enumerate() {
            let p = format!("bodies/{k}");
            let one = |name: &str| -> Result<DVec3, WorldError> {
                Ok(c.vec3(&format!("{p}/{name}"), Some(1)).map_err(col)?[0])
            };
            let r = c.f64(&format!("{p}/rotation"), Some(4)).map_err(col)?;
            b.body.pose.position = one("position")?;
            b.body.pose.rotation = DQuat::from_xyzw(r[0], r[1], r[2], r[3]);
            let (v, w) = (one("velocity")?, one("angular_velocity")?);
            b.body.velocity = v;
            b.body.angular_velocity = w;
            if matches!(b.body.motion, Motion::Free { .. }) {
                // grit-mesh offers no setter for the angular momentum: it is recomputed from
                // the angular velocity (equal to round-off, not always to the bit).
                b.body = b.body.clone().with_free_velocity(v, w);
                if b.body.angular_momentum().to_array().map(f64::to_bits)
                    != one("angular_momentum")?.to_array().map(f64::to_bits)
                {
                    tracing::warn!(
                        body = %b.name,
                        "free body's angular momentum restored to round-off, not bit for bit"
                    );
                }
            }
            b.fluid_force = one("fluid_force")?;
            b.triangle_fluid_force = c
                .vec3(
                    &format!("{p}/triangle_fluid_force"),
                    Some(b.triangle_fluid_force.len()),
                )
                .map_err(col)?;
            b.grain_force = one("grain_force")?;
            b.grain_torque = one("grain_torque")?;
            b.impacts = c.scalar_u64(&format!("{p}/impacts")).map_err(col)?;
            b.sliding_records = c.scalar_u64(&format!("{p}/sliding_records")).map_err(col)?;
            match (&mut b.ledger, &cp.wear[k]) {
                (Some(l), Some(saved)) => {
                    if l.triangles() != saved.triangles() || l.models() != saved.models() {
                        return Err(WorldError::Restore(RestoreError::Wear {
                            body: b.name.clone(),
                            message: "triangle count or wear models differ".into(),
                        }));
                    }
                    *l = saved.clone();
                }
                (None, None) => {}
                _ => {
                    return Err(WorldError::Restore(RestoreError::Wear {
                        body: b.name.clone(),
                        message: "wear models present in only one of scene and checkpoint".into(),
                    }));
                }
            }
        }
        for (k, j) in self.jets.iter_mut().enumerate() {
            let p = format!("jets/{k}");
            let counters = c.u64(&format!("{p}/counters"), Some(2)).map_err(col)?;
            let pts = c.vec3(&format!("{p}/recent_position"), None).map_err(col)?;
            let radii = c
                .f64(&format!("{p}/recent_radius"), Some(pts.len()))
                .map_err(col)?;
            j.restore(JetState {
                layers: counters[0],
                grains: counters[1],
                grain_volume: c.scalar_f64(&format!("{p}/grain_volume")).map_err(col)?,
                recent: pts.into_iter().zip(radii).collect(),
            });
        }
        let grain = c.u64("wet_onsets/grain", None).map_err(col)?;
        let n = Some(grain.len());
        let body = c.u64("wet_onsets/body", n).map_err(col)?;
        let speed = c.f64("wet_onsets/approach_speed", n).map_err(col)?;
        let wet = c.bools("wet_onsets/wet", n).map_err(col)?;
        self.wet_onsets.clear();
        for k in 0..grain.len() {
            if body[k] as usize >= self.bodies.len() {
                return Err(col(StateError::Value {
                    name: "wet_onsets/body".into(),
                    index: k,
                    value: body[k],
                }));
            }
            self.wet_onsets.insert(
                (grain[k], body[k] as usize),
                super::WetOnset {
                    approach_speed: speed[k],
                    wet: wet[k],
                },
            );
        }
        self.fluid_ledger = take_ledger(c, "ledger/fluid").map_err(col)?;
        self.grain_ledger = take_ledger(c, "ledger/grains").map_err(col)?;
        self.time = time;
        self.steps = steps;
        self.impacts.clear();
        self.wet_rebounds.clear();
        Ok(())
    }
}

/// Puts `prefix/` in front of the column named by a state error.
fn prefixed(prefix: &str, e: StateError) -> StateError {
    let p = |name: String| format!("{prefix}/{name}");
    match e {
        StateError::Missing { name } => StateError::Missing { name: p(name) },
        StateError::WrongType { name, expected } => StateError::WrongType {
            name: p(name),
            expected,
        },
        StateError::Length {
            name,
            expected,
            found,
        } => StateError::Length {
            name: p(name),
            expected,
            found,
        },
        StateError::Value { name, index, value } => StateError::Value {
            name: p(name),
            index,
            value,
        },
    }
}
