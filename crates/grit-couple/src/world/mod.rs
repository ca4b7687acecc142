//! The world: every particle set, body and ledger a scene declares, and the time loop that
//! steps them together (the design's "Stepping"):
//! fluid-grain coupling forces -> fluid step (density rate, forces, wall forces per triangle)
//! -> grain step (grit-dem sub-steps the grains that touch walls; contact onsets become
//! grit-wear impacts in each body's ledger) -> bodies advanced from their fluid forces ->
//! emit / remove particles -> statistics.
//!
//! The World holds the sets; the solvers hold settings and scratch. Every scatter is summed in
//! a fixed order (triangle forces in triangle order, grain reactions sorted by (fluid, grain)),
//! so results do not depend on the thread count.

mod build;
mod checkpoint;
mod error;
mod stats;

use std::collections::BTreeMap;
use std::time::Instant;

use glam::DVec3;
use grit_dem::{DemSolver, Grains, WallEventKind, WallRef};
use grit_kernels::{CellGrid, GridSpec, Kernel, WendlandC2};
use grit_mesh::{Body, Motion};
use grit_sph::{Fluid, SphSolver, WallSet};
use grit_wear::{Impact, Sliding, WearLedger};
use rayon::prelude::*;

pub use checkpoint::{
    CHECKPOINT_FORMAT, GRIT_VERSION, RestoreError, WorldCheckpoint, scene_fingerprint,
};
pub use error::WorldError;
pub use stats::StepStats;

use crate::coupling::drag::drag_force;
use crate::coupling::fluid_forces::{FluidSample, ForceModel, grain_response};
use crate::coupling::interpolation::{
    FluidView, KernelNeighbour, gather_reactions, sample_fluid, spread_reaction,
};
use crate::coupling::regime::{UNRESOLVED_MIN_H_OVER_D, is_resolved};
use crate::coupling::resolved::PenaltyContact;
use crate::coupling::wet_restitution::{impact_stokes, legendre_2006};
use crate::derived::DerivedNumbers;
use crate::emit::jet::JetEmitter;
use crate::emit::mass_ledger::{MassLedger, quanta};
use crate::emit::particles::{FluidParticles, GrainParticles};
use crate::scene::{CouplingMode, Scene, TimeStepSpec, WetRestitutionChoice};

/// Kernel sum below which a grain counts as out of the fluid (in air) and feels no fluid force.
pub const MIN_FLUID_FRACTION: f64 = 0.1;

/// Most grain sub-steps per fluid step for grain-grain contacts.
pub const MAX_GRAIN_SUBSTEPS: usize = 100_000;

struct SphPart {
    solver: SphSolver,
    fluid: Fluid,
    walls: Vec<WallSet>,
    viscosity: f64,
    rest_density: f64,
}

struct DemPart {
    solver: DemSolver,
    grains: Grains,
    /// Parcel weight of each grain, aligned with `grains`.
    weight: Vec<f64>,
    density: f64,
    /// DEM material index of each body's surface.
    wall_material: Vec<u16>,
}

/// One body with its ledger and the forces on it.
pub struct BodyState {
    /// Body name (the scene's).
    pub name: String,
    /// The rigid body and its mesh (grit-mesh).
    pub body: Body,
    /// Wear per model and triangle, if the body has wear models.
    pub ledger: Option<WearLedger>,
    /// Fluid force on the body in the last step [N].
    pub fluid_force: DVec3,
    /// Fluid force per triangle in the last step [N], indexed by triangle id.
    pub triangle_fluid_force: Vec<DVec3>,
    /// Grain contact force on the body, time-averaged over the last step [N] (grit-dem's wall
    /// load, times the grains' mean parcel weight: exact when every parcel has the same weight).
    pub grain_force: DVec3,
    /// Grain contact torque on the body about its reference point (centre of mass of a closed
    /// mesh), time-averaged over the last step [N m], weighted like `grain_force`.
    pub grain_torque: DVec3,
    /// Impacts recorded on this body so far.
    pub impacts: u64,
    /// Sliding records (one per grain-wall contact and grain step) fed to the ledger so far.
    pub sliding_records: u64,
}

/// One grain-wall rebound the wet restitution acted on (scene `coupling.wet_restitution`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WetRebound {
    /// Body index (scene order).
    pub body: usize,
    /// Stable grain id.
    pub grain: u64,
    /// Normal approach speed at contact onset [m/s].
    pub approach_speed: f64,
    /// Impact Stokes number rho_p d V / (9 mu) at onset [-].
    pub stokes: f64,
    /// e_wet / e_dry applied to the normal rebound velocity [-].
    pub factor: f64,
}

/// A grain-wall contact in progress, as seen at its onset (for the wet restitution).
#[derive(Debug, Clone, Copy, PartialEq)]
struct WetOnset {
    approach_speed: f64,
    wet: bool,
}

