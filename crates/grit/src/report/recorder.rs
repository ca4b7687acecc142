//! The bridge from a running [`World`] to a report's [`CaseData`]: call
//! [`CaseRecorder::observe`] after every step (it fits `World::run_until`'s observer) and
//! [`CaseRecorder::case_data`] at the end.
//!
//! It records the per-step series, the fluid force on the worn body averaged over the second
//! half of the run (the jet needs the first part to reach the bucket and fill it), and which
//! grains hit the body (by grain id, weighted by their parcel weight).
//!
//! A resumed run (`grit resume`) rebuilds its recorders with [`CaseRecorder::resumed`]: the
//! series and the force integral are replayed from the file's `/series` rows (the same sums in
//! the same order, so bit for bit), the grains that hit and the real grains emitted come from
//! the checkpoint ([`RecorderState`]); the report of the resumed run then covers the whole run.

use std::collections::BTreeMap;

use glam::DVec3;
use grit_couple::scene::EmitterSpec;
use grit_couple::world::{StepStats, World};

use super::{CaseData, MeshData, ModelWear, ReportError, SeriesPoint, default_smoothing_length};

/// Impacts a smoothing disc holds on average in the maps (relative noise ~ 1/sqrt(25) = 20 %).
pub const IMPACTS_PER_DISC: f64 = 25.0;
/// Relative uncertainty above which the maps hatch a triangle [-].
pub const MAX_RELATIVE_UNCERTAINTY: f64 = 0.3;

/// What a [`CaseRecorder`] knows that the file's `/series` does not: stored with every
/// checkpoint (`/checkpoint/<k>/report/<body index>/`) so a resumed run's report covers the
/// whole run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RecorderState {
    /// Index of the recorded body in `World::bodies()`.
    pub body: usize,
    /// Ids of the grains that hit the body, increasing.
    pub hit_grains: Vec<u64>,
    /// Parcel weight of each grain of `hit_grains` (real grains per simulated grain) [-].
    pub hit_weights: Vec<f64>,
    /// Real grains emitted so far (sum of the parcel weights) [-].
    pub emitted_real: f64,
}

/// Accumulates what a report needs while a world steps.
#[derive(Clone, Debug)]
pub struct CaseRecorder {
    body: usize,
    end_time: f64,
    series: Vec<SeriesPoint>,
    force_sum: DVec3,
    force_time: f64,
    /// Grain id -> parcel weight of the grains that hit the body.
    hit: BTreeMap<u64, f64>,
    /// Real grains emitted so far (sum of the parcel weights).
    emitted_real: f64,
}

impl CaseRecorder {
    /// A recorder for body `body` of a run ending at `end_time` [s].
    pub fn new(body: usize, end_time: f64) -> Self {
        CaseRecorder {
            body,
            end_time,
            series: Vec::new(),
            force_sum: DVec3::ZERO,
            force_time: 0.0,
            hit: BTreeMap::new(),
            emitted_real: 0.0,
        }
    }

    /// A recorder for a run resumed from a checkpoint, ending at `end_time` [s]: `state` as
    /// stored with the checkpoint, `history` the steps before it in order (the series point of
    /// each step and the fluid force on the body [N] in it, from the file's `/series`), replayed
    /// exactly as [`CaseRecorder::observe`] recorded them. The force average then covers the
    /// second half of the WHOLE run to `end_time`, also when the end time was extended.
    /// Fails when the state's grain and weight lists differ in length.
    pub fn resumed(
        state: &RecorderState,
        end_time: f64,
        history: impl IntoIterator<Item = (SeriesPoint, DVec3)>,
    ) -> Result<Self, ReportError> {
        if state.hit_grains.len() != state.hit_weights.len() {
            return Err(ReportError::BadValue {
                field: format!("checkpoint report/{}/hit_weights", state.body),
                value: state.hit_weights.len() as f64,
                allowed: "one weight per grain of hit_grains (the checkpoint is damaged)",
            });
        }
        let mut r = CaseRecorder::new(state.body, end_time);
        r.hit = state
            .hit_grains
            .iter()
            .copied()
            .zip(state.hit_weights.iter().copied())
            .collect();
        r.emitted_real = state.emitted_real;
        for (point, force) in history {
            r.record_step(point, force);
        }
        Ok(r)
    }