/// A running simulation.
pub struct World {
    scene: Scene,
    time: f64,
    steps: u64,
    derived: DerivedNumbers,
    sph: Option<SphPart>,
    dem: Option<DemPart>,
    bodies: Vec<BodyState>,
    jets: Vec<JetEmitter>,
    fluid_ledger: MassLedger,
    grain_ledger: MassLedger,
    force_model: ForceModel,
    impacts: Vec<(usize, Impact)>,
    /// Grain-wall contacts in progress keyed by (grain id, body): their onset (wet restitution).
    wet_onsets: BTreeMap<(u64, usize), WetOnset>,
    /// Rebounds the wet restitution acted on in the last step.
    wet_rebounds: Vec<WetRebound>,
    /// Fluid force on every grain in the last step [N] (empty before the first step).
    grain_fluid_force: Vec<DVec3>,
}

/// What the coupling pass hands to the rest of the step.
struct CouplingOut {
    /// Fluid force on every grain [N] (added mass folded in), if grains and fluid exist.
    grain_force: Option<Vec<DVec3>>,
    /// Reaction per fluid particle as an acceleration [m/s^2] (two-way, or resolved grains).
    fluid_extra: Option<Vec<DVec3>>,
    /// Grain-fluid kernel pairs.
    pairs: usize,
    /// Whether each grain is inside the fluid (kernel sum at least [`MIN_FLUID_FRACTION`]).
    wet: Vec<bool>,
}

impl World {
    /// The scene the world was built from.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Simulated time [s].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The scene's derived numbers.
    pub fn derived(&self) -> &DerivedNumbers {
        &self.derived
    }

    /// The fluid particles, if the scene has a fluid.
    pub fn fluid(&self) -> Option<&Fluid> {
        self.sph.as_ref().map(|s| &s.fluid)
    }

    /// The grains, if the scene has grains.
    pub fn grains(&self) -> Option<&Grains> {
        self.dem.as_ref().map(|d| &d.grains)
    }

    /// Parcel weight of each grain (aligned with [`World::grains`]).
    pub fn parcel_weights(&self) -> &[f64] {
        self.dem.as_ref().map_or(&[], |d| d.weight.as_slice())
    }

    /// The bodies, in the scene's order.
    pub fn bodies(&self) -> &[BodyState] {
        &self.bodies
    }

    /// The jet emitters, in the scene's order.
    pub fn jets(&self) -> &[JetEmitter] {
        &self.jets
    }

    /// Impacts of the last step, as (body index, impact).
    pub fn last_impacts(&self) -> &[(usize, Impact)] {
        &self.impacts
    }

    /// Grain-wall rebounds of the last step whose normal rebound velocity the wet restitution
    /// scaled (empty unless the scene asks for `Legendre2006`).
    pub fn last_wet_rebounds(&self) -> &[WetRebound] {
        &self.wet_rebounds
    }

    /// Fluid force on every grain in the last step [N], aligned with [`World::grains`] as they
    /// were during that step: drag, pressure gradient and added mass for unresolved grains, the
    /// summed penalty contact for resolved ones (gravity not included). Empty before the first
    /// step and after a restore (it is an output of the step, not state).
    pub fn last_grain_fluid_forces(&self) -> &[DVec3] {
        &self.grain_fluid_force
    }

    /// Whether each grain is coupled resolved (penalty contact, [`crate::coupling::resolved`])
    /// rather than unresolved; aligned with [`World::grains`]. All false without fluid.
    pub fn resolved_grains(&self) -> Vec<bool> {
        let (Some(f), Some(d)) = (&self.scene.fluid, &self.dem) else {
            return vec![false; self.dem.as_ref().map_or(0, |d| d.grains.len())];
        };
        let (dx, h) = (f.spacing, f.smoothing_length());
        d.grains
            .radius
            .iter()
            .map(|r| is_resolved(self.scene.coupling.regime, 2.0 * r, dx, h))
            .collect()
    }

    /// Fluid mass bookkeeping (emitted, removed).
    pub fn fluid_ledger(&self) -> &MassLedger {
        &self.fluid_ledger
    }

    /// Grain mass bookkeeping (emitted, removed; parcel mass = real mass x weight).
    pub fn grain_ledger(&self) -> &MassLedger {
        &self.grain_ledger
    }

    /// Whether emitted = present + removed holds exactly for fluid and grains.
    pub fn mass_balances(&self) -> bool {
        let fluid_ok = match &self.sph {
            Some(s) => self.fluid_ledger.balances(s.fluid.mass.iter().copied()),
            None => self.fluid_ledger.emitted_count == 0,
        };
        let grains_ok = match &self.dem {
            Some(d) => self
                .grain_ledger
                .balances((0..d.grains.len()).map(|i| d.grains.mass[i] * d.weight[i])),
            None => self.grain_ledger.emitted_count == 0,
        };
        fluid_ok && grains_ok
    }

    /// Moves newly emitted particles into the solver sets.
    fn absorb(&mut self, fluid: FluidParticles, grains: GrainParticles) -> Result<(), WorldError> {
        if let Some(s) = &mut self.sph
            && !fluid.is_empty()
        {
            for i in 0..fluid.len() {
                s.fluid.push(
                    fluid.position[i],
                    fluid.velocity[i],
                    fluid.density[i],
                    fluid.mass[i],
                    0,
                );
                let last = s.fluid.len() - 1;
                s.fluid.pressure[last] = fluid.pressure[i];
            }
            s.fluid.rates_valid = false;
        }
        if let Some(d) = &mut self.dem {
            for i in 0..grains.len() {
                d.grains
                    .push(
                        grains.position[i],
                        grains.velocity[i],
                        grains.radius[i],
                        grains.mass[i],
                        0,
                    )
                    .map_err(|e| WorldError::Dem(e.to_string()))?;
                d.weight.push(grains.parcel_weight[i]);
            }
        }
        Ok(())
    }

    /// Advances by one step.
    pub fn step(&mut self) -> Result<StepStats, WorldError> {
        let _span = tracing::info_span!("step", n = self.steps + 1).entered();
        let mut stats = StepStats {
            step: self.steps + 1,
            ..Default::default()
        };
        let t_start = Instant::now();

        // Step size.
        let remaining = self.scene.end_time - self.time;
        let (mut dt, mut limit) = match self.scene.time_step {
            TimeStepSpec::Fixed(dt) => (dt, "fixed"),
            TimeStepSpec::Adaptive { .. } => self.adaptive_dt()?,
        };
        if remaining > 0.0 && remaining < dt {
            dt = remaining;
            limit = "end";
        }
        stats.dt = dt;
        stats.limit = limit;

        // Coupling forces (grains from fluid; reactions back to fluid when two-way).
        let span = tracing::info_span!("coupling").entered();
        let CouplingOut {
            grain_force,
            fluid_extra,
            pairs,
            wet,
        } = self.coupling_forces();
        stats.fluid_grain_interactions = pairs;
        self.grain_fluid_force = grain_force.clone().unwrap_or_default();
        drop(span);
        // The grains' reaction adds to the fluid's acceleration: the adaptive step must also
        // respect grit-sph's force limit with it (dense two-way loading).
        if let (TimeStepSpec::Adaptive { .. }, Some(extra), Some(s)) =
            (self.scene.time_step, fluid_extra.as_deref(), &self.sph)
            && s.fluid.rates_valid
        {
            let (with_extra, _) = s.solver.limits(&s.fluid, Some(extra)).min();
            if with_extra.is_finite() && with_extra > 0.0 && with_extra < dt {
                dt = with_extra;
                limit = "force";
                stats.dt = dt;
                stats.limit = limit;
            }
        }
        let t_coupled = Instant::now();

        // Fluid.
        if let Some(s) = &mut self.sph {
            let _span = tracing::info_span!("fluid").entered();
            let n_before = s.fluid.len();
            let quanta_before: i128 = s.fluid.mass.iter().map(|m| quanta(*m)).sum();
            let report = s
                .solver
                .step(&mut s.fluid, &mut s.walls, fluid_extra.as_deref(), dt)
                .map_err(|e| WorldError::Sph(e.to_string()))?;
            stats.fluid_interactions = report.interactions;
            stats.fluid_removed = report.removed;
            stats.fluid_guarded = report.guarded;
            debug_assert_eq!(n_before - report.removed, s.fluid.len());
            if report.removed > 0 {
                // Book exactly what left: the quanta present before minus those present after.
                let quanta_after: i128 = s.fluid.mass.iter().map(|m| quanta(*m)).sum();
                self.fluid_ledger
                    .remove_many(report.removed as u64, quanta_before - quanta_after);
            }
            for (b, tri) in self.bodies.iter_mut().zip(&report.triangle_force) {
                b.triangle_fluid_force.clone_from(tri);
                // Fixed order: triangle index.
                b.fluid_force = tri.iter().fold(DVec3::ZERO, |acc, f| acc + *f);
            }
        }
        let t_fluid = Instant::now();

        // Grains.
        self.impacts.clear();
        self.wet_rebounds.clear();
        let mut slidings: Vec<(usize, Sliding)> = Vec::new();
        let wet_model = match (&self.sph, self.scene.coupling.wet_restitution) {
            (Some(s), WetRestitutionChoice::Legendre2006) => Some(s.viscosity),
            _ => None,
        };
        if let Some(d) = &mut self.dem
            && !d.grains.is_empty()
        {
            let _span = tracing::info_span!("grains").entered();
            let walls: Vec<WallRef> = self
                .bodies
                .iter()
                .zip(&d.wall_material)
                .map(|(b, m)| WallRef::Mesh {
                    body: &b.body,
                    material: *m,
                })
                .collect();
            let external = grain_force.unwrap_or_else(|| vec![DVec3::ZERO; d.grains.len()]);
            // Sub-steps when grain-grain contacts need a shorter step than the fluid's (wall
            // contacts are sub-stepped per grain inside grit-dem); the limit is re-read before
            // every sub-step since it follows each contact's normal speed.
            let mut events = Vec::new();
            let (mut done, mut n_sub) = (0.0, 0usize);
            // Impulse and angular impulse (about each body's reference point) of the grains on
            // every body over the step.
            let mut load: Vec<(DVec3, DVec3)> = vec![(DVec3::ZERO, DVec3::ZERO); walls.len()];
            let centres: Vec<DVec3> = self.bodies.iter().map(|b| b.body.centre_world()).collect();
            while done < dt * (1.0 - 1e-12) {
                let limit = d
                    .solver
                    .stable_dt(&mut d.grains)
                    .map_err(|e| WorldError::Dem(e.to_string()))?;
                let left = dt - done;
                let min_h = dt / MAX_GRAIN_SUBSTEPS as f64;
                let h = if limit < left {
                    (0.999 * limit).max(min_h)
                } else {
                    left
                };
                let report = d
                    .solver
                    .step(&mut d.grains, &walls, &external, self.time + done, h)
                    .map_err(|e| WorldError::Dem(e.to_string()))?;
                for ((l, wl), c) in load.iter_mut().zip(&report.wall_loads).zip(&centres) {
                    l.0 += wl.force * h;
                    l.1 += wl.torque_about(*c) * h;
                }
                done += h;
                n_sub += 1;
                stats.grain_contacts = stats.grain_contacts.max(report.grain_contacts);
                stats.grain_wall_contacts += report.wall_contacts;
                stats.max_grain_substeps = stats.max_grain_substeps.max(report.max_substeps);
                if let Some(mu) = wet_model {
                    let e_dry = self
                        .scene
                        .grains
                        .as_ref()
                        .map_or(1.0, |g| g.contact.restitution());
                    apply_wet_restitution(
                        &report.events,
                        &mut d.grains,
                        &self.bodies,
                        &wet,
                        d.density,
                        mu,
                        e_dry,
                        &mut self.wet_onsets,
                        &mut self.wet_rebounds,
                    );
                }
                events.extend(report.events);
            }
            stats.grain_substeps = n_sub;
            // Parcels: each simulated grain stands for w real grains (mean weight, in grain
            // order).
            let w = if d.weight.is_empty() {
                1.0
            } else {
                d.weight.iter().sum::<f64>() / d.weight.len() as f64
            };
            drop(walls);
            for (b, (imp, ang)) in self.bodies.iter_mut().zip(&load) {
                b.grain_force = *imp * (w / dt);
                b.grain_torque = *ang * (w / dt);
            }
            for e in &events {
                if let (
                    WallEventKind::Sliding {
                        normal_force,
                        distance,
                    },
                    Some(tri),
                ) = (&e.kind, e.triangle)
                {
                    slidings.push((
                        e.body,
                        Sliding {
                            triangle: tri,
                            grain: e.grain_id,
                            substep: self.steps,
                            normal_force: normal_force.max(0.0),
                            distance: distance.max(0.0),
                            weight: d.weight.get(e.grain_index).copied().unwrap_or(1.0),
                        },
                    ));
                }
                if let (WallEventKind::Onset, Some(tri)) = (&e.kind, e.triangle) {
                    self.impacts.push((
                        e.body,
                        Impact {
                            triangle: tri,
                            grain: e.grain_id,
                            substep: self.steps,
                            time: e.time,
                            velocity: e.relative_velocity,
                            normal: e.normal,
                            mass: e.mass,
                            radius: e.radius,
                            density: d.density,
                            roundness: 1.0,
                            weight: d.weight.get(e.grain_index).copied().unwrap_or(1.0),
                        },
                    ));
                }
            }
        }
        for (k, b) in self.bodies.iter_mut().enumerate() {
            let mine: Vec<Impact> = self
                .impacts
                .iter()
                .filter(|(i, _)| *i == k)
                .map(|(_, imp)| *imp)
                .collect();
            b.impacts += mine.len() as u64;
            stats.impacts += mine.len();
            let slid: Vec<Sliding> = slidings
                .iter()
                .filter(|(i, _)| *i == k)
                .map(|(_, s)| *s)
                .collect();
            b.sliding_records += slid.len() as u64;
            stats.sliding_records += slid.len();
            if let Some(l) = &mut b.ledger {
                let wear_err = |e: grit_wear::WearError| WorldError::Wear {
                    body: b.name.clone(),
                    message: e.to_string(),
                };
                if !mine.is_empty() {
                    l.record_impacts(&mine).map_err(wear_err)?;
                }
                if !slid.is_empty() {
                    l.record_sliding(&slid).map_err(wear_err)?;
                }
            }
        }
        let t_grains = Instant::now();

        // Bodies that move: free bodies from the fluid force, the grain load and their weight.
        for (k, b) in self.bodies.iter_mut().enumerate() {
            if matches!(b.body.motion, Motion::Fixed) {
                continue;
            }
            let com = b.body.centre_world();
            let mut torque = b.grain_torque;
            // Fixed order: triangle index.
            for (t, f) in b.triangle_fluid_force.iter().enumerate() {
                let c = b.body.mesh.triangle_corners(t as u32);
                let centroid = b.body.to_world((c[0] + c[1] + c[2]) / 3.0);
                torque += (centroid - com).cross(*f);
            }
            let weight = b
                .body
                .mass_properties()
                .map_or(DVec3::ZERO, |m| m.mass * self.scene.gravity);
            b.body.advance(
                self.time,
                dt,
                b.fluid_force + b.grain_force + weight,
                torque,
            );
            if let Some(s) = &mut self.sph
                && let Some(w) = s.walls.get_mut(k)
            {
                // set_rigid_motion takes the velocity of the body-frame origin; Body::velocity
                // is that of the body's centre (mass centre or box centre).
                let origin_velocity = b.body.velocity
                    - b.body
                        .angular_velocity
                        .cross(b.body.centre_world() - b.body.pose.position);
                w.set_rigid_motion(
                    b.body.pose.rotation,
                    b.body.pose.position,
                    origin_velocity,
                    b.body.angular_velocity,
                );
            }
        }

        self.time += dt;
        self.steps += 1;

        // Emit and remove.
        let (mut nf, mut ng) = (FluidParticles::default(), GrainParticles::default());
        for jet in &mut self.jets {
            let (f, g) = jet.emit_until(
                self.time,
                &mut nf,
                &mut ng,
                &mut self.fluid_ledger,
                &mut self.grain_ledger,
            );
            stats.fluid_emitted += f;
            stats.grains_emitted += g;
        }
        self.absorb(nf, ng)?;
        if let Some(d) = &mut self.dem {
            let keep: Vec<bool> = d
                .grains
                .position
                .iter()
                .map(|p| self.scene.domain.contains(*p))
                .collect();
            for (i, k) in keep.iter().enumerate() {
                if !k {
                    self.grain_ledger.remove(d.grains.mass[i] * d.weight[i]);
                    stats.grains_removed += 1;
                }
            }
            if stats.grains_removed > 0 {
                d.grains.retain_mask(&keep);
                let mut i = 0;
                d.weight.retain(|_| {
                    i += 1;
                    keep[i - 1]
                });
            }
        }
        let t_end = Instant::now();

        stats.time = self.time;
        stats.fluid_count = self.sph.as_ref().map_or(0, |s| s.fluid.len());
        stats.grain_count = self.dem.as_ref().map_or(0, |d| d.grains.len());
        stats.body_fluid_force = self.bodies.iter().map(|b| b.fluid_force).collect();
        stats.body_grain_force = self.bodies.iter().map(|b| b.grain_force).collect();
        stats.phase_seconds = [
            (t_coupled - t_start).as_secs_f64(),
            (t_fluid - t_coupled).as_secs_f64(),
            (t_grains - t_fluid).as_secs_f64(),
            (t_end - t_grains).as_secs_f64(),
        ];
        Ok(stats)
    }