    /// The state to store with a checkpoint (see [`RecorderState`]).
    pub fn state(&self) -> RecorderState {
        RecorderState {
            body: self.body,
            hit_grains: self.hit.keys().copied().collect(),
            hit_weights: self.hit.values().copied().collect(),
            emitted_real: self.emitted_real,
        }
    }

    /// The index of the recorded body in `World::bodies()`.
    pub fn body(&self) -> usize {
        self.body
    }

    /// Records one step (call after every step).
    pub fn observe(&mut self, world: &World, s: &StepStats) {
        let point = SeriesPoint {
            time: s.time,
            dt: s.dt,
            fluid_interactions: s.fluid_interactions as u64,
            fluid_grain_interactions: s.fluid_grain_interactions as u64,
            grain_contacts: s.grain_contacts as u64,
            grain_wall_contacts: s.grain_wall_contacts as u64,
            fluid_count: s.fluid_count as u64,
            grain_count: s.grain_count as u64,
        };
        let force = s
            .body_fluid_force
            .get(self.body)
            .copied()
            .unwrap_or(DVec3::ZERO);
        self.record_step(point, force);
        for (b, imp) in world.last_impacts() {
            if *b == self.body {
                self.hit.entry(imp.grain).or_insert(imp.weight);
            }
        }
        // Real grains emitted so far: the newly emitted grains sit at the end of the set.
        if s.grains_emitted > 0 {
            let w = world.parcel_weights();
            let start = w.len().saturating_sub(s.grains_emitted);
            self.emitted_real += w[start..].iter().sum::<f64>();
        }
    }

    /// The series point and the force average of one step (`force` [N] on the body).
    fn record_step(&mut self, point: SeriesPoint, force: DVec3) {
        if point.time > 0.5 * self.end_time {
            self.force_sum += force * point.dt;
            self.force_time += point.dt;
        }
        self.series.push(point);
    }

    /// The recorded series.
    pub fn series(&self) -> &[SeriesPoint] {
        &self.series
    }

    /// The report's input for the world at the end of the run: the body's mesh in its BODY
    /// frame (positions in the summary are body-frame, also for a moving runner), its ledger
    /// (every model), the series, the histogram, the mean force and the hit share. The view
    /// looks along the scene's first jet (along +x without a jet), turned into the body frame
    /// at the end pose, with the body's +y up; the angle label is the jet's world angle.
    pub fn case_data(&self, world: &World, case: &str) -> Result<CaseData, ReportError> {
        let b = world.bodies().get(self.body).ok_or(ReportError::BadValue {
            field: "body".into(),
            value: self.body as f64,
            allowed: "the index of a body of the world",
        })?;
        let ledger = b.ledger.as_ref().ok_or(ReportError::NoModels)?;
        // The body frame: on a moving body (a runner) the wear belongs to the bucket, not to
        // where it happens to be at the end; for a fixed body the two frames coincide.
        let mesh = MeshData {
            vertices: b.body.mesh.vertices().to_vec(),
            triangles: b.body.mesh.triangles().to_vec(),
        };
        let models = ledger
            .model_labels()
            .into_iter()
            .enumerate()
            .map(|(m, label)| ModelWear {
                label,
                volume: ledger.volume(m).map(<[f64]>::to_vec).unwrap_or_default(),
            })
            .collect();
        let impacts = ledger.impacts_per_triangle().to_vec();
        let jet = world.scene().emitters.iter().find_map(|e| match e {
            EmitterSpec::Jet(j) => Some(j.direction),
            EmitterSpec::Block(_) => None,
        });
        let jet_world = jet.unwrap_or(DVec3::X);
        let angle_deg = jet_world.y.atan2(jet_world.x).to_degrees();
        // Seen from the jet in the body frame (at the end pose for a moving body).
        let view_direction = b.body.vector_to_body(jet_world);
        let smoothing_length = default_smoothing_length(&mesh, &impacts, IMPACTS_PER_DISC);
        Ok(CaseData {
            case: case.to_string(),
            angle_deg,
            view_direction,
            view_up: DVec3::Y,
            mesh,
            wall_density: ledger.target().density,
            models,
            impacts,
            smoothing_length,
            max_relative_uncertainty: MAX_RELATIVE_UNCERTAINTY,
            series: self.series.clone(),
            histogram: Some(ledger.histogram().clone()),
            body_force: if self.force_time > 0.0 {
                self.force_sum / self.force_time
            } else {
                b.fluid_force
            },
            grains_emitted: self.emitted_real,
            grains_hit: self.hit.values().sum(),
        })
    }
}