    /// The adaptive step: the fluid's CFL/force/viscous limits (the a-priori estimate while the
    /// fluid is empty); for a grain-only scene the grain-grain limit, capped by the output
    /// interval.
    fn adaptive_dt(&mut self) -> Result<(f64, &'static str), WorldError> {
        if let Some(s) = &mut self.sph {
            if !s.fluid.is_empty() {
                if !s.fluid.rates_valid {
                    s.solver
                        .evaluate(&mut s.fluid, &mut s.walls)
                        .map_err(|e| WorldError::Sph(e.to_string()))?;
                }
                let (dt, l) = s.solver.limits(&s.fluid, None).min();
                let name = match l {
                    grit_sph::Limit::Cfl => "cfl",
                    grit_sph::Limit::Force => "force",
                    grit_sph::Limit::Viscous => "viscous",
                    grit_sph::Limit::None => "none",
                };
                if dt.is_finite() && dt > 0.0 {
                    return Ok((dt.min(self.derived.fluid_dt.unwrap_or(f64::INFINITY)), name));
                }
            }
            return Ok((
                self.derived.fluid_dt.unwrap_or(self.scene.output.every),
                "cfl",
            ));
        }
        if let Some(d) = &mut self.dem {
            let dt = d
                .solver
                .stable_dt(&mut d.grains)
                .map_err(|e| WorldError::Dem(e.to_string()))?;
            let contact =
                self.derived.grain_dt.unwrap_or(f64::INFINITY) * crate::derived::STEPS_PER_CONTACT;
            return Ok((dt.min(contact).min(self.scene.output.every), "contact"));
        }
        Ok((self.scene.output.every, "none"))
    }

    /// The fluid interpolated at `points` [m] with the coupling kernel (Wendland C2 of smoothing
    /// length `max(h, 2 d_max)`, d_max the largest unresolved grain diameter), Shepard-normalised; `None` where the kernel sum is below
    /// [`MIN_FLUID_FRACTION`] (no fluid there) or the scene has no fluid.
    pub fn fluid_at(&self, points: &[DVec3]) -> Vec<Option<FluidSample>> {
        match self.coupling_kernel() {
            Some(c) => points
                .par_iter()
                .with_min_len(64)
                .map(|q| c.sample(*q).1)
                .collect(),
            None => vec![None; points.len()],
        }
    }

    fn coupling_kernel(&self) -> Option<CouplingKernel<'_>> {
        let s = self.sph.as_ref()?;
        if s.fluid.is_empty() {
            return None;
        }
        let h = s.solver.smoothing_length();
        let resolved = self.resolved_grains();
        let d_max = self.dem.as_ref().map_or(0.0, |d| {
            d.grains
                .radius
                .iter()
                .zip(&resolved)
                .filter(|(_, res)| !**res)
                .fold(0.0f64, |a, (r, _)| a.max(2.0 * r))
        });
        // One coupling length for all unresolved grains: h, widened to 2 d_max when they are
        // large (resolved grains use the penalty contact instead).
        let hc = h.max(UNRESOLVED_MIN_H_OVER_D * d_max);
        let support = WendlandC2.support_radius(hc);
        let grid = CellGrid::build(
            GridSpec::bounding(&s.fluid.position, support),
            &s.fluid.position,
        )
        .ok()?;
        let g = self.scene.gravity;
        Some(CouplingKernel {
            fluid: &s.fluid,
            grid,
            hc,
            support,
            // grit-sph stores the acceleration without gravity: Du/Dt = a + g.
            material_acceleration: s.fluid.acceleration.iter().map(|a| *a + g).collect(),
            viscosity: s.viscosity,
        })
    }

    /// Fluid forces on every grain [N] (as external forces for grit-dem, added mass folded in),
    /// the reaction per fluid particle as an acceleration [m/s^2] when two-way, and the number of
    /// grain-fluid kernel pairs.
    fn coupling_forces(&self) -> CouplingOut {
        let dry = |n: usize| CouplingOut {
            grain_force: None,
            fluid_extra: None,
            pairs: 0,
            wet: vec![false; n],
        };
        let (Some(s), Some(d)) = (&self.sph, &self.dem) else {
            return dry(self.dem.as_ref().map_or(0, |d| d.grains.len()));
        };
        if d.grains.is_empty() {
            return dry(0);
        }
        let Some(ck) = self.coupling_kernel() else {
            return dry(d.grains.len());
        };
        let g = self.scene.gravity;
        let two_way = self.scene.coupling.mode == CouplingMode::TwoWay;
        let resolved = self.resolved_grains();
        let any_resolved = resolved.iter().any(|r| *r);
        let penalty = match (&self.scene.fluid, self.derived.sound_speed) {
            (Some(f), Some(c)) => PenaltyContact::for_fluid(f.spacing, c),
            _ => PenaltyContact::for_fluid(f64::NAN, f64::NAN),
        };
        // Two-way: the fluid's material acceleration includes the grains' reaction of this
        // step, which grit-sph's stored acceleration leaves out (it has neither gravity nor extra
        // forces). Its drag part does not depend on Du/Dt: it is spread first and added to the
        // Du/Dt the added-mass term samples. Without it a settling suspension carried an extra
        // C_a phi of its load (tests/hindered_settling.rs: 1/(1 + 1.5 phi) instead of 1/(1 + phi)).
        let mut ck = ck;
        if two_way {
            let extra = drag_reaction_acceleration(&ck, &self.force_model, d, &resolved);
            for (a, e) in ck.material_acceleration.iter_mut().zip(&extra) {
                *a += *e;
            }
        }
        #[allow(clippy::type_complexity)]
        let per_grain: Vec<(DVec3, Vec<(usize, usize, DVec3)>, usize, bool)> = (0..d.grains.len())
            .into_par_iter()
            .with_min_len(64)
            .map(|i| {
                if resolved[i] {
                    return resolved_contact(&ck, &penalty, &d.grains, i);
                }
                let (nb, sample) = ck.sample(d.grains.position[i]);
                let Some(sample) = sample else {
                    return (DVec3::ZERO, Vec::new(), nb.len(), false);
                };
                let m = d.grains.mass[i];
                let diameter = 2.0 * d.grains.radius[i];
                let rho_p = m / (std::f64::consts::PI / 6.0 * diameter.powi(3));
                let r = grain_response(
                    &self.force_model,
                    &sample,
                    diameter,
                    rho_p,
                    d.grains.velocity[i],
                    m * g,
                );
                let mut records = Vec::new();
                if two_way {
                    spread_reaction(
                        &s.fluid.mass,
                        &s.fluid.density,
                        &nb,
                        i,
                        r.reaction_on_fluid() * d.weight[i],
                        &mut records,
                    );
                }
                (m * r.acceleration - m * g, records, nb.len(), true)
            })
            .collect();
        let pairs = per_grain.iter().map(|p| p.2).sum();
        let forces = per_grain.iter().map(|p| p.0).collect();
        let wet = per_grain.iter().map(|p| p.3).collect();
        // Resolved grains always push the fluid (they are walls to it, also in one-way mode).
        let extra = if two_way || any_resolved {
            let mut records: Vec<_> = per_grain.into_iter().flat_map(|p| p.1).collect();
            let f = gather_reactions(&mut records, s.fluid.len());
            Some(f.iter().zip(&s.fluid.mass).map(|(f, m)| *f / *m).collect())
        } else {
            None
        };
        CouplingOut {
            grain_force: Some(forces),
            fluid_extra: extra,
            pairs,
            wet,
        }
    }

    /// Steps until `time` [s] (or the scene's end time, whichever is first), calling `observer`
    /// after every step; returns the number of steps taken.
    pub fn run_until(
        &mut self,
        time: f64,
        mut observer: impl FnMut(&World, &StepStats),
    ) -> Result<u64, WorldError> {
        if time < self.time {
            return Err(WorldError::TimeInPast {
                now: self.time,
                asked: time,
            });
        }
        let stop = time.min(self.scene.end_time);
        let mut n = 0;
        // Stop within a relative 1e-12 of the target to avoid a last step of round-off size.
        while self.time < stop * (1.0 - 1e-12) {
            let remaining = stop - self.time;
            let stats = self.step_capped(remaining)?;
            n += 1;
            observer(self, &stats);
        }
        Ok(n)
    }

    /// A step no longer than `cap` [s].
    fn step_capped(&mut self, cap: f64) -> Result<StepStats, WorldError> {
        let end = self.scene.end_time;
        self.scene.end_time = (self.time + cap).min(end);
        let r = self.step();
        self.scene.end_time = end;
        r
    }
}

/// Penalty contact of resolved grain `i` with the fluid (Potapov et al. 2001,
/// [`crate::coupling::resolved`]): the force on the grain [N] (minus the sum of the forces on
/// the fluid particles, summed in the grid's fixed order), the force record on every fluid
/// particle in range, the number of those particles and whether there is any. One simulated
/// grain is one real grain here (a parcel weight does not scale a surface contact).
#[allow(clippy::type_complexity)]
fn resolved_contact(
    ck: &CouplingKernel<'_>,
    penalty: &PenaltyContact,
    grains: &Grains,
    i: usize,
) -> (DVec3, Vec<(usize, usize, DVec3)>, usize, bool) {
    let f = ck.fluid;
    let (centre, radius, vg) = (grains.position[i], grains.radius[i], grains.velocity[i]);
    let mut records = Vec::new();
    let mut on_grain = DVec3::ZERO;
    let mut n = 0;
    ck.grid
        .for_each_within(&f.position, centre, penalty.reach(radius), |j, _, _| {
            n += 1;
            let a = penalty.acceleration(f.position[j], f.velocity[j], centre, radius, vg);
            if a != DVec3::ZERO {
                let force = a * f.mass[j];
                on_grain -= force;
                records.push((j, i, force));
            }
        });
    (on_grain, records, n, n > 0)
}

/// Acceleration [m/s^2] of every fluid particle from the drag reactions of the unresolved grains
/// (parcel weights included), spread and gathered like the full reactions (fixed order).
fn drag_reaction_acceleration(
    ck: &CouplingKernel<'_>,
    model: &ForceModel,
    d: &DemPart,
    resolved: &[bool],
) -> Vec<DVec3> {
    let f = ck.fluid;
    let mut records: Vec<(usize, usize, DVec3)> = (0..d.grains.len())
        .into_par_iter()
        .with_min_len(64)
        .flat_map_iter(|i| {
            let mut out = Vec::new();
            if resolved[i] {
                return out;
            }
            let (nb, sample) = ck.sample(d.grains.position[i]);
            if let Some(s) = sample {
                let drag = drag_force(
                    &model.drag,
                    s.density,
                    s.viscosity,
                    2.0 * d.grains.radius[i],
                    s.velocity,
                    d.grains.velocity[i],
                );
                spread_reaction(&f.mass, &f.density, &nb, i, -drag * d.weight[i], &mut out);
            }
            out
        })
        .collect();
    gather_reactions(&mut records, f.len())
        .iter()
        .zip(&f.mass)
        .map(|(force, m)| *force / *m)
        .collect()
}

/// The fluid's neighbour grid and arrays for kernel interpolation at grains.
struct CouplingKernel<'a> {
    fluid: &'a Fluid,
    grid: CellGrid,
    hc: f64,
    support: f64,
    material_acceleration: Vec<DVec3>,
    viscosity: f64,
}

impl CouplingKernel<'_> {
    /// Neighbours of `q` (grid order) and the fluid sample there, `None` out of the fluid.
    fn sample(&self, q: DVec3) -> (Vec<KernelNeighbour>, Option<FluidSample>) {
        let f = self.fluid;
        let kernel = WendlandC2;
        let mut nb = Vec::new();
        self.grid
            .for_each_within(&f.position, q, self.support, |j, r, dist| {
                nb.push(KernelNeighbour {
                    index: j,
                    w: kernel.value(dist, self.hc),
                    grad_w: kernel.gradient(r, self.hc),
                });
            });
        let fraction: f64 = nb
            .iter()
            .map(|n| f.mass[n.index] / f.density[n.index] * n.w)
            .sum();
        if fraction < MIN_FLUID_FRACTION {
            return (nb, None);
        }
        let view = FluidView {
            mass: &f.mass,
            density: &f.density,
            velocity: &f.velocity,
            pressure: &f.pressure,
            acceleration: &self.material_acceleration,
            viscosity: self.viscosity,
        };
        let sample = sample_fluid(&view, &nb);
        (nb, sample)
    }
}

/// Wet restitution (Legendre et al. 2006): at the onset of a grain-wall contact the normal
/// approach speed and whether the grain is in the fluid are kept; when the contact ends, the
/// grain's normal velocity relative to the wall (now a rebound) is scaled by
/// e_wet / e_dry = exp(-35 / St), St = rho_p d V / (9 mu), so the dry contact law's e_dry becomes
/// the fit's e_wet. Grains out of the fluid rebound dry. Events are processed in grit-dem's order
/// (grain index, then time), so the result does not depend on the thread count.
#[allow(clippy::too_many_arguments)]
fn apply_wet_restitution(
    events: &[grit_dem::WallContactEvent],
    grains: &mut Grains,
    bodies: &[BodyState],
    wet: &[bool],
    grain_density: f64,
    viscosity: f64,
    e_dry: f64,
    onsets: &mut BTreeMap<(u64, usize), WetOnset>,
    rebounds: &mut Vec<WetRebound>,
) {
    for e in events {
        let key = (e.grain_id, e.body);
        match e.kind {
            WallEventKind::Onset => {
                onsets.insert(
                    key,
                    WetOnset {
                        approach_speed: (-e.relative_velocity.dot(e.normal)).max(0.0),
                        wet: wet.get(e.grain_index).copied().unwrap_or(false),
                    },
                );
            }
            WallEventKind::End => {
                let Some(onset) = onsets.remove(&key) else {
                    continue;
                };
                if !onset.wet || e_dry <= 0.0 {
                    continue;
                }
                let i = e.grain_index;
                let Some(v) = grains.velocity.get(i).copied() else {
                    continue;
                };
                let stokes = impact_stokes(
                    grain_density,
                    2.0 * e.radius,
                    onset.approach_speed,
                    viscosity,
                );
                let factor = legendre_2006(e_dry, stokes) / e_dry;
                let wall_v = bodies
                    .get(e.body)
                    .map_or(DVec3::ZERO, |b| b.body.point_velocity(e.point));
                let vn = (v - wall_v).dot(e.normal);
                if vn > 0.0 {
                    grains.velocity[i] = v - (1.0 - factor) * vn * e.normal;
                }
                rebounds.push(WetRebound {
                    body: e.body,
                    grain: e.grain_id,
                    approach_speed: onset.approach_speed,
                    stokes,
                    factor,
                });
            }
            WallEventKind::Sliding { .. } => {}
        }
    }
}
